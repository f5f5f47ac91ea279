#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/ply_io.h>

#include "test_support.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>

using namespace pcl::mlwave;
using test::ScratchDir;
using Kind = FileError::Location;

namespace {

/** Appends \a value in little- or big-endian byte order, independent of the host. */
template <typename T> void
put (std::string& out, T value, bool big_endian = false)
{
  unsigned char bytes[sizeof (T)];
  std::memcpy (bytes, &value, sizeof (T));
  std::uint16_t probe = 1;
  const bool host_little = *reinterpret_cast<unsigned char*> (&probe) == 1;
  if (host_little == big_endian)
    for (std::size_t i = 0; i < sizeof (T) / 2; ++i)
      std::swap (bytes[i], bytes[sizeof (T) - 1 - i]);
  out.append (reinterpret_cast<const char*> (bytes), sizeof (T));
}

std::string
bytesOf (std::initializer_list<int> values)
{
  std::string out;
  for (int v : values)
    out += static_cast<char> (v);
  return out;
}

Mesh
triangle ()
{
  Mesh mesh;
  mesh.vertices.resize (3, 3);
  mesh.vertices << 0, 1, 0,
                   0, 0, -2,
                   0, 0, 0.5;
  mesh.faces.add ({0, 1, 2});
  return mesh;
}

/** A quad and a triangle with every attribute PLY can hold, in numbers with no short decimal form. */
Mesh
attributedMesh ()
{
  Mesh mesh;
  mesh.vertices.resize (3, 5);
  mesh.vertices << 0.1, 1.0 / 3.0, 1, 0, 2,
                   0, 1e-300, 1, 1, 0.5,
                   -7.25, 0, 0, 1e300, -0.25;
  mesh.faces.add ({0, 1, 2, 3});
  mesh.faces.add ({1, 4, 2});
  mesh.normals = Eigen::Matrix3Xd::Zero (3, 5);
  mesh.normals.row (2).setOnes ();
  mesh.normals (0, 1) = std::sqrt (0.5);
  mesh.texcoords.resize (2, 5);
  mesh.texcoords << 0, 0.2, 0.4, 0.6, 0.8,
                    1, 0.9, 0.7, 0.3, 0.1;
  mesh.texcoord_faces = mesh.faces;
  mesh.mask = {0, 1, 0, 255, 0};
  return mesh;
}

const std::string kTriangleHeader = "ply\n"
                                    "format binary_little_endian 1.0\n"
                                    "comment written by pcl_mlwave\n"
                                    "element vertex 3\n"
                                    "property double x\n"
                                    "property double y\n"
                                    "property double z\n"
                                    "element face 1\n"
                                    "property list uchar int vertex_indices\n"
                                    "end_header\n";

/** Header of a binary little-endian file with float x y z vertices and uchar/int faces. */
std::string
binaryHeader (int vertices, int faces, const std::string& format = "binary_little_endian")
{
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string (vertices) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string (faces) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
}

std::string
binaryTriangle (bool big_endian = false)
{
  std::string data = binaryHeader (3, 1, big_endian ? "binary_big_endian" : "binary_little_endian");
  for (float value : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.5f, -2.f})
    put (data, value, big_endian);
  put<std::uint8_t> (data, 3);
  for (std::int32_t index : {0, 1, 2})
    put (data, index, big_endian);
  return data;
}

const std::string kAsciiTriangle = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                   "end_header\n0 0 0\n1 0 0\n0 1.5 -2\n3 0 1 2\n";

void
expectTriangleRead (const Mesh& mesh)
{
  ASSERT_EQ (mesh.numVertices (), 3);
  ASSERT_EQ (mesh.numFaces (), 1u);
  EXPECT_EQ (mesh.vertices.col (1), Eigen::Vector3d (1, 0, 0));
  EXPECT_EQ (mesh.vertices.col (2), Eigen::Vector3d (0, 1.5, -2));
  EXPECT_EQ (std::vector<int> (mesh.faces[0].begin (), mesh.faces[0].end ()), (std::vector<int> {0, 1, 2}));
  EXPECT_FALSE (mesh.hasNormals ());
  EXPECT_FALSE (mesh.hasTexcoords ());
  EXPECT_FALSE (mesh.hasMask ());
}

} // namespace

// ---------------------------------------------------------------------------------------------- writing

