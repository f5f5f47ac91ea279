#pragma once

#include <pcl/mlwave/common/landmark_set.h>

#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief Parses a BU-3DFE / BU-4DFE `.bnd` landmark file.
  *
  * One landmark per line, `vertexIndex x y z` (83 rows in BU-3DFE and BU-4DFE; any count is
  * accepted). Landmarks are named "0".."N-1" by row and keep the file's vertex index (-1 is
  * accepted and means "on no vertex"). Rows of three values `x y z` are accepted too and get
  * vertex_index -1; a file must not mix the two kinds. Blank and `#` lines are skipped. Units mm.
  * Throws FileError naming \a source and the line for: an empty file (no rows), rows of another
  * width, non-integer or negative (< -1) vertex indices, and NaN or Inf coordinates.
  */
LandmarkSet
parseBnd (std::string_view text, const std::string& source);

/** \brief Reads a `.bnd` file (or a gzip-compressed one). */
LandmarkSet
loadBnd (const std::string& path);

/** \brief The set as `.bnd` text, one row per landmark in set order (names are not stored: the
  * reader names rows "0".."N-1"). Rows are `vertexIndex x y z`, or `x y z` when no landmark has a
  * vertex index. Throws InvalidInputError for an empty set, which the reader would refuse. */
std::string
formatBnd (const LandmarkSet& landmarks);

/** \brief Writes formatBnd (landmarks) atomically to \a path; gzip-compressed when \a path ends in ".gz". */
void
saveBnd (const std::string& path, const LandmarkSet& landmarks);

} // namespace mlwave
} // namespace pcl
