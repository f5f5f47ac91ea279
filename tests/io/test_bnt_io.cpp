#include <pcl/mlwave/io/bnt_io.h>
#include <pcl/mlwave/io/file_bytes.h>

#include "test_support.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

using namespace pcl::mlwave;
using test::ScratchDir;
using Kind = FileError::Location;

namespace {
constexpr double kZmin = -1e9;

/** Little-endian bytes built by shifting, independent of the code under test. */
template <typename T> std::string
le (T value)
{
  std::uint64_t bits = 0;
  std::memcpy (&bits, &value, sizeof (T));
  std::string out;
  for (std::size_t i = 0; i < sizeof (T); ++i)
    out += static_cast<char> ((bits >> (8 * i)) & 0xff);
  return out;
}

/** 2 rows x 3 columns; pixel (1, 2) is missing (its Z is zmin) and holds NaN elsewhere. */
BntScan
smallScan ()
{
  BntScan scan;
  scan.rows = 2;
  scan.cols = 3;
  scan.zmin = kZmin;
  scan.image_file = "bs000_N_N_0.png";
  const double nan = std::numeric_limits<double>::quiet_NaN ();
  scan.x.resize (6); scan.x << 0, 1, 2, 0, 1, nan;
  scan.y.resize (6); scan.y << 1, 1, 1, 0, 0, nan;
  scan.z.resize (6); scan.z << 10, 11, 12, 13, 14, kZmin;
  scan.u.resize (6); scan.u << 0, 0.5, 1, 0, 0.5, 0;
  scan.v.resize (6); scan.v << 0, 0, 0, 1, 1, 0.25;
  return scan;
}

std::string
smallScanBytes ()
{
  std::string bytes = le<std::uint16_t> (2) + le<std::uint16_t> (3) + le (kZmin) + le<std::uint16_t> (15) +
                      "bs000_N_N_0.png" + le<std::uint32_t> (30);
  const double nan = std::numeric_limits<double>::quiet_NaN ();
  for (double value : {0.0, 1.0, 2.0, 0.0, 1.0, nan, 1.0, 1.0, 1.0, 0.0, 0.0, nan, 10.0, 11.0, 12.0, 13.0, 14.0, kZmin,
                       0.0, 0.5, 1.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.25})
    bytes += le (value);
  return bytes;
}

constexpr std::size_t kDataOffset = 2 + 2 + 8 + 2 + 15 + 4;  // 33
} // namespace

TEST (BntIo, WritesExactBytesForTwoByThreeScan)
{
  const std::string bytes = formatBnt (smallScan ());
  EXPECT_EQ (bytes.size (), kDataOffset + 30 * 8);
  EXPECT_EQ (bytes, smallScanBytes ());
}

TEST (BntIo, ReadsEveryFieldAndPlaneAsStored)
{
  const BntScan scan = parseBnt (smallScanBytes (), "mem");
  EXPECT_EQ (scan.rows, 2);
  EXPECT_EQ (scan.cols, 3);
  EXPECT_EQ (scan.zmin, kZmin);
  EXPECT_EQ (scan.image_file, "bs000_N_N_0.png");
  EXPECT_EQ (scan.z[4], 14.0);
  EXPECT_EQ (scan.u[1], 0.5);
  EXPECT_EQ (scan.v[5], 0.25);
  EXPECT_TRUE (std::isnan (scan.x[5]));  // missing pixels keep what the file holds
  EXPECT_EQ (scan.numValid (), 5);
  EXPECT_FALSE (scan.isValid (5));
}

TEST (BntIo, RoundTripsBytesThroughPlainAndGzipFiles)
{
  ScratchDir dir;
  saveBnt (dir.file ("s.bnt"), smallScan ());
  saveBnt (dir.file ("s.bnt.gz"), smallScan ());
  EXPECT_EQ (test::readAll (dir.file ("s.bnt")), smallScanBytes ());
  EXPECT_EQ (formatBnt (loadBnt (dir.file ("s.bnt"))), smallScanBytes ());
  EXPECT_EQ (formatBnt (loadBnt (dir.file ("s.bnt.gz"))), smallScanBytes ());
}

