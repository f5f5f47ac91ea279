// Pixels of scenes rendered offscreen (needs an X display; ctest provides a private Xvfb one).
#include "render.h"
#include "scene.h"
#include "sequence.h"
#include "shape_explorer.h"
#include "view_test_support.h"

#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/model_io.h>

#include <test_support.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>

using namespace pcl::mlwave;
using namespace view_test;

namespace {

/** The fraction of a square image that a plane of any size covers when framed from the front: the camera
  * fits the plane's circumscribed circle (radius side / sqrt 2) into the 30 degree view angle, so the plane's
  * half side is cos (15 deg) / sqrt (2) of the half image. */
const double kPlaneFraction = std::pow (std::cos (15.0 * M_PI / 180.0) / std::sqrt (2.0), 2.0);

Rgb
dominantColour (const RgbImage& image)
{
  std::map<Rgb, std::size_t> histogram;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (!isBackground (image.at (x, y)))
        ++histogram[image.at (x, y)];
  Rgb best {0, 0, 0};
  std::size_t most = 0;
  for (const auto& [colour, count] : histogram)
    if (count > most) {
      best = colour;
      most = count;
    }
  return best;
}

bool
near (const Rgb& a, const Rgb& b, int tolerance)
{
  for (int c = 0; c < 3; ++c)
    if (std::abs (int (a[c]) - int (b[c])) > tolerance)
      return false;
  return true;
}

/** A fit plane \a offset mm in front of a scan plane, coloured by its distance to the scan. */
view::Scene
displacedPlanes (double offset)
{
  view::Scene scene;
  scene.scan = planeMesh (100.0, 0.0);
  scene.fit = planeMesh (100.0, offset, 13);
  scene.fit_scalars = view::distancesToData (scene.fit.vertices, scene.scan);
  return scene;
}

} // namespace

TEST (RenderScene, FrontViewOfAPlaneCoversThePredictedFractionOnBackground)
{
  MLW_REQUIRE_DISPLAY ();
  view::Scene scene;
  scene.fit = planeMesh (80.0);
  const RgbImage image = view::renderToImage (scene, bareState (240, 240));
  ASSERT_EQ (image.width, 240);
  ASSERT_EQ (image.height, 240);
  EXPECT_NEAR (coverage (image), kPlaneFraction, 0.012);  // 0.4665: one pixel row per edge is 0.006
  // Outside the predicted square (2 pixels margin for the rasterised edge) there is only background.
  const double half = 120.0 * std::sqrt (kPlaneFraction);
  std::size_t stray = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (std::max (std::abs (x + 0.5 - 120.0), std::abs (y + 0.5 - 120.0)) > half + 2.0)
        stray += isBackground (image.at (x, y)) ? 0 : 1;
  EXPECT_EQ (stray, 0u);
  // And inside it, none (the plane faces the camera and the light, one plain colour).
  EXPECT_TRUE (!isBackground (image.at (120, 120)));
  EXPECT_TRUE (!isBackground (image.at (int (120 - half + 3), int (120 + half - 3))));
}

TEST (RenderScene, PlaneSizeDoesNotChangeTheFramingButAWideImageDoes)
{
  MLW_REQUIRE_DISPLAY ();
  view::Scene small, large;
  small.fit = planeMesh (10.0);
  large.fit = planeMesh (500.0);
  EXPECT_NEAR (coverage (view::renderToImage (small, bareState ())), coverage (view::renderToImage (large, bareState ())),
               0.01);
  // Twice as wide: the vertical angle still limits, the square takes half as much of the image.
  EXPECT_NEAR (coverage (view::renderToImage (large, bareState (480, 240))), kPlaneFraction / 2.0, 0.01);
}

