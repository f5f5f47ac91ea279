// The mlw_view executable end to end: screenshots read back from PNG, the window driven by scripted keys, and
// its exit codes. Needs an X display (ctest provides a private Xvfb one); the no-display case is tested here too.
#include "render.h"
#include "view_test_support.h"

#include <pcl/mlwave/io/mesh_io.h>

#include <test_support.h>

#include <gtest/gtest.h>

#include <filesystem>

using namespace pcl::mlwave;
using namespace view_test;

namespace {

const std::string kViewer = MLW_VIEW_EXECUTABLE;
const std::string kSample = MLW_SOURCE_DIR "/data/sample/bs000_E_HAPPY_0";

/** mlw_view with \a arguments, stderr kept in \a dir; its exit status. */
int
runViewer (const test::ScratchDir& dir, const std::string& arguments, const std::string& environment = "")
{
  return runCommand ("cd '" + dir.path ().string () + "' && " + environment + " '" + kViewer + "' " + arguments +
                     " > stdout.txt 2> stderr.txt");
}

std::string
errors (const test::ScratchDir& dir)
{
  return test::readAll (dir.file ("stderr.txt"));
}

/** Lit pixels in the left and right halves of the image. */
std::pair<std::size_t, std::size_t>
halves (const RgbImage& image)
{
  std::size_t left = 0, right = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (!isBackground (image.at (x, y)))
        (2 * x < image.width ? left : right) += 1;
  return {left, right};
}

} // namespace

TEST (RenderApp, FrontScreenshotOfTheSampleShowsTheFaceFrontally)
{
  MLW_REQUIRE_DISPLAY ();
  test::ScratchDir dir;
  const std::string common = "--scan " + kSample + ".bnt.gz --fit " + kSample + "_gt.obj.gz --landmarks " + kSample +
                             ".lm3 --hide scan bar caption --size 240 200 --screenshot ";
  for (const char* camera : {"front", "left", "right"})
    ASSERT_EQ (runViewer (dir, common + camera + ".png --camera " + camera), 0) << errors (dir);
  EXPECT_TRUE (errors (dir).empty ()) << errors (dir);
  const RgbImage front = view::loadPng (dir.file ("front.png"));
  ASSERT_EQ (front.width, 240);
  ASSERT_EQ (front.height, 200);
  // From the front the silhouette of the face is nearly symmetric, and the 22 landmarks (eyes, nose, mouth,
  // chin: all on the front of the face) sit in the middle.
  const auto [front_left, front_right] = halves (front);
  EXPECT_NEAR (double (front_left) / (front_left + front_right), 0.5, 0.06);
  EXPECT_GT (coverage (front), 0.12);
  const auto landmarkColumn = [] (const RgbImage& image) {
    double sum = 0.0;
    std::size_t count = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        if (image.at (x, y) == view::palette::kDataLandmark) {
          sum += x;
          ++count;
        }
    return count ? sum / count / image.width : -1.0;
  };
  EXPECT_NEAR (landmarkColumn (front), 0.5, 0.08);
  // From the face's left (+x) the face looks towards the image's left, from its right towards the right.
  const double left = landmarkColumn (view::loadPng (dir.file ("left.png")));
  const double right = landmarkColumn (view::loadPng (dir.file ("right.png")));
  EXPECT_GT (left, 0.0) << "landmarks visible in profile";
  EXPECT_LT (left, 0.4);
  EXPECT_GT (right, 0.6);
  // Most of the ground truth lies on the scan: the low (blue) end of the map dominates the front view.
  const std::size_t blue = countPixels (front, [] (const Rgb& p) { return p[2] > p[0] + 80 && p[2] > p[1]; });
  EXPECT_GT (blue, (front_left + front_right) / 2);
}

TEST (RenderApp, ScreenshotIsWrittenAtomicallyAndReadsBack)
{
  MLW_REQUIRE_DISPLAY ();
  test::ScratchDir dir;
  saveMesh (dir.file ("plane.obj"), planeMesh (80.0));
  ASSERT_EQ (runViewer (dir, "--fit plane.obj --size 64 48 --screenshot out/../shot.png"), 2)
      << "a missing folder is a file error";
  EXPECT_NE (errors (dir).find ("shot.png"), std::string::npos) << errors (dir);
  ASSERT_EQ (runViewer (dir, "--fit plane.obj --size 64 48 --screenshot shot.png"), 0) << errors (dir);
  const RgbImage image = view::loadPng (dir.file ("shot.png"));
  EXPECT_EQ (image.width, 64);
  EXPECT_EQ (image.height, 48);
  EXPECT_GT (coverage (image), 0.1);
  // Only the PNG and the two logs: no temporary file left behind.
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator (dir.path ()))
    files += entry.path ().filename () == "plane.obj" ? 0 : 1;
  EXPECT_EQ (files, 3u);
}

