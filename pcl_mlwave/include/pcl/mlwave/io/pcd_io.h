#pragma once

#include <pcl/mlwave/common/mesh.h>

#include <string>

namespace pcl {
namespace mlwave {

/** \brief Reads a PCD file through PCL (ascii, binary or binary_compressed) into a point cloud Mesh.
  *
  * Needs x, y and z fields of one float each (TYPE F, SIZE 4, COUNT 1: PCL converts no other
  * layout); normal_x/y/z are taken when they are floats too and finite everywhere. Non-finite
  * points (PCL's "no measurement") are dropped. gzip-compressed files are refused, since PCL reads
  * the file itself. Throws FileError naming the file (and the line or byte offset for header
  * problems, which parsePcdHeader finds before PCL sees the file).
  */
Mesh
loadPcd (const std::string& path);

/** \brief Writes the vertices (and normals, when present) as a binary PCD file, atomically. */
void
savePcd (const std::string& path, const Mesh& mesh);

} // namespace mlwave
} // namespace pcl
