// The face template built from ICT-FaceKit: resampling accuracy, landmarks, masks, the file. Skips without ICT.
#include <pcl/mlwave/template/ict_face_template.h>
#include <pcl/mlwave/io/face_template_io.h>

#include "test_support.h"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>

using namespace pcl::mlwave;

namespace {
#define MLW_REQUIRE_ICT()                                                           \
  do {                                                                              \
    if (!test::haveIct ())                                                          \
      GTEST_SKIP () << "ICT-FaceKit not found at " << MLW_ICT_DIR;                  \
  } while (0)

const IctTemplate&
ict ()
{
  static const IctTemplate built = buildIctTemplate (MLW_ICT_DIR);
  return built;
}

std::string
identityName (int i)
{
  char name[32];
  std::snprintf (name, sizeof (name), "identity%03d", i);
  return name;
}

struct RoundTrip
{
  double interior_max = 0.0, interior_mean = 0.0, near_max = 0.0, near_mean = 0.0;
  int interior = 0, near = 0;
};

/** Resample \a shape, map it back, and measure the error per coverage class (mm). */
RoundTrip
roundTrip (const Eigen::Matrix3Xd& shape)
{
  const GridResampler& resampler = *ict ().resampler;
  const Eigen::Matrix3Xd back = resampler.mapToTemplate (resampler.resample (shape));
  const std::vector<TemplateCoverage> coverage = resampler.templateCoverage ();
  RoundTrip result;
  for (Eigen::Index v = 0; v < shape.cols (); ++v) {
    const double error = (back.col (v) - shape.col (v)).norm ();
    if (coverage[v] == TemplateCoverage::Interior) {
      result.interior_max = std::max (result.interior_max, error);
      result.interior_mean += error;
      ++result.interior;
    }
    if (coverage[v] >= TemplateCoverage::NearMask) {
      result.near_max = std::max (result.near_max, error);
      result.near_mean += error;
      ++result.near;
    }
  }
  result.interior_mean /= result.interior;
  result.near_mean /= result.near;
  return result;
}

/** The unmasked grid vertex nearest to where the template landmark \a name projects (regions hold only
  * unmasked vertices; the alar crests, for one, sit in the masked alar grooves). */
Eigen::Index
gridVertexOf (const std::string& name)
{
  const FaceTemplate& face = ict ().face_template;
  const Landmark* landmark = ict ().template_landmarks.find (name);
  const Eigen::Vector2d rc = ict ().resampler->templateGridPositions ().col (landmark->vertex_index);
  Eigen::Index best = -1;
  double nearest = 3.0;  // cells
  for (Eigen::Index g = 0; g < face.numVertices (); ++g) {
    const double distance = (Eigen::Vector2d (face.grid ().rowOf (g), face.grid ().colOf (g)) - rc).norm ();
    if (!face.isMasked (g) && distance < nearest) {
      nearest = distance;
      best = g;
    }
  }
  EXPECT_GE (best, 0) << "no unmasked grid vertex near " << name;
  return std::max<Eigen::Index> (best, 0);
}
} // namespace

