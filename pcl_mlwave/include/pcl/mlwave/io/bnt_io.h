#pragma once

#include <pcl/mlwave/common/mesh.h>

#include <Eigen/Core>

#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief A Bosphorus `.bnt` range scan exactly as stored, so that formatBnt (parseBnt (b)) == b.
  *
  * File layout (little-endian): uint16 rows, uint16 cols, float64 zmin, uint16 L, L bytes of the
  * texture image file name (no NUL), uint32 n = 5 * rows * cols, then n float64 as five planes
  * X[N], Y[N], Z[N], U[N], V[N] with N = rows * cols. Pixels are in row-major order as stored
  * (pixel (r, c) is entry r * cols + c). A pixel is missing where its Z equals zmin (the
  * background marker); missing pixels keep whatever X, Y, U, V the file holds. Units mm.
  */
struct BntScan
{
  int rows = 0;
  int cols = 0;
  /** \brief Background marker: Z == zmin means "no measurement at this pixel". */
  double zmin = 0.0;
  /** \brief The texture image the (u, v) coordinates refer to, e.g. "bs000_N_N_0.png". */
  std::string image_file;
  Eigen::ArrayXd x, y, z, u, v;

  /** \brief rows * cols. */
  Eigen::Index numPixels () const { return static_cast<Eigen::Index> (rows) * cols; }
  /** \brief Whether pixel \a i holds a measurement (its Z differs from zmin). */
  bool isValid (Eigen::Index i) const { return z[i] != zmin; }
  /** \brief The number of valid pixels. */
  Eigen::Index numValid () const;
};

/** \brief No range scanner measures a face 100 m away: a valid pixel's X, Y or Z beyond this is corrupt data
  * (typically a missing pixel whose Z was written as some other marker than zmin). */
constexpr double kBntMaxCoordinateMm = 1e5;

/** \brief Parses the bytes of a `.bnt` file.
  *
  * Throws FileError naming \a source and the byte offset for: a truncated header or data block,
  * n != 5 * rows * cols, n doubles that the remaining bytes cannot hold (checked before
  * allocating), bytes after the data, a non-finite zmin, NaN or Inf in any plane at a valid
  * pixel, and |X|, |Y| or |Z| above kBntMaxCoordinateMm at a valid pixel. Missing pixels may hold anything.
  */
BntScan
parseBnt (std::string_view bytes, const std::string& source);

/** \brief Reads a `.bnt` file (or a gzip-compressed one). */
BntScan
loadBnt (const std::string& path);

/** \brief The scan as `.bnt` bytes; throws InvalidInputError when it does not fit the format
  * (sizes beyond uint16/uint32, planes not rows * cols long, a name longer than 65535 bytes) or
  * holds what parseBnt refuses (a non-finite zmin, NaN or Inf or a coordinate beyond kBntMaxCoordinateMm at a
  * valid pixel). */
std::string
formatBnt (const BntScan& scan);

/** \brief Writes formatBnt (scan) atomically to \a path; gzip-compressed when \a path ends in ".gz". */
void
saveBnt (const std::string& path, const BntScan& scan);

/** \brief The valid pixels of \a scan as a mesh in mm, in pixel order.
  *
  * Each valid pixel becomes one vertex (x, y, z) with one texture coordinate (u, v). When
  * \a triangulate is false the result is a point cloud (texcoords set, no faces). When it is
  * true, every pixel square whose four corners (r, c), (r, c+1), (r+1, c), (r+1, c+1) are all
  * valid gives two triangles, (r,c) (r+1,c) (r,c+1) and (r,c+1) (r+1,c) (r+1,c+1): counter-clockwise
  * seen from +Z when rows run along -Y and columns along +X. No triangle spans a missing pixel.
  * texcoord_faces then equal faces (one texture coordinate per vertex).
  */
Mesh
bntToMesh (const BntScan& scan, bool triangulate);

} // namespace mlwave
} // namespace pcl
