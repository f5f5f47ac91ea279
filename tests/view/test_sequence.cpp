// Sequence mode without a display: frames.csv, frame files in numeric order, stepping and playback.
#include "sequence.h"
#include "view_test_support.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/mesh_io.h>

#include <test_support.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace pcl::mlwave;
using namespace view_test;

TEST (FramesCsv, ReadsFrameStatusAndResidualAndIgnoresOtherColumns)
{
  const auto records = view::parseFramesCsv ("frame,file,status,rms_mm,note\r\n"
                                             "0,000.obj,ok,0.81,\"first, with a comma\"\r\n"
                                             "\n"
                                             "1,001.obj,failed,,\"\"\"quoted\"\"\"\n"
                                             "2,002.obj,ok,,\n"
                                             "10,010.obj,ok,1.5e-1,x\n",
                                             "frames.csv");
  ASSERT_EQ (records.size (), 4u);
  EXPECT_TRUE (records.at (0).ok ());
  EXPECT_DOUBLE_EQ (records.at (0).rms_mm, 0.81);
  EXPECT_FALSE (records.at (1).ok ());
  EXPECT_EQ (records.at (1).status, "failed");
  EXPECT_TRUE (std::isnan (records.at (2).rms_mm));
  EXPECT_DOUBLE_EQ (records.at (10).rms_mm, 0.15);
  // Columns in any order, without status: every frame is ok.
  const auto minimal = view::parseFramesCsv ("rms_mm,frame\n0.5,3\n", "f.csv");
  ASSERT_EQ (minimal.size (), 1u);
  EXPECT_TRUE (minimal.at (3).ok ());
  EXPECT_DOUBLE_EQ (minimal.at (3).rms_mm, 0.5);
  // A skipped frame's residual is not read.
  EXPECT_NO_THROW (view::parseFramesCsv ("frame,status,rms_mm\n4,lost,garbage\n", "f.csv"));
}