TEST (IctFaceTemplate, CoversTheDefaultGridInLandscape)
{
  MLW_REQUIRE_ICT ();
  const FaceTemplate& face = ict ().face_template;
  EXPECT_EQ (face.grid (), (GridSize {129, 193}));
  EXPECT_EQ (ict ().registered_template.numVertices (), 6706);
  EXPECT_EQ (ict ().registered_template.numFaces (), 6560u);
  EXPECT_EQ (ict ().resampler->orientation (), GridOrientation::Landscape);
  const double coverage = double (face.numUnmasked ()) / face.numVertices ();
  std::printf ("coverage: %ld of %ld grid vertices unmasked (%.1f %%), %ld masked at cliffs, scale %.2f cells/unit\n",
               static_cast<long> (face.numUnmasked ()), static_cast<long> (face.numVertices ()), 100.0 * coverage,
               static_cast<long> (ict ().resampler->numCliffMasked ()), ict ().resampler->scale ());
  EXPECT_GT (coverage, 0.75);
  EXPECT_LT (coverage, 0.85);
  EXPECT_EQ (face.landmarks ().size (), 90u);
  EXPECT_EQ (face.regions ().size (), 5u);
  // The neutral lies in mm around the ICT face (nose tip about 130 mm in front of the origin).
  EXPECT_NEAR (face.landmarkPosition ("nose_tip", face.neutral ()).z (), 130.7, 0.1);
  // Quads face outwards, away from the projection centre, almost everywhere: the image layout keeps them
  // counter-clockwise seen from the front (the rest sit in folds at cliff rims).
  const Mesh mesh = face.neutralMesh ();
  const Eigen::Vector3d centre = ict ().resampler->projectionCentre ();
  std::size_t outwards = 0;
  for (std::size_t f = 0; f < mesh.faces.size (); ++f) {
    const PolygonView q = mesh.faces[f];
    const Eigen::Vector3d normal =
      (mesh.vertices.col (q[2]) - mesh.vertices.col (q[0])).cross (mesh.vertices.col (q[3]) - mesh.vertices.col (q[1]));
    outwards += normal.dot (mesh.vertices.col (q[0]) - centre) > 0;
  }
  EXPECT_GT (outwards, 0.99 * mesh.faces.size ());
}

TEST (IctFaceTemplate, ResamplesTheNeutralAndIdentitiesToSubMillimetreOnTheInterior)
{
  MLW_REQUIRE_ICT ();
  std::vector<Eigen::Matrix3Xd> shapes = {ict ().registered_template.vertices};
  for (int i : {0, 1, 2, 17, 50, 99})
    shapes.push_back (loadIctFaceRegion (MLW_ICT_DIR, identityName (i)).vertices);
  // A face two standard deviations out along identity mode 3.
  const Eigen::Matrix3Xd& neutral = ict ().registered_template.vertices;
  shapes.push_back (neutral + 2.0 * (loadIctFaceRegion (MLW_ICT_DIR, identityName (3)).vertices - neutral));
  for (std::size_t s = 0; s < shapes.size (); ++s) {
    const RoundTrip error = roundTrip (shapes[s]);
    std::printf ("round trip, shape %zu: interior (%d vertices) max %.3f mean %.4f mm; with near-mask (%d) max %.3f mean %.4f mm\n",
                 s, error.interior, error.interior_max, error.interior_mean, error.near, error.near_max, error.near_mean);
    EXPECT_GT (error.interior, 0.55 * neutral.cols ()) << "shape " << s;
    EXPECT_LT (error.interior_max, 1.0) << "shape " << s;
    EXPECT_LT (error.interior_mean, 0.1) << "shape " << s;
    // Cells touching a hole or cliff rim (lip, eyelid and nostril rims at 2 mm spacing) stay under 2 mm.
    EXPECT_LT (error.near_max, 2.0) << "shape " << s;
    EXPECT_LT (error.near_mean, 0.1) << "shape " << s;
  }
}

TEST (IctFaceTemplate, LandmarksOnTheGridMatchTheIctVertices)
{
  MLW_REQUIRE_ICT ();
  const FaceTemplate& face = ict ().face_template;
  for (const Landmark& landmark : ict ().template_landmarks)
    EXPECT_LT ((face.landmarkPosition (landmark.name, face.neutral ()) - landmark.position).norm (), 1e-6) << landmark.name;
  // Identities the weights were not fitted to.
  double worst = 0.0;
  for (int i = 0; i < 100; i += 5) {
    const Mesh shape = loadIctFaceRegion (MLW_ICT_DIR, identityName (i));
    const Eigen::Matrix3Xd grid = ict ().resampler->resample (shape.vertices);
    for (const Landmark& landmark : ict ().template_landmarks)
      worst = std::max (worst, (face.landmarkPosition (landmark.name, grid) - shape.vertices.col (landmark.vertex_index)).norm ());
  }
  std::printf ("landmarks on 20 identities: worst %.3f mm\n", worst);
  EXPECT_LT (worst, 1.0);
}

