// The one translation unit that includes CGAL's AABB tree.
#include "../parallel_for.h"
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <vector>

namespace pcl {
namespace mlwave {

namespace {
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point toCgal (const Eigen::Vector3d& p) { return {p.x (), p.y (), p.z ()}; }
Eigen::Vector3d toEigen (const Point& p) { return {p.x (), p.y (), p.z ()}; }

/** Barycentric coordinates of \a p projected into the plane of triangle (a, b, c). */
Eigen::Vector3d
barycentricOf (const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
  const Eigen::Vector3d e0 = b - a, e1 = c - a, d = p - a;
  const double d00 = e0.dot (e0), d01 = e0.dot (e1), d11 = e1.dot (e1);
  const double d20 = d.dot (e0), d21 = d.dot (e1);
  const double denominator = d00 * d11 - d01 * d01;
  if (!(std::abs (denominator) > 0.0))
    return {1.0, 0.0, 0.0};  // degenerate triangle: all weight on one corner
  const double v = (d11 * d20 - d01 * d21) / denominator;
  const double w = (d00 * d21 - d01 * d20) / denominator;
  return {1.0 - v - w, v, w};
}
} // namespace

struct TriangleMeshSearch::Impl
{
  std::vector<Triangle> triangles;
  std::vector<Eigen::Vector3i> corners;
  Eigen::Matrix3Xd vertices;
  Tree tree;

  SurfacePoint
  describe (std::size_t triangle, const Eigen::Vector3d& point) const
  {
    SurfacePoint result;
    result.triangle = static_cast<int> (triangle);
    result.corners = corners[triangle];
    result.point = point;
    result.barycentric = barycentricOf (point, vertices.col (result.corners[0]), vertices.col (result.corners[1]),
                                        vertices.col (result.corners[2]));
    return result;
  }
};

TriangleMeshSearch::TriangleMeshSearch (const Mesh& mesh) : impl_ (std::make_unique<Impl> ())
{
  mesh.validate ("mesh to search");
  if (mesh.faces.empty ())
    throw InvalidInputError ("a mesh search needs faces; got a point cloud");
  impl_->vertices = mesh.vertices;
  for (std::size_t f = 0; f < mesh.faces.size (); ++f) {
    const PolygonView polygon = mesh.faces[f];
    for (std::size_t k = 1; k + 1 < polygon.size (); ++k) {
      const Eigen::Vector3i corner (polygon[0], polygon[k], polygon[k + 1]);
      impl_->corners.push_back (corner);
      impl_->triangles.emplace_back (toCgal (mesh.vertices.col (corner[0])), toCgal (mesh.vertices.col (corner[1])),
                                     toCgal (mesh.vertices.col (corner[2])));
    }
  }
  impl_->tree.insert (impl_->triangles.begin (), impl_->triangles.end ());
  impl_->tree.build ();
  // Built eagerly: the lazy build inside the first query would race between threads.
  impl_->tree.accelerate_distance_queries ();
}

TriangleMeshSearch::~TriangleMeshSearch () = default;
TriangleMeshSearch::TriangleMeshSearch (TriangleMeshSearch&&) noexcept = default;
TriangleMeshSearch& TriangleMeshSearch::operator= (TriangleMeshSearch&&) noexcept = default;

std::size_t
TriangleMeshSearch::numTriangles () const
{
  return impl_->triangles.size ();
}

SurfacePoint
TriangleMeshSearch::closestPoint (const Eigen::Vector3d& query) const
{
  const auto hit = impl_->tree.closest_point_and_primitive (toCgal (query));
  const std::size_t triangle = static_cast<std::size_t> (hit.second - impl_->triangles.cbegin ());
  SurfacePoint result = impl_->describe (triangle, toEigen (hit.first));
  result.distance = (result.point - query).norm ();
  return result;
}

Eigen::VectorXd
TriangleMeshSearch::distances (const Eigen::Matrix3Xd& queries, unsigned threads) const
{
  Eigen::VectorXd result (queries.cols ());
  detail::parallelFor (queries.cols (), threads, [&] (Eigen::Index i) {
    result[i] = std::sqrt (impl_->tree.squared_distance (toCgal (queries.col (i))));
  });
  return result;
}

std::optional<SurfacePoint>
TriangleMeshSearch::firstHit (const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) const
{
  if (!(direction.squaredNorm () > 0.0))
    throw InvalidInputError ("ray direction must be non-zero");
  const Kernel::Ray_3 ray (toCgal (origin), Kernel::Vector_3 (direction.x (), direction.y (), direction.z ()));
  const auto primitive = impl_->tree.first_intersected_primitive (ray);
  if (!primitive)
    return std::nullopt;
  const std::size_t triangle = static_cast<std::size_t> (*primitive - impl_->triangles.cbegin ());
  // Ray-plane intersection of the hit triangle gives the parameter and the point.
  const Eigen::Vector3i& corner = impl_->corners[triangle];
  const Eigen::Vector3d a = impl_->vertices.col (corner[0]);
  const Eigen::Vector3d normal = (impl_->vertices.col (corner[1]) - a).cross (impl_->vertices.col (corner[2]) - a);
  const double along = normal.dot (direction);
  const double t = std::abs (along) > 0.0 ? normal.dot (a - origin) / along : 0.0;
  SurfacePoint result = impl_->describe (triangle, origin + t * direction);
  result.distance = t;
  return result;
}

} // namespace mlwave
} // namespace pcl
