#pragma once

#include <pcl/mlwave/common/landmark_set.h>

#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief Parses plain landmark text: one landmark per line, `x y z` or `name x y z`.
  *
  * The last three tokens of a line are the coordinates; everything before them (trimmed, inner
  * blanks kept) is the name, which may contain spaces. Unnamed rows are named "0", "1", ... by
  * row. `#` comment lines and blank lines are skipped. vertex_index is -1, units mm.
  * Throws FileError naming \a source and the line for: an empty file (no rows), a line with fewer
  * than three tokens, NaN, Inf or non-numeric coordinates, a mix of named and unnamed rows, and
  * duplicate names.
  */
LandmarkSet
parseLandmarkTxt (std::string_view text, const std::string& source);

/** \brief Reads a plain landmark text file (or a gzip-compressed one). */
LandmarkSet
loadLandmarkTxt (const std::string& path);

/** \brief The set as `name x y z` lines in set order. Throws InvalidInputError for an empty set
  * (the reader refuses empty files) and for a name that would not read back (line break,
  * surrounding blanks, leading '#'). */
std::string
formatLandmarkTxt (const LandmarkSet& landmarks);

/** \brief Writes formatLandmarkTxt (landmarks) atomically to \a path; gzip-compressed when \a path ends in ".gz". */
void
saveLandmarkTxt (const std::string& path, const LandmarkSet& landmarks);

} // namespace mlwave
} // namespace pcl