/** Width and height from a baseline or progressive JPEG's SOF segment, {0, 0} when there is none. */
std::pair<int, int>
jpegSize (const std::string& bytes)
{
  for (std::size_t i = 2; i + 9 < bytes.size ();) {
    if (static_cast<unsigned char> (bytes[i]) != 0xFF)
      return {0, 0};
    const unsigned char marker = static_cast<unsigned char> (bytes[i + 1]);
    const auto byte = [&] (std::size_t k) { return static_cast<int> (static_cast<unsigned char> (bytes[k])); };
    if (marker == 0xC0 || marker == 0xC2)
      return {byte (i + 7) * 256 + byte (i + 8), byte (i + 5) * 256 + byte (i + 6)};
    i += 2 + static_cast<std::size_t> (byte (i + 2) * 256 + byte (i + 3));
  }
  return {0, 0};
}

TEST (RenderApp, ScreenshotFormatFollowsTheExtension)
{
  MLW_REQUIRE_DISPLAY ();
  test::ScratchDir dir;
  saveMesh (dir.file ("plane.obj"), planeMesh (80.0));
  // .jpg and .JPEG are JPEG files (SOI marker, the image's size in the frame header, EOI at the end).
  for (const std::string name : {"shot.jpg", "shot.JPEG"}) {
    ASSERT_EQ (runViewer (dir, "--fit plane.obj --size 64 48 --screenshot " + name), 0) << errors (dir);
    const std::string bytes = test::readAll (dir.file (name));
    ASSERT_GT (bytes.size (), 4u);
    EXPECT_EQ (bytes.substr (0, 3), std::string ("\xFF\xD8\xFF")) << name;
    EXPECT_EQ (bytes.substr (bytes.size () - 2), std::string ("\xFF\xD9")) << name;
    EXPECT_EQ (jpegSize (bytes), std::make_pair (64, 48)) << name;
  }
  // Another extension is refused before anything is drawn, and nothing is written.
  EXPECT_EQ (runViewer (dir, "--fit plane.obj --size 64 48 --screenshot shot.bmp"), 3);
  EXPECT_NE (errors (dir).find ("shot.bmp: unknown image format '.bmp'; write .png or .jpg"), std::string::npos)
      << errors (dir);
  EXPECT_FALSE (std::filesystem::exists (dir.file ("shot.bmp")));
}

TEST (RenderApp, WindowRunsScriptedKeysAndSavesScreenshots)
{
  MLW_REQUIRE_DISPLAY ();
  test::ScratchDir dir;
  saveMesh (dir.file ("plane.obj"), planeMesh (80.0));
  // p saves mlw_view_001.png, h shows the help, p saves mlw_view_002.png, q closes the window.
  ASSERT_EQ (runViewer (dir, "--fit plane.obj --size 320 240 --keys p,h,p,q"), 0) << errors (dir);
  ASSERT_TRUE (std::filesystem::exists (dir.file ("mlw_view_001.png")));
  ASSERT_TRUE (std::filesystem::exists (dir.file ("mlw_view_002.png")));
  const RgbImage plain = view::loadPng (dir.file ("mlw_view_001.png"));
  const RgbImage help = view::loadPng (dir.file ("mlw_view_002.png"));
  ASSERT_EQ (plain.width, 320);
  ASSERT_EQ (plain.height, 240);
  ASSERT_EQ (help.width, 320);
  // The help box (black, 85 % opaque) darkens the middle of the window.
  const auto dark = [] (const Rgb& p) { return p[0] < 15 && p[1] < 15 && p[2] < 15; };
  EXPECT_EQ (countPixels (plain, dark), 0u);
  EXPECT_GT (countPixels (help, dark), 320u * 240u / 10);
  // Side by side in a window, with the scan translucent key and a camera change on the way.
  saveMesh (dir.file ("scan.obj"), planeMesh (80.0, -3.0));
  ASSERT_EQ (runViewer (dir, "--scan scan.obj --fit plane.obj --side-by-side --hide caption bar --size 320 160 --keys o,c,c,c,p,q"), 0)
      << errors (dir);
  const RgbImage split = view::loadPng (dir.file ("mlw_view_003.png"));
  std::size_t grey_left = 0, grey_right = 0;
  for (int y = 0; y < split.height; ++y)
    for (int x = 0; x < split.width; ++x) {
      const Rgb p = split.at (x, y);
      if (!isBackground (p) && p[0] == p[1] && p[1] == p[2] && p[0] > 100)
        (x < 160 ? grey_left : grey_right) += 1;
    }
  EXPECT_GT (grey_left, 160u * 160u / 4) << "the scan, front on again after three camera changes";
  EXPECT_EQ (grey_right, 0u);
}

