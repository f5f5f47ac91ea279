#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/fit_evaluation.h>
#include <pcl/mlwave/fitting/fit_quality.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <cmath>
#include <limits>
#include <sstream>

namespace pcl {
namespace mlwave {

FitQuality
assessFitQuality (const FaceTemplate& face, const FitResult& fit, const Mesh& scan, double tau_mm,
                  Eigen::Index max_scan_samples)
{
  const Eigen::Index n = fit.fitted_vertices.cols ();
  if (n != static_cast<Eigen::Index> (face.numVertices ()))
    throw InvalidInputError ("fit quality: the fit has " + std::to_string (n) + " vertices, the template " +
                             std::to_string (face.numVertices ()));
  if (scan.vertices.cols () == 0)
    throw InvalidInputError ("fit quality: the scan is empty");
  FitQuality quality;
  quality.tau_mm = tau_mm;
  quality.vertex_distances.setConstant (n, std::numeric_limits<double>::quiet_NaN ());
  Eigen::Matrix3Xd unmasked (3, n);
  std::vector<Eigen::Index> index;
  for (Eigen::Index g = 0; g < n; ++g)
    if (!face.isMasked (g)) {
      unmasked.col (static_cast<Eigen::Index> (index.size ())) = fit.fitted_vertices.col (g);
      index.push_back (g);
    }
  unmasked.conservativeResize (3, static_cast<Eigen::Index> (index.size ()));
  Eigen::VectorXd distances;
  quality.exact_surface = scan.numFaces () > 0;
  if (quality.exact_surface)
    distances = TriangleMeshSearch (scan).distances (unmasked);
  else {
    Eigen::Matrix3Xd finite (3, scan.vertices.cols ());
    Eigen::Index kept = 0;
    for (Eigen::Index i = 0; i < scan.vertices.cols (); ++i)
      if (scan.vertices.col (i).allFinite ())
        finite.col (kept++) = scan.vertices.col (i);
    finite.conservativeResize (3, kept);
    const FittingTarget cloud (std::move (finite));
    const std::vector<NearestTargetPoint> nearest = cloud.nearest (unmasked);
    distances.resize (unmasked.cols ());
    for (Eigen::Index i = 0; i < distances.size (); ++i)
      distances[i] = std::sqrt (nearest[static_cast<std::size_t> (i)].squared_distance);
  }
  std::vector<double> values (distances.data (), distances.data () + distances.size ());
  for (std::size_t i = 0; i < index.size (); ++i) {
    quality.vertex_distances[index[i]] = distances[static_cast<Eigen::Index> (i)];
    quality.beyond_tau += distances[static_cast<Eigen::Index> (i)] > tau_mm ? 1 : 0;
  }
  const ErrorSummary summary = summariseErrors (values);
  quality.vertices = summary.count;
  quality.median_mm = summary.median;
  quality.mean_mm = summary.mean;
  quality.below_1mm = summary.below_1mm;

  int with_correspondence = 0;
  for (Eigen::Index g : index)
    with_correspondence += fit.vertex_has_correspondence.size () == static_cast<std::size_t> (n) &&
                               fit.vertex_has_correspondence[static_cast<std::size_t> (g)]
                             ? 1
                             : 0;
  quality.face_coverage = index.empty () ? 0.0 : static_cast<double> (with_correspondence) / static_cast<double> (index.size ());

  // The scan side: where do the scan points near the fitted face lie?
  const Mesh fitted = face.mesh (fit.fitted_vertices);
  const TriangleMeshSearch fitted_search (fitted);
  const Eigen::Index stride = std::max<Eigen::Index> (1, (scan.vertices.cols () + max_scan_samples - 1) / max_scan_samples);
  Eigen::Matrix3Xd samples (3, (scan.vertices.cols () + stride - 1) / stride);
  Eigen::Index count = 0;
  for (Eigen::Index i = 0; i < scan.vertices.cols (); i += stride)
    if (scan.vertices.col (i).allFinite ())
      samples.col (count++) = scan.vertices.col (i);
  samples.conservativeResize (3, count);
  const Eigen::VectorXd to_fit = fitted_search.distances (samples);
  int near = 0, on = 0;
  for (Eigen::Index i = 0; i < to_fit.size (); ++i)
    if (to_fit[i] <= tau_mm) {
      ++near;
      on += to_fit[i] <= 2.0 ? 1 : 0;
    }
  quality.near_scan_points = near;
  quality.near_points_on_fit = near > 0 ? static_cast<double> (on) / near : 0.0;

  std::ostringstream text;
  if (quality.face_coverage < FitQuality::kMinFaceCoverage) {
    text << "the scan covers only " << std::lround (100.0 * quality.face_coverage)
         << " % of the fitted face within tau: most of the fit is the model's prior, not data";
    quality.warnings.push_back (text.str ());
    text.str ("");
  }
  if (quality.near_points_on_fit < FitQuality::kMinNearPointsOnFit) {
    text << "only " << std::lround (100.0 * quality.near_points_on_fit) << " % of the " << near
         << " scan points within tau of the fitted face lie on it (within 2 mm): the scan may not hold a face "
            "surface here (a cloud without a surface, the wrong landmarks, or a bad pose)";
    quality.warnings.push_back (text.str ());
  }
  return quality;
}

} // namespace mlwave
} // namespace pcl
