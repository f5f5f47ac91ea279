#pragma once

#include <pcl/mlwave/common/mesh.h>

#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief Parses binary or ASCII STL into an indexed triangle mesh.
  *
  * Binary STL is an 80-byte header, a little-endian uint32 triangle count and 50 bytes per
  * triangle (float32 normal, three float32 vertices, uint16 attribute). The data is taken as binary
  * when its size is exactly 84 + 50 * count, even if the header starts with "solid" (many binary
  * writers put it there); otherwise as ASCII when it starts with "solid" and, from 84 bytes on,
  * holds no NUL byte; otherwise it is a binary file whose size disagrees with its count.
  *
  * ASCII STL is "solid name", then per triangle "facet normal nx ny nz", "outer loop", three
  * "vertex x y z", "endloop", "endfacet", and finally "endsolid name"; keywords in any case; several
  * solids in one file are concatenated.
  *
  * Corners with bit-identical positions become one vertex, numbered in the order first seen; facet
  * normals and attributes are not kept (normals stay empty). Throws FileError naming \a source:
  * binary problems with their byte offset, ASCII problems with their line.
  */
Mesh
parseStl (std::string_view bytes, const std::string& source);

/** \brief Reads a .stl file (gzip-compressed files are decompressed transparently). */
Mesh
loadStl (const std::string& path);

} // namespace mlwave
} // namespace pcl
