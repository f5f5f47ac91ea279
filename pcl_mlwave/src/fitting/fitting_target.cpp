#include "../parallel_for.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/fitting_target.h>

#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace pcl {
namespace mlwave {

namespace {

/** nanoflann's dataset interface over the columns of a 3 x n matrix. */
struct ColumnCloud
{
  const Eigen::Matrix3Xd* points = nullptr;

  std::size_t kdtree_get_point_count () const { return static_cast<std::size_t> (points->cols ()); }
  double kdtree_get_pt (std::size_t i, std::size_t dim) const { return (*points) (static_cast<Eigen::Index> (dim), static_cast<Eigen::Index> (i)); }
  template <class Box> bool kdtree_get_bbox (Box&) const { return false; }
};

using KdTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, ColumnCloud>, ColumnCloud, 3, unsigned>;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN ();

} // namespace

struct FittingTarget::Index
{
  ColumnCloud cloud;
  KdTree tree;

  explicit Index (const Eigen::Matrix3Xd& points)
  : cloud {&points}, tree (3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams (10))
  {
    tree.buildIndex ();
  }
};

FittingTarget::FittingTarget (Eigen::Matrix3Xd points, Eigen::Matrix3Xd normals)
: points_ (std::move (points)), normals_ (std::move (normals))
{
  if (points_.cols () == 0)
    throw InvalidInputError ("fitting target: the scan has no points");
  if (!points_.allFinite ())
    throw InvalidInputError ("fitting target: the scan has non-finite points");
  if (normals_.cols () != 0 && normals_.cols () != points_.cols ())
    throw InvalidInputError ("fitting target: " + std::to_string (normals_.cols ()) + " normals for " +
                             std::to_string (points_.cols ()) + " points");
  index_ = std::make_unique<Index> (points_);
}

FittingTarget::~FittingTarget () = default;
FittingTarget::FittingTarget (FittingTarget&& other) noexcept
: points_ (std::move (other.points_)), normals_ (std::move (other.normals_)), index_ (std::move (other.index_))
{
  // The kd-tree reads the points through a pointer: point it at the moved-to matrix.
  if (index_)
    index_->cloud.points = &points_;
}
FittingTarget&
FittingTarget::operator= (FittingTarget&& other) noexcept
{
  points_ = std::move (other.points_);
  normals_ = std::move (other.normals_);
  index_ = std::move (other.index_);
  if (index_)
    index_->cloud.points = &points_;
  return *this;
}

FittingTarget
FittingTarget::fromMesh (const Mesh& scan, int normal_neighbours)
{
  const Eigen::Index n = scan.vertices.cols ();
  std::vector<Eigen::Index> kept;
  std::vector<Eigen::Index> new_index (static_cast<std::size_t> (n), -1);
  for (Eigen::Index i = 0; i < n; ++i)
    if (scan.vertices.col (i).allFinite () && !(scan.hasMask () && scan.mask[static_cast<std::size_t> (i)] != 0)) {
      new_index[static_cast<std::size_t> (i)] = static_cast<Eigen::Index> (kept.size ());
      kept.push_back (i);
    }
  if (kept.empty ())
    throw InvalidInputError ("fitting target: the scan has no usable points");
  Eigen::Matrix3Xd points (3, static_cast<Eigen::Index> (kept.size ()));
  for (std::size_t k = 0; k < kept.size (); ++k)
    points.col (static_cast<Eigen::Index> (k)) = scan.vertices.col (kept[k]);

  Eigen::Matrix3Xd normals;
  if (scan.hasNormals () && scan.normals.cols () == n) {
    normals.resize (3, points.cols ());
    for (std::size_t k = 0; k < kept.size (); ++k) {
      const Eigen::Vector3d normal = scan.normals.col (kept[k]);
      const double length = normal.norm ();
      normals.col (static_cast<Eigen::Index> (k)) =
        (length > 0.0 && std::isfinite (length)) ? Eigen::Vector3d (normal / length) : Eigen::Vector3d::Constant (kNaN);
    }
  }
  else if (!scan.faces.empty ()) {
    // Area-weighted vertex normals: the cross products of a polygon fan sum to twice its vector area.
    Eigen::Matrix3Xd sums = Eigen::Matrix3Xd::Zero (3, points.cols ());
    for (std::size_t f = 0; f < scan.faces.size (); ++f) {
      const PolygonView polygon = scan.faces[f];
      bool usable = polygon.size () >= 3;
      for (std::size_t j = 0; usable && j < polygon.size (); ++j)
        usable = polygon[j] >= 0 && polygon[j] < n && new_index[static_cast<std::size_t> (polygon[j])] >= 0;
      if (!usable)
        continue;
      Eigen::Vector3d area = Eigen::Vector3d::Zero ();
      const Eigen::Vector3d origin = scan.vertices.col (polygon[0]);
      for (std::size_t j = 1; j + 1 < polygon.size (); ++j)
        area += (scan.vertices.col (polygon[j]) - origin).cross (scan.vertices.col (polygon[j + 1]) - origin);
      for (std::size_t j = 0; j < polygon.size (); ++j)
        sums.col (new_index[static_cast<std::size_t> (polygon[j])]) += area;
    }
    // Points no face uses keep no normal: point-to-point there, as for clouds.
    normals.resize (3, points.cols ());
    for (Eigen::Index k = 0; k < points.cols (); ++k) {
      const double length = sums.col (k).norm ();
      normals.col (k) = (length > 0.0 && std::isfinite (length)) ? Eigen::Vector3d (sums.col (k) / length)
                                                                  : Eigen::Vector3d::Constant (kNaN);
    }
    return FittingTarget (std::move (points), std::move (normals));
  }
  FittingTarget target (std::move (points), std::move (normals));
  if (target.normals ().cols () == 0)
    target.estimateNormals (normal_neighbours);
  return target;
}

void
FittingTarget::estimateNormals (int neighbours)
{
  if (neighbours < 3)
    throw InvalidInputError ("fitting target: normal estimation needs at least 3 neighbours");
  Eigen::Matrix3Xd normals (3, points_.cols ());
  detail::parallelFor<Eigen::Index> (points_.cols (), 0, [&] (Eigen::Index i) {
    const std::vector<NearestTargetPoint> near = nearestK (points_.col (i), neighbours);
    normals.col (i).setConstant (kNaN);
    if (near.size () < 3)
      return;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
    for (const NearestTargetPoint& p : near)
      centroid += points_.col (p.index);
    centroid /= static_cast<double> (near.size ());
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero ();
    for (const NearestTargetPoint& p : near) {
      const Eigen::Vector3d d = points_.col (p.index) - centroid;
      scatter += d * d.transpose ();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen (scatter);
    const Eigen::Vector3d values = eigen.eigenvalues ();
    // Collinear (or repeated) neighbourhoods have no plane: the two smallest spreads both vanish.
    if (!(values (1) > 1e-12 * values (2)))
      return;
    Eigen::Vector3d normal = eigen.eigenvectors ().col (0);
    if (normal.z () < 0.0)
      normal = -normal;
    normals.col (i) = normal;
  });
  normals_ = std::move (normals);
}

NearestTargetPoint
FittingTarget::nearest (const Eigen::Vector3d& query) const
{
  unsigned index = 0;
  double squared = 0.0;
  nanoflann::KNNResultSet<double, unsigned> result (1);
  result.init (&index, &squared);
  index_->tree.findNeighbors (result, query.data (), nanoflann::SearchParams ());
  return {static_cast<int> (index), squared};
}

std::vector<NearestTargetPoint>
FittingTarget::nearest (const Eigen::Matrix3Xd& queries, unsigned threads) const
{
  return nearest (queries, threads, {});
}

namespace {

/** nanoflann result set of the nearest point within a squared bound: the bound prunes from the first node on. */
class NearestWithin
{
public:
  explicit NearestWithin (double bound_squared) : squared_ (bound_squared) {}
  bool full () const { return true; }
  bool addPoint (double squared, unsigned index)
  {
    if (squared < squared_) {
      squared_ = squared;
      index_ = static_cast<int> (index);
    }
    return true;
  }
  double worstDist () const { return squared_; }
  NearestTargetPoint found () const
  {
    return index_ >= 0 ? NearestTargetPoint {index_, squared_}
                       : NearestTargetPoint {-1, std::numeric_limits<double>::infinity ()};
  }

private:
  double squared_;
  int index_ = -1;
};

} // namespace

std::vector<int>
indicesOf (const std::vector<NearestTargetPoint>& found)
{
  std::vector<int> indices (found.size ());
  std::transform (found.begin (), found.end (), indices.begin (), [] (const NearestTargetPoint& p) { return p.index; });
  return indices;
}

std::vector<NearestTargetPoint>
FittingTarget::nearest (const Eigen::Matrix3Xd& queries, unsigned threads, const std::vector<std::uint8_t>& skip,
                        double max_distance, const std::vector<int>& hints) const
{
  if (!skip.empty () && skip.size () != static_cast<std::size_t> (queries.cols ()))
    throw InvalidInputError ("FittingTarget::nearest: " + std::to_string (skip.size ()) + " skip flags for " +
                             std::to_string (queries.cols ()) + " queries");
  if (!hints.empty () && hints.size () != static_cast<std::size_t> (queries.cols ()))
    throw InvalidInputError ("FittingTarget::nearest: " + std::to_string (hints.size ()) + " hints for " +
                             std::to_string (queries.cols ()) + " queries");
  const NearestTargetPoint none {-1, std::numeric_limits<double>::infinity ()};
  std::vector<NearestTargetPoint> result (static_cast<std::size_t> (queries.cols ()), none);
  if (points_.cols () == 0)
    return result;
  // Every bound is searched a relative hair beyond itself (answers past the distance bound are dropped afterwards):
  // the tree's pruning sums round differently from its point distances, so a point on a bound is still found as
  // nearest () finds it.
  const auto slightlyBeyond = [] (double squared) { return squared * (1.0 + 1e-9) + 1e-300; };
  const double limit = std::isfinite (max_distance) ? max_distance * max_distance : std::numeric_limits<double>::infinity ();
  const double bound = slightlyBeyond (limit);  // infinite stays infinite
  detail::parallelFor<Eigen::Index> (queries.cols (), threads, [&] (Eigen::Index i) {
    if (!skip.empty () && skip[static_cast<std::size_t> (i)])
      return;
    const Eigen::Vector3d query = queries.col (i);
    double column_bound = bound;
    const int hint = hints.empty () ? -1 : hints[static_cast<std::size_t> (i)];
    if (hint >= 0 && hint < points_.cols ())
      column_bound = std::min (bound, slightlyBeyond ((points_.col (hint) - query).squaredNorm ()));
    NearestWithin within (column_bound);
    index_->tree.findNeighbors (within, query.data (), nanoflann::SearchParams ());
    const NearestTargetPoint found = within.found ();
    if (found.squared_distance <= limit)
      result[static_cast<std::size_t> (i)] = found;
  });
  return result;
}

std::vector<NearestTargetPoint>
FittingTarget::nearestK (const Eigen::Vector3d& query, int k) const
{
  const std::size_t wanted = static_cast<std::size_t> (std::max (0, std::min<int> (k, static_cast<int> (points_.cols ()))));
  std::vector<unsigned> indices (wanted);
  std::vector<double> squared (wanted);
  nanoflann::KNNResultSet<double, unsigned> result (wanted);
  result.init (indices.data (), squared.data ());
  index_->tree.findNeighbors (result, query.data (), nanoflann::SearchParams ());
  std::vector<NearestTargetPoint> near;
  for (std::size_t i = 0; i < result.size (); ++i)
    near.push_back ({static_cast<int> (indices[i]), squared[i]});
  return near;
}

} // namespace mlwave
} // namespace pcl