TEST (FramesCsv, MalformedFilesAreFileErrorsWithTheLine)
{
  using Kind = FileError::Location;
  MLW_EXPECT_FILE_ERROR (view::parseFramesCsv ("", "f.csv"), "empty file", Kind::None);
  MLW_EXPECT_FILE_ERROR (view::parseFramesCsv ("index,rms_mm\n0,1\n", "f.csv"), "f.csv:1: the header has no 'frame'",
                         Kind::Line);
  MLW_EXPECT_FILE_ERROR (view::parseFramesCsv ("frame,rms_mm\n0,1\n1\n", "f.csv"), "f.csv:3: 1 fields", Kind::Line);
  MLW_EXPECT_FILE_ERROR (view::parseFramesCsv ("frame,rms_mm\n-1,1\n", "f.csv"), "f.csv:2: frame '-1'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (view::parseFramesCsv ("frame,rms_mm\n99999999999,1\n", "f.csv"), "f.csv:2", Kind::Line);
  MLW_EXPECT_FILE_ERROR (view::parseFramesCsv ("frame,rms_mm\n0,1\n\n0,2\n", "f.csv"), "f.csv:4: frame 0 appears twice",
                         Kind::Line);
  MLW_EXPECT_FILE_ERROR (view::parseFramesCsv ("frame,rms_mm\n0,abc\n", "f.csv"), "f.csv:2: rms_mm 'abc'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (view::parseFramesCsv ("frame,rms_mm\n0,inf\n", "f.csv"), "f.csv:2", Kind::Line);
  MLW_EXPECT_FILE_ERROR (view::parseFramesCsv ("frame,rms_mm\n0,-2\n", "f.csv"), "f.csv:2", Kind::Line);
  MLW_EXPECT_FILE_ERROR (view::parseFramesCsv ("frame,note\n0,\"open\n", "f.csv"), "f.csv:2: unterminated", Kind::Line);
  MLW_EXPECT_FILE_ERROR (view::parseFramesCsv (std::string ("frame\n0\0\n", 9), "f.csv"), "binary", Kind::None);
}

TEST (SequenceFiles, FramesAreSortedNumericallyNotLexically)
{
  test::ScratchDir dir;
  const Mesh plane = planeMesh (10.0, 0.0, 2);
  for (const char* name : {"2.obj", "10.obj", "1.ply", "003.obj.gz", "0.OBJ"})
    saveMesh (dir.file (name), plane);
  dir.write ("10.landmarks.txt", "nose_tip 0 0 1\n");
  dir.write ("notes.txt", "not a frame\n");
  dir.write ("frames.csv", "frame\n");
  dir.write ("x1.obj", "v 0 0 0\n");
  const auto frames = view::listFrameFiles (dir.path ().string ());
  ASSERT_EQ (frames.size (), 5u);
  const int expected[] = {0, 1, 2, 3, 10};
  for (std::size_t k = 0; k < frames.size (); ++k)
    EXPECT_EQ (frames[k].frame, expected[k]);
  EXPECT_EQ (std::filesystem::path (frames[1].mesh).filename (), "1.ply");
  EXPECT_EQ (std::filesystem::path (frames[4].landmarks).filename (), "10.landmarks.txt");
  EXPECT_TRUE (frames[0].landmarks.empty ());
}

TEST (SequenceFiles, BadFoldersAreFileErrorsNamingThem)
{
  test::ScratchDir dir;
  MLW_EXPECT_FILE_ERROR (view::listFrameFiles (dir.file ("none")), "not a folder", FileError::Location::None);
  MLW_EXPECT_FILE_ERROR (view::listFrameFiles (dir.path ().string ()), "no frame meshes", FileError::Location::None);
  const Mesh plane = planeMesh (10.0, 0.0, 2);
  saveMesh (dir.file ("5.obj"), plane);
  saveMesh (dir.file ("005.ply"), plane);
  MLW_EXPECT_FILE_ERROR (view::listFrameFiles (dir.path ().string ()), "two meshes for frame 5",
                         FileError::Location::None);
}

TEST (SequenceSource, PlaysTheFramesTheTrackerKeptWithTheirResiduals)
{
  test::ScratchDir dir;
  for (int frame = 0; frame < 4; ++frame)
    saveMesh (dir.file ("00" + std::to_string (frame) + ".obj"), planeMesh (10.0 + frame, 0.0, 2));
  dir.write ("frames.csv", "frame,file,status,rms_mm\n0,000.obj,ok,0.25\n1,001.obj,no_landmarks,\n"
                           "2,002.obj,ok,0.5\n3,003.obj,ok,\n");
  view::SequenceSource sequence (dir.path ().string ());
  EXPECT_EQ (sequence.frames (), (std::vector<int> {0, 2, 3}));
  EXPECT_EQ (sequence.currentFrame (), 0);
  const auto caption = [&sequence] {
    std::string text;
    for (const std::string& line : sequence.scene ().caption)
      text += line + "\n";
    return text;
  };
  EXPECT_NE (caption ().find ("frame 0 "), std::string::npos) << caption ();
  EXPECT_NE (caption ().find ("1 skipped"), std::string::npos) << caption ();
  EXPECT_NE (caption ().find ("residual 0.250 mm rms"), std::string::npos) << caption ();
  EXPECT_NEAR (sequence.scene ().fit.vertices.row (0).maxCoeff (), 5.0, 1e-12);

  EXPECT_TRUE (sequence.handleKey ("Right"));
  EXPECT_EQ (sequence.currentFrame (), 2);
  EXPECT_NEAR (sequence.scene ().fit.vertices.row (0).maxCoeff (), 6.0, 1e-12);
  EXPECT_NE (caption ().find ("residual 0.500 mm rms"), std::string::npos) << caption ();
  sequence.handleKey ("Right");
  EXPECT_NE (caption ().find ("residual n/a"), std::string::npos) << caption ();
  sequence.handleKey ("Right");
  EXPECT_EQ (sequence.currentFrame (), 0) << "stepping wraps around";
  sequence.handleKey ("Left");
  EXPECT_EQ (sequence.currentFrame (), 3);
  sequence.handleKey ("Home");
  EXPECT_EQ (sequence.currentFrame (), 0);
  sequence.handleKey ("End");
  EXPECT_EQ (sequence.currentFrame (), 3);
  EXPECT_FALSE (sequence.handleKey ("x"));

  EXPECT_FALSE (sequence.advance ()) << "paused";
  sequence.handleKey ("space");
  EXPECT_TRUE (sequence.playing ());
  EXPECT_TRUE (sequence.advance ());
  EXPECT_EQ (sequence.currentFrame (), 0);
  sequence.pause ();
  EXPECT_FALSE (sequence.playing ());

  sequence.selectFrame (2);
  EXPECT_EQ (sequence.currentFrame (), 2);
  try {
    sequence.selectFrame (1);
    ADD_FAILURE () << "frame 1 was skipped";
  }
  catch (const InvalidInputError& error) {
    EXPECT_NE (std::string (error.what ()).find ("skipped by the tracker (status 'no_landmarks')"), std::string::npos)
        << error.what ();
  }
  EXPECT_THROW (sequence.selectFrame (7), InvalidInputError);
}

TEST (SequenceSource, ASequenceWithEveryFrameSkippedIsAFileError)
{
  test::ScratchDir dir;
  saveMesh (dir.file ("0.obj"), planeMesh (10.0, 0.0, 2));
  dir.write ("frames.csv", "frame,status\n0,failed\n");
  MLW_EXPECT_FILE_ERROR (view::SequenceSource (dir.path ().string ()), "every frame", FileError::Location::None);
  dir.write ("frames.csv", "frame,status\n0,ok\n0,ok\n");
  MLW_EXPECT_FILE_ERROR (view::SequenceSource (dir.path ().string ()), "frames.csv:3", FileError::Location::Line);
}

TEST (SequenceSource, JitterIsTheMeanSecondDifferenceOfTheFrames)
{
  const Eigen::Matrix3Xd still = planeMesh (10.0, 0.0, 2).vertices;
  Eigen::Matrix3Xd up = still;
  up.row (2).array () += 1.0;
  // 0, 1, 0, 0: the second differences of the middle frames are -2 and 1 (mm, every vertex alike).
  const std::vector<double> jitter = view::frameJitter ({still, up, still, still});
  ASSERT_EQ (jitter.size (), 4u);
  EXPECT_TRUE (std::isnan (jitter[0]));
  EXPECT_NEAR (jitter[1], 2.0, 1e-12);
  EXPECT_NEAR (jitter[2], 1.0, 1e-12);
  EXPECT_TRUE (std::isnan (jitter[3]));
  // A frame of another vertex count has no jitter, nor do its neighbours' that need it.
  const std::vector<double> mixed = view::frameJitter ({still, up, planeMesh (10.0, 0.0, 3).vertices, still});
  EXPECT_TRUE (std::isnan (mixed[1]));
  EXPECT_TRUE (std::isnan (mixed[2]));
}

TEST (SequenceSource, ThePlotHoldsTheResidualAndTheJitterOfEveryPlayedFrame)
{
  test::ScratchDir dir;
  for (int k = 0; k < 4; ++k)
    saveMesh (dir.file (std::to_string (k) + ".obj"), planeMesh (80.0, k == 1 ? 1.0 : 0.0, 4));
  dir.write ("frames.csv", "frame,status,rms_mm\n0,ok,0.5\n1,ok,0.25\n2,lost,\n3,ok,0.125\n");
  view::SequenceSource sequence (dir.path ().string ());
  const view::ScenePlot& plot = sequence.scene ().plot;
  ASSERT_EQ (plot.series.size (), 2u);
  EXPECT_EQ (plot.series[0].values, (std::vector<double> {0.5, 0.25, 0.125})) << "frame 2 was skipped";
  ASSERT_EQ (plot.series[1].values.size (), 3u);
  EXPECT_NEAR (plot.series[1].values[1], 2.0, 1e-12) << "frames 0, 1, 3 at z = 0, 1, 0";
  EXPECT_EQ (plot.marker, 0);
  sequence.handleKey ("End");
  EXPECT_EQ (sequence.scene ().plot.marker, 2);
}

TEST (SequenceSource, WithGroundTruthEveryFrameIsColouredByItsDistanceToItsOwn)
{
  test::ScratchDir dir;
  std::filesystem::create_directories (dir.path () / "fit");
  std::filesystem::create_directories (dir.path () / "truth");
  for (int k = 0; k < 3; ++k) {
    saveMesh (dir.file ("fit/00" + std::to_string (k) + ".obj"), planeMesh (80.0, 0.0, 4));
    if (k != 2)  // the last frame has no ground truth
      saveMesh (dir.file ("truth/00" + std::to_string (k) + ".obj"), planeMesh (100.0, 0.5 * (k + 1), 4));
  }
  view::SequenceSource sequence (dir.file ("fit"));
  EXPECT_EQ (sequence.scene ().fit_scalars.size (), 0) << "plain without ground truth";
  sequence.setGroundTruth (dir.file ("truth"));
  ASSERT_EQ (sequence.scene ().fit_scalars.size (), 25);
  EXPECT_NEAR (sequence.scene ().fit_scalars.maxCoeff (), 0.5, 1e-9);
  EXPECT_EQ (sequence.scene ().scalar_name, "distance to the ground truth");
  sequence.handleKey ("Right");
  EXPECT_NEAR (sequence.scene ().fit_scalars.minCoeff (), 1.0, 1e-9) << "frame 1 against its own ground truth";
  std::string caption;
  for (const std::string& line : sequence.scene ().caption)
    caption += line + "\n";
  EXPECT_NE (caption.find ("face (25 vertices): median 1.00 mm"), std::string::npos) << caption;
  sequence.handleKey ("Right");
  EXPECT_EQ (sequence.scene ().fit_scalars.size (), 0) << "frame 2 has none";
  MLW_EXPECT_FILE_ERROR (sequence.setGroundTruth (dir.file ("missing")), "missing", FileError::Location::None);
}
