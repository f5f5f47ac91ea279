#pragma once
// Internal: a scan as its sensor saw it. A range scan holds one surface per line of sight, so what lies in front of a
// face along that line (a hand, hair) hides the face behind it: the automatic initialisation's occlusion-aware search
// asks "how far in front of this point is the scan?".

#include <pcl/mlwave/fitting/fitting_target.h>

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

/** \brief The axis a range scan was taken along, up to its sign: the direction most of its normals share (the
  * principal axis of their scatter, which their orientation does not change); \a fallback where it has no normals. */
Eigen::Vector3d
viewingAxis (const FittingTarget& target, const Eigen::Vector3d& fallback);

/** \brief Points seen along one direction: per square cell across it, the depth of the frontmost point. The cells
  * grow where the points spread so far that there would be more than 4 million of them. */
class DepthBuffer
{
public:
  DepthBuffer (const Eigen::Matrix3Xd& points, const Eigen::Vector3d& towards_sensor, double cell);

  /** \brief How far (mm) the frontmost point in \a p's cell lies in front of \a p (negative: behind it); NaN where
    * the cell holds none, so that every comparison with it is false. */
  double inFront (const Eigen::Vector3d& p) const;

  const Eigen::Vector3d& view () const { return view_; }
  /** \brief The cell size (mm): the one asked for, or coarser where the points spread so far that the buffer would
    * exceed its bound (4 million cells). */
  double cell () const { return cell_; }
  std::size_t cellCount () const { return front_.size (); }

private:
  Eigen::Vector2d across (const Eigen::Vector3d& p) const { return {across_.dot (p), up_.dot (p)}; }
  std::ptrdiff_t cellOf (const Eigen::Vector3d& p) const;

  Eigen::Vector3d view_, across_, up_;
  double cell_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero ();
  std::ptrdiff_t columns_ = 0, rows_ = 0;
  std::vector<double> front_;
};

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
