#include <pcl/mlwave/template/ict_face_template.h>
#include <pcl/mlwave/template/landmark_mapping.h>
#include <pcl/mlwave/synth/bnd_layout.h>

#include "test_support.h"

#include <set>

using namespace pcl::mlwave;

namespace {
std::string
layoutPath ()
{
  return std::string (MLW_SOURCE_DIR) + "/launch_configs/synth/bu3dfe_83_on_ict.yaml";
}

int
templateVertex (const std::string& name)
{
  for (const IctLandmark& landmark : ictLandmarks ())
    if (landmark.name == name)
      return landmark.vertex;
  return -1;
}

const char* const kHeader = "format: pcl_mlwave_bnd_layout\nversion: 1\nnearest_among_vertices: 6706\nrows:\n";
} // namespace

TEST (BndLayout, ShippedTableHas83RowsAndMappedRowsUseTheVertexOfTheirTemplateLandmark)
{
  const BndLayout layout = BndLayout::load (layoutPath ());
  ASSERT_EQ (layout.size (), 83u);
  EXPECT_EQ (layout.nearestAmongVertices (), 6706);
  const LandmarkMapping mapping =
    loadLandmarkMapping (std::string (MLW_SOURCE_DIR) + "/launch_configs/landmarks/bu3dfe_bnd.yaml");
  ASSERT_EQ (mapping.size (), 12u);
  for (const auto& [row, template_name] : mapping.entries ()) {
    const int expected = templateVertex (template_name);
    ASSERT_GE (expected, 0) << template_name;
    EXPECT_EQ (layout.rows ().at (static_cast<std::size_t> (std::stoi (row))).vertex, expected)
      << "row " << row << " (" << template_name << ")";
  }
  // Lips are Multi-PIE 48-67 one to one.
  for (int row = 48; row < 68; ++row)
    EXPECT_EQ (layout.rows ()[static_cast<std::size_t> (row)].vertex, ictMultiPieVertices ()[static_cast<std::size_t> (row)]);
  // 83 distinct vertices: no two rows collapse onto one point.
  const std::vector<int> vertices = layout.vertices ();
  EXPECT_EQ (std::set<int> (vertices.begin (), vertices.end ()).size (), 83u);
}

TEST (BndLayout, EveryShippedVertexFollowsFromItsRuleOnTheIctNeutral)
{
  if (!test::haveIct ())
    GTEST_SKIP () << "ICT-FaceKit not found";
  const BndLayout layout = BndLayout::load (layoutPath ());
  const Mesh neutral = loadIctFaceRegion (MLW_ICT_DIR, "generic_neutral_mesh", IctFaceRegion::FullFace);
  for (const BndRowRule& rule : layout.rows ()) {
    EXPECT_EQ (resolveBndRow (rule, neutral.vertices, layout.nearestAmongVertices ()), rule.vertex) << "row " << rule.row;
    // The vertex is close to the point its rule describes (ICT's vertex spacing there is 1-5 mm).
    EXPECT_LT ((neutral.vertices.col (rule.vertex) - bndRowPoint (rule, neutral.vertices)).norm (), 3.0) << "row " << rule.row;
  }
  // The table is left-right symmetric like the ICT neutral: the contour's ends mirror each other.
  const Eigen::Vector3d right = neutral.vertices.col (layout.rows ()[68].vertex);
  const Eigen::Vector3d left = neutral.vertices.col (layout.rows ()[82].vertex);
  EXPECT_NEAR (right.x (), -left.x (), 1e-3);
  EXPECT_LT (right.x (), 0.0);  // the subject's right is -x in ICT
}