TEST (IctFaceTemplate, ResamplingIsLinearAndBatchEqualsSingleOnIctShapes)
{
  MLW_REQUIRE_ICT ();
  const GridResampler& resampler = *ict ().resampler;
  const Eigen::Matrix3Xd a = loadIctFaceRegion (MLW_ICT_DIR, identityName (4)).vertices;
  const Eigen::Matrix3Xd b = loadIctFaceRegion (MLW_ICT_DIR, identityName (5)).vertices;
  const Eigen::Matrix3Xd combined = resampler.resample (0.3 * a + 1.7 * b);
  EXPECT_LT ((combined - (0.3 * resampler.resample (a) + 1.7 * resampler.resample (b))).cwiseAbs ().maxCoeff (), 1e-9);
  Eigen::MatrixXd batch (a.cols (), 6);
  batch.leftCols (3) = a.transpose ();
  batch.rightCols (3) = b.transpose ();
  const Eigen::MatrixXd grids = resampler.resampleBatch (batch);
  EXPECT_LT ((grids.leftCols (3).transpose () - resampler.resample (a)).cwiseAbs ().maxCoeff (), 1e-10);
  EXPECT_LT ((grids.rightCols (3).transpose () - resampler.resample (b)).cwiseAbs ().maxCoeff (), 1e-10);
}

TEST (IctFaceTemplate, SubjectsLeftIsPlusXAndTheBosphorusPointsAreMirrorPairs)
{
  MLW_REQUIRE_ICT ();
  const LandmarkSet& landmarks = ict ().template_landmarks;
  auto at = [&] (const std::string& name) { return landmarks.find (name)->position; };
  for (const char* side : {"eyebrow_%s_outer", "eyebrow_%s_middle", "eyebrow_%s_inner", "eye_%s_outer_corner",
                           "eye_%s_inner_corner", "nose_saddle_%s", "nose_peak_%s", "mouth_%s_corner"}) {
    char left[64], right[64];
    std::snprintf (left, sizeof (left), side, "left");
    std::snprintf (right, sizeof (right), side, "right");
    EXPECT_GT (at (left).x (), 5.0) << left;
    const Eigen::Vector3d mirrored (-at (right).x (), at (right).y (), at (right).z ());
    EXPECT_LT ((at (left) - mirrored).norm (), 0.01) << left;  // ICT is symmetric to a few micrometres
  }
  EXPECT_GT (at ("multipie_16").x (), 0.0);  // Multi-PIE's jaw runs from the subject's right to the left
  EXPECT_NEAR (at ("chin_middle").x (), 0.0, 1e-9);
  EXPECT_GT (at ("chin_middle").z (), at ("multipie_08").z ());  // the pogonion is in front of the menton
}