TEST (PlyIo, WritesExactBinaryBytes)
{
  const std::string expected =
    kTriangleHeader +
    bytesOf ({0, 0, 0, 0, 0, 0, 0, 0, /**/ 0, 0, 0, 0, 0, 0, 0, 0, /**/ 0, 0, 0, 0, 0, 0, 0, 0,            // (0, 0, 0)
              0, 0, 0, 0, 0, 0, 0xf0, 0x3f, /**/ 0, 0, 0, 0, 0, 0, 0, 0, /**/ 0, 0, 0, 0, 0, 0, 0, 0,      // (1, 0, 0)
              0, 0, 0, 0, 0, 0, 0, 0, /**/ 0, 0, 0, 0, 0, 0, 0, 0xc0, /**/ 0, 0, 0, 0, 0, 0, 0xe0, 0x3f,   // (0, -2, 0.5)
              3, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0});                                                    // 3 0 1 2
  EXPECT_EQ (formatPly (triangle (), PlyEncoding::BinaryLittleEndian), expected);
}

TEST (PlyIo, WritesExactAsciiText)
{
  EXPECT_EQ (formatPly (triangle (), PlyEncoding::Ascii),
             "ply\n"
             "format ascii 1.0\n"
             "comment written by pcl_mlwave\n"
             "element vertex 3\n"
             "property double x\n"
             "property double y\n"
             "property double z\n"
             "element face 1\n"
             "property list uchar int vertex_indices\n"
             "end_header\n"
             "0 0 0\n1 0 0\n0 -2 0.5\n3 0 1 2\n");
}

TEST (PlyIo, WritesNormalsTexcoordsAndMaskAsVertexProperties)
{
  const std::string text = formatPly (attributedMesh (), PlyEncoding::Ascii);
  const std::string header = text.substr (0, text.find ("end_header\n") + 11);
  EXPECT_EQ (header, "ply\n"
                     "format ascii 1.0\n"
                     "comment written by pcl_mlwave\n"
                     "element vertex 5\n"
                     "property double x\nproperty double y\nproperty double z\n"
                     "property double nx\nproperty double ny\nproperty double nz\n"
                     "property double s\nproperty double t\n"
                     "property uchar mask\n"
                     "element face 2\n"
                     "property list uchar int vertex_indices\n"
                     "end_header\n");
  EXPECT_NE (text.find ("\n0 1 1e+300 0 0 1 0.6 0.3 255\n"), std::string::npos) << text;  // vertex 3
  EXPECT_NE (text.find ("\n4 0 1 2 3\n3 1 4 2\n"), std::string::npos) << text;
}

TEST (PlyIo, WritesPointCloudWithoutFaceElement)
{
  Mesh cloud = triangle ();
  cloud.faces.clear ();
  const std::string text = formatPly (cloud, PlyEncoding::Ascii);
  EXPECT_EQ (text.find ("element face"), std::string::npos);
  EXPECT_EQ (parsePly (text, "cloud.ply"), cloud);
  EXPECT_EQ (parsePly (formatPly (cloud, PlyEncoding::BinaryLittleEndian), "cloud.ply"), cloud);
}

TEST (PlyIo, UsesUintListCountForPolygonsOver255Corners)
{
  Mesh mesh;
  mesh.vertices.resize (3, 300);
  std::vector<int> ring (300);
  for (int i = 0; i < 300; ++i) {
    mesh.vertices.col (i) = Eigen::Vector3d (std::cos (i * 0.02), std::sin (i * 0.02), 0);
    ring[static_cast<std::size_t> (i)] = i;
  }
  mesh.faces.add (ring.begin (), ring.end ());
  const std::string bytes = formatPly (mesh, PlyEncoding::BinaryLittleEndian);
  EXPECT_NE (bytes.find ("property list uint int vertex_indices\n"), std::string::npos);
  EXPECT_EQ (parsePly (bytes, "ring.ply"), mesh);
}

// ---------------------------------------------------------------------------------------------- round trips

TEST (PlyIo, RoundTripsEveryAttributeExactlyInBothEncodings)
{
  const Mesh mesh = attributedMesh ();
  EXPECT_EQ (parsePly (formatPly (mesh, PlyEncoding::Ascii), "a.ply"), mesh);
  EXPECT_EQ (parsePly (formatPly (mesh, PlyEncoding::BinaryLittleEndian), "b.ply"), mesh);
}

