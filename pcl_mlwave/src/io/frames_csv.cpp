// frames.csv (pcl/mlwave/io/sequence_io.h); the frame-name parser, which needs the mesh formats, is in
// dispatch/frame_files.cpp, so that this file builds with the other readers alone (tests/fuzz).
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/csv.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/sequence_io.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

namespace pcl {
namespace mlwave {

namespace {

constexpr int kMaxFrame = 999999999;

std::string_view
trim (std::string_view text)
{
  while (!text.empty () && (text.front () == ' ' || text.front () == '\t' || text.front () == '\r'))
    text.remove_prefix (1);
  while (!text.empty () && (text.back () == ' ' || text.back () == '\t' || text.back () == '\r'))
    text.remove_suffix (1);
  return text;
}

std::string
lowerCase (std::string text)
{
  std::transform (text.begin (), text.end (), text.begin (), [] (unsigned char c) { return std::tolower (c); });
  return text;
}

bool
allDigits (std::string_view text)
{
  return !text.empty () && std::all_of (text.begin (), text.end (), [] (unsigned char c) { return std::isdigit (c); });
}

/** A number field: empty or "nan" is NaN; anything else must be a whole decimal number (strtod's syntax). */
bool
parseNumber (const std::string& text, double& value)
{
  if (text.empty () || lowerCase (text) == "nan") {
    value = std::numeric_limits<double>::quiet_NaN ();
    return true;
  }
  const auto result = std::from_chars (text.data (), text.data () + text.size (), value);
  return result.ec == std::errc () && result.ptr == text.data () + text.size () && std::isfinite (value);
}

/** Why \a frame cannot be written or read, or empty. */
std::string
problemOf (const TrackedFrame& frame)
{
  const auto distance = [] (double value) { return std::isnan (value) || (std::isfinite (value) && value >= 0.0); };
  if (frame.frame < 0 || frame.frame > kMaxFrame)
    return "frame " + std::to_string (frame.frame) + " is not 0 .. " + std::to_string (kMaxFrame);
  const bool ok = trim (frame.status) == "ok";  // a skipped frame's distances are neither written nor read
  if (ok && (!distance (frame.rms_mm) || !distance (frame.median_mm)))
    return "rms_mm and median_mm must be distances in mm (>= 0) or nan";
  if (ok && !(std::isnan (frame.below_1mm) || (frame.below_1mm >= 0.0 && frame.below_1mm <= 1.0)))
    return "below_1mm must be a fraction in [0, 1] or nan";
  if (ok && !(std::isnan (frame.coverage) || (frame.coverage >= 0.0 && frame.coverage <= 1.0)))
    return "coverage must be a fraction in [0, 1] or nan";
  if (frame.landmarks < 0)
    return "landmarks must be >= 0";
  if (!distance (frame.seconds))
    return "seconds must be >= 0 or nan";
  return "";
}

std::string
formatNumber (double value, int precision)
{
  if (std::isnan (value))
    return "nan";
  std::ostringstream out;
  out << std::setprecision (precision) << value;
  return out.str ();
}

} // namespace

const std::vector<std::string>&
framesCsvColumns ()
{
  static const std::vector<std::string> columns = {"frame",   "file",      "status",  "rms_mm",   "median_mm",
                                                   "below_1mm", "landmarks", "seconds", "converged",
                                                   "coverage",  "tracking"};
  return columns;
}

FramesCsv
parseFramesCsv (std::string_view text, const std::string& source)
{
  if (text.find ('\0') != std::string_view::npos)
    throw FileError (source, "binary data in a CSV file");
  FramesCsv csv;
  std::vector<int> column_of (framesCsvColumns ().size (), -1);  // per known column, its index in the header
  std::set<int> seen;
  std::size_t line_number = 0;
  while (!text.empty ()) {
    const std::size_t end = std::min (text.find ('\n'), text.size ());
    const std::string_view line = trim (text.substr (0, end));
    text.remove_prefix (std::min (end + 1, text.size ()));
    ++line_number;
    if (line.empty ())
      continue;
    std::vector<std::string> fields = splitCsvRow (line, source, line_number);
    for (std::string& field : fields)
      field = std::string (trim (field));
    if (csv.columns.empty ()) {
      for (std::size_t c = 0; c < fields.size (); ++c) {
        const std::string name = lowerCase (fields[c]);
        if (std::find (csv.columns.begin (), csv.columns.end (), name) != csv.columns.end ())
          throw FileError::atLine (source, line_number, "column '" + name + "' appears twice in the header");
        csv.columns.push_back (name);
        const auto known = std::find (framesCsvColumns ().begin (), framesCsvColumns ().end (), name);
        if (known != framesCsvColumns ().end ())
          column_of[static_cast<std::size_t> (known - framesCsvColumns ().begin ())] = static_cast<int> (c);
      }
      if (column_of[0] < 0)
        throw FileError::atLine (source, line_number, "the header has no 'frame' column");
      continue;
    }
    if (fields.size () != csv.columns.size ())
      throw FileError::atLine (source, line_number,
                               std::to_string (fields.size ()) + " fields where the header has " +
                                 std::to_string (csv.columns.size ()));
    const auto field = [&] (std::size_t column) -> const std::string* {
      return column_of[column] < 0 ? nullptr : &fields[static_cast<std::size_t> (column_of[column])];
    };
    const auto fail = [&] (const std::string& message) { throw FileError::atLine (source, line_number, message); };
    TrackedFrame frame;
    const std::string& number = *field (0);
    const auto parsed = std::from_chars (number.data (), number.data () + number.size (), frame.frame);
    if (!allDigits (number) || parsed.ec != std::errc () || parsed.ptr != number.data () + number.size () ||
        frame.frame > kMaxFrame)
      fail ("frame '" + number + "' is not a frame number");
    if (const std::string* file = field (1))
      frame.file = *file;
    if (const std::string* status = field (2))
      frame.status = *status;
    double* numbers[] = {&frame.rms_mm, &frame.median_mm, &frame.below_1mm, nullptr, &frame.seconds};
    for (std::size_t k = 0; k < 5; ++k) {
      const std::string* text_value = field (3 + k);
      if (!text_value || (k < 3 && !frame.ok ()))  // a skipped frame has no fit to measure
        continue;
      if (k == 3) {
        int landmarks = 0;
        const auto result = std::from_chars (text_value->data (), text_value->data () + text_value->size (), landmarks);
        if (!text_value->empty () &&
            (!allDigits (*text_value) || result.ec != std::errc () || result.ptr != text_value->data () + text_value->size ()))
          fail ("landmarks '" + *text_value + "' is not a count");
        frame.landmarks = landmarks;
      }
      else if (!parseNumber (*text_value, *numbers[k]))
        fail (framesCsvColumns ()[3 + k] + " '" + *text_value + "' is not a number");
    }
    if (const std::string* converged = field (8)) {
      const std::string value = lowerCase (*converged);
      if (value != "true" && value != "false" && !value.empty ())
        fail ("converged '" + *converged + "' is not true or false");
      frame.converged = value == "true";
    }
    if (const std::string* coverage = field (9); coverage && frame.ok () && !parseNumber (*coverage, frame.coverage))
      fail ("coverage '" + *coverage + "' is not a number");
    if (const std::string* tracking = field (10))
      frame.tracking = *tracking;
    const std::string problem = problemOf (frame);
    if (!problem.empty ())
      fail (problem);
    if (!seen.insert (frame.frame).second)
      fail ("frame " + number + " appears twice");
    csv.frames.push_back (std::move (frame));
  }
  if (csv.columns.empty ())
    throw FileError (source, "empty file");
  return csv;
}

FramesCsv
loadFramesCsv (const std::string& path)
{
  return parseFramesCsv (readFileBytes (path), path);
}

std::string
formatFramesCsv (const std::vector<TrackedFrame>& frames)
{
  std::string text;
  for (const std::string& column : framesCsvColumns ())
    text += (text.empty () ? "" : ",") + column;
  text += "\n";
  std::set<int> seen;
  for (const TrackedFrame& frame : frames) {
    const std::string problem = problemOf (frame);
    if (!problem.empty ())
      throw InvalidInputError ("frames.csv output: " + problem);
    if (!seen.insert (frame.frame).second)
      throw InvalidInputError ("frames.csv output: frame " + std::to_string (frame.frame) + " appears twice");
    // Fields are trimmed when read: leading and trailing blanks of the texts are not kept.
    const std::string status (trim (frame.status));
    const bool ok = status == "ok";
    const double nan = std::numeric_limits<double>::quiet_NaN ();
    text += std::to_string (frame.frame) + "," + csvField (trim (frame.file)) + "," + csvField (status) +
            "," + formatNumber (ok ? frame.rms_mm : nan, 6) + "," + formatNumber (ok ? frame.median_mm : nan, 6) + "," +
            formatNumber (ok ? frame.below_1mm : nan, 6) + "," + std::to_string (frame.landmarks) + "," +
            formatNumber (frame.seconds, 4) + "," + (frame.converged ? "true" : "false") + "," +
            formatNumber (ok ? frame.coverage : nan, 6) + "," + csvField (trim (frame.tracking)) + "\n";
  }
  return text;
}

void
saveFramesCsv (const std::string& path, const std::vector<TrackedFrame>& frames)
{
  writeFileAtomically (path, formatFramesCsv (frames));
}

} // namespace mlwave
} // namespace pcl
