#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/csv.h>

#include <algorithm>

namespace pcl {
namespace mlwave {

std::vector<std::string>
splitCsvRow (std::string_view line, const std::string& source, std::size_t line_number)
{
  std::vector<std::string> fields (1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size (); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size () && line[i + 1] == '"') {
        fields.back () += '"';
        ++i;
      }
      else if (c == '"')
        quoted = false;
      else
        fields.back () += c;
    }
    else if (c == '"')
      quoted = true;
    else if (c == ',')
      fields.emplace_back ();
    else
      fields.back () += c;
  }
  if (quoted)
    throw FileError::atLine (source, line_number, "unterminated quoted field");
  return fields;
}

std::string
csvField (std::string_view text)
{
  std::string field (text);
  std::replace_if (field.begin (), field.end (), [] (char c) { return c == '\n' || c == '\r'; }, ' ');
  if (field.find_first_of (",\"") == std::string::npos)
    return field;
  std::string quoted = "\"";
  for (char c : field)
    quoted += c == '"' ? std::string ("\"\"") : std::string (1, c);
  return quoted + "\"";
}

} // namespace mlwave
} // namespace pcl