TEST (PlyIo, RoundTripsThroughPlainAndGzipFiles)
{
  ScratchDir dir;
  const Mesh mesh = attributedMesh ();
  savePly (dir.file ("m.ply"), mesh);
  savePly (dir.file ("m.ply.gz"), mesh, PlyEncoding::Ascii);
  EXPECT_EQ (test::readAll (dir.file ("m.ply")), formatPly (mesh, PlyEncoding::BinaryLittleEndian));
  EXPECT_EQ (loadPly (dir.file ("m.ply")), mesh);
  EXPECT_EQ (loadPly (dir.file ("m.ply.gz")), mesh);
}

TEST (PlyIo, WritesConsistentCornerTexcoordsPerVertexAndDropsSeams)
{
  Mesh mesh = triangle ();
  mesh.texcoords.resize (2, 4);
  mesh.texcoords << 9, 0.25, 0.5, 0.75,
                    9, 0, 1, 0.5;
  mesh.texcoord_faces.add ({3, 1, 2});  // separately numbered, but one texture coordinate per vertex
  const Mesh read = parsePly (formatPly (mesh, PlyEncoding::BinaryLittleEndian), "uv.ply");
  ASSERT_EQ (read.texcoords.cols (), 3);
  EXPECT_EQ (read.texcoords.col (0), Eigen::Vector2d (0.75, 0.5));
  EXPECT_EQ (read.texcoords.col (2), Eigen::Vector2d (0.5, 1));
  EXPECT_EQ (read.texcoord_faces, read.faces);

  Mesh seam = attributedMesh ();
  seam.texcoords.conservativeResize (2, 6);
  seam.texcoords.col (5) = Eigen::Vector2d (0.5, 0.5);
  seam.texcoord_faces.clear ();
  seam.texcoord_faces.add ({0, 1, 2, 3});
  seam.texcoord_faces.add ({5, 4, 2});  // vertex 1 has texture coordinates 1 and 5
  const std::string text = formatPly (seam, PlyEncoding::Ascii);
  EXPECT_EQ (text.find ("property double s"), std::string::npos);
  const Mesh without = parsePly (text, "seam.ply");
  EXPECT_FALSE (without.hasTexcoords ());
  EXPECT_TRUE (without.texcoord_faces.empty ());
  EXPECT_EQ (without.vertices, seam.vertices);
}

// ---------------------------------------------------------------------------------------------- reading

TEST (PlyIo, ReadsAsciiLittleAndBigEndianTheSame)
{
  expectTriangleRead (parsePly (kAsciiTriangle, "a.ply"));
  expectTriangleRead (parsePly (binaryTriangle (false), "le.ply"));
  expectTriangleRead (parsePly (binaryTriangle (true), "be.ply"));
}

TEST (PlyIo, AcceptsCrlfHeaderAndComments)
{
  std::string data = binaryTriangle ();
  const std::size_t end = data.find ("end_header\n") + 11;
  std::string header;
  for (char c : data.substr (0, end))
    header += c == '\n' ? std::string ("\r\n") : std::string (1, c);
  header.insert (header.find ("element"), "comment made on windows\r\nobj_info scanner 3\r\n");
  expectTriangleRead (parsePly (header + data.substr (end), "crlf.ply"));
}

TEST (PlyIo, ReadsEveryScalarTypeNameAndAlias)
{
  const char* names[] = {"char", "int8", "uchar", "uint8", "short", "int16", "ushort", "uint16",
                         "int", "int32", "uint", "uint32", "float", "float32", "double", "float64"};
  std::string ascii = "ply\nformat ascii 1.0\nelement vertex 1\n";
  std::string binary = "ply\nformat binary_big_endian 1.0\nelement vertex 1\n";
  for (const char* name : names) {
    ascii += std::string ("property ") + name + " p_" + name + "\n";
    binary += std::string ("property ") + name + " p_" + name + "\n";
  }
  ascii += "property short x\nproperty uint16 y\nproperty float64 z\nend_header\n"
           "-128 -1 255 7 -32768 -2 65535 9 -5 -6 4294967295 8 0.5 1.5 2.5 3.5 -3 40000 0.125\n";
  binary += "property short x\nproperty uint16 y\nproperty float64 z\nend_header\n";
  put<std::int8_t> (binary, -1, true);
  put<std::int8_t> (binary, 2, true);
  put<std::uint8_t> (binary, 3, true);
  put<std::uint8_t> (binary, 4, true);
  put<std::int16_t> (binary, -5, true);
  put<std::int16_t> (binary, 6, true);
  put<std::uint16_t> (binary, 7, true);
  put<std::uint16_t> (binary, 8, true);
  put<std::int32_t> (binary, -9, true);
  put<std::int32_t> (binary, 10, true);
  put<std::uint32_t> (binary, 11, true);
  put<std::uint32_t> (binary, 12, true);
  put<float> (binary, 13, true);
  put<float> (binary, 14, true);
  put<double> (binary, 15, true);
  put<double> (binary, 16, true);
  put<std::int16_t> (binary, -3, true);
  put<std::uint16_t> (binary, 40000, true);
  put<double> (binary, 0.125, true);
  for (const std::string& data : {ascii, binary}) {
    const Mesh mesh = parsePly (data, "types.ply");
    ASSERT_EQ (mesh.numVertices (), 1);
    EXPECT_EQ (mesh.vertices.col (0), Eigen::Vector3d (-3, 40000, 0.125));
  }
}

