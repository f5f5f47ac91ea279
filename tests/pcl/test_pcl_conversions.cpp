#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/pcl/pcl_conversions.h>

#include <gtest/gtest.h>

#include <limits>

using namespace pcl::mlwave;

namespace {
Mesh
quadWithNormals ()
{
  Mesh mesh;
  mesh.vertices.resize (3, 4);
  mesh.vertices << 0, 10.5, 10.5, 0,
                   0, 0, 20.25, 20.25,
                   1, 1, 1, 1;
  mesh.normals = Eigen::Matrix3Xd::Zero (3, 4);
  mesh.normals.row (2).setOnes ();
  mesh.faces.add ({0, 1, 2, 3});
  return mesh;
}
} // namespace

TEST (PclConversions, PolygonMeshRoundTripKeepsQuadsAndNormals)
{
  const Mesh mesh = quadWithNormals ();
  pcl::PolygonMesh converted;
  toPolygonMesh (mesh, converted);
  ASSERT_EQ (converted.polygons.size (), 1u);
  EXPECT_EQ (converted.polygons[0].vertices.size (), 4u);
  EXPECT_EQ (converted.cloud.width * converted.cloud.height, 4u);
  const Mesh back = fromPolygonMesh (converted);
  EXPECT_EQ (back, mesh);  // values are exactly representable in float
}

TEST (PclConversions, PolygonMeshWithoutNormalsHasXyzOnly)
{
  Mesh mesh = quadWithNormals ();
  mesh.normals.resize (3, 0);
  pcl::PolygonMesh converted;
  toPolygonMesh (mesh, converted);
  EXPECT_EQ (converted.cloud.fields.size (), 3u);
  EXPECT_EQ (fromPolygonMesh (converted), mesh);
}

TEST (PclConversions, PolygonMeshWithBadIndexIsRejected)
{
  pcl::PolygonMesh converted;
  toPolygonMesh (quadWithNormals (), converted);
  converted.polygons[0].vertices[2] = 7;
  EXPECT_THROW (fromPolygonMesh (converted), InvalidInputError);
}

TEST (PclConversions, PointCloudMarksMissingNormalsAsNan)
{
  Mesh mesh = quadWithNormals ();
  mesh.normals.resize (3, 0);
  pcl::PointCloud<pcl::PointNormal> cloud;
  toPointCloud (mesh, cloud);
  ASSERT_EQ (cloud.size (), 4u);
  EXPECT_FLOAT_EQ (cloud[2].y, 20.25f);
  EXPECT_TRUE (std::isnan (cloud[2].normal_x));
  const Mesh back = fromPointCloud (cloud);
  EXPECT_FALSE (back.hasNormals ());
  EXPECT_EQ (back.vertices, mesh.vertices);
}

TEST (PclConversions, PointCloudDropsNonFinitePoints)
{
  pcl::PointCloud<pcl::PointNormal> cloud;
  toPointCloud (quadWithNormals (), cloud);
  cloud[1].x = std::numeric_limits<float>::quiet_NaN ();
  const Mesh back = fromPointCloud (cloud, LengthUnit::Centimetre);
  EXPECT_EQ (back.numVertices (), 3);
  EXPECT_TRUE (back.hasNormals ());
  EXPECT_EQ (back.unit, LengthUnit::Centimetre);
  EXPECT_DOUBLE_EQ (back.vertices (0, 1), 10.5);  // old vertex 2
}
