// The viewer's plain parts: distances, framing, landmark pairs, loading a scene, keys, PNG files. No display.
#include "render.h"
#include "scene.h"
#include "view_state.h"
#include "view_test_support.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/template/face_openings.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <test_support.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace pcl::mlwave;
using namespace view_test;

TEST (ViewScene, DistanceToASurfaceIsToTheTriangleNotToItsNearestVertex)
{
  Mesh triangle;
  triangle.vertices.resize (3, 3);
  triangle.vertices << 0, 100, 0, 0, 0, 100, 0, 0, 0;
  triangle.faces.add ({0, 1, 2});
  Eigen::Matrix3Xd queries (3, 3);
  queries.col (0) << 20, 20, 3;    // above the inside: 3 mm (the nearest vertex is 28.4 mm away)
  queries.col (1) << 50, 50, -4;   // below the hypotenuse's middle: 4 mm
  queries.col (2) << 110, 0, 0;    // beyond a corner: 10 mm to it
  const Eigen::VectorXd d = view::distancesToData (queries, triangle);
  EXPECT_NEAR (d[0], 3.0, 1e-9);
  EXPECT_NEAR (d[1], 4.0, 1e-9);
  EXPECT_NEAR (d[2], 10.0, 1e-9);
}

TEST (ViewScene, DistanceToAPointCloudIsToItsNearestUnmaskedPoint)
{
  Mesh cloud;
  cloud.vertices.resize (3, 3);
  cloud.vertices << 0, 10, 1, 0, 0, 0, 0, 0, 0;
  cloud.mask = {0, 0, 1};  // the point at x = 1 carries no data
  Eigen::Matrix3Xd queries (3, 2);
  queries.col (0) << 1, 0, 0;
  queries.col (1) << 7, 4, 0;
  const Eigen::VectorXd d = view::distancesToData (queries, cloud);
  EXPECT_NEAR (d[0], 1.0, 1e-12);
  EXPECT_NEAR (d[1], 5.0, 1e-12);
  cloud.mask = {1, 1, 1};
  EXPECT_THROW (view::distancesToData (queries, cloud), InvalidInputError);
}

TEST (ViewScene, FitFramesItsDrawnVerticesAndScanOutliersDoNotWidenTheBox)
{
  view::Scene scene;
  scene.fit = planeMesh (100.0, 0.0, 4);
  scene.fit.vertices.conservativeResize (3, scene.fit.vertices.cols () + 1);
  scene.fit.vertices.col (scene.fit.vertices.cols () - 1) << 1e4, 0, 0;  // in no face: not drawn
  view::Bounds bounds = view::viewBounds (scene);
  EXPECT_NEAR (bounds.min.x (), -50.0, 1e-12);
  EXPECT_NEAR (bounds.max.x (), 50.0, 1e-12);
  EXPECT_NEAR (bounds.radius (), 50.0 * std::sqrt (2.0), 1e-12);

  view::Scene scan_only;
  scan_only.scan = planeMesh (100.0, 0.0, 40);
  scan_only.scan.faces.clear ();
  scan_only.scan.vertices.conservativeResize (3, scan_only.scan.vertices.cols () + 3);
  for (int k = 1; k <= 3; ++k)
    scan_only.scan.vertices.col (scan_only.scan.vertices.cols () - k) << 5000.0 * k, -3000.0, 900.0;
  bounds = view::viewBounds (scan_only);
  EXPECT_NEAR (bounds.max.x (), 52.0, 1.0);  // the percentile box grown by 2 %
  EXPECT_NEAR (bounds.min.y (), -52.0, 1.0);
  EXPECT_LT (bounds.max.z (), 1.0);
  EXPECT_TRUE (view::viewBounds (view::Scene ()).empty ());
}

