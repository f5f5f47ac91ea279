#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/surface_alignment.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <cmath>
#include <string>

namespace pcl {
namespace mlwave {

SurfaceAlignment
alignToSurface (const Eigen::Matrix3Xd& points, const Mesh& mesh, const TriangleMeshSearch& search,
                const SimilarityTransform& start, const SurfaceAlignmentOptions& options)
{
  if (!points.allFinite ())
    throw InvalidInputError ("surface alignment: non-finite point");
  if (options.max_iterations < 1 || !(options.max_distance > 0.0) || !(options.tolerance >= 0.0))
    throw InvalidInputError ("surface alignment: max_iterations must be >= 1, max_distance > 0, tolerance >= 0");
  const int unknowns = options.estimate_scale ? 7 : 6;  // rotation, translation[, log scale]
  SurfaceAlignment result;
  result.transform = start;
  for (int round = 0; round < options.max_iterations; ++round) {
    const Eigen::Matrix3Xd placed = result.transform.apply (points);
    // Linearised about the placed points' centroid, so that rotation, scale and shift barely couple.
    const Eigen::Vector3d centre = placed.rowwise ().mean ();
    Eigen::Matrix<double, 7, 7> normal = Eigen::Matrix<double, 7, 7>::Zero ();
    Eigen::Matrix<double, 7, 1> gradient = Eigen::Matrix<double, 7, 1>::Zero ();
    std::size_t pairs = 0;
    double squared = 0.0;
    for (Eigen::Index i = 0; i < points.cols (); ++i) {
      const SurfacePoint hit = search.closestPoint (placed.col (i));
      if (!(hit.distance <= options.max_distance))
        continue;
      const Eigen::Vector3d a = mesh.vertices.col (hit.corners[0]), b = mesh.vertices.col (hit.corners[1]),
                            c = mesh.vertices.col (hit.corners[2]);
      const Eigen::Vector3d cross = (b - a).cross (c - a);
      if (!(cross.norm () > 0.0))
        continue;  // a degenerate triangle has no plane
      const Eigen::Vector3d n = cross.normalized ();
      const Eigen::Vector3d arm = placed.col (i) - centre;
      Eigen::Matrix<double, 7, 1> row;
      row << arm.cross (n), n, n.dot (arm);
      const double residual = n.dot (placed.col (i) - hit.point);
      normal += row * row.transpose ();
      gradient += row * residual;
      squared += residual * residual;
      ++pairs;
    }
    if (pairs < 6)
      throw InvalidInputError ("surface alignment: " + std::to_string (pairs) + " of " + std::to_string (points.cols ()) +
                               " points within " + std::to_string (options.max_distance) + " mm of the surface");
    const Eigen::VectorXd step = -normal.topLeftCorner (unknowns, unknowns).ldlt ().solve (gradient.head (unknowns));
    if (!step.allFinite ())
      throw InvalidInputError ("surface alignment: the points do not determine a motion (a plane or a line?)");
    // The update x -> s_d R_d (x - centre) + centre + t_d, composed after the current transform.
    SimilarityTransform update;
    const Eigen::Vector3d omega = step.head<3> ();
    if (omega.norm () > 0.0)
      update.rotation = Eigen::AngleAxisd (omega.norm (), omega.normalized ()).toRotationMatrix ();
    update.scale = options.estimate_scale ? std::exp (step[6]) : 1.0;
    update.translation = centre + step.segment<3> (3) - update.scale * (update.rotation * centre);
    result.transform = update * result.transform;
    result.rms_mm = std::sqrt (squared / static_cast<double> (pairs));
    result.pairs = pairs;
    result.iterations = round + 1;
    if ((update.apply (placed) - placed).colwise ().norm ().maxCoeff () <= options.tolerance) {
      result.converged = true;
      break;
    }
  }
  return result;
}

} // namespace mlwave
} // namespace pcl
