#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/bnt_io.h>
#include <pcl/mlwave/io/file_bytes.h>

#include "io/byte_reader.h"
#include "io/writer_support.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iomanip>
#include <limits>
#include <sstream>
#include <vector>

namespace pcl {
namespace mlwave {

using io_detail::ByteReader;

namespace {

/** Copies one plane of \a count little-endian doubles straight into an array. */
Eigen::ArrayXd
readPlane (ByteReader& reader, Eigen::Index count, const char* what)
{
  const std::string_view bytes = reader.readBytes (static_cast<std::size_t> (count) * sizeof (double), what);
  Eigen::ArrayXd plane (count);
  if (count > 0)
    std::memcpy (plane.data (), bytes.data (), bytes.size ());
  if (!io_detail::kHostIsLittleEndian)
    for (Eigen::Index i = 0; i < count; ++i)
      plane[i] = io_detail::byteSwapped (plane[i]);
  return plane;
}

void
appendPlane (std::string& out, const Eigen::ArrayXd& plane)
{
  if (io_detail::kHostIsLittleEndian) {
    out.append (reinterpret_cast<const char*> (plane.data ()), static_cast<std::size_t> (plane.size ()) * sizeof (double));
    return;
  }
  for (Eigen::Index i = 0; i < plane.size (); ++i)
    io_detail::appendLittleEndian (out, plane[i]);
}

} // namespace

Eigen::Index
BntScan::numValid () const
{
  Eigen::Index count = 0;
  for (Eigen::Index i = 0; i < z.size (); ++i)
    count += isValid (i) ? 1 : 0;
  return count;
}

BntScan
parseBnt (std::string_view bytes, const std::string& source)
{
  if (bytes.empty ())
    throw FileError (source, "empty file");
  ByteReader reader (bytes, source);
  BntScan scan;
  scan.rows = reader.read<std::uint16_t> ("row count");
  scan.cols = reader.read<std::uint16_t> ("column count");
  const std::size_t zmin_offset = reader.offset ();
  scan.zmin = reader.read<double> ("zmin");
  if (!std::isfinite (scan.zmin))
    reader.failAt (zmin_offset, "zmin (the background marker) is not finite");
  const std::uint16_t name_length = reader.read<std::uint16_t> ("image file name length");
  scan.image_file = std::string (reader.readBytes (name_length, "image file name"));

  const std::size_t count_offset = reader.offset ();
  const std::uint32_t count = reader.read<std::uint32_t> ("value count");
  const std::uint64_t pixels = static_cast<std::uint64_t> (scan.rows) * static_cast<std::uint64_t> (scan.cols);
  if (count != 5 * pixels)
    reader.failAt (count_offset, "value count " + std::to_string (count) + " is not 5 * " + std::to_string (scan.rows) +
                                   " rows * " + std::to_string (scan.cols) + " columns = " + std::to_string (5 * pixels));
  // Checked before any plane is allocated, so a forged count cannot exhaust memory.
  reader.require (static_cast<std::size_t> (count) * sizeof (double),
                  "the data (" + std::to_string (count) + " doubles)");

  const std::size_t data_offset = reader.offset ();
  const Eigen::Index n = static_cast<Eigen::Index> (pixels);
  scan.x = readPlane (reader, n, "X plane");
  scan.y = readPlane (reader, n, "Y plane");
  scan.z = readPlane (reader, n, "Z plane");
  scan.u = readPlane (reader, n, "U plane");
  scan.v = readPlane (reader, n, "V plane");
  if (reader.remaining () != 0)
    reader.fail (std::to_string (reader.remaining ()) + " unexpected bytes after the data");

  const Eigen::ArrayXd* planes[] = {&scan.x, &scan.y, &scan.z, &scan.u, &scan.v};
  const char* plane_names[] = {"X", "Y", "Z", "U", "V"};
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!scan.isValid (i))
      continue;
    for (int p = 0; p < 5; ++p) {
      const double value = (*planes[p])[i];
      const bool finite = std::isfinite (value);
      if (!finite || (p < 3 && std::abs (value) > kBntMaxCoordinateMm)) {
        std::ostringstream what;
        what << plane_names[p] << " of valid pixel " << i << " (row " << i / scan.cols << ", column " << i % scan.cols
             << ") ";
        if (finite)
          what << "is " << std::setprecision (6) << value << " mm, beyond " << kBntMaxCoordinateMm
               << " mm: not a measurement (a missing pixel's Z must equal zmin, " << scan.zmin << ")";
        else
          what << "is not finite";
        reader.failAt (data_offset + (static_cast<std::size_t> (p) * static_cast<std::size_t> (n) + static_cast<std::size_t> (i)) * sizeof (double),
                       what.str ());
      }
    }
  }
  return scan;
}

BntScan
loadBnt (const std::string& path)
{
  return parseBnt (readFileBytes (path), path);
}