TEST (RenderScene, SideViewsSeeAPlaneFacingFrontEdgeOn)
{
  MLW_REQUIRE_DISPLAY ();
  view::Scene scene;
  scene.fit = planeMesh (80.0);
  view::ViewState state = bareState ();
  for (view::CameraView side : {view::CameraView::Left, view::CameraView::Right}) {
    state.camera = side;
    EXPECT_LT (coverage (view::renderToImage (scene, state)), 0.01) << view::toString (side);
  }
  // A sphere looks the same from everywhere: a disc of angular radius asin (sin 15 deg / sqrt 3).
  scene.fit = sphereMesh (40.0);
  const double disc = M_PI / 4.0 * std::pow (std::tan (std::asin (std::sin (15.0 * M_PI / 180.0) / std::sqrt (3.0))) /
                                                 std::tan (15.0 * M_PI / 180.0),
                                             2.0);
  EXPECT_NEAR (coverage (view::renderToImage (scene, state)), disc, 0.015);
}

TEST (RenderScene, ErrorColoursGoFromTheLowToTheHighEndOfTheMapWithTheDistance)
{
  MLW_REQUIRE_DISPLAY ();
  view::ViewState state = bareState ();
  state.show_scan = false;  // the scan plane would hide the coincident fit's colour in places
  state.range_min = 0.0;
  state.range_max = 5.0;
  const RgbImage on_scan = view::renderToImage (displacedPlanes (0.0), state);
  const RgbImage halfway = view::renderToImage (displacedPlanes (2.5), state);
  const RgbImage far = view::renderToImage (displacedPlanes (5.0), state);
  // The plane faces the headlight: its pixels are the map's colour itself, up to the lighting's rounding.
  EXPECT_TRUE (near (dominantColour (on_scan), view::colourMap (0.0), 3));
  EXPECT_TRUE (near (dominantColour (halfway), view::colourMap (0.5), 3));
  EXPECT_TRUE (near (dominantColour (far), view::colourMap (1.0), 3));
  const auto fractionNear = [] (const RgbImage& image, const Rgb& colour) {
    return countPixels (image, [&colour] (const Rgb& p) { return near (p, colour, 6); }) /
           double (image.width * image.height - countPixels (image, isBackground));
  };
  EXPECT_GT (fractionNear (on_scan, view::colourMap (0.0)), 0.97);
  EXPECT_EQ (fractionNear (on_scan, view::colourMap (1.0)), 0.0);
  EXPECT_GT (fractionNear (far, view::colourMap (1.0)), 0.97);
  EXPECT_EQ (fractionNear (far, view::colourMap (0.0)), 0.0);
  // Widening the range to 10 mm makes 5 mm the middle of the map.
  state.range_max = 10.0;
  EXPECT_TRUE (near (dominantColour (view::renderToImage (displacedPlanes (5.0), state)), view::colourMap (0.5), 3));
}

TEST (RenderScene, LandmarkGlyphsAndPairLinesAppearOnlyWithLandmarks)
{
  MLW_REQUIRE_DISPLAY ();
  view::Scene scene;
  scene.fit = planeMesh (100.0);
  const view::ViewState state = bareState ();
  const RgbImage without = view::renderToImage (scene, state);
  EXPECT_EQ (countColour (without, view::palette::kDataLandmark), 0u);
  EXPECT_EQ (countColour (without, view::palette::kFitLandmark), 0u);

  scene.data_landmarks.add ("nose_tip", Eigen::Vector3d (-20.0, 10.0, 2.0));
  scene.data_landmarks.add ("chin", Eigen::Vector3d (20.0, -25.0, 2.0));
  const RgbImage data_only = view::renderToImage (scene, state);
  const std::size_t magenta = countColour (data_only, view::palette::kDataLandmark);
  // Two spheres of radius 0.8 % of the plane's diagonal (1.13 mm, 1.9 pixels here): about 2 x 11 pixels.
  EXPECT_GT (magenta, 14u);
  EXPECT_LT (magenta, 40u);
  EXPECT_EQ (countColour (data_only, view::palette::kFitLandmark), 0u);

  scene.fit_landmarks.add ("nose_tip", Eigen::Vector3d (20.0, 10.0, 2.0));
  scene.landmark_pairs = view::landmarkPairs (scene.data_landmarks, scene.fit_landmarks);
  ASSERT_EQ (scene.landmark_pairs.size (), 1u);
  const RgbImage both = view::renderToImage (scene, state);
  EXPECT_GE (countColour (both, view::palette::kDataLandmark), magenta - 3) << "the line may cross a pixel or two";
  // The white sphere and the white line joining the two nose tips, 40 mm = about 46 pixels long.
  const std::size_t white = countColour (both, view::palette::kFitLandmark);
  EXPECT_GT (white, magenta / 2 + 46);
  bool line_between = true;
  for (int x = 100; x < 140; ++x)  // along y = 10 mm, between the spheres
    line_between = line_between && [&] {
      for (int y = 100; y < 115; ++y)
        if (both.at (x, y) == view::palette::kLandmarkPair)
          return true;
      return false;
    }();
  EXPECT_TRUE (line_between);

  // Hiding the layer (key l) hides every glyph and line.
  view::ViewState hidden = state;
  EXPECT_EQ (view::applyViewKey (hidden, "l"), view::ViewAction::Redraw);
  const RgbImage none = view::renderToImage (scene, hidden);
  EXPECT_EQ (countColour (none, view::palette::kDataLandmark), 0u);
  EXPECT_EQ (countColour (none, view::palette::kFitLandmark), 0u);
}

