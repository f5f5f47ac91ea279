#pragma once
// Running mlw_batch from the tests and reading what it writes.

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace batch_test {

inline std::string
quoted (const std::filesystem::path& path)
{
  return "'" + path.string () + "'";
}

/** Runs a shell command; its exit status (128 + signal when killed). */
inline int
runShell (const std::string& command)
{
  const int status = std::system (command.c_str ());
  if (WIFSIGNALED (status))
    return 128 + WTERMSIG (status);
  return WIFEXITED (status) ? WEXITSTATUS (status) : -1;
}

/** Runs `mlw_batch ARGS` with stdout and stderr into \a log; its exit status. */
inline int
runBatchTool (const std::string& arguments, const std::filesystem::path& log, const std::string& environment = "")
{
  return runShell (environment + " " + std::string (MLW_BATCH_EXECUTABLE) + " " + arguments + " > " + quoted (log) +
                   " 2>&1");
}

inline std::string
readText (const std::filesystem::path& path)
{
  std::ifstream in (path, std::ios::binary);
  return std::string (std::istreambuf_iterator<char> (in), std::istreambuf_iterator<char> ());
}

inline std::vector<std::string>
splitFields (const std::string& line)
{
  std::vector<std::string> fields (1);
  bool quoted_field = false;
  for (std::size_t i = 0; i < line.size (); ++i) {
    const char c = line[i];
    if (quoted_field && c == '"' && i + 1 < line.size () && line[i + 1] == '"')
      fields.back () += line[++i];
    else if (c == '"')
      quoted_field = !quoted_field;
    else if (c == ',' && !quoted_field)
      fields.emplace_back ();
    else
      fields.back () += c;
  }
  return fields;
}

/** A CSV file as rows of column -> value. */
inline std::vector<std::map<std::string, std::string>>
readCsv (const std::filesystem::path& path)
{
  std::istringstream in (readText (path));
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  for (std::string line; std::getline (in, line);) {
    const std::vector<std::string> fields = splitFields (line);
    if (header.empty ()) {
      header = fields;
      continue;
    }
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < fields.size () && c < header.size (); ++c)
      row[header[c]] = fields[c];
    rows.push_back (row);
  }
  return rows;
}

/** results.csv without the columns that differ between runs of one item (time, memory, host, job). */
inline std::vector<std::map<std::string, std::string>>
resultsWithoutRunColumns (const std::filesystem::path& path)
{
  auto rows = readCsv (path);
  for (auto& row : rows)
    for (const char* column : {"fit_seconds", "seconds", "peak_rss_mb", "host", "job"})
      row.erase (column);
  return rows;
}

/** Occurrences of \a needle in \a text. */
inline int
countOf (const std::string& text, const std::string& needle)
{
  int count = 0;
  for (std::size_t at = text.find (needle); at != std::string::npos; at = text.find (needle, at + needle.size ()))
    ++count;
  return count;
}

} // namespace batch_test
