#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <gtest/gtest.h>

using namespace pcl::mlwave;

namespace {
/** The square [0,10] x [0,10] in the plane z = 0, as one quad. */
Mesh
square ()
{
  Mesh mesh;
  mesh.vertices.resize (3, 4);
  mesh.vertices << 0, 10, 10, 0,
                   0, 0, 10, 10,
                   0, 0, 0, 0;
  mesh.faces.add ({0, 1, 2, 3});
  return mesh;
}
} // namespace

TEST (TriangleMeshSearch, ClosestPointAboveTheSquareIsItsFootWithBarycentrics)
{
  const TriangleMeshSearch search (square ());
  EXPECT_EQ (search.numTriangles (), 2u);
  const SurfacePoint hit = search.closestPoint ({7.0, 2.0, 3.0});
  EXPECT_NEAR (hit.distance, 3.0, 1e-12);
  EXPECT_TRUE (hit.point.isApprox (Eigen::Vector3d (7, 2, 0), 1e-12));
  const Mesh mesh = square ();
  Eigen::Vector3d rebuilt = Eigen::Vector3d::Zero ();
  for (int k = 0; k < 3; ++k)
    rebuilt += hit.barycentric[k] * mesh.vertices.col (hit.corners[k]);
  EXPECT_TRUE (rebuilt.isApprox (hit.point, 1e-12));
  EXPECT_NEAR (hit.barycentric.sum (), 1.0, 1e-12);
}

TEST (TriangleMeshSearch, ClosestPointOutsideTheSquareIsOnItsBoundary)
{
  const TriangleMeshSearch search (square ());
  const SurfacePoint hit = search.closestPoint ({13.0, 14.0, 0.0});
  EXPECT_NEAR (hit.distance, 5.0, 1e-12);  // to the corner (10, 10)
  const Eigen::VectorXd d = search.distances ((Eigen::Matrix3Xd (3, 3) << 5, -2, 5, 5, 5, 5, 1, 0, -4).finished ());
  EXPECT_NEAR (d[0], 1.0, 1e-12);
  EXPECT_NEAR (d[1], 2.0, 1e-12);
  EXPECT_NEAR (d[2], 4.0, 1e-12);
}

TEST (TriangleMeshSearch, RayHitsTheNearestSurfaceFirst)
{
  Mesh two = square ();
  two.vertices.conservativeResize (3, 8);
  two.vertices.rightCols (4) = two.vertices.leftCols (4);
  two.vertices.row (2).tail (4).setConstant (5.0);  // a second square at z = 5
  two.faces.add ({4, 5, 6, 7});
  const TriangleMeshSearch search (two);
  const auto hit = search.firstHit ({2.5, 7.5, 20.0}, {0.0, 0.0, -2.0});
  ASSERT_TRUE (hit.has_value ());
  EXPECT_NEAR (hit->point.z (), 5.0, 1e-12);
  EXPECT_NEAR (hit->distance, 7.5, 1e-12);  // t in units of the direction vector
  EXPECT_GE (hit->corners.minCoeff (), 4);
  EXPECT_FALSE (search.firstHit ({2.5, 7.5, 20.0}, {0.0, 0.0, 1.0}).has_value ());
  EXPECT_FALSE (search.firstHit ({12.5, 7.5, 20.0}, {0.0, 0.0, -1.0}).has_value ());
}

TEST (TriangleMeshSearch, RejectsPointCloudsAndZeroRays)
{
  Mesh cloud = square ();
  cloud.faces.clear ();
  EXPECT_THROW (TriangleMeshSearch {cloud}, InvalidInputError);
  const TriangleMeshSearch search (square ());
  EXPECT_THROW (search.firstHit ({0, 0, 1}, {0, 0, 0}), InvalidInputError);
}
