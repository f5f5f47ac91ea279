#pragma once

#include <pcl/mlwave/common/mesh.h>

#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief Parses Object File Format text: OFF, NOFF, COFF or CNOFF.
  *
  * Layout: the keyword; the counts "nV nF [nE]" (on the keyword line or the next one; nE is
  * ignored); nV vertex lines "x y z" (NOFF, CNOFF: followed by "nx ny nz", which become normals);
  * nF face lines "k i0 .. ik-1" with 0-based indices. Colours and any other values after the
  * required ones on a vertex or face line are ignored. '#' starts a comment that runs to the end of
  * the line; blank lines are skipped. After the last face only comments and blank lines may follow.
  * Binary OFF is not supported. Throws FileError naming \a source and the line.
  */
Mesh
parseOff (std::string_view text, const std::string& source);

/** \brief Reads an .off file (gzip-compressed files are decompressed transparently). */
Mesh
loadOff (const std::string& path);

/** \brief The mesh as OFF text, NOFF when it has normals.
  *
  * "OFF" (or "NOFF"), then "nV nF 0" (the edge count is written as 0, as most writers do), one
  * line per vertex, one line "k i0 .. ik-1" per face; numbers in their shortest exact form. Texture
  * coordinates, mask and length unit have no place in OFF and are not written.
  */
std::string
formatOff (const Mesh& mesh);

/** \brief Writes formatOff(mesh) atomically; gzip-compressed when \a path ends in ".gz". */
void
saveOff (const std::string& path, const Mesh& mesh);

} // namespace mlwave
} // namespace pcl