TEST (PlyIo, SkipsOtherPropertiesAndElementsIncludingLists)
{
  // Colours and a list on the vertices, a flag and per-corner texcoords on the faces, and an
  // "edge" element with its own list before the faces: all must be stepped over exactly.
  const std::string header = "ply\nformat binary_little_endian 1.0\n"
                             "element vertex 3\nproperty uchar red\nproperty float x\nproperty list ushort double junk\n"
                             "property float y\nproperty float z\nproperty uchar green\n"
                             "element edge 2\nproperty list uint short ends\nproperty int weight\n"
                             "element face 1\nproperty int flags\nproperty list uchar int vertex_index\n"
                             "property list uchar float texcoord\n"
                             "end_header\n";
  std::string data = header;
  const float positions[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1.5f, -2}};
  for (int v = 0; v < 3; ++v) {
    put<std::uint8_t> (data, 200);
    put<float> (data, positions[v][0]);
    put<std::uint16_t> (data, static_cast<std::uint16_t> (v));  // a list of v doubles
    for (int k = 0; k < v; ++k)
      put<double> (data, std::numeric_limits<double>::quiet_NaN ());  // skipped values need not be finite
    put<float> (data, positions[v][1]);
    put<float> (data, positions[v][2]);
    put<std::uint8_t> (data, 100);
  }
  for (int e = 0; e < 2; ++e) {
    put<std::uint32_t> (data, 2);
    put<std::int16_t> (data, 0);
    put<std::int16_t> (data, 1);
    put<std::int32_t> (data, 77);
  }
  put<std::int32_t> (data, -1);
  put<std::uint8_t> (data, 3);
  for (std::int32_t index : {0, 1, 2})
    put (data, index);
  put<std::uint8_t> (data, 6);
  for (int k = 0; k < 6; ++k)
    put<float> (data, 0.5f);
  expectTriangleRead (parsePly (data, "extra.ply"));

  const std::string text = "ply\nformat ascii 1.0\n" + header.substr (header.find ("element vertex")) +
         "200 0 0 0 0 100\n200 1 1 nan 0 0 100\n200 0 2 7 8 1.5 -2 100\n"
         "2 0 1 77\n2 1 2 78\n"
         "-1 3 0 1 2 6 0 0 1 0 0 1\n";
  expectTriangleRead (parsePly (text, "extra.ply"));
}

TEST (PlyIo, ReadsNormalsTexcoordNameVariantsAndMask)
{
  for (const auto& [u, v] : {std::pair<std::string, std::string> {"s", "t"}, {"u", "v"}, {"texture_u", "texture_v"}}) {
    const std::string text = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                             "property float " + u + "\nproperty float " + v + "\nproperty uchar mask\n"
                             "element face 1\nproperty list uchar uint vertex_indices\nend_header\n"
                             "0 0 0 0 0 1 0.25 0.5 0\n1 0 0 0 0 1 0.75 0.5 1\n0 1 0 0 1 0 0.5 1 0\n3 0 1 2\n";
    const Mesh mesh = parsePly (text, "attr.ply");
    ASSERT_EQ (mesh.texcoords.cols (), 3) << u;
    EXPECT_EQ (mesh.texcoords.col (1), Eigen::Vector2d (0.75, 0.5)) << u;
    EXPECT_EQ (mesh.texcoord_faces, mesh.faces) << u;
    ASSERT_EQ (mesh.normals.cols (), 3);
    EXPECT_EQ (mesh.normals.col (2), Eigen::Vector3d (0, 1, 0));
    EXPECT_EQ (mesh.mask, (std::vector<std::uint8_t> {0, 1, 0}));
    mesh.validate ();
  }
}