TEST (BntIo, MeshKeepsValidPixelsWithTexcoordsAndTriangulatesFullSquaresOnly)
{
  const BntScan scan = smallScan ();
  const Mesh cloud = bntToMesh (scan, false);
  ASSERT_EQ (cloud.numVertices (), 5);
  EXPECT_EQ (cloud.numFaces (), 0u);
  EXPECT_EQ (cloud.vertices.col (4), Eigen::Vector3d (1, 0, 14));
  EXPECT_EQ (cloud.texcoords.col (4), Eigen::Vector2d (0.5, 1));
  EXPECT_EQ (cloud.unit, LengthUnit::Millimetre);

  // Squares: (0,0)-(1,1) is full; (0,1)-(1,2) lacks pixel (1,2).
  const Mesh mesh = bntToMesh (scan, true);
  mesh.validate ();
  PolygonList expected;
  expected.add ({0, 3, 1});
  expected.add ({1, 3, 4});
  EXPECT_EQ (mesh.faces, expected);
  EXPECT_EQ (mesh.texcoord_faces, expected);
  // Counter-clockwise seen from +Z for rows along -Y and columns along +X.
  const Eigen::Vector3d a = mesh.vertices.col (0), b = mesh.vertices.col (3), c = mesh.vertices.col (1);
  EXPECT_GT ((b - a).cross (c - a).z (), 0.0);
}

TEST (BntIo, ReadsAndMeshesA35kPointScan)
{
  BntScan scan;
  scan.rows = 175;
  scan.cols = 200;
  scan.zmin = kZmin;
  scan.image_file = "big.png";
  const Eigen::Index n = scan.numPixels ();
  scan.x = Eigen::ArrayXd::LinSpaced (n, 0, 1);
  scan.y = Eigen::ArrayXd::LinSpaced (n, 1, 2);
  scan.z = Eigen::ArrayXd::LinSpaced (n, 2, 3);
  scan.u = Eigen::ArrayXd::LinSpaced (n, 0, 1);
  scan.v = Eigen::ArrayXd::LinSpaced (n, 1, 0);
  scan.z[0] = kZmin;
  const std::string bytes = formatBnt (scan);
  const BntScan read = parseBnt (bytes, "big.bnt");
  EXPECT_TRUE ((read.z == scan.z).all ());
  EXPECT_TRUE ((read.v == scan.v).all ());
  const Mesh mesh = bntToMesh (read, true);
  EXPECT_EQ (mesh.numVertices (), n - 1);
  EXPECT_EQ (mesh.numFaces (), static_cast<std::size_t> (2 * (174 * 199 - 1)));  // one square lost to pixel 0
}

TEST (BntIo, RejectsEmptyAndTruncatedFilesWithByteOffset)
{
  const std::string bytes = smallScanBytes ();
  MLW_EXPECT_FILE_ERROR (parseBnt ("", "empty.bnt"), "empty.bnt: empty file", Kind::None);
  MLW_EXPECT_FILE_ERROR (parseBnt (bytes.substr (0, 7), "head.bnt"),
                         "head.bnt@byte 4: truncated: zmin needs 8 bytes, 3 left", Kind::ByteOffset);
  MLW_EXPECT_FILE_ERROR (parseBnt (bytes.substr (0, 20), "name.bnt"),
                         "name.bnt@byte 14: truncated: image file name needs 15 bytes, 6 left", Kind::ByteOffset);
  MLW_EXPECT_FILE_ERROR (parseBnt (bytes.substr (0, bytes.size () - 1), "data.bnt"),
                         "data.bnt@byte 33: truncated: the data (30 doubles) needs 240 bytes, 239 left", Kind::ByteOffset);
  MLW_EXPECT_FILE_ERROR (parseBnt (bytes + "xy", "tail.bnt"), "tail.bnt@byte 273: 2 unexpected bytes after the data",
                         Kind::ByteOffset);
}

TEST (BntIo, RejectsValueCountThatDisagreesWithTheGridOrExceedsTheFile)
{
  std::string bytes = smallScanBytes ();
  bytes.replace (29, 4, le<std::uint32_t> (31));
  MLW_EXPECT_FILE_ERROR (parseBnt (bytes, "count.bnt"),
                         "count.bnt@byte 29: value count 31 is not 5 * 2 rows * 3 columns = 30", Kind::ByteOffset);
  // A forged 65535 x 65535 header: 21 billion doubles claimed, refused before any allocation.
  const std::string forged = le<std::uint16_t> (65535) + le<std::uint16_t> (13107) + le (kZmin) + le<std::uint16_t> (0) +
                             le<std::uint32_t> (5u * 65535u * 13107u) + le (1.0);
  MLW_EXPECT_FILE_ERROR (parseBnt (forged, "forged.bnt"),
                         "forged.bnt@byte 18: truncated: the data (4294836225 doubles) needs 34358689800 bytes, 8 left",
                         Kind::ByteOffset);
}

