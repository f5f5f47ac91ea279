#pragma once

#include <pcl/mlwave/template/face_template.h>
#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/fitting_options.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The errors of one fit of one scan (paper section 6.2/6.3), per grid vertex.
  *
  * ground_truth_error: exact point-to-triangle distance (mm) from each fitted vertex to the ground-truth
  * surface; data_distance: to the scan's triangulated surface; both NaN where the vertex is not evaluated.
  * evaluated: unmasked, inside the evaluation region (the unoccluded region for occluded scans, else all)
  * and with a correspondence in the fit's final surface term (vertex_has_correspondence); evaluated_all: the
  * same without the correspondence condition (ground-truth error only). detail: inside the characteristic
  * detail region. evaluated_with_data: of evaluated_all, the vertices whose closest point on the true surface has
  * the scan within kTrueDataRadius: a vertex set fixed by the scan and the truth, not by the fit's own
  * correspondences, so that methods (or options) that pair different vertices are compared on the same vertices.
  */
struct FitErrors
{
  static constexpr double kTrueDataRadius = 2.0;  ///< mm: the scan's noise and sampling, far under an occluder's offset

  Eigen::VectorXd ground_truth_error;
  Eigen::VectorXd data_distance;
  std::vector<std::uint8_t> evaluated;
  std::vector<std::uint8_t> evaluated_all;
  std::vector<std::uint8_t> evaluated_with_data;
  std::vector<std::uint8_t> detail;
};

/** \brief The errors of \a fit against \a ground_truth and \a scan (both in the scan frame, mm).
  * \a region: one flag per grid vertex (1 = evaluate), or empty for every vertex. Vertices of the
  * FaceTemplate::kCharacteristicDetailRegion region are flagged in FitErrors::detail (none when the template
  * lacks it). Throws InvalidInputError when sizes disagree. */
FitErrors
measureFitErrors (const FaceTemplate& face, const FitResult& fit, const TriangleMeshSearch& ground_truth,
                  const TriangleMeshSearch& scan, const std::vector<std::uint8_t>& region = {});

/** \brief Per grid vertex of \a fitted (the scan frame): 1 where the surface term of \a options would pair it with a
  * point of \a target (unmasked, nearest point within tau, normal test), the test that sets a fit's
  * vertex_has_correspondence, applied to a fitted shape read back from disk (mlw_track's summary). */
std::vector<std::uint8_t>
surfaceCorrespondenceFlags (const FaceTemplate& face, const Eigen::Matrix3Xd& fitted, const FittingTarget& target,
                            const FittingOptions& options);

/** \brief Median, mean, RMS and the share under 1 mm of a sample of errors (mm). */
struct ErrorSummary
{
  int count = 0;
  double median = 0.0;   ///< NaN for an empty sample
  double mean = 0.0;     ///< NaN for an empty sample
  double rms = 0.0;      ///< NaN for an empty sample
  double below_1mm = 0.0;  ///< fraction in [0, 1]; NaN for an empty sample
};

/** \brief The summary of \a values (NaN entries are skipped). The median of an even count is the mean of the
  * two middle values. */
ErrorSummary
summariseErrors (std::vector<double> values);

/** \brief The entries of \a values whose flag in \a selection (and, when given, in \a also) is set. */
std::vector<double>
selectErrors (const Eigen::VectorXd& values, const std::vector<std::uint8_t>& selection,
              const std::vector<std::uint8_t>* also = nullptr);

/** \brief The cumulative error curve: for each threshold x, the fraction of \a values (NaN skipped) that are
  * below x. */
std::vector<double>
cumulativeErrorCurve (const std::vector<double>& values, const std::vector<double>& thresholds);

/** \brief Per grid vertex: "vertex,evaluated,evaluated_all,evaluated_with_data,detail,ground_truth_mm,data_mm" (empty fields for
  * NaN), with a header line; exact to 9 significant digits. */
std::string
formatFitErrorsCsv (const FitErrors& errors);

} // namespace mlwave
} // namespace pcl
