#pragma once

#include <pcl/mlwave/common/mesh.h>

#include <Eigen/Core>

#include <memory>
#include <optional>

namespace pcl {
namespace mlwave {

/** \brief Where a query meets a mesh: the point, the triangle it lies on and its barycentric coordinates.
  *
  * triangle indexes the fan triangulation of the mesh (Mesh::triangulated()); corners are the three mesh
  * vertices of that triangle, so point = sum_k barycentric[k] * vertices.col(corners[k]).
  */
struct SurfacePoint
{
  Eigen::Vector3d point = Eigen::Vector3d::Zero ();
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero ();
  Eigen::Vector3i corners = Eigen::Vector3i::Constant (-1);
  int triangle = -1;
  /** Distance from the query point (closest-point queries) or ray parameter t (ray queries). */
  double distance = 0.0;
};

/** \brief Exact closest-point and ray queries on a triangulated mesh (a CGAL AABB tree).
  *
  * Built once from a Mesh (polygons are fanned into triangles); queries are const and thread-safe.
  * CGAL stays inside one translation unit behind this interface because it is slow to compile.
  */
class TriangleMeshSearch
{
public:
  using Ptr = std::shared_ptr<TriangleMeshSearch>;
  using ConstPtr = std::shared_ptr<const TriangleMeshSearch>;

  /** \brief Indexes the faces of \a mesh; throws InvalidInputError for a mesh without faces. */
  explicit TriangleMeshSearch (const Mesh& mesh);
  ~TriangleMeshSearch ();
  TriangleMeshSearch (TriangleMeshSearch&&) noexcept;
  TriangleMeshSearch& operator= (TriangleMeshSearch&&) noexcept;

  /** \brief The exact closest point on the surface to \a query. */
  SurfacePoint
  closestPoint (const Eigen::Vector3d& query) const;

  /** \brief Closest-point distances for every column of \a queries, on \a threads threads (0: all cores). */
  Eigen::VectorXd
  distances (const Eigen::Matrix3Xd& queries, unsigned threads = 0) const;

  /** \brief The first surface point hit by the ray origin + t * direction, t > 0, if any. */
  std::optional<SurfacePoint>
  firstHit (const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const;

  std::size_t numTriangles () const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace mlwave
} // namespace pcl
