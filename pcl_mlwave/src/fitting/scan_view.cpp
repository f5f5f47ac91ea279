#include "scan_view.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

namespace {
/** The most cells a depth buffer holds (8 bytes each): a face scan at 2 mm needs about 20 000. */
constexpr std::ptrdiff_t kMaxCells = 4'000'000;
} // namespace


Eigen::Vector3d
viewingAxis (const FittingTarget& target, const Eigen::Vector3d& fallback)
{
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero ();
  Eigen::Index counted = 0;
  for (Eigen::Index i = 0; i < target.size (); ++i)
    if (target.hasNormal (i)) {
      scatter += target.normals ().col (i) * target.normals ().col (i).transpose ();
      ++counted;
    }
  if (counted < 30)
    return fallback.normalized ();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver (scatter);
  return solver.eigenvectors ().col (2);  // eigenvalues come ascending
}

DepthBuffer::DepthBuffer (const Eigen::Matrix3Xd& points, const Eigen::Vector3d& towards_sensor, double cell)
  : view_ (towards_sensor.normalized ()), cell_ (cell)
{
  across_ = view_.unitOrthogonal ();
  up_ = view_.cross (across_);
  if (points.cols () == 0)
    return;
  Eigen::Vector2d low = Eigen::Vector2d::Constant (std::numeric_limits<double>::infinity ()), high = -low;
  for (Eigen::Index i = 0; i < points.cols (); ++i) {
    const Eigen::Vector2d c = across (points.col (i));
    low = low.cwiseMin (c);
    high = high.cwiseMax (c);
  }
  origin_ = low;
  // A scene far larger than a face (metres of room in mm) would need billions of cells: coarser cells keep the
  // buffer bounded.
  const Eigen::Vector2d extent = high - low;
  const auto cellsAt = [&] (double cell) {
    return (std::floor (extent.x () / cell) + 1.0) * (std::floor (extent.y () / cell) + 1.0);
  };
  while (cellsAt (cell_) > static_cast<double> (kMaxCells))
    cell_ *= 1.25;
  columns_ = static_cast<std::ptrdiff_t> (extent.x () / cell_) + 1;
  rows_ = static_cast<std::ptrdiff_t> (extent.y () / cell_) + 1;
  front_.assign (static_cast<std::size_t> (columns_ * rows_), std::numeric_limits<double>::quiet_NaN ());
  for (Eigen::Index i = 0; i < points.cols (); ++i) {
    double& front = front_[static_cast<std::size_t> (cellOf (points.col (i)))];
    const double depth = view_.dot (points.col (i));
    if (!(front >= depth))  // NaN: the cell's first point
      front = depth;
  }
}

std::ptrdiff_t
DepthBuffer::cellOf (const Eigen::Vector3d& p) const
{
  const Eigen::Vector2d c = (across (p) - origin_) / cell_;
  if (!(c.x () >= 0.0 && c.y () >= 0.0 && c.x () < static_cast<double> (columns_) && c.y () < static_cast<double> (rows_)))
    return -1;
  return static_cast<std::ptrdiff_t> (c.y ()) * columns_ + static_cast<std::ptrdiff_t> (c.x ());
}

double
DepthBuffer::inFront (const Eigen::Vector3d& p) const
{
  const std::ptrdiff_t k = cellOf (p);
  return k < 0 ? std::numeric_limits<double>::quiet_NaN () : front_[static_cast<std::size_t> (k)] - view_.dot (p);
}

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