TEST (BndLayout, PolylineRulesInterpolateByArcLength)
{
  Eigen::Matrix3Xd face = Eigen::Matrix3Xd::Zero (3, 7000);
  const int a = templateVertex ("multipie_36"), b = templateVertex ("multipie_37"), c = templateVertex ("multipie_38");
  face.col (a) = Eigen::Vector3d (0, 0, 0);
  face.col (b) = Eigen::Vector3d (3, 0, 0);
  face.col (c) = Eigen::Vector3d (3, 1, 0);
  BndRowRule rule;
  rule.along = {"multipie_36", "multipie_37", "multipie_38"};
  rule.fraction = 0.875;  // 3.5 of 4 mm: halfway up the second segment
  EXPECT_TRUE (bndRowPoint (rule, face).isApprox (Eigen::Vector3d (3, 0.5, 0)));
  rule.fraction = 0.25;
  EXPECT_TRUE (bndRowPoint (rule, face).isApprox (Eigen::Vector3d (1, 0, 0)));
  BndRowRule down;
  down.at = "multipie_38";
  down.down_mm = 7.0;
  EXPECT_TRUE (bndRowPoint (down, face).isApprox (Eigen::Vector3d (3, -6, 0)));
}

TEST (BndLayout, LandmarksOnAMeshAreRowsWithVertexAndPosition)
{
  const BndLayout layout = BndLayout::parse (std::string (kHeader) +
                                               "  0: {vertex: 2, at: multipie_39}\n"
                                               "  1: {vertex: 0, along: [multipie_39, multipie_38], fraction: 0.5}\n",
                                             "layout.yaml");
  Eigen::Matrix3Xd vertices (3, 3);
  vertices << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  const LandmarkSet rows = layout.landmarksOn (vertices);
  ASSERT_EQ (rows.size (), 2u);
  EXPECT_EQ (rows[0].name, "0");
  EXPECT_EQ (rows[0].vertex_index, 2);
  EXPECT_EQ (rows[0].position, Eigen::Vector3d (3, 6, 9));
  EXPECT_EQ (rows[1].name, "1");
  EXPECT_EQ (rows[1].position, Eigen::Vector3d (1, 4, 7));
  EXPECT_THROW (layout.landmarksOn (vertices.leftCols (2)), InvalidInputError);
}

TEST (BndLayout, MalformedTablesAreFileErrorsWithTheLine)
{
  using Kind = FileError::Location;
  const std::string header = kHeader;
  MLW_EXPECT_FILE_ERROR (BndLayout::parse (header + "  0: {vertex: 1, at: multipie_39}\n  2: {vertex: 1, at: multipie_39}\n", "t.yaml"),
                         "without gaps", Kind::Line);
  MLW_EXPECT_FILE_ERROR (BndLayout::parse (header + "  0: {vertex: 1, at: multipie_39, colour: red}\n", "t.yaml"),
                         "unknown key 'colour'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (BndLayout::parse (header + "  0: {vertex: 1, at: multipie_39, along: [a, b], fraction: 0}\n", "t.yaml"),
                         "exactly one of", Kind::Line);
  MLW_EXPECT_FILE_ERROR (
    BndLayout::parse (header + "  0: {vertex: 1, along: [multipie_39, multipie_38], fraction: 1.5}\n", "t.yaml"),
    "fraction in [0, 1]", Kind::Line);
  MLW_EXPECT_FILE_ERROR (BndLayout::parse (header + "  0: {vertex: 1, at: no_such_point}\n", "t.yaml"),
                         "not an ICT template landmark", Kind::Line);
  MLW_EXPECT_FILE_ERROR (BndLayout::parse (header + "  0: {vertex: -3, at: multipie_39}\n", "t.yaml"), "vertex >= 0",
                         Kind::Line);
  MLW_EXPECT_FILE_ERROR (BndLayout::parse ("format: other\nversion: 1\nnearest_among_vertices: 1\nrows: {}\n", "t.yaml"),
                         "format must be", Kind::Line);
  MLW_EXPECT_FILE_ERROR (BndLayout::parse ("rows: [unclosed\n", "t.yaml"), "t.yaml", Kind::Line);
}
