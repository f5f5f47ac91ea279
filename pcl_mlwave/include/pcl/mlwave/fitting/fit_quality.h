#pragma once

#include <pcl/mlwave/template/face_template.h>
#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/common/mesh.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief How well a fitted face matches its scan, in the one definition every tool reports.
  *
  * Distances are exact point-to-surface distances from every unmasked fitted vertex to the scan's surface (its
  * triangles; the nearest scan point for a cloud without faces), over all fitted vertices, not only those the
  * surface term used; the vertices farther than tau are counted apart. Two coverage figures catch a fit to
  * something that is not a face: the share of fitted vertices with a correspondence, and the share of the scan
  * points near the fitted face (within tau) that lie on it (within 2 mm): a face scan puts nearly all of its near
  * points on the fit, a random cloud puts them anywhere in the tau shell.
  */
struct FitQuality
{
  bool exact_surface = false;  ///< true: distances to the scan's triangles; false: to its nearest points
  int vertices = 0;            ///< unmasked fitted vertices
  double median_mm = 0.0;
  double mean_mm = 0.0;
  double below_1mm = 0.0;      ///< fraction of vertices
  int beyond_tau = 0;          ///< vertices farther than tau from the scan
  double tau_mm = 0.0;
  double face_coverage = 0.0;  ///< fraction of unmasked vertices with a correspondence in the final surface term
  int near_scan_points = 0;    ///< scan points (sampled) within tau of the fitted face
  double near_points_on_fit = 0.0;  ///< of those, the fraction within 2 mm
  Eigen::VectorXd vertex_distances;  ///< per grid vertex (mm), NaN where masked
  std::vector<std::string> warnings;

  /** Below these a fit gets a warning. */
  static constexpr double kMinFaceCoverage = 0.5;
  static constexpr double kMinNearPointsOnFit = 0.6;
};

/** \brief Measures \a fit against \a scan (scan frame, mm): see FitQuality. At most \a max_scan_samples scan
  * points (evenly strided) are used for the near-point share. */
FitQuality
assessFitQuality (const FaceTemplate& face, const FitResult& fit, const Mesh& scan, double tau_mm,
                  Eigen::Index max_scan_samples = 60000);

} // namespace mlwave
} // namespace pcl