TEST (IctFaceTemplate, MasksAreInsideTheFaceAndLeaveOutWhatTheyShould)
{
  MLW_REQUIRE_ICT ();
  const FaceTemplate& face = ict ().face_template;
  for (const GridRegion& region : face.regions ()) {
    EXPECT_GT (region.vertices.size (), 1000u) << region.name;
    for (int g : region.vertices)
      ASSERT_FALSE (face.isMasked (g)) << region.name << " holds masked grid vertex " << g;
  }
  auto in = [&] (const std::string& region, const std::string& landmark) {
    return face.regionMask (region)[gridVertexOf (landmark)] != 0;
  };
  const std::string detail = FaceTemplate::kCharacteristicDetailRegion;
  for (const char* feature : {"nose_tip", "eye_left_inner_corner", "multipie_40", "mouth_left_corner", "lower_lip_outer_middle",
                              "nose_peak_right"})
    EXPECT_TRUE (in (detail, feature)) << feature;
  for (const char* elsewhere : {"multipie_03", "multipie_13", "eyebrow_left_outer", "chin_middle"})
    EXPECT_FALSE (in (detail, elsewhere)) << elsewhere;
  EXPECT_LT (face.findRegion (detail)->vertices.size (), 0.2 * face.numUnmasked ());

  const std::string eye = FaceTemplate::unoccludedRegionName (Occlusion::Eye);
  const std::string glasses = FaceTemplate::unoccludedRegionName (Occlusion::Glasses);
  const std::string mouth = FaceTemplate::unoccludedRegionName (Occlusion::Mouth);
  const std::string hair = FaceTemplate::unoccludedRegionName (Occlusion::Hair);
  for (const char* covered : {"eye_left_outer_corner", "eye_right_inner_corner", "eyebrow_left_middle", "multipie_37"})
    EXPECT_FALSE (in (eye, covered)) << covered;
  for (const char* open : {"nose_tip", "mouth_right_corner", "chin_middle"})
    EXPECT_TRUE (in (eye, open)) << open;
  for (const char* covered : {"eye_left_outer_corner", "nose_saddle_right", "eyebrow_right_outer", "multipie_27"})
    EXPECT_FALSE (in (glasses, covered)) << covered;
  for (const char* open : {"nose_tip", "mouth_left_corner", "chin_middle"})
    EXPECT_TRUE (in (glasses, open)) << open;
  for (const char* covered : {"mouth_left_corner", "upper_lip_outer_middle", "lower_lip_outer_middle", "multipie_33", "chin_middle"})
    EXPECT_FALSE (in (mouth, covered)) << covered;
  for (const char* open : {"eye_left_outer_corner", "eyebrow_right_inner", "multipie_28"})
    EXPECT_TRUE (in (mouth, open)) << open;
  for (const char* open : {"eyebrow_left_middle", "nose_tip", "chin_middle", "eye_right_outer_corner"})
    EXPECT_TRUE (in (hair, open)) << open;
  // Hair hides the forehead: the top-most unmasked grid vertex above the nose is left out.
  const GridSize grid = face.grid ();
  const int col = grid.colOf (gridVertexOf ("nose_tip"));
  int top = 0;
  while (face.isMasked (grid.index (top, col)))
    ++top;
  EXPECT_FALSE (face.regionMask (hair)[grid.index (top, col)]);
  EXPECT_TRUE (face.regionMask (mouth)[grid.index (top, col)]);
}

TEST (IctFaceTemplate, TemplateFileRoundTripsExactly)
{
  MLW_REQUIRE_ICT ();
  test::ScratchDir dir;
  saveFaceTemplate (dir.file ("ict.mlwt"), ict ().face_template);
  const FaceTemplate loaded = loadFaceTemplate (dir.file ("ict.mlwt"));
  EXPECT_EQ (loaded, ict ().face_template);
  EXPECT_EQ (formatFaceTemplate (loaded), test::readAll (dir.file ("ict.mlwt")));
  EXPECT_EQ (buildIctFaceTemplate (MLW_ICT_DIR), ict ().face_template);  // the build is deterministic
}

TEST (IctFaceTemplate, FullFaceRegionAndMissingFilesAreHandled)
{
  MLW_REQUIRE_ICT ();
  const Mesh full = loadIctFaceRegion (MLW_ICT_DIR, "generic_neutral_mesh", IctFaceRegion::FullFace);
  EXPECT_EQ (full.numVertices (), 9409);
  EXPECT_EQ (full.numFaces (), 9230u);
  EXPECT_EQ (full.unit, LengthUnit::Millimetre);
  EXPECT_NEAR (full.vertices.row (0).maxCoeff (), 91.97, 0.01);  // cm became mm
  EXPECT_THROW (loadIctFaceRegion (MLW_ICT_DIR, "no_such_shape"), FileError);
  Mesh tiny;
  tiny.vertices = Eigen::Matrix3Xd::Zero (3, 10);
  EXPECT_THROW (cropIctFaceRegion (tiny, IctFaceRegion::NarrowFace), InvalidInputError);
}