TEST (RenderScene, SideBySideDrawsTheScanLeftAndTheColouredFitRight)
{
  MLW_REQUIRE_DISPLAY ();
  view::Scene scene = displacedPlanes (5.0);
  view::ViewState state = bareState (480, 240);
  state.side_by_side = true;
  const RgbImage image = view::renderToImage (scene, state);
  std::size_t left_grey = 0, left_red = 0, right_grey = 0, right_red = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const Rgb p = image.at (x, y);
      const bool grey = !isBackground (p) && p[0] == p[1] && p[1] == p[2];
      const bool red = near (p, view::colourMap (1.0), 6);
      (x < 240 ? left_grey : right_grey) += grey;
      (x < 240 ? left_red : right_red) += red;
    }
  // Each half frames the fit plane as a square image would; the scan plane is 5 mm farther from the camera
  // (which stands 50 sqrt (2) / sin (15 deg) from the fit).
  const double distance = 50.0 * std::sqrt (2.0) / std::sin (15.0 * M_PI / 180.0);
  EXPECT_NEAR (left_grey / (240.0 * 240.0), kPlaneFraction * std::pow (distance / (distance + 5.0), 2.0), 0.012);
  EXPECT_NEAR (right_red / (240.0 * 240.0), kPlaneFraction, 0.012);
  EXPECT_EQ (left_red, 0u);
  EXPECT_EQ (right_grey, 0u);
}

TEST (RenderScene, AnOpaqueScanALittleInFrontNeverSpecklesTheFitsColours)
{
  MLW_REQUIRE_DISPLAY ();
  // The scan plane 0.5 mm in front of the fit, as a noisy scan is in places, and wider than it.
  view::Scene scene = displacedPlanes (-0.5);
  scene.scan = planeMesh (130.0, 0.0);
  view::ViewState state = bareState ();
  ASSERT_FALSE (state.translucent_scan) << "the default: opaque";
  const Rgb colour = view::colourMap (0.1);
  const auto inside = [] (const RgbImage& image, const std::function<bool (const Rgb&)>& test) {
    std::size_t count = 0;  // the middle half of the image, inside the fit plane's square
    for (int y = image.height / 4; y < 3 * image.height / 4; ++y)
      for (int x = image.width / 4; x < 3 * image.width / 4; ++x)
        count += test (image.at (x, y)) ? 1 : 0;
    return count;
  };
  const RgbImage opaque = view::renderToImage (scene, state);
  const std::size_t middle = static_cast<std::size_t> (opaque.width / 2) * (opaque.height / 2);
  EXPECT_EQ (inside (opaque, [&] (const Rgb& p) { return near (p, colour, 6); }), middle);
  // The scan shows around the fit in its own grey.
  EXPECT_GT (countPixels (opaque, [] (const Rgb& p) { return !isBackground (p) && p[0] == p[1] && p[1] == p[2]; }), 0u);
  // Translucent (key o): the scan's grey mixes into every colour.
  state.translucent_scan = true;
  const RgbImage translucent = view::renderToImage (scene, state);
  EXPECT_EQ (inside (translucent, [&] (const Rgb& p) { return near (p, colour, 6); }), 0u);
}

