// FaceTemplate on a tiny synthetic grid.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/face_template.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

using namespace pcl::mlwave;

namespace {
/** A 4 x 5 grid in the plane z = 0 with x = col, y = -row, and the vertex (1, 1) masked. */
FaceTemplate
tinyTemplate ()
{
  const GridSize grid {4, 5};
  Eigen::Matrix3Xd neutral (3, grid.numVertices ());
  for (Eigen::Index g = 0; g < grid.numVertices (); ++g)
    neutral.col (g) << grid.colOf (g), -grid.rowOf (g), 0.0;
  std::vector<std::uint8_t> mask (grid.numVertices (), 0);
  mask[grid.index (1, 1)] = 1;
  return FaceTemplate (grid, neutral, mask);
}
} // namespace

TEST (FaceTemplate, FacesLeaveOutQuadsWithAMaskedCorner)
{
  const FaceTemplate face = tinyTemplate ();
  EXPECT_EQ (face.numVertices (), 20);
  EXPECT_EQ (face.numUnmasked (), 19);
  EXPECT_EQ (face.faces ().size (), 12u - 4u);
  const Mesh mesh = face.neutralMesh ();
  EXPECT_EQ (mesh.numFaces (), 8u);
  EXPECT_EQ (mesh.mask, face.mask ());
  EXPECT_EQ (mesh.unit, LengthUnit::Millimetre);
  for (std::size_t f = 0; f < mesh.faces.size (); ++f) {  // every quad faces +z, the viewer
    const PolygonView q = mesh.faces[f];
    const Eigen::Vector3d n = (mesh.vertices.col (q[1]) - mesh.vertices.col (q[0])).cross (mesh.vertices.col (q[2]) - mesh.vertices.col (q[1]));
    EXPECT_GT (n.z (), 0.0);
  }
}

TEST (FaceTemplate, LandmarksAreFixedCombinationsOfGridVertices)
{
  FaceTemplate face = tinyTemplate ();
  face.addLandmark ("centre", {{7, 0.25}, {8, 0.25}, {12, 0.25}, {13, 0.25}});
  face.addLandmark ("corner", {{0, 1.0}});
  EXPECT_EQ (face.landmarkNames (), (std::vector<std::string> {"centre", "corner"}));
  EXPECT_TRUE (face.landmarkPosition ("centre", face.neutral ()).isApprox (Eigen::Vector3d (2.5, -1.5, 0.0)));
  const Eigen::Matrix3Xd moved = face.neutral ().array () + 4.0;
  EXPECT_TRUE (face.landmarkPosition ("centre", moved).isApprox (Eigen::Vector3d (6.5, 2.5, 4.0)));
  const LandmarkSet set = face.landmarkPositions (face.neutral ());
  ASSERT_EQ (set.size (), 2u);
  EXPECT_EQ (set[1].name, "corner");
  EXPECT_EQ (set[1].position, Eigen::Vector3d::Zero ());
  const FaceTemplate::SparseRowMatrix op = face.landmarkOperator ();
  EXPECT_EQ (op.rows (), 2);
  EXPECT_EQ (op.cols (), 20);
  const Eigen::MatrixXd positions = op * face.neutral ().transpose ();
  EXPECT_TRUE (positions.row (0).transpose ().isApprox (Eigen::Vector3d (2.5, -1.5, 0.0)));
  EXPECT_THROW (face.addLandmark ("centre", {{1, 1.0}}), InvalidInputError);
  EXPECT_THROW (face.addLandmark ("far", {{20, 1.0}}), InvalidInputError);
  EXPECT_THROW (face.addLandmark ("none", {}), InvalidInputError);
  EXPECT_THROW (face.addLandmark ("nan", {{1, std::nan ("")}}), InvalidInputError);
  EXPECT_THROW (face.landmarkPosition ("missing", face.neutral ()), InvalidInputError);
}

TEST (FaceTemplate, RegionsAreSortedUniqueVertexSets)
{
  FaceTemplate face = tinyTemplate ();
  face.setRegion (FaceTemplate::kCharacteristicDetailRegion, {5, 3, 3, 19});
  EXPECT_EQ (face.findRegion ("characteristic_detail")->vertices, (std::vector<int> {3, 5, 19}));
  face.setRegion ("characteristic_detail", {2});
  EXPECT_EQ (face.regions ().size (), 1u);
  const std::vector<std::uint8_t> flags = face.regionMask ("characteristic_detail");
  EXPECT_EQ (std::count (flags.begin (), flags.end (), 1), 1);
  EXPECT_EQ (flags[2], 1);
  EXPECT_EQ (FaceTemplate::unoccludedRegionName (Occlusion::Glasses), "unoccluded_glasses");
  EXPECT_THROW (face.setRegion ("bad", {20}), InvalidInputError);
  EXPECT_THROW (face.regionMask ("missing"), InvalidInputError);
}

TEST (FaceTemplate, RejectsInconsistentConstruction)
{
  const GridSize grid {4, 5};
  EXPECT_THROW (FaceTemplate (grid, Eigen::Matrix3Xd::Zero (3, 19), std::vector<std::uint8_t> (20, 0)), InvalidInputError);
  EXPECT_THROW (FaceTemplate (grid, Eigen::Matrix3Xd::Zero (3, 20), std::vector<std::uint8_t> (19, 0)), InvalidInputError);
  EXPECT_THROW (FaceTemplate (grid, Eigen::Matrix3Xd::Zero (3, 20), std::vector<std::uint8_t> (20, 2)), InvalidInputError);
  Eigen::Matrix3Xd bad = Eigen::Matrix3Xd::Zero (3, 20);
  bad (1, 3) = std::numeric_limits<double>::infinity ();
  EXPECT_THROW (FaceTemplate (grid, bad, std::vector<std::uint8_t> (20, 0)), InvalidInputError);
  EXPECT_EQ (tinyTemplate (), tinyTemplate ());
  FaceTemplate other = tinyTemplate ();
  other.addLandmark ("x", {{0, 1.0}});
  EXPECT_NE (other, tinyTemplate ());
}