std::string
formatBnt (const BntScan& scan)
{
  const int max16 = std::numeric_limits<std::uint16_t>::max ();
  if (scan.rows < 0 || scan.cols < 0 || scan.rows > max16 || scan.cols > max16)
    throw InvalidInputError ("BNT output: " + std::to_string (scan.rows) + " x " + std::to_string (scan.cols) +
                             " pixels do not fit the 16-bit sizes");
  if (scan.image_file.size () > static_cast<std::size_t> (max16))
    throw InvalidInputError ("BNT output: image file name longer than 65535 bytes");
  const std::uint64_t values = 5 * static_cast<std::uint64_t> (scan.rows) * static_cast<std::uint64_t> (scan.cols);
  if (values > std::numeric_limits<std::uint32_t>::max ())
    throw InvalidInputError ("BNT output: " + std::to_string (values) + " values do not fit the 32-bit count");
  const Eigen::Index n = scan.numPixels ();
  for (const Eigen::ArrayXd* plane : {&scan.x, &scan.y, &scan.z, &scan.u, &scan.v})
    if (plane->size () != n)
      throw InvalidInputError ("BNT output: a plane has " + std::to_string (plane->size ()) + " entries for " +
                               std::to_string (n) + " pixels");
  // What parseBnt refuses is not written either.
  if (!std::isfinite (scan.zmin))
    throw InvalidInputError ("BNT output: zmin (the background marker) is not finite");
  for (Eigen::Index i = 0; i < n; ++i)
    if (scan.isValid (i) && !(std::isfinite (scan.x[i]) && std::isfinite (scan.y[i]) && std::isfinite (scan.z[i]) &&
                              std::isfinite (scan.u[i]) && std::isfinite (scan.v[i])))
      throw InvalidInputError ("BNT output: valid pixel " + std::to_string (i) + " holds NaN or Inf");
  for (Eigen::Index i = 0; i < n; ++i)
    if (scan.isValid (i) && (std::abs (scan.x[i]) > kBntMaxCoordinateMm || std::abs (scan.y[i]) > kBntMaxCoordinateMm ||
                             std::abs (scan.z[i]) > kBntMaxCoordinateMm))
      throw InvalidInputError ("BNT output: valid pixel " + std::to_string (i) + " lies beyond 1e5 mm");

  std::string out;
  out.reserve (18 + scan.image_file.size () + static_cast<std::size_t> (values) * sizeof (double));
  io_detail::appendLittleEndian (out, static_cast<std::uint16_t> (scan.rows));
  io_detail::appendLittleEndian (out, static_cast<std::uint16_t> (scan.cols));
  io_detail::appendLittleEndian (out, scan.zmin);
  io_detail::appendLittleEndian (out, static_cast<std::uint16_t> (scan.image_file.size ()));
  out += scan.image_file;
  io_detail::appendLittleEndian (out, static_cast<std::uint32_t> (values));
  for (const Eigen::ArrayXd* plane : {&scan.x, &scan.y, &scan.z, &scan.u, &scan.v})
    appendPlane (out, *plane);
  return out;
}

void
saveBnt (const std::string& path, const BntScan& scan)
{
  const std::string bytes = formatBnt (scan);
  io_detail::saveOutput (path, bytes);
}

Mesh
bntToMesh (const BntScan& scan, bool triangulate)
{
  const Eigen::Index n = scan.numPixels ();
  for (const Eigen::ArrayXd* plane : {&scan.x, &scan.y, &scan.z, &scan.u, &scan.v})
    if (plane->size () != n)
      throw InvalidInputError ("bntToMesh: a plane has " + std::to_string (plane->size ()) + " entries for " +
                               std::to_string (n) + " pixels");

  std::vector<int> vertex_of_pixel (static_cast<std::size_t> (n), -1);
  int valid = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (scan.isValid (i))
      vertex_of_pixel[static_cast<std::size_t> (i)] = valid++;

  Mesh mesh;
  mesh.unit = LengthUnit::Millimetre;
  mesh.vertices.resize (3, valid);
  mesh.texcoords.resize (2, valid);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int vertex = vertex_of_pixel[static_cast<std::size_t> (i)];
    if (vertex < 0)
      continue;
    mesh.vertices.col (vertex) << scan.x[i], scan.y[i], scan.z[i];
    mesh.texcoords.col (vertex) << scan.u[i], scan.v[i];
  }
  if (!triangulate)
    return mesh;

  const auto vertexAt = [&] (int r, int c) {
    return vertex_of_pixel[static_cast<std::size_t> (r) * static_cast<std::size_t> (scan.cols) + static_cast<std::size_t> (c)];
  };
  for (int r = 0; r + 1 < scan.rows; ++r)
    for (int c = 0; c + 1 < scan.cols; ++c) {
      const int a = vertexAt (r, c), b = vertexAt (r, c + 1), d = vertexAt (r + 1, c), e = vertexAt (r + 1, c + 1);
      if (a < 0 || b < 0 || d < 0 || e < 0)
        continue;
      mesh.faces.add ({a, d, b});
      mesh.faces.add ({b, d, e});
    }
  mesh.texcoord_faces = mesh.faces;
  return mesh;
}

} // namespace mlwave
} // namespace pcl