TEST (RenderScene, FilledVerticesAreDrawnGreyAndTheRestInTheColourMap)
{
  MLW_REQUIRE_DISPLAY ();
  view::Scene scene = displacedPlanes (5.0);
  scene.scan = Mesh ();
  // The left half of the fit (x < 0) without data.
  for (Eigen::Index v = 0; v < scene.fit.numVertices (); ++v)
    if (scene.fit.vertices (0, v) < -1e-9)
      scene.fit_scalars[v] = std::numeric_limits<double>::quiet_NaN ();
  const RgbImage image = view::renderToImage (scene, bareState ());
  std::size_t left_grey = 0, right_red = 0, left_red = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const Rgb p = image.at (x, y);
      if (x < image.width / 2 - 3)
        left_grey += near (p, view::palette::kScan, 6) ? 1 : 0, left_red += near (p, view::colourMap (1.0), 6) ? 1 : 0;
      else if (x > image.width / 2 + 3)
        right_red += near (p, view::colourMap (1.0), 6) ? 1 : 0;
    }
  const double half_plane = 0.5 * kPlaneFraction * image.width * image.height;
  EXPECT_GT (left_grey, 0.9 * half_plane);
  EXPECT_GT (right_red, 0.9 * half_plane);
  EXPECT_EQ (left_red, 0u);
}

TEST (RenderScene, TheHistogramShowsTheSharesOfTheDistancesInTheirColours)
{
  MLW_REQUIRE_DISPLAY ();
  // A quarter of the fit's vertices at 0.1 mm, three quarters at 4.9 mm: two bars, the second three times as tall.
  view::Scene scene = displacedPlanes (0.0);
  scene.scan = Mesh ();
  for (Eigen::Index v = 0; v < scene.fit_scalars.size (); ++v)
    scene.fit_scalars[v] = v % 4 == 0 ? 0.1 : 4.9;
  view::ViewState state = bareState (400, 300);
  state.show_caption = true;       // the histogram goes with the caption ...
  state.camera = view::CameraView::Left;  // ... and the plane seen edge-on leaves it alone in the picture
  const RgbImage image = view::renderToImage (scene, state);
  const Rgb low = view::colourMap (0.025), high = view::colourMap (0.975);
  std::size_t low_pixels = 0, high_pixels = 0;
  int low_top = image.height, high_top = image.height;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      if (image.at (x, y) == low) {
        ++low_pixels;
        low_top = std::min (low_top, y);
      }
      if (image.at (x, y) == high) {
        ++high_pixels;
        high_top = std::min (high_top, y);
      }
    }
  ASSERT_GT (low_pixels, 20u);
  EXPECT_NEAR (double (high_pixels) / low_pixels, 3.0, 0.4);
  // Bottom left, below the middle of the picture; the bars stand on one base line.
  EXPECT_GT (low_top, image.height / 2);
  EXPECT_LT (high_top, low_top);
  state.show_histogram = false;
  const RgbImage hidden = view::renderToImage (scene, state);
  EXPECT_EQ (countColour (hidden, low) + countColour (hidden, high), 0u);
}

TEST (RenderScene, ATurntableStripHoldsTheViewsFromRightToLeftSideBySide)
{
  MLW_REQUIRE_DISPLAY ();
  view::Scene scene = displacedPlanes (5.0);
  scene.scan = Mesh ();
  const view::ViewState state = bareState (120, 120);
  const RgbImage strip = view::renderTurntable (scene, state, 3);
  ASSERT_EQ (strip.width, 360);
  ASSERT_EQ (strip.height, 120);
  const RgbImage front = view::renderToImage (scene, state);
  // The middle picture is the front view; at +-90 degrees the plane is seen edge-on.
  RgbImage tiles[3];
  for (int k = 0; k < 3; ++k) {
    tiles[k].width = tiles[k].height = 120;
    for (int y = 0; y < 120; ++y)
      for (int x = 0; x < 120; ++x) {
        const Rgb p = strip.at (k * 120 + x, y);
        tiles[k].rgb.insert (tiles[k].rgb.end (), p.begin (), p.end ());
      }
  }
  EXPECT_EQ (differingPixels (tiles[1], front), 0u);
  EXPECT_NEAR (coverage (tiles[1]), kPlaneFraction, 0.02);
  EXPECT_LT (coverage (tiles[0]), 0.03);
  EXPECT_LT (coverage (tiles[2]), 0.03);
  EXPECT_THROW (view::renderTurntable (scene, state, 0), InvalidInputError);
}

