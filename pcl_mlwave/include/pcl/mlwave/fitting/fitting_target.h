#pragma once

#include <pcl/mlwave/common/mesh.h>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The nearest target point of one query: its index, squared distance and whether it has a normal. */
struct NearestTargetPoint
{
  int index = -1;  ///< -1: no target point (empty target)
  double squared_distance = 0.0;
};

/** \brief The index of each point found (-1 where none was), e.g. as the next search's hints. */
std::vector<int>
indicesOf (const std::vector<NearestTargetPoint>& found);

/** \brief The data a model is fitted to: points in the scan frame (mm) with optional unit normals, indexed
  * by a kd-tree (nanoflann) for the surface term's nearest neighbours.
  *
  * Point-to-plane needs a normal at the nearest point; points without one (a column of NaN) fall back to
  * point-to-point, as the reference does for clouds. Meshes get area-weighted vertex normals; clouds can have
  * normals estimated from their k nearest neighbours (a PCA plane fit).
  */
class FittingTarget
{
public:
  using Ptr = std::shared_ptr<FittingTarget>;
  using ConstPtr = std::shared_ptr<const FittingTarget>;

  /** \brief Neighbours used by estimateNormals () when none is given. */
  static constexpr int kDefaultNormalNeighbours = 12;

  /** \brief A target of \a points (3 x n, finite) and \a normals (3 x n, each unit length or all NaN; empty:
    * none). Throws InvalidInputError for an empty or non-finite cloud, or normals of another size. */
  explicit FittingTarget (Eigen::Matrix3Xd points, Eigen::Matrix3Xd normals = Eigen::Matrix3Xd ());
  ~FittingTarget ();
  FittingTarget (FittingTarget&&) noexcept;
  FittingTarget& operator= (FittingTarget&&) noexcept;

  /** \brief The target of a scan: its vertices, with area-weighted vertex normals where it has faces (the
    * mesh's own normals when it carries them), otherwise estimated (see estimateNormals). Vertices no face
    * uses are kept (they are measured points) and get estimated normals only in clouds; masked vertices and
    * non-finite positions are dropped. Throws InvalidInputError when no point is left. */
  static FittingTarget
  fromMesh (const Mesh& scan, int normal_neighbours = kDefaultNormalNeighbours);

  /** \brief Normals by a plane fit to each point's \a neighbours nearest points; a point whose neighbourhood
    * is degenerate (fewer than 3 points, or collinear) gets none. Orientation is irrelevant to the
    * point-to-plane term, so they are only made to face +z for consistency. */
  void estimateNormals (int neighbours = kDefaultNormalNeighbours);

  Eigen::Index size () const { return points_.cols (); }
  const Eigen::Matrix3Xd& points () const { return points_; }
  /** \brief 3 x n unit normals, NaN where a point has none; empty when the target has no normals at all. */
  const Eigen::Matrix3Xd& normals () const { return normals_; }
  bool hasNormal (Eigen::Index i) const { return normals_.cols () > 0 && !std::isnan (normals_ (0, i)); }

  /** \brief The nearest target point of \a query. */
  NearestTargetPoint nearest (const Eigen::Vector3d& query) const;
  /** \brief The nearest target point of every column of \a queries, on \a threads threads (0: all cores). */
  std::vector<NearestTargetPoint> nearest (const Eigen::Matrix3Xd& queries, unsigned threads = 0) const;
  /** \brief As nearest (queries, threads), but columns flagged nonzero in \a skip (empty: none) are not searched, and
    * only target points within \a max_distance count: a column with none beyond gets index -1 and an infinite
    * squared distance. The bound prunes the kd-tree search, so queries far from the scan (ears, neck, the side
    * turned away) cost little. \a hints (empty: none) holds per column a target point near it, or -1: its distance
    * bounds that column's search too, so a query that moved little since its last search is answered by a few nodes.
    * The answer is the same with or without hints (the first point in the tree's order at the least distance). */
  std::vector<NearestTargetPoint> nearest (const Eigen::Matrix3Xd& queries, unsigned threads,
                                           const std::vector<std::uint8_t>& skip,
                                           double max_distance = std::numeric_limits<double>::infinity (),
                                           const std::vector<int>& hints = {}) const;
  /** \brief The \a k nearest target points of \a query, nearest first. */
  std::vector<NearestTargetPoint> nearestK (const Eigen::Vector3d& query, int k) const;

private:
  struct Index;
  Eigen::Matrix3Xd points_;
  Eigen::Matrix3Xd normals_;
  std::unique_ptr<Index> index_;
};

} // namespace mlwave
} // namespace pcl
