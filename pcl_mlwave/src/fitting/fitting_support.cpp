#include "fitting_support.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

Correspondences
findCorrespondences (const FaceTemplate& face, const Eigen::Matrix3Xd& fitted, const FittingTarget& target,
                     const FittingOptions& options)
{
  const std::vector<NearestTargetPoint> nearest = target.nearest (fitted, options.threads);
  const double tau2 = options.max_correspondence_distance * options.max_correspondence_distance;
  const bool check_normals = options.max_normal_angle_deg < 180.0;
  const double min_cos = std::cos (options.max_normal_angle_deg * M_PI / 180.0);
  const GridSize& grid = face.grid ();
  Correspondences result;
  result.index.assign (static_cast<std::size_t> (fitted.cols ()), -1);
  result.distances.setConstant (fitted.cols (), std::numeric_limits<double>::quiet_NaN ());
  for (Eigen::Index g = 0; g < fitted.cols (); ++g) {
    if (face.isMasked (g))
      continue;
    const NearestTargetPoint& p = nearest[static_cast<std::size_t> (g)];
    result.distances[g] = std::sqrt (p.squared_distance);
    if (p.index < 0 || p.squared_distance > tau2)
      continue;
    if (check_normals && target.hasNormal (p.index)) {
      const int r = grid.rowOf (g), c = grid.colOf (g);
      const auto at = [&] (int rr, int cc) {
        return fitted.col (grid.index (std::clamp (rr, 0, grid.rows - 1), std::clamp (cc, 0, grid.cols - 1)));
      };
      const Eigen::Vector3d normal = (at (r, c + 1) - at (r, c - 1)).cross (at (r + 1, c) - at (r - 1, c));
      const double length = normal.norm ();
      if (length > 0.0 && std::abs (normal.dot (target.normals ().col (p.index))) < min_cos * length)
        continue;
    }
    result.index[static_cast<std::size_t> (g)] = p.index;
  }
  return result;
}

WeightBounds
boxBounds (double mean, double stddev, double lambda, double reference, double value, bool fit)
{
  const double half = lambda * stddev;
  WeightBounds bounds {std::min (mean - half, reference), std::max (mean + half, reference), false};
  if (!fit || !(bounds.upper > bounds.lower)) {
    const double epsilon = 1e-12 * std::max (1.0, std::abs (value));
    return {value - epsilon, value + epsilon, true};
  }
  bounds.lower = std::min (bounds.lower, value);
  bounds.upper = std::max (bounds.upper, value);
  return bounds;
}

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