TEST (RenderScene, AScanWithoutFacesIsDrawnAsPoints)
{
  MLW_REQUIRE_DISPLAY ();
  view::Scene scene;
  scene.scan = planeMesh (100.0, 0.0, 30);
  scene.scan.faces.clear ();
  const RgbImage image = view::renderToImage (scene, bareState ());
  const std::size_t lit = countPixels (image, [] (const Rgb& p) { return !isBackground (p); });
  // 31 x 31 points of 2 x 2 pixels, not a filled square (0.47 of 57,600 pixels).
  EXPECT_GT (lit, 31u * 31u * 2u);
  EXPECT_LT (lit, 31u * 31u * 6u);
}

TEST (RenderScene, SequenceRendersTheRequestedFrame)
{
  MLW_REQUIRE_DISPLAY ();
  test::ScratchDir dir;
  saveMesh (dir.file ("0.obj"), planeMesh (80.0));
  saveMesh (dir.file ("1.obj"), sphereMesh (40.0));
  saveMesh (dir.file ("10.obj"), planeMesh (80.0));
  view::SequenceSource sequence (dir.path ().string ());
  const view::ViewState state = bareState ();
  const RgbImage plane = view::renderToImage (sequence.scene (), state);
  sequence.selectFrame (1);
  const RgbImage sphere = view::renderToImage (sequence.scene (), state);
  EXPECT_NEAR (coverage (plane), kPlaneFraction, 0.012);
  EXPECT_LT (coverage (sphere), kPlaneFraction - 0.1);  // a disc in the same frame, not a square
  EXPECT_GT (differingPixels (plane, sphere), 5000u);
  sequence.selectFrame (10);
  EXPECT_EQ (differingPixels (plane, view::renderToImage (sequence.scene (), state)), 0u);
}

TEST (RenderScene, TheSequencePlotShowsBothSeriesAndMarksTheCurrentFrame)
{
  MLW_REQUIRE_DISPLAY ();
  test::ScratchDir dir;
  for (int k = 0; k < 5; ++k)
    saveMesh (dir.file (std::to_string (k) + ".obj"), planeMesh (80.0, k % 2 ? 1.0 : 0.0, 4));
  dir.write ("frames.csv", "frame,rms_mm\n0,0.1\n1,0.2\n2,0.3\n3,0.4\n4,0.5\n");
  view::SequenceSource sequence (dir.path ().string ());
  view::ViewState state = bareState (400, 300);
  state.show_caption = true;
  state.camera = view::CameraView::Left;  // the planes edge-on: the plot alone at the bottom
  const RgbImage first = view::renderToImage (sequence.scene (), state);
  sequence.handleKey ("End");
  const RgbImage last = view::renderToImage (sequence.scene (), state);
  const Rgb residual = sequence.scene ().plot.series.at (0).colour, jitter = sequence.scene ().plot.series.at (1).colour;
  EXPECT_GT (countColour (first, residual), 50u);
  EXPECT_GT (countColour (first, jitter), 50u);
  // The marker: a vertical line in the text colour at the left end of the plot for the first frame, the right
  // end for the last.
  const auto markerPixels = [] (const RgbImage& image, double at) {
    std::size_t count = 0;
    const int x0 = static_cast<int> (at * image.width);
    for (int y = static_cast<int> (0.84 * image.height); y < static_cast<int> (0.94 * image.height); ++y)
      for (int x = x0 - 3; x <= x0 + 3; ++x)
        count += image.at (x, y) == view::palette::kText ? 1 : 0;
    return count;
  };
  EXPECT_GT (markerPixels (first, 0.36), 20u);
  EXPECT_EQ (markerPixels (first, 0.86), 0u);
  EXPECT_GT (markerPixels (last, 0.86), 20u);
  EXPECT_EQ (markerPixels (last, 0.36), 0u);
}