TEST (PlyIo, AcceptsTrailingWhitespaceAfterTheData)
{
  expectTriangleRead (parsePly (binaryTriangle () + "\n", "nl.ply"));
  expectTriangleRead (parsePly (kAsciiTriangle + "\n\n  \n", "nl.ply"));
}

// ---------------------------------------------------------------------------------------------- bad input

TEST (PlyIo, RejectsEmptyFile)
{
  MLW_EXPECT_FILE_ERROR (parsePly ("", "empty.ply"), "empty.ply: empty file", Kind::None);
  ScratchDir dir;
  MLW_EXPECT_FILE_ERROR (loadPly (dir.write ("empty.ply", "")), "empty.ply: empty file", Kind::None);
}

TEST (PlyIo, RejectsWrongMagic)
{
  MLW_EXPECT_FILE_ERROR (parsePly ("solid cube\n", "stl.ply"), "stl.ply:1: missing 'ply' magic", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parsePly ("plyx\nformat ascii 1.0\nend_header\n", "x.ply"), "x.ply:1: missing 'ply' magic",
                         Kind::Line);
}

TEST (PlyIo, RejectsBinaryGarbage)
{
  MLW_EXPECT_FILE_ERROR (parsePly (bytesOf ({0x89, 'P', 'N', 'G', 0, 0, 0x1a, 0xff}), "png.ply"),
                         "png.ply:1: missing 'ply' magic", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\n" + bytesOf ({0xde, 0xad, 0, 0xbe, 0xef, '\n'}), "junk.ply"),
                         "junk.ply:2: missing end_header (binary data in the header)", Kind::Line);
}

TEST (PlyIo, RejectsBadHeaderLines)
{
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\nformat binary_middle_endian 1.0\nend_header\n", "f.ply"),
                         "f.ply:2: unknown PLY format 'binary_middle_endian'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\nformat ascii 2.0\nend_header\n", "v.ply"), "v.ply:2: unsupported PLY version",
                         Kind::Line);
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
                                   "nf.ply"),
                         "nf.ply:6: no format line before end_header", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\nformat ascii 1.0\nproperty float x\nend_header\n", "p.ply"),
                         "p.ply:3: property before any element", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\nformat ascii 1.0\nelement vertex 1\nproperty half x\nend_header\n", "t.ply"),
                         "t.ply:4: unknown property type 'half'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\n"
                                   "end_header\n", "lc.ply"),
                         "lc.ply:4: list count type must be an integer type, not float", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", "neg.ply"),
                         "neg.ply:3: element count -1 out of range", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\nformat ascii 1.0\nelemnt vertex 1\nend_header\n", "k.ply"),
                         "k.ply:3: unknown header keyword 'elemnt'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\nformat ascii 1.0\nelement face 1\nproperty int vertex_indices\nend_header\n",
                                   "s.ply"),
                         "s.ply:4: face property 'vertex_indices' must be a list of integers", Kind::Line);
}

TEST (PlyIo, RejectsMissingEndHeader)
{
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\r\nformat ascii 1.0\r\nelement vertex 0\r\n", "cut.ply"),
                         "cut.ply:3: missing end_header", Kind::Line);
  std::string binary = binaryTriangle ();
  binary.erase (binary.find ("end_header\n"), 11);
  MLW_EXPECT_FILE_ERROR (parsePly (binary, "noend.ply"), "noend.ply:9: missing end_header (binary data in the header)",
                         Kind::Line);
}

TEST (PlyIo, RejectsVertexElementWithoutXyz)
{
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\nformat ascii 1.0\ncomment c\nelement vertex 1\nproperty float x\n"
                                   "property float z\nend_header\n0 0\n", "noy.ply"),
                         "noy.ply:4: element vertex has no property 'y'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                   "property list uchar float z\nend_header\n0 0 1 0\n", "listz.ply"),
                         "listz.ply:6: vertex property 'z' must be a scalar", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\nformat ascii 1.0\nelement face 0\nend_header\n", "nolist.ply"),
                         "nolist.ply:3: element face has no list property 'vertex_indices'", Kind::Line);
}