TEST (BntIo, RejectsNanAndInfAtValidPixelsOnly)
{
  std::string bytes = smallScanBytes ();
  // Y of pixel 2 (valid): plane 1, entry 2.
  const std::size_t y2 = kDataOffset + (1 * 6 + 2) * 8;
  bytes.replace (y2, 8, le (std::numeric_limits<double>::quiet_NaN ()));
  MLW_EXPECT_FILE_ERROR (parseBnt (bytes, "nan.bnt"),
                         "nan.bnt@byte " + std::to_string (y2) + ": Y of valid pixel 2 (row 0, column 2) is not finite",
                         Kind::ByteOffset);
  bytes = smallScanBytes ();
  const std::size_t u3 = kDataOffset + (3 * 6 + 3) * 8;
  bytes.replace (u3, 8, le (-std::numeric_limits<double>::infinity ()));
  MLW_EXPECT_FILE_ERROR (parseBnt (bytes, "inf.bnt"),
                         "inf.bnt@byte " + std::to_string (u3) + ": U of valid pixel 3 (row 1, column 0) is not finite",
                         Kind::ByteOffset);
  bytes = smallScanBytes ();
  bytes.replace (4, 8, le (std::numeric_limits<double>::quiet_NaN ()));
  MLW_EXPECT_FILE_ERROR (parseBnt (bytes, "zmin.bnt"), "zmin.bnt@byte 4: zmin (the background marker) is not finite",
                         Kind::ByteOffset);
  // The missing pixel 5 holds NaN in X and Y in smallScanBytes () and is accepted.
  EXPECT_NO_THROW (parseBnt (smallScanBytes (), "ok.bnt"));
}

TEST (BntIo, RejectsTextGarbage)
{
  // "#VRML V2.0 utf8\n..." read as a header claims 22051 x 19794 pixels.
  MLW_EXPECT_FILE_ERROR (parseBnt ("#VRML V2.0 utf8\nShape { }\n", "text.bnt"), "text.bnt@byte 14: truncated",
                         Kind::ByteOffset);
}

TEST (BntIo, WriterRefusesScansThatDoNotFitTheFormat)
{
  BntScan scan = smallScan ();
  scan.z.resize (5);
  EXPECT_THROW (formatBnt (scan), InvalidInputError);
  scan = smallScan ();
  scan.image_file.assign (70000, 'a');
  EXPECT_THROW (formatBnt (scan), InvalidInputError);
  scan = smallScan ();
  scan.rows = 70000;
  EXPECT_THROW (formatBnt (scan), InvalidInputError);
}

TEST (BntIo, WriterRefusesWhatTheReaderRejects)
{
  BntScan scan = smallScan ();
  scan.zmin = std::numeric_limits<double>::quiet_NaN ();
  EXPECT_THROW (formatBnt (scan), InvalidInputError);
  scan = smallScan ();
  scan.v[2] = std::numeric_limits<double>::infinity ();  // pixel 2 is valid
  EXPECT_THROW (formatBnt (scan), InvalidInputError);
  // NaN at the missing pixel 5 is what real scans hold, and is written.
  EXPECT_EQ (formatBnt (smallScan ()), smallScanBytes ());
}

TEST (BntIo, RejectsAbsurdCoordinatesAtValidPixelsOnly)
{
  // A missing pixel written with Z = 1e300 instead of zmin reads as a valid pixel 1e300 mm away: refused, with
  // the place, rather than added to the scan as a point.
  std::string bytes = smallScanBytes ();
  const std::size_t z1 = kDataOffset + (2 * 6 + 1) * 8;
  bytes.replace (z1, 8, le (1e300));
  MLW_EXPECT_FILE_ERROR (parseBnt (bytes, "far.bnt"),
                         "far.bnt@byte " + std::to_string (z1) + ": Z of valid pixel 1 (row 0, column 1) is 1e+300 mm, "
                         "beyond 100000 mm: not a measurement (a missing pixel's Z must equal zmin, -1e+09)",
                         Kind::ByteOffset);
  bytes = smallScanBytes ();
  const std::size_t x4 = kDataOffset + (0 * 6 + 4) * 8;
  bytes.replace (x4, 8, le (-2e5));
  EXPECT_THROW (parseBnt (bytes, "x.bnt"), FileError);
  // 1e5 mm itself, and any texture coordinate, are accepted; so is 1e300 at the missing pixel 5.
  bytes = smallScanBytes ();
  bytes.replace (x4, 8, le (1e5));
  bytes.replace (kDataOffset + (3 * 6 + 4) * 8, 8, le (1e300));
  bytes.replace (kDataOffset + (0 * 6 + 5) * 8, 8, le (1e300));
  EXPECT_NO_THROW (parseBnt (bytes, "ok.bnt"));
  BntScan scan = smallScan ();
  scan.y[0] = 1e300;
  EXPECT_THROW (formatBnt (scan), InvalidInputError);
}
