// The sequence folder format (pcl/mlwave/io/sequence_io.h): frame names, frames.csv read and written, and the CSV
// dialect under it (pcl/mlwave/io/csv.h).
#include <pcl/mlwave/io/csv.h>
#include <pcl/mlwave/io/sequence_io.h>

#include "test_support.h"

#include <cmath>

using namespace pcl::mlwave;
using Kind = FileError::Location;

TEST (Csv, SplitsQuotedFieldsAndQuotesWhatNeedsIt)
{
  EXPECT_EQ (splitCsvRow ("a,,b", "t.csv", 1), (std::vector<std::string> {"a", "", "b"}));
  EXPECT_EQ (splitCsvRow ("", "t.csv", 1), (std::vector<std::string> {""}));
  EXPECT_EQ (splitCsvRow ("x,", "t.csv", 1), (std::vector<std::string> {"x", ""}));
  EXPECT_EQ (splitCsvRow ("\"a, b\",\"say \"\"hi\"\"\", c ", "t.csv", 1),
             (std::vector<std::string> {"a, b", "say \"hi\"", " c "}));
  MLW_EXPECT_FILE_ERROR (splitCsvRow ("a,\"open", "t.csv", 7), "t.csv:7: unterminated quoted field", Kind::Line);
  EXPECT_EQ (csvField ("plain text"), "plain text");
  EXPECT_EQ (csvField ("a,b"), "\"a,b\"");
  EXPECT_EQ (csvField ("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ (csvField ("two\nlines"), "two lines");
  for (const std::string text : {"a,b", "\"", "x \"y\", z", ""})
    EXPECT_EQ (splitCsvRow (csvField (text), "t.csv", 1), (std::vector<std::string> {text})) << text;
}

TEST (SequenceIo, FrameNumbersComeFromNamesOfMeshFilesOnly)
{
  std::string stem;
  EXPECT_EQ (frameNumber ("000.wrl", &stem), 0);
  EXPECT_EQ (stem, "000");
  EXPECT_EQ (frameNumber ("12.OBJ.gz", &stem), 12);
  EXPECT_EQ (stem, "12");
  EXPECT_EQ (frameNumber ("123456789.ply"), 123456789);
  for (const char* name : {"frames.csv", "000.landmarks.txt", "000.weights.txt.gz", ".obj", "1234567890.obj", "a1.obj",
                           "000.bnd", "000", "000.obj.bak", "-1.obj"})
    EXPECT_EQ (frameNumber (name), -1) << name;
}

TEST (SequenceIo, FramesCsvAsMlwTrackWritesIt)
{
  TrackedFrame fitted;
  fitted.frame = 0;
  fitted.file = "000.wrl";
  fitted.rms_mm = 0.612345678;
  fitted.median_mm = 0.48;
  fitted.below_1mm = 0.83;
  fitted.landmarks = 12;
  fitted.seconds = 4.23456;
  fitted.converged = true;
  fitted.coverage = 0.97;
  fitted.tracking = "reinitialised";
  TrackedFrame skipped;
  skipped.frame = 1;
  skipped.file = "frame, one.wrl";
  skipped.status = "skipped: the scan has no points\nat all";
  skipped.rms_mm = 3.0;  // a skipped frame has no fit: not written
  skipped.seconds = 0.01;
  const std::string text = formatFramesCsv ({fitted, skipped});
  EXPECT_EQ (text, "frame,file,status,rms_mm,median_mm,below_1mm,landmarks,seconds,converged,coverage,tracking\n"
                   "0,000.wrl,ok,0.612346,0.48,0.83,12,4.235,true,0.97,reinitialised\n"
                   "1,\"frame, one.wrl\",skipped: the scan has no points at all,nan,nan,nan,0,0.01,false,nan,\n");
  const FramesCsv csv = parseFramesCsv (text, "frames.csv");
  EXPECT_EQ (csv.columns, framesCsvColumns ());
  ASSERT_EQ (csv.frames.size (), 2u);
  EXPECT_TRUE (csv.frames[0].ok ());
  EXPECT_DOUBLE_EQ (csv.frames[0].rms_mm, 0.612346);
  EXPECT_EQ (csv.frames[0].landmarks, 12);
  EXPECT_TRUE (csv.frames[0].converged);
  EXPECT_DOUBLE_EQ (csv.frames[0].coverage, 0.97);
  EXPECT_EQ (csv.frames[0].tracking, "reinitialised");
  EXPECT_FALSE (csv.frames[1].ok ());
  EXPECT_EQ (csv.frames[1].file, "frame, one.wrl");
  EXPECT_TRUE (std::isnan (csv.frames[1].rms_mm));
  EXPECT_DOUBLE_EQ (csv.frames[1].seconds, 0.01);
  EXPECT_EQ (formatFramesCsv (csv.frames), text) << "the written text is canonical";

  test::ScratchDir dir;
  saveFramesCsv (dir.file ("frames.csv"), csv.frames);
  EXPECT_EQ (test::readAll (dir.file ("frames.csv")), text);
  EXPECT_EQ (loadFramesCsv (dir.file ("frames.csv")).frames.size (), 2u);
}

TEST (SequenceIo, FramesCsvColumnsAreFoundByName)
{
  const FramesCsv csv = parseFramesCsv ("RMS_mm , Frame,extra\r\n\n 0.5, 3 ,x\r\n", "f.csv");
  EXPECT_EQ (csv.columns, (std::vector<std::string> {"rms_mm", "frame", "extra"}));
  ASSERT_EQ (csv.frames.size (), 1u);
  EXPECT_EQ (csv.frames[0].frame, 3);
  EXPECT_EQ (csv.frames[0].status, "ok");
  EXPECT_DOUBLE_EQ (csv.frames[0].rms_mm, 0.5);
  EXPECT_TRUE (std::isnan (csv.frames[0].seconds));
}

TEST (SequenceIo, FramesCsvRefusesMalformedRowsWithTheirLine)
{
  MLW_EXPECT_FILE_ERROR (parseFramesCsv ("", "f.csv"), "f.csv: empty file", Kind::None);
  MLW_EXPECT_FILE_ERROR (parseFramesCsv ("frame,frame\n", "f.csv"), "f.csv:1: column 'frame' appears twice", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseFramesCsv ("frame,below_1mm\n0,1.5\n", "f.csv"), "f.csv:2: below_1mm must be a fraction",
                         Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseFramesCsv ("frame,landmarks\n0,-3\n", "f.csv"), "f.csv:2: landmarks '-3'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseFramesCsv ("frame,seconds\n0,-1\n", "f.csv"), "f.csv:2: seconds must be", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseFramesCsv ("frame,converged\n0,maybe\n", "f.csv"), "f.csv:2: converged 'maybe'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseFramesCsv ("frame\n1000000000\n", "f.csv"), "f.csv:2: frame '1000000000'", Kind::Line);
  // What the reader refuses is not written.
  TrackedFrame bad;
  bad.frame = -1;
  EXPECT_THROW (formatFramesCsv ({bad}), InvalidInputError);
  TrackedFrame twice;
  EXPECT_THROW (formatFramesCsv ({twice, twice}), InvalidInputError);
  TrackedFrame negative;
  negative.median_mm = -0.5;
  EXPECT_THROW (formatFramesCsv ({negative}), InvalidInputError);
}