TEST (PlyIo, RejectsOversizedHeaderCountsBeforeAllocating)
{
  // Binary: 1000 vertices of 12 bytes cannot fit the 49 bytes that follow the header.
  std::string binary = binaryTriangle ();
  const std::size_t data_start = binaryHeader (3, 1).size ();
  binary.replace (binary.find ("vertex 3"), 8, "vertex 1000");
  MLW_EXPECT_FILE_ERROR (parsePly (binary, "big.ply"),
                         "big.ply@byte " + std::to_string (data_start + 3) +
                           ": element 'vertex' declares 1000 records of at least 12 bytes, but only 49 bytes remain",
                         Kind::ByteOffset);
  // Face records are at least 1 + 3 * 4 bytes; a count of 2^62 must not overflow the check.
  std::string faces = binaryTriangle ();
  faces.replace (faces.find ("face 1"), 6, "face 4611686018427387904");
  MLW_EXPECT_FILE_ERROR (parsePly (faces, "faces.ply"), "element 'face' declares 4611686018427387904 records of at least 13 bytes",
                         Kind::ByteOffset);
  // Binary: cutting 2 bytes leaves 11 for a face record of at least 13.
  const std::string triangle_bytes = binaryTriangle ();
  MLW_EXPECT_FILE_ERROR (parsePly (triangle_bytes.substr (0, triangle_bytes.size () - 2), "cut.ply"),
                         "cut.ply@byte " + std::to_string (data_start + 36) +
                           ": element 'face' declares 1 records of at least 13 bytes, but only 11 bytes remain",
                         Kind::ByteOffset);
  // ASCII: the 29 bytes of data hold at most 5 records of 3 values ("0 0 0\n" each).
  std::string ascii = kAsciiTriangle;
  ascii.replace (ascii.find ("vertex 3"), 8, "vertex 6");
  MLW_EXPECT_FILE_ERROR (parsePly (ascii, "big.ply"),
                         "big.ply:3: element 'vertex' declares 6 records, but the 29 bytes of data hold at most 5",
                         Kind::Line);
  MLW_EXPECT_FILE_ERROR (parsePly ("ply\nformat ascii 1.0\nelement vertex 3000000000\nproperty float x\n"
                                   "property float y\nproperty float z\nend_header\n", "huge.ply"),
                         "huge.ply:3: vertex count 3000000000 exceeds the int index range", Kind::Line);
}

TEST (PlyIo, RejectsTruncatedData)
{
  // The header counts fit the size (a record's minimum), but the first vertex's list uses up the
  // bytes that the second vertex needs: the error points at the value that is cut off.
  std::string varying = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty list uchar uchar junk\n"
                        "property float x\nproperty float y\nproperty float z\nend_header\n";
  const std::size_t data_start = varying.size ();
  put<std::uint8_t> (varying, 10);
  varying += std::string (10 + 12, '\x01');
  put<std::uint8_t> (varying, 0);
  varying += "abc";
  MLW_EXPECT_FILE_ERROR (parsePly (varying, "cut.ply"),
                         "cut.ply@byte " + std::to_string (data_start + 24) +
                           ": truncated: data ends in element 'vertex' after 1 of 2 records",
                         Kind::ByteOffset);
  // A list count larger than the bytes left is reported at the count, before the list is read.
  std::string long_list = binaryTriangle ();
  const std::size_t count_offset = binaryHeader (3, 1).size () + 36;
  long_list[count_offset] = 4;
  MLW_EXPECT_FILE_ERROR (parsePly (long_list, "list.ply"),
                         "list.ply@byte " + std::to_string (count_offset) +
                           ": truncated: list of 4 values runs past the end of the file in element 'face' after 0 of 1 records",
                         Kind::ByteOffset);
  std::string ascii = kAsciiTriangle;
  ascii.replace (ascii.find ("3 0 1 2\n"), 8, "4 0 1 2\n");
  MLW_EXPECT_FILE_ERROR (parsePly (ascii, "cut.ply"),
                         "cut.ply:13: truncated: data ends in element 'face' after 0 of 1 records", Kind::Line);
}

TEST (PlyIo, RejectsNanCoordinates)
{
  const std::size_t data_start = binaryHeader (3, 1).size ();
  std::string nan = binaryTriangle ();
  const float quiet_nan = std::numeric_limits<float>::quiet_NaN ();
  std::memcpy (&nan[data_start + 16], &quiet_nan, 4);  // vertex 1, y
  MLW_EXPECT_FILE_ERROR (parsePly (nan, "nan.ply"),
                         "nan.ply@byte " + std::to_string (data_start + 16) + ": vertex 1: y is not finite",
                         Kind::ByteOffset);
  std::string ascii = kAsciiTriangle;
  ascii.replace (ascii.find ("1 0 0\n"), 5, "1 nan 0");
  MLW_EXPECT_FILE_ERROR (parsePly (ascii, "nan.ply"), "nan.ply:11: vertex 1: y is not finite", Kind::Line);
}

