#pragma once

#include <pcl/mlwave/common/landmark_set.h>

#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief Parses a Bosphorus `.lm3` 3D landmark file.
  *
  * Layout: `#` comment line(s), a blank line, `<N> landmarks:`, then N pairs of lines: a label
  * line (which may contain spaces, e.g. "Outer left eyebrow") and an `x y z` line. Blank and `#`
  * lines are skipped anywhere. Landmarks are named by label in file order, vertex_index -1, mm.
  * Throws FileError naming \a source and the line for: an empty file, a missing count line, a count
  * larger than the lines left, fewer pairs than announced, a coordinate line that is not three
  * finite numbers, duplicate labels, and content after the last pair.
  */
LandmarkSet
parseLm3 (std::string_view text, const std::string& source);

/** \brief Reads a `.lm3` file (or a gzip-compressed one). */
LandmarkSet
loadLm3 (const std::string& path);

/** \brief The set as `.lm3` text ("# pcl_mlwave landmarks", blank line, "<N> landmarks:", pairs).
  * Positions are written as stored (no unit conversion); vertex indices are not part of the format.
  * Throws InvalidInputError for a name that would not read back (line break, surrounding blanks,
  * leading '#'). */
std::string
formatLm3 (const LandmarkSet& landmarks);

/** \brief Writes formatLm3 (landmarks) atomically to \a path; gzip-compressed when \a path ends in ".gz". */
void
saveLm3 (const std::string& path, const LandmarkSet& landmarks);

} // namespace mlwave
} // namespace pcl