TEST (RenderApp, SequenceScreenshotsShowTheRequestedFrameAndPlaybackRuns)
{
  MLW_REQUIRE_DISPLAY ();
  test::ScratchDir dir;
  std::filesystem::create_directories (dir.path () / "seq");
  saveMesh (dir.file ("seq/000.obj"), planeMesh (80.0));
  saveMesh (dir.file ("seq/001.obj"), sphereMesh (40.0));
  saveMesh (dir.file ("seq/002.obj"), sphereMesh (40.0));
  dir.write ("seq/frames.csv", "frame,file,status,rms_mm,iterations\n0,000.obj,ok,0.5,3\n1,001.obj,failed,,0\n"
                               "2,002.obj,ok,0.7,4\n");
  const std::string bare = " --hide caption bar --size 120 120 --screenshot ";
  ASSERT_EQ (runViewer (dir, "--sequence seq" + bare + "f0.png"), 0) << errors (dir);
  ASSERT_EQ (runViewer (dir, "--sequence seq --frame 2" + bare + "f2.png"), 0) << errors (dir);
  ASSERT_EQ (runViewer (dir, "--sequence seq --keys Right" + bare + "next.png"), 0) << errors (dir);
  EXPECT_EQ (runViewer (dir, "--sequence seq --frame 1" + bare + "f1.png"), 3) << "frame 1 was skipped";
  EXPECT_NE (errors (dir).find ("skipped"), std::string::npos) << errors (dir);
  const RgbImage f0 = view::loadPng (dir.file ("f0.png")), f2 = view::loadPng (dir.file ("f2.png"));
  EXPECT_GT (differingPixels (f0, f2), 1000u);
  // Right steps over the skipped frame 1 to frame 2.
  EXPECT_EQ (differingPixels (f2, view::loadPng (dir.file ("next.png"))), 0u);

  // Playing in a window: still running (not crashed) when timeout stops it after 2 s, about 50 frames later.
  EXPECT_EQ (runViewer (dir, "--sequence seq --size 120 120 --keys space", "timeout 2"), 124) << errors (dir);
  EXPECT_TRUE (errors (dir).empty ()) << errors (dir);

}

TEST (RenderApp, ExplorerScreenshotsFollowTheIdentityAndExpressionFlags)
{
  MLW_REQUIRE_DISPLAY ();
  test::ScratchDir dir;
  const std::string bare = " --hide caption bar --size 120 120 --screenshot ";
  const std::string model = " --model " MLW_SOURCE_DIR "/models/default.mlw.gz";
  ASSERT_EQ (runViewer (dir, model + " --identity 1 3" + bare + "identity.png"), 0) << errors (dir);
  ASSERT_EQ (runViewer (dir, model + " --expression 1 3" + bare + "expression.png"), 0) << errors (dir);
  ASSERT_EQ (runViewer (dir, model + " --keys e,e,e,e,e,e" + bare + "keys.png"), 0) << errors (dir);
  const RgbImage identity = view::loadPng (dir.file ("identity.png")), expression = view::loadPng (dir.file ("expression.png"));
  EXPECT_GT (differingPixels (identity, expression), 1000u);
  // Six presses of e (+0.5 sd each) reach what --expression 1 3 sets.
  EXPECT_EQ (differingPixels (expression, view::loadPng (dir.file ("keys.png"))), 0u);
  EXPECT_EQ (runViewer (dir, model + " --identity 4 1" + bare + "bad.png"), 3) << "the default model has rank 3";
}

TEST (RenderApp, BadInputExitsWithAClearMessage)
{
  test::ScratchDir dir;
  EXPECT_EQ (runViewer (dir, "--fit missing.obj --screenshot x.png"), 2);
  EXPECT_NE (errors (dir).find ("missing.obj"), std::string::npos) << errors (dir);
  dir.write ("broken.obj", "v 1 2 3\nf 1 2 9\n");
  EXPECT_EQ (runViewer (dir, "--fit broken.obj --screenshot x.png"), 2);
  EXPECT_NE (errors (dir).find ("broken.obj:2"), std::string::npos) << errors (dir);
  saveMesh (dir.file ("plane.obj"), planeMesh (80.0));
  EXPECT_EQ (runViewer (dir, "--fit plane.obj --range 5 1 --screenshot x.png"), 3);
  EXPECT_NE (errors (dir).find ("range"), std::string::npos) << errors (dir);
  EXPECT_EQ (runViewer (dir, "--ground-truth plane.obj --scan plane.obj --screenshot x.png"), 3);
  EXPECT_EQ (runViewer (dir, "--sequence nowhere --screenshot x.png"), 2);
  EXPECT_NE (errors (dir).find ("nowhere"), std::string::npos) << errors (dir);
  EXPECT_EQ (runViewer (dir, "--frame 3 --fit plane.obj"), 3);
  // Without a display: a window cannot open, and the message says what to do.
  EXPECT_EQ (runViewer (dir, "--fit plane.obj", "env -u DISPLAY"), 4);
  EXPECT_NE (errors (dir).find ("xvfb-run"), std::string::npos) << errors (dir);
  EXPECT_EQ (runViewer (dir, "--fit plane.obj --screenshot x.png", "env -u DISPLAY"), 4);
  EXPECT_NE (errors (dir).find ("xvfb-run"), std::string::npos) << errors (dir);
  EXPECT_FALSE (std::filesystem::exists (dir.file ("x.png")));
}