TEST (PlyIo, RejectsInfCoordinates)
{
  std::string inf = binaryTriangle (true);
  const std::size_t big_start = binaryHeader (3, 1, "binary_big_endian").size ();
  std::string big_infinity;
  put (big_infinity, -std::numeric_limits<float>::infinity (), true);
  inf.replace (big_start + 32, 4, big_infinity);  // vertex 2, z
  MLW_EXPECT_FILE_ERROR (parsePly (inf, "inf.ply"),
                         "inf.ply@byte " + std::to_string (big_start + 32) + ": vertex 2: z is not finite",
                         Kind::ByteOffset);
  std::string ascii = kAsciiTriangle;
  ascii.replace (ascii.find ("0 1.5 -2"), 8, "0 1.5 1e999");
  MLW_EXPECT_FILE_ERROR (parsePly (ascii, "inf.ply"), "inf.ply:12: vertex 2: z is not finite", Kind::Line);
  ascii = kAsciiTriangle;
  ascii.replace (ascii.find ("0 1.5 -2"), 8, "-inf 1.5 0");
  MLW_EXPECT_FILE_ERROR (parsePly (ascii, "inf.ply"), "inf.ply:12: vertex 2: x is not finite", Kind::Line);
}

TEST (PlyIo, ReadsUnderflowingAsciiNumberAsZero)
{
  std::string ascii = kAsciiTriangle;
  ascii.replace (ascii.find ("0 1.5 -2"), 8, "0 1.5 1e-999");  // underflow is a tiny number, not an error
  EXPECT_EQ (parsePly (ascii, "tiny.ply").vertices (2, 2), 0.0);
}

TEST (PlyIo, RejectsFaceIndexOutOfRange)
{
  std::string binary = binaryTriangle ();
  const std::size_t index_offset = binary.size () - 4;
  binary[index_offset] = 3;
  MLW_EXPECT_FILE_ERROR (parsePly (binary, "idx.ply"),
                         "idx.ply@byte " + std::to_string (index_offset) + ": face 0: vertex index 3 out of range [0, 3)",
                         Kind::ByteOffset);
  std::string ascii = kAsciiTriangle;
  ascii.replace (ascii.find ("3 0 1 2"), 7, "3 0 -1 2");
  MLW_EXPECT_FILE_ERROR (parsePly (ascii, "idx.ply"), "idx.ply:13: face 0: vertex index -1 out of range [0, 3)", Kind::Line);
}

TEST (PlyIo, RejectsFacesWithFewerThanThreeCorners)
{
  std::string binary = binaryTriangle ();
  const std::size_t count_offset = binary.size () - 13;
  binary[count_offset] = 2;
  MLW_EXPECT_FILE_ERROR (parsePly (binary, "two.ply"),
                         "two.ply@byte " + std::to_string (count_offset) + ": face 0 has 2 vertices (at least 3 needed)",
                         Kind::ByteOffset);
  std::string ascii = kAsciiTriangle;
  ascii.replace (ascii.find ("3 0 1 2"), 7, "2 0 1 2");
  MLW_EXPECT_FILE_ERROR (parsePly (ascii, "two.ply"), "two.ply:13: face 0 has 2 vertices", Kind::Line);
}

TEST (PlyIo, RejectsTrailingData)
{
  const std::string binary = binaryTriangle ();
  MLW_EXPECT_FILE_ERROR (parsePly (binary + "\nxyz", "tail.ply"),
                         "tail.ply@byte " + std::to_string (binary.size () + 1) +
                           ": 3 bytes of unexpected data after the last element",
                         Kind::ByteOffset);
  MLW_EXPECT_FILE_ERROR (parsePly (kAsciiTriangle + "\n3 0 1 2\n", "tail.ply"),
                         "tail.ply:15: unexpected '3' after the last element", Kind::Line);
}

TEST (PlyIo, RejectsMalformedAsciiValues)
{
  std::string ascii = kAsciiTriangle;
  ascii.replace (ascii.find ("3 0 1 2"), 7, "3 0 1 two");
  MLW_EXPECT_FILE_ERROR (parsePly (ascii, "w.ply"), "w.ply:13: expected an integer (int), got 'two'", Kind::Line);
  ascii = kAsciiTriangle;
  ascii.replace (ascii.find ("3 0 1 2"), 7, "300 0 1 2");
  MLW_EXPECT_FILE_ERROR (parsePly (ascii, "r.ply"), "r.ply:13: value 300 out of range for uchar", Kind::Line);
  ascii = kAsciiTriangle;
  ascii.replace (ascii.find ("1 0 0"), 5, "1 0x1 0");
  MLW_EXPECT_FILE_ERROR (parsePly (ascii, "h.ply"), "h.ply:11: expected a number (float), got '0x1'", Kind::Line);
}

