#pragma once
// Line-oriented scanning of text formats, with the 1-based line number kept for errors.

#include <pcl/mlwave/common/exceptions.h>

#include "io/number_parse.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {
namespace io_detail {

inline bool
isSpace (char c)
{
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

inline std::string_view
trim (std::string_view text)
{
  while (!text.empty () && isSpace (text.front ()))
    text.remove_prefix (1);
  while (!text.empty () && isSpace (text.back ()))
    text.remove_suffix (1);
  return text;
}

/** ASCII case-insensitive equality (keywords of STL, section headings of .lm2, ...). */
inline bool
equalsIgnoreCase (std::string_view a, std::string_view b)
{
  return a.size () == b.size () &&
         std::equal (a.begin (), a.end (), b.begin (), [] (char x, char y) {
           return std::tolower (static_cast<unsigned char> (x)) == std::tolower (static_cast<unsigned char> (y));
         });
}

/** Splits the next whitespace-separated token off the front of \a rest; false (and \a rest
  * emptied) when only blanks are left. */
inline bool
nextToken (std::string_view& rest, std::string_view& token)
{
  std::size_t begin = 0;
  while (begin < rest.size () && isSpace (rest[begin]))
    ++begin;
  if (begin == rest.size ()) {
    rest = {};
    return false;
  }
  std::size_t end = begin;
  while (end < rest.size () && !isSpace (rest[end]))
    ++end;
  token = rest.substr (begin, end - begin);
  rest.remove_prefix (end);
  return true;
}

/** The I/O layer's rule for empty input: text with no byte other than blanks is "empty file",
  * a problem of the file as a whole (FileError::Location::None). */
inline void
rejectEmptyText (std::string_view text, const std::string& source)
{
  if (trim (text).empty ())
    throw FileError (source, "empty file");
}

/** Walks a text buffer line by line. A NUL byte anywhere is rejected: text formats never hold one,
  * and it is the surest sign of binary garbage. */
class TextScanner
{
public:
  TextScanner (std::string_view text, std::string source) : text_ (text), source_ (std::move (source)) {}

  /** Next line without its terminator ('\n', "\r\n"); false at the end of the buffer. */
  bool
  nextLine (std::string_view& line)
  {
    if (position_ >= text_.size ())
      return false;
    std::size_t end = text_.find ('\n', position_);
    if (end == std::string_view::npos)
      end = text_.size ();
    line = text_.substr (position_, end - position_);
    position_ = end + 1;
    ++line_number_;
    if (line.find ('\0') != std::string_view::npos)
      fail ("binary data (NUL byte) in a text file");
    if (!line.empty () && line.back () == '\r')
      line.remove_suffix (1);
    return true;
  }

  /** Next line that is neither blank nor starts with \a comment (after leading blanks). */
  bool
  nextContentLine (std::string_view& line, char comment = '#')
  {
    while (nextLine (line)) {
      const std::string_view content = trim (line);
      if (!content.empty () && content.front () != comment) {
        line = content;
        return true;
      }
    }
    return false;
  }

  std::size_t lineNumber () const { return line_number_; }
  /** Byte offset just past the last line returned. */
  std::size_t position () const { return position_ < text_.size () ? position_ : text_.size (); }
  std::string_view remainder () const { return position_ >= text_.size () ? std::string_view () : text_.substr (position_); }
  const std::string& source () const { return source_; }

  [[noreturn]] void
  fail (const std::string& message) const
  {
    throw FileError::atLine (source_, line_number_, message);
  }

private:
  std::string_view text_;
  std::string source_;
  std::size_t position_ = 0;
  std::size_t line_number_ = 0;
};

/** Parses a whole token as a finite double; fails naming \a what otherwise (after \a context, e.g.
  * "vertex 3: "). Decimal underflow reads as 0. */
inline double
parseFiniteDouble (std::string_view token, const TextScanner& scanner, const char* what, const std::string& context = {})
{
  double value = 0.0;
  if (!parseDoubleToken (token, value))
    scanner.fail (context + "expected a number for " + what + ", got '" + std::string (token.substr (0, 40)) + "'");
  if (!std::isfinite (value))
    scanner.fail (context + what + " is not finite: '" + std::string (token.substr (0, 40)) + "'");
  return value;
}

/** Parses a whole token as an integer in [lo, hi]; fails naming \a what otherwise. */
inline long long
parseInteger (std::string_view token, const TextScanner& scanner, const char* what,
              long long lo = std::numeric_limits<long long>::min (), long long hi = std::numeric_limits<long long>::max ())
{
  long long value = 0;
  if (!parseIntegerToken (token, value))
    scanner.fail (std::string ("expected an integer for ") + what + ", got '" + std::string (token.substr (0, 40)) + "'");
  if (value < lo || value > hi)
    scanner.fail (std::string (what) + " " + std::to_string (value) + " out of range [" + std::to_string (lo) + ", " +
                  std::to_string (hi) + "]");
  return value;
}

/** Whitespace-separated tokens of one line. */
class LineTokens
{
public:
  LineTokens (std::string_view line, const TextScanner& scanner) : rest_ (line), scanner_ (scanner) {}

  bool next (std::string_view& token) { return nextToken (rest_, token); }

  std::string_view
  require (const char* what)
  {
    std::string_view token;
    if (!next (token))
      scanner_.fail (std::string ("missing ") + what);
    return token;
  }

  double nextDouble (const char* what) { return parseFiniteDouble (require (what), scanner_, what); }

  long long
  nextInteger (const char* what, long long lo = std::numeric_limits<long long>::min (),
               long long hi = std::numeric_limits<long long>::max ())
  {
    return parseInteger (require (what), scanner_, what, lo, hi);
  }

  bool
  atEnd () const
  {
    for (char c : rest_)
      if (!isSpace (c))
        return false;
    return true;
  }

  std::string_view rest () const { return trim (rest_); }

private:
  std::string_view rest_;
  const TextScanner& scanner_;
};

} // namespace io_detail
} // namespace mlwave
} // namespace pcl
