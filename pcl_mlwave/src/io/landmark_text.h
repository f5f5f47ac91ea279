#pragma once
// Pieces shared by the landmark text formats (.lm3, .lm2, .bnd, plain text).

#include <pcl/mlwave/common/exceptions.h>

#include "io/text_scanner.h"

#include <Eigen/Core>

#include <algorithm>
#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {
namespace io_detail {

/** The number of lines in \a text (a last line without terminator counts). */
inline std::size_t
countLines (std::string_view text)
{
  const std::size_t newlines = static_cast<std::size_t> (std::count (text.begin (), text.end (), '\n'));
  return newlines + (!text.empty () && text.back () != '\n' ? 1 : 0);
}

/** Parses the Bosphorus count line "<N> landmarks:" and checks N against the lines left, so that a
  * forged count is refused before anything is reserved. */
inline std::size_t
parseLandmarkCountLine (std::string_view line, const TextScanner& scanner)
{
  LineTokens tokens (line, scanner);
  std::string_view count_token, word;
  if (!tokens.next (count_token) || !tokens.next (word) || !tokens.atEnd () ||
      !(equalsIgnoreCase (word, "landmarks:") || equalsIgnoreCase (word, "landmarks")))
    scanner.fail ("expected '<N> landmarks:', got '" + std::string (line.substr (0, 60)) + "'");
  const long long count = parseInteger (count_token, scanner, "landmark count", 0);
  const std::size_t lines_left = countLines (scanner.remainder ());
  if (static_cast<unsigned long long> (count) > lines_left)
    scanner.fail ("landmark count " + std::to_string (count) + " exceeds the " + std::to_string (lines_left) +
                  " lines left in the file");
  return static_cast<std::size_t> (count);
}

/** A landmark position from three tokens: finite numbers, named "landmark x/y/z" in errors. */
inline Eigen::Vector3d
parseLandmarkPosition (std::string_view x, std::string_view y, std::string_view z, const TextScanner& scanner)
{
  return {parseFiniteDouble (x, scanner, "landmark x"), parseFiniteDouble (y, scanner, "landmark y"),
          parseFiniteDouble (z, scanner, "landmark z")};
}

/** A coordinate line of exactly N finite numbers (the .lm3 "x y z" and .lm2 "x y" lines), the
  * numbers named by \a axes in errors; \a label names the landmark when there are more. */
template <int N> Eigen::Matrix<double, N, 1>
parseCoordinateLine (std::string_view line, const TextScanner& scanner, const char* const (&axes)[N],
                     const std::string& label)
{
  LineTokens tokens (line, scanner);
  Eigen::Matrix<double, N, 1> position;
  for (int k = 0; k < N; ++k)
    position[k] = tokens.nextDouble (axes[k]);
  if (!tokens.atEnd ())
    scanner.fail (std::string (N == 3 ? "expected 'x y z'" : "expected 'x y'") + " for landmark '" + label +
                  "', got more values");
  return position;
}

/** Refuses names that a line-based landmark file cannot hold so that they read back unchanged:
  * the readers trim lines, skip blank and '#' lines, and reject NUL bytes as binary garbage. */
inline void
checkWritableLandmarkName (const std::string& name, const char* format)
{
  if (name.find ('\n') != std::string::npos || name.find ('\0') != std::string::npos || trim (name) != name ||
      name.empty () || name.front () == '#')
    throw InvalidInputError (std::string (format) + " output: landmark name '" + name +
                             "' cannot be written (empty, a line break, a NUL byte, surrounding blanks or a leading '#')");
}

} // namespace io_detail
} // namespace mlwave
} // namespace pcl