TEST (PlyIo, WriterRefusesNanNormalsAndTexcoordsThatTheReaderWouldReject)
{
  Mesh mesh = attributedMesh ();
  mesh.normals (0, 3) = std::numeric_limits<double>::quiet_NaN ();
  EXPECT_THROW (formatPly (mesh, PlyEncoding::BinaryLittleEndian), InvalidInputError);
  mesh = attributedMesh ();
  mesh.texcoords (1, 4) = -std::numeric_limits<double>::infinity ();
  EXPECT_THROW (formatPly (mesh, PlyEncoding::Ascii), InvalidInputError);
}

TEST (PlyIo, ReadsAHeaderOfManyProperties)
{
  // Its cost is linear in the header (see BM_ParsePlyWideHeader in benchmarks/bench_io.cpp).
  std::string text = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n";
  for (int i = 0; i < 20000; ++i)
    text += "property uchar p" + std::to_string (i) + "\n";
  text += "end_header\n1 2 3";
  for (int i = 0; i < 20000; ++i)
    text += " 7";
  text += "\n";
  const Mesh mesh = parsePly (text, "wide.ply");
  ASSERT_EQ (mesh.numVertices (), 1);
  EXPECT_EQ (mesh.vertices (2, 0), 3.0);
}

TEST (PlyIo, WritesExtraFloatAttributesAndColoursThatReadersSkip)
{
  Mesh mesh = triangle ();
  mesh.mask = {0, 1, 0};
  PlyVertexAttributes attributes;
  attributes.scalars.push_back ({"confidence", {1.0f, 0.0f, 0.1f}});
  attributes.scalars.push_back ({"scan_distance_mm", {0.25f, std::numeric_limits<float>::quiet_NaN (), 3.0f}});
  attributes.colours = {{{255, 0, 0}}, {{128, 128, 128}}, {{0, 10, 200}}};
  EXPECT_EQ (formatPly (mesh, PlyEncoding::Ascii, attributes),
             "ply\n"
             "format ascii 1.0\n"
             "comment written by pcl_mlwave\n"
             "element vertex 3\n"
             "property double x\n"
             "property double y\n"
             "property double z\n"
             "property uchar mask\n"
             "property float confidence\n"
             "property float scan_distance_mm\n"
             "property uchar red\n"
             "property uchar green\n"
             "property uchar blue\n"
             "element face 1\n"
             "property list uchar int vertex_indices\n"
             "end_header\n"
             "0 0 0 0 1 0.25 255 0 0\n1 0 0 1 0 nan 128 128 128\n0 -2 0.5 0 0.1 3 0 10 200\n3 0 1 2\n");
  // Both encodings read back to the same mesh, the extra properties skipped.
  EXPECT_EQ (parsePly (formatPly (mesh, PlyEncoding::Ascii, attributes), "a.ply"), mesh);
  const std::string binary = formatPly (mesh, PlyEncoding::BinaryLittleEndian, attributes);
  EXPECT_EQ (parsePly (binary, "b.ply"), mesh);
  // 3 vertices of 3 doubles, the mask, 2 floats and 3 colour bytes, and one triangle.
  EXPECT_EQ (binary.size () - binary.find ("end_header\n") - 11, 3u * (24 + 1 + 8 + 3) + 13);

  PlyVertexAttributes short_one;
  short_one.scalars.push_back ({"confidence", {1.0f}});
  EXPECT_THROW (formatPly (mesh, PlyEncoding::Ascii, short_one), InvalidInputError);
  PlyVertexAttributes taken;
  taken.scalars.push_back ({"mask", {1.0f, 1.0f, 1.0f}});
  EXPECT_THROW (formatPly (mesh, PlyEncoding::Ascii, taken), InvalidInputError);
  PlyVertexAttributes spaced;
  spaced.scalars.push_back ({"a b", {1.0f, 1.0f, 1.0f}});
  EXPECT_THROW (formatPly (mesh, PlyEncoding::Ascii, spaced), InvalidInputError);
  PlyVertexAttributes few_colours;
  few_colours.colours = {{{1, 2, 3}}};
  EXPECT_THROW (formatPly (mesh, PlyEncoding::Ascii, few_colours), InvalidInputError);
}