TEST (RenderScene, ExplorerIdentityAndExpressionChangeTheImageDifferently)
{
  MLW_REQUIRE_DISPLAY ();
  auto model = std::make_shared<const MultilinearWaveletModel> (loadModel (MLW_SOURCE_DIR "/models/default.mlw.gz"));
  view::ShapeExplorer explorer (model, "default");
  view::ViewState state = bareState (200, 200);
  state.show_landmarks = false;
  state.range_max = view::ShapeExplorer::kSuggestedRangeMax;
  const RgbImage mean = view::renderToImage (explorer.scene (), state);
  explorer.setIdentity (0, 3.0);
  const RgbImage identity = view::renderToImage (explorer.scene (), state);
  explorer.setIdentity (0, 0.0);
  explorer.setExpression (0, 3.0);
  const RgbImage expression = view::renderToImage (explorer.scene (), state);
  // Every changed pixel here is the face's shape or colour: there is no caption or bar to change.
  const std::size_t face = mean.width * mean.height - countPixels (mean, isBackground);
  EXPECT_GT (differingPixels (mean, identity), face / 4);
  EXPECT_GT (differingPixels (mean, expression), face / 20);
  EXPECT_GT (differingPixels (identity, expression), face / 4);
  // At the mean the face is at distance 0 from itself: nothing for the colour map to say, all neutral grey.
  const std::size_t grey = countPixels (mean, [] (const Rgb& p) { return !isBackground (p) && p[0] == p[1] && p[1] == p[2]; });
  EXPECT_GT (grey, 0.99 * face);
  EXPECT_LT (countPixels (identity, [] (const Rgb& p) { return !isBackground (p) && p[0] == p[1] && p[1] == p[2]; }),
             0.5 * face);
}

TEST (RenderScene, ExplorerFaceDirectionsDrawASymmetricMeanFaceAndColourWhatMoved)
{
  MLW_REQUIRE_DISPLAY ();
  auto model = std::make_shared<const MultilinearWaveletModel> (loadModel (MLW_SOURCE_DIR "/models/default.mlw.gz"));
  const auto& c = model->getCoefficients ();
  view::ShapeExplorer explorer (model, "default");
  explorer.setFaces ({{"a", c.identity_mean + c.identity_stddev, c.expression_mean},
                      {"b", c.identity_mean, c.expression_mean + c.expression_stddev}});
  view::ViewState state = bareState (240, 240);
  state.show_landmarks = false;
  state.range_max = view::ShapeExplorer::kSuggestedRangeMax;
  const RgbImage mean = view::renderToImage (explorer.scene (), state);
  // The mean face's silhouette (with its eye and mouth openings) is its own mirror image about its middle column.
  int left = mean.width, right = -1;
  for (int y = 0; y < mean.height; ++y)
    for (int x = 0; x < mean.width; ++x)
      if (!isBackground (mean.at (x, y)))
        left = std::min (left, x), right = std::max (right, x);
  ASSERT_LT (left, right);
  std::size_t both = 0, either = 0;
  for (int y = 0; y < mean.height; ++y)
    for (int x = left; x <= right; ++x) {
      const bool here = !isBackground (mean.at (x, y)), mirrored = !isBackground (mean.at (left + right - x, y));
      both += here && mirrored;
      either += here || mirrored;
    }
  EXPECT_GT (double (both) / either, 0.97) << "silhouette symmetry (intersection over union)";
  const double covered = coverage (mean);
  EXPECT_GT (covered, 0.2);  // the framing sphere around a face taller than wide: 0.27 here
  EXPECT_LT (covered, 0.5);
  // Towards face b's expression: the mouth region moves and is coloured, the rest stays grey.
  explorer.setExpression (1, 1.0);
  const RgbImage moved = view::renderToImage (explorer.scene (), state);
  const std::size_t face = moved.width * moved.height - countPixels (moved, isBackground);
  const std::size_t grey = countPixels (moved, [] (const Rgb& p) { return !isBackground (p) && p[0] == p[1] && p[1] == p[2]; });
  EXPECT_LT (grey, face) << "something moved";
  EXPECT_GT (differingPixels (mean, moved), face / 50);
}