TEST (ViewScene, CameraLooksFromTheChosenSideAtTheDistanceThatFitsTheSphere)
{
  view::Bounds bounds;
  bounds.add (Eigen::Vector3d (-30, -40, 0));
  bounds.add (Eigen::Vector3d (30, 40, 0));  // radius 50
  const double fit = 50.0 / std::sin (15.0 * M_PI / 180.0);
  view::CameraPose pose = view::cameraPose (bounds, view::CameraView::Front, 1.0);
  EXPECT_TRUE (pose.position.isApprox (Eigen::Vector3d (0, 0, fit)));
  EXPECT_TRUE (pose.focal_point.isZero ());
  EXPECT_TRUE (pose.view_up.isApprox (Eigen::Vector3d::UnitY ()));
  EXPECT_TRUE (view::cameraPose (bounds, view::CameraView::Left, 1.0).position.isApprox (Eigen::Vector3d (fit, 0, 0)));
  EXPECT_TRUE (view::cameraPose (bounds, view::CameraView::Right, 1.0).position.isApprox (Eigen::Vector3d (-fit, 0, 0)));
  // Wider than tall: the vertical angle limits, as for a square. Taller: the narrower horizontal one does.
  EXPECT_NEAR (view::cameraPose (bounds, view::CameraView::Front, 2.0).position.z (), fit, 1e-9);
  const double horizontal = std::atan (0.5 * std::tan (15.0 * M_PI / 180.0));
  EXPECT_NEAR (view::cameraPose (bounds, view::CameraView::Front, 0.5).position.z (), 50.0 / std::sin (horizontal), 1e-9);
  EXPECT_EQ (view::parseCameraView ("left"), view::CameraView::Left);
  EXPECT_THROW (view::parseCameraView ("top"), InvalidInputError);
}

TEST (ViewScene, LandmarksPairByNameElseThroughTheMappingTable)
{
  LandmarkSet data, fit;
  data.add ("Nose tip", Eigen::Vector3d (0, 0, 1));
  data.add ("Chin middle", Eigen::Vector3d (0, -5, 0));
  data.add ("Left ear lobe", Eigen::Vector3d (9, 0, 0));
  fit.add ("chin_middle", Eigen::Vector3d (0, -5, 0));
  fit.add ("nose_tip", Eigen::Vector3d (0, 0, 1));
  EXPECT_TRUE (view::landmarkPairs (data, fit).empty ());
  LandmarkMapping mapping ("bosphorus");
  mapping.add ("Nose tip", "nose_tip");
  mapping.add ("Chin middle", "chin_middle");
  const auto pairs = view::landmarkPairs (data, fit, &mapping);
  ASSERT_EQ (pairs.size (), 2u);
  EXPECT_EQ (pairs[0], std::make_pair (std::size_t (0), std::size_t (1)));
  EXPECT_EQ (pairs[1], std::make_pair (std::size_t (1), std::size_t (0)));
  // Shared names win: the table is not consulted.
  LandmarkSet same;
  same.add ("Left ear lobe", Eigen::Vector3d (9, 0, 0));
  EXPECT_EQ (view::landmarkPairs (data, same, &mapping).size (), 1u);
}

TEST (ViewScene, LoadSceneColoursByTheGroundTruthWhenGivenElseTheScan)
{
  test::ScratchDir dir;
  saveMesh (dir.file ("scan.ply"), planeMesh (100.0, 0.0, 10));
  saveMesh (dir.file ("gt.obj"), planeMesh (100.0, 2.0, 10));
  saveMesh (dir.file ("fit.obj"), planeMesh (80.0, 0.5, 8));
  view::SceneFiles files;
  files.scan = dir.file ("scan.ply");
  files.fit = dir.file ("fit.obj");
  view::Scene scene = view::loadScene (files);
  ASSERT_EQ (scene.fit_scalars.size (), scene.fit.numVertices ());
  EXPECT_NEAR (scene.fit_scalars.minCoeff (), 0.5, 1e-9);
  EXPECT_NEAR (scene.fit_scalars.maxCoeff (), 0.5, 1e-9);
  EXPECT_EQ (scene.scalar_name, "distance to the scan");
  files.ground_truth = dir.file ("gt.obj");
  scene = view::loadScene (files);
  EXPECT_NEAR (scene.fit_scalars.maxCoeff (), 1.5, 1e-9);
  EXPECT_EQ (scene.scalar_name, "distance to the ground truth");
  EXPECT_EQ (scene.scan.numVertices (), 121);  // the scan is still what is drawn
  // Without a scan the ground truth is drawn in its place.
  files.scan.clear ();
  scene = view::loadScene (files);
  EXPECT_TRUE (scene.scan.vertices.isApprox (planeMesh (100.0, 2.0, 10).vertices));
  // A scan without a fit: nothing to colour.
  view::SceneFiles scan_only;
  scan_only.scan = dir.file ("scan.ply");
  EXPECT_EQ (view::loadScene (scan_only).fit_scalars.size (), 0);
}

