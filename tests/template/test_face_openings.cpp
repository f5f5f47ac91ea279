// The eye and mouth openings of the shipped default model's template, and the output meshes with holes kept or
// filled: no hole but the openings, filled vertices flagged, the fill a harmonic membrane.
#include "mesh_holes.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/face_openings.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <gtest/gtest.h>

#include <numeric>

using namespace pcl::mlwave;

namespace {

class FaceOpeningsTest : public ::testing::Test
{
protected:
  static void SetUpTestSuite ()
  {
    model_ = std::make_shared<const MultilinearWaveletModel> (loadModel (MLW_SOURCE_DIR "/models/default.mlw.gz"));
  }
  static void TearDownTestSuite () { model_.reset (); }
  static const FaceTemplate& face () { return model_->getFaceTemplate (); }

  static std::shared_ptr<const MultilinearWaveletModel> model_;
};

std::shared_ptr<const MultilinearWaveletModel> FaceOpeningsTest::model_;

} // namespace

TEST_F (FaceOpeningsTest, FindsBothEyesAndTheMouthAmongTheMaskedVertices)
{
  const MaskRegions regions = maskRegions (face ());
  const GridSize& grid = face ().grid ();
  ASSERT_EQ (regions.opening_sizes.size (), 3u) << "left eye, right eye, mouth";
  for (int size : regions.opening_sizes)
    EXPECT_GT (size, 20);
  // The two eyes are mirror images of each other within a few grid vertices.
  EXPECT_NEAR (regions.opening_sizes[0], regions.opening_sizes[1], 0.25 * regions.opening_sizes[0]);
  for (Eigen::Index g = 0; g < grid.numVertices (); ++g) {
    EXPECT_FALSE (regions.outside[g] && regions.openings[g]) << g;
    if (regions.outside[g] || regions.openings[g])
      ASSERT_TRUE (face ().isMasked (g)) << g;
  }
  // The grid's corners lie beyond the face outline.
  EXPECT_TRUE (regions.outside[0]);
  EXPECT_TRUE (regions.outside[static_cast<std::size_t> (grid.numVertices () - 1)]);
  EXPECT_GT (regions.interior_filled, 0) << "nostrils and folds inside the outline";
}

TEST_F (FaceOpeningsTest, KeepLeavesOnlyTheOpeningsOpenAndFillLeavesNoHole)
{
  const MaskRegions regions = maskRegions (face ());
  const Eigen::Matrix3Xd& neutral = face ().neutral ();

  // What the tools wrote before: every quad with a masked corner left out, holes all over the face.
  const test::MeshHoles before = test::meshHoles (face ().grid (), face ().mesh (neutral));
  EXPECT_GT (before.holes.size (), 3u);

  const Mesh keep = outputMesh (face (), neutral, HoleMode::Keep);
  const test::MeshHoles kept = test::meshHoles (face ().grid (), keep);
  ASSERT_EQ (kept.holes.size (), 3u);
  int largest_opening = 0;
  for (int size : regions.opening_sizes)
    largest_opening = std::max (largest_opening, size);
  for (const std::vector<Eigen::Index>& hole : kept.holes) {
    EXPECT_LE (static_cast<int> (hole.size ()), largest_opening);
    for (Eigen::Index g : hole)
      EXPECT_TRUE (regions.openings[g]) << "hole vertex " << g << " is not in an opening";
  }
  EXPECT_EQ (kept.euler_characteristic, 1 - 3) << "a disc with three holes";

  const Mesh fill = outputMesh (face (), neutral, HoleMode::Fill);
  const test::MeshHoles filled = test::meshHoles (face ().grid (), fill);
  EXPECT_TRUE (filled.holes.empty ());
  EXPECT_EQ (filled.euler_characteristic, 1) << "a disc";

  // The staircase rims are cut at 45 degrees: triangles where a quad has one corner off.
  std::size_t triangles = 0;
  for (std::size_t f = 0; f < keep.faces.size (); ++f)
    triangles += keep.faces[f].size () == 3 ? 1 : 0;
  EXPECT_GT (triangles, 100u);
}

TEST_F (FaceOpeningsTest, FilledVerticesAreFlaggedAndLieOnAHarmonicMembrane)
{
  const MaskRegions regions = maskRegions (face ());
  const GridSize& grid = face ().grid ();
  // A shape whose masked vertices hold nonsense: the fill must not depend on them.
  Eigen::Matrix3Xd geometry = face ().neutral ();
  for (Eigen::Index g = 0; g < grid.numVertices (); ++g)
    if (face ().isMasked (g))
      geometry.col (g) = Eigen::Vector3d (1e3, -1e3, 1e3);
  const Mesh fill = outputMesh (face (), geometry, HoleMode::Fill);
  EXPECT_EQ (fill.mask, face ().mask ());
  std::vector<std::uint8_t> used (static_cast<std::size_t> (grid.numVertices ()), 0);
  for (int index : fill.faces.indices ())
    used[static_cast<std::size_t> (index)] = 1;
  int used_masked = 0;
  for (Eigen::Index g = 0; g < grid.numVertices (); ++g) {
    if (!face ().isMasked (g)) {
      EXPECT_EQ (fill.vertices.col (g), geometry.col (g));
      continue;
    }
    if (regions.outside[g]) {
      EXPECT_FALSE (used[g]);
      continue;
    }
    ASSERT_TRUE (used[g]) << "filled vertex " << g << " is left out";
    ++used_masked;
    const int r = grid.rowOf (g), c = grid.colOf (g);
    const Eigen::Vector3d mean = 0.25 * (fill.vertices.col (grid.index (r - 1, c)) + fill.vertices.col (grid.index (r + 1, c)) +
                                         fill.vertices.col (grid.index (r, c - 1)) + fill.vertices.col (grid.index (r, c + 1)));
    ASSERT_LT ((fill.vertices.col (g) - mean).norm (), 1e-6) << g;
    ASSERT_LT (fill.vertices.col (g).norm (), 300.0) << g;
  }
  EXPECT_EQ (used_masked, regions.interior_filled + std::accumulate (regions.opening_sizes.begin (),
                                                                    regions.opening_sizes.end (), 0));
}

TEST (HoleMode, ParsesItsTwoNamesAndRefusesOthers)
{
  EXPECT_EQ (parseHoleMode ("keep"), HoleMode::Keep);
  EXPECT_EQ (parseHoleMode ("fill"), HoleMode::Fill);
  EXPECT_STREQ (toString (HoleMode::Fill), "fill");
  EXPECT_THROW (parseHoleMode ("open"), InvalidInputError);
}
