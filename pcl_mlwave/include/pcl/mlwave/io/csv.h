#pragma once
/** \file
  * The one CSV dialect of pcl_mlwave's tables (frames.csv, the scan and shape manifests): fields separated by
  * commas, a field holding a comma, a quote or a line break quoted ("a, b"), a quote inside quotes doubled.
  */

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The fields of one CSV line (without its line break), unquoted, not trimmed; "a,,b" has three fields
  * and "" one empty field. Throws FileError naming \a source and \a line_number for an unterminated quoted
  * field. */
std::vector<std::string>
splitCsvRow (std::string_view line, const std::string& source, std::size_t line_number);

/** \brief \a text as one CSV field: line breaks become spaces (a row stays one line), and the field is quoted when
  * it holds a comma or a quote. splitCsvRow reads it back (but for those line breaks). */
std::string
csvField (std::string_view text);

} // namespace mlwave
} // namespace pcl