TEST (ViewScene, RegionSummaryAndHistogramCountOnlyVerticesWithData)
{
  const double nan = std::numeric_limits<double>::quiet_NaN ();
  Eigen::VectorXd distances (5);
  distances << 0.5, 1.0, 2.0, 12.0, nan;
  const std::vector<int> all {0, 1, 2, 3, 4};
  const std::vector<std::string> lines = view::regionSummary (distances, all, {1, 2}, 10.0);
  ASSERT_EQ (lines.size (), 2u);
  EXPECT_EQ (lines[0], "face (4 vertices): median 1.50 mm, 95th percentile 10.50 mm, 25.0 % beyond 10 mm");
  EXPECT_EQ (lines[1], "detail region (2 vertices): median 1.50 mm, 95th percentile 1.95 mm, 0.0 % beyond 10 mm");
  EXPECT_EQ (view::regionSummary (distances, all, {}, 1.5).size (), 1u);
  EXPECT_EQ (view::regionSummary (distances, all, {}, 1.5)[0].substr (0, 16), "face (4 vertices");
  // Five bins over [0, 5): 0.5, 1.0 and 2.0 in their bins, 12 in the last (beyond), NaN nowhere.
  const std::vector<double> shares = view::distanceHistogram (distances, all, 0.0, 5.0, 5);
  EXPECT_EQ (shares, (std::vector<double> {0.25, 0.25, 0.25, 0.0, 0.25}));
  EXPECT_EQ (view::distanceHistogram (distances, {4}, 0.0, 5.0, 3), (std::vector<double> {0.0, 0.0, 0.0}));
}

TEST (ViewScene, FilledVerticesOfAMaskedFitAreLeftOutOfTheColoursAndTheCaption)
{
  test::ScratchDir dir;
  saveMesh (dir.file ("scan.ply"), planeMesh (100.0, 0.0, 10));
  Mesh fit = planeMesh (80.0, 0.5, 8);  // 81 vertices
  fit.mask.assign (static_cast<std::size_t> (fit.numVertices ()), 0);
  for (int v = 0; v < 9; ++v)
    fit.mask[static_cast<std::size_t> (v)] = 1;  // the first row: filled
  fit.vertices.row (2).head (9).setConstant (7.0);  // far from the scan: would be 7 mm
  saveMesh (dir.file ("fit.ply"), fit);
  view::SceneFiles files;
  files.scan = dir.file ("scan.ply");
  files.fit = dir.file ("fit.ply");
  const view::Scene scene = view::loadScene (files);
  ASSERT_EQ (scene.fit_scalars.size (), 81);
  for (int v = 0; v < 81; ++v)
    EXPECT_EQ (std::isnan (scene.fit_scalars[v]), v < 9) << v;
  EXPECT_EQ (scene.histogram_vertices.size (), 72u);
  std::string caption;
  for (const std::string& line : scene.caption)
    caption += line + "\n";
  EXPECT_NE (caption.find ("face (72 vertices): median 0.50 mm, 95th percentile 0.50 mm, 0.0 % beyond 10 mm"),
             std::string::npos) << caption;
  EXPECT_NE (caption.find ("filled vertices grey"), std::string::npos) << caption;
}

