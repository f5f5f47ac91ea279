#include "fitting/small_model.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/fit_quality.h>

#include <gtest/gtest.h>

#include <random>

namespace {

using namespace pcl::mlwave;

/** A fit of the small template's plane (z = 0, 120 x 80 mm) lifted by \a lift mm, every vertex matched. */
FitResult
liftedPlaneFit (const FaceTemplate& face, double lift)
{
  FitResult fit;
  fit.fitted_vertices = face.neutral ();
  fit.fitted_vertices.row (2).array () += lift;
  fit.vertex_has_correspondence.assign (static_cast<std::size_t> (face.numVertices ()), 1);
  return fit;
}

/** A scan of the plane z = 0: a 5 mm grid of points over x in [-20, 140], y in [-100, 20], triangulated. */
Mesh
planeScan ()
{
  const int columns = 33, rows = 25;
  Mesh scan;
  scan.vertices.resize (3, columns * rows);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c)
      scan.vertices.col (r * columns + c) << -20.0 + 5.0 * c, 20.0 - 5.0 * r, 0.0;
  for (int r = 0; r + 1 < rows; ++r)
    for (int c = 0; c + 1 < columns; ++c) {
      const int v = r * columns + c;
      scan.faces.add ({v, v + columns, v + columns + 1});
      scan.faces.add ({v, v + columns + 1, v + 1});
    }
  return scan;
}

TEST (FitQuality, ExactDistancesToTheScanSurfaceOverEveryFittedVertex)
{
  const FaceTemplate::Ptr face = fitting_test::smallTemplate ();
  const FitQuality quality = assessFitQuality (*face, liftedPlaneFit (*face, 0.5), planeScan (), 10.0);
  EXPECT_TRUE (quality.exact_surface);
  EXPECT_EQ (quality.vertices, 117);
  EXPECT_NEAR (quality.median_mm, 0.5, 1e-12);
  EXPECT_NEAR (quality.mean_mm, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ (quality.below_1mm, 1.0);
  EXPECT_EQ (quality.beyond_tau, 0);
  EXPECT_DOUBLE_EQ (quality.face_coverage, 1.0);
  EXPECT_TRUE (quality.warnings.empty ());
  for (Eigen::Index g = 0; g < quality.vertex_distances.size (); ++g)
    EXPECT_NEAR (quality.vertex_distances[g], 0.5, 1e-12);

  // Lifted by 12 mm: every vertex beyond tau, and no scan point within tau lies on the fit.
  const FitQuality far = assessFitQuality (*face, liftedPlaneFit (*face, 12.0), planeScan (), 10.0);
  EXPECT_EQ (far.beyond_tau, 117);
  EXPECT_DOUBLE_EQ (far.below_1mm, 0.0);
}

TEST (FitQuality, MaskedVerticesAreLeftOutAndLowCoverageIsAWarning)
{
  std::vector<std::uint8_t> mask (117, 0);
  for (int g = 0; g < 13; ++g)
    mask[static_cast<std::size_t> (g)] = 1;  // the top row
  const FaceTemplate::Ptr face = fitting_test::smallTemplate (mask);
  FitResult fit = liftedPlaneFit (*face, 0.2);
  for (std::size_t g = 0; g < 80; ++g)
    fit.vertex_has_correspondence[g] = 0;
  const FitQuality quality = assessFitQuality (*face, fit, planeScan (), 10.0);
  EXPECT_EQ (quality.vertices, 104);
  EXPECT_TRUE (std::isnan (quality.vertex_distances[0]));
  EXPECT_NEAR (quality.face_coverage, 37.0 / 104.0, 1e-12);
  ASSERT_EQ (quality.warnings.size (), 1u);
  EXPECT_NE (quality.warnings[0].find ("covers only 36 %"), std::string::npos) << quality.warnings[0];
}

TEST (FitQuality, ARandomCloudAroundTheFitIsNotAFaceSurface)
{
  const FaceTemplate::Ptr face = fitting_test::smallTemplate ();
  std::mt19937 rng (5);
  std::uniform_real_distribution<double> x (-10, 130), y (-90, 10), z (-10, 10);
  Mesh cloud;
  cloud.vertices.resize (3, 150000);
  for (Eigen::Index i = 0; i < cloud.vertices.cols (); ++i)
    cloud.vertices.col (i) << x (rng), y (rng), z (rng);
  // Dense enough that every vertex has a point within a millimetre: the per-vertex figures look fine.
  const FitQuality quality = assessFitQuality (*face, liftedPlaneFit (*face, 0.0), cloud, 10.0);
  EXPECT_FALSE (quality.exact_surface);
  EXPECT_GT (quality.below_1mm, 0.85);
  EXPECT_LT (quality.near_points_on_fit, 0.3);
  ASSERT_EQ (quality.warnings.size (), 1u);
  EXPECT_NE (quality.warnings[0].find ("may not hold a face surface"), std::string::npos) << quality.warnings[0];

  // A cloud sampled on the plane itself is a surface.
  for (Eigen::Index i = 0; i < cloud.vertices.cols (); ++i)
    cloud.vertices (2, i) = 0.1 * z (rng) / 10.0;
  EXPECT_TRUE (assessFitQuality (*face, liftedPlaneFit (*face, 0.0), cloud, 10.0).warnings.empty ());
  EXPECT_THROW (assessFitQuality (*face, liftedPlaneFit (*face, 0.0), Mesh (), 10.0), InvalidInputError);
}

} // namespace