TEST (ViewScene, LoadSceneNamesTheFileAndTheProblem)
{
  test::ScratchDir dir;
  saveMesh (dir.file ("fit.obj"), planeMesh (80.0));
  view::SceneFiles files;
  files.fit = dir.file ("missing.obj");
  MLW_EXPECT_FILE_ERROR (view::loadScene (files), "missing.obj", FileError::Location::None);
  files.fit = dir.write ("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  MLW_EXPECT_FILE_ERROR (view::loadScene (files), "bad.obj:3", FileError::Location::Line);
  files.fit = dir.write ("empty.off", "OFF\n0 0 0\n");
  MLW_EXPECT_FILE_ERROR (view::loadScene (files), "no vertices", FileError::Location::None);
  files.fit = dir.file ("fit.obj");
  files.landmarks = dir.write ("lm.lm3", "# x\n\n1 landmarks:\nNose tip\n1 2 nan\n");
  EXPECT_THROW (view::loadScene (files), FileError);
  view::SceneFiles truth_alone;
  truth_alone.ground_truth = dir.file ("fit.obj");
  EXPECT_THROW (view::loadScene (truth_alone), InvalidInputError);
  EXPECT_THROW (view::loadScene (view::SceneFiles ()), InvalidInputError);
}

TEST (ViewKeys, KeysToggleLayersCycleModesAndMoveTheRange)
{
  view::ViewState state;
  EXPECT_EQ (view::applyViewKey (state, "s"), view::ViewAction::Redraw);
  EXPECT_FALSE (state.show_scan);
  EXPECT_EQ (view::applyViewKey (state, "f"), view::ViewAction::Redraw);
  EXPECT_FALSE (state.show_fit);
  view::applyViewKey (state, "f");
  EXPECT_TRUE (state.show_fit);
  view::applyViewKey (state, "h");
  EXPECT_TRUE (state.show_help);
  view::applyViewKey (state, "m");
  EXPECT_EQ (state.shading, view::Shading::Flat);
  view::applyViewKey (state, "m");
  EXPECT_EQ (state.shading, view::Shading::Wireframe);
  view::applyViewKey (state, "m");
  EXPECT_EQ (state.shading, view::Shading::Smooth);
  EXPECT_EQ (view::applyViewKey (state, "c"), view::ViewAction::ResetCamera);
  EXPECT_EQ (state.camera, view::CameraView::Left);
  EXPECT_EQ (view::applyViewKey (state, "r"), view::ViewAction::ResetCamera);
  EXPECT_EQ (state.camera, view::CameraView::Left);
  state.range_min = 1.0;
  state.range_max = 5.0;
  view::applyViewKey (state, "plus");
  EXPECT_DOUBLE_EQ (state.range_max, 6.0);  // the span grows by 1.25, the minimum stays
  EXPECT_DOUBLE_EQ (state.range_min, 1.0);
  view::applyViewKey (state, "minus");
  view::applyViewKey (state, "KP_Subtract");
  EXPECT_DOUBLE_EQ (state.range_max, 1.0 + 4.0 / 1.25);
  for (int k = 0; k < 100; ++k)
    view::applyViewKey (state, "minus");
  EXPECT_NO_THROW (state.validate ()) << "narrowing stops short of an empty range";
  EXPECT_NE (state.status.find ("colour range"), std::string::npos);
  EXPECT_EQ (view::applyViewKey (state, "p"), view::ViewAction::Screenshot);
  EXPECT_EQ (view::applyViewKey (state, "Escape"), view::ViewAction::Quit);
  EXPECT_EQ (view::applyViewKey (state, "space"), view::ViewAction::None);
}

TEST (ViewKeys, HelpListsEveryKeyAndKeyListsSplitOnCommas)
{
  const std::string help = view::helpText ({{"space", "play or pause"}});
  for (const auto& binding : view::viewKeyBindings ())
    EXPECT_NE (help.find (binding.keys), std::string::npos) << binding.keys;
  EXPECT_NE (help.find ("play or pause"), std::string::npos);
  EXPECT_EQ (view::splitKeys ("h, Right,,p"), (std::vector<std::string> {"h", "Right", "p"}));
  EXPECT_TRUE (view::splitKeys ("").empty ());
  view::ViewState state;
  state.width = 8;
  EXPECT_THROW (state.validate (), InvalidInputError);
  state.width = 100;
  state.range_min = 3.0;
  state.range_max = 3.0;
  EXPECT_THROW (state.validate (), InvalidInputError);
}

TEST (ViewPng, EncodedImagesDecodeToTheSamePixelsAndBadFilesAreFileErrors)
{
  if (!view::rendererBuilt ())
    GTEST_SKIP () << "this build has no VTK renderer";
  RgbImage image;
  image.width = 7;
  image.height = 3;
  for (int k = 0; k < 7 * 3 * 3; ++k)
    image.rgb.push_back (static_cast<std::uint8_t> (k * 37 % 256));
  const std::string bytes = view::encodePng (image);
  ASSERT_GT (bytes.size (), 8u);
  EXPECT_EQ (bytes.substr (1, 3), "PNG");
  const RgbImage back = view::decodePng (bytes, "image.png");
  EXPECT_EQ (back.width, 7);
  EXPECT_EQ (back.height, 3);
  EXPECT_EQ (back.rgb, image.rgb);
  EXPECT_EQ (back.at (1, 0), (Rgb {image.rgb[3], image.rgb[4], image.rgb[5]}));

  test::ScratchDir dir;
  view::savePng (dir.file ("a.png"), image);
  EXPECT_EQ (view::loadPng (dir.file ("a.png")).rgb, image.rgb);
  MLW_EXPECT_FILE_ERROR (view::decodePng ("GIF89a....", "x.png"), "not a PNG", FileError::Location::None);
  MLW_EXPECT_FILE_ERROR (view::decodePng ("", "x.png"), "empty file", FileError::Location::None);
  MLW_EXPECT_FILE_ERROR (view::decodePng (bytes.substr (0, bytes.size () / 2), "half.png"), "half.png@byte",
                         FileError::Location::ByteOffset);
  // Every single flipped byte after the signature is caught before libpng sees it (by a CRC or a check).
  for (std::size_t k = 8; k < bytes.size (); ++k) {
    std::string flipped = bytes;
    flipped[k] = static_cast<char> (flipped[k] ^ 0x10);
    EXPECT_THROW (view::decodePng (flipped, "flipped.png"), FileError) << "byte " << k;
  }
  for (std::size_t size = 0; size < bytes.size (); ++size)
    EXPECT_THROW (view::decodePng (bytes.substr (0, size), "cut.png"), FileError) << size << " bytes";
  MLW_EXPECT_FILE_ERROR (view::loadPng (dir.file ("none.png")), "none.png", FileError::Location::None);
  image.rgb.pop_back ();
  EXPECT_THROW (view::encodePng (image), InvalidInputError);
}

TEST (ViewCamera, TurntableAzimuthsGoFromTheRightToTheLeftAndTurnTheCameraAboutTheVertical)
{
  EXPECT_EQ (view::turntableAzimuths (1), (std::vector<double> {0.0}));
  EXPECT_EQ (view::turntableAzimuths (3), (std::vector<double> {-90.0, 0.0, 90.0}));
  EXPECT_EQ (view::turntableAzimuths (5).size (), 5u);
  EXPECT_DOUBLE_EQ (view::turntableAzimuths (5)[1], -45.0);
  EXPECT_THROW (view::turntableAzimuths (0), InvalidInputError);
  EXPECT_THROW (view::turntableAzimuths (view::kMaxTurntableViews + 1), InvalidInputError);
  view::Bounds bounds;
  bounds.add (Eigen::Vector3d (-10, -20, -5));
  bounds.add (Eigen::Vector3d (10, 20, 5));
  // +90 degrees from the front is the view from the face's left, -90 from its right; the distance stays.
  const view::CameraPose left = view::cameraPose (bounds, view::CameraView::Left, 1.0);
  const view::CameraPose turned = view::cameraPose (bounds, view::CameraView::Front, 1.0, 30.0, 90.0);
  EXPECT_TRUE (turned.position.isApprox (left.position, 1e-12));
  EXPECT_TRUE (view::cameraPose (bounds, view::CameraView::Front, 1.0, 30.0, -90.0)
                 .position.isApprox (view::cameraPose (bounds, view::CameraView::Right, 1.0).position, 1e-12));
  EXPECT_TRUE (turned.focal_point.isApprox (bounds.centre ()));
}

TEST (ViewScene, AnObjFitOnTheModelsGridGetsTheTemplatesMaskSoItsFiguresAreMlwFits)
{
  const MultilinearWaveletModel model = loadModel (MLW_SOURCE_DIR "/models/default.mlw.gz");
  const FaceTemplate& face = model.getFaceTemplate ();
  test::ScratchDir dir;
  const Mesh mean = outputMesh (face, face.neutral (), HoleMode::Fill);
  Mesh obj = mean;
  obj.mask.clear ();
  saveMesh (dir.file ("fit.obj"), obj);
  saveMesh (dir.file ("scan.ply"), face.neutralMesh ());
  view::SceneFiles files;
  files.scan = dir.file ("scan.ply");
  files.fit = dir.file ("fit.obj");
  const view::Scene scene = view::loadScene (files, &model);
  EXPECT_EQ (scene.fit.mask, face.mask ());
  EXPECT_EQ (static_cast<Eigen::Index> (scene.histogram_vertices.size ()), face.numUnmasked ());
  EXPECT_NE (scene.caption.at (3).find ("face (" + std::to_string (face.numUnmasked ()) + " vertices): median 0.00 mm"),
             std::string::npos) << scene.caption.at (3);
  EXPECT_NE (scene.caption.at (4).find ("detail region ("), std::string::npos) << scene.caption.at (4);
  // Without the model nothing says which vertices were filled: all of them count.
  EXPECT_GT (view::loadScene (files).histogram_vertices.size (), scene.histogram_vertices.size ());
}
