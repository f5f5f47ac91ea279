#include "batch_manifest.h"
#include "sequence_tracking.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/csv.h>
#include <pcl/mlwave/io/file_bytes.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <regex>
#include <set>
#include <sstream>

using namespace pcl::mlwave;
namespace fs = std::filesystem;

namespace mlw_app {

std::string
toString (BatchKind kind)
{
  return kind == BatchKind::Fit ? "fit" : "track";
}

BatchKind
parseBatchKind (const std::string& text)
{
  if (text == "fit")
    return BatchKind::Fit;
  if (text == "track")
    return BatchKind::Track;
  throw InvalidInputError ("batch kind '" + text + "': expected fit or track");
}

DatasetLayout
parseDatasetLayout (const std::string& text)
{
  if (text == "auto")
    return DatasetLayout::Auto;
  if (text == "bu3dfe")
    return DatasetLayout::Bu3dfe;
  if (text == "bosphorus")
    return DatasetLayout::Bosphorus;
  if (text == "bu4dfe")
    return DatasetLayout::Bu4dfe;
  throw InvalidInputError ("layout '" + text + "': expected auto, bu3dfe, bosphorus or bu4dfe");
}

std::string
toString (DatasetLayout layout)
{
  switch (layout) {
  case DatasetLayout::Bu3dfe: return "bu3dfe";
  case DatasetLayout::Bosphorus: return "bosphorus";
  case DatasetLayout::Bu4dfe: return "bu4dfe";
  default: return "auto";
  }
}

namespace {

/** The first of \a stem + each extension (also gzipped) that is a file; empty when none. */
std::string
firstExisting (const fs::path& folder, const std::string& stem, const std::vector<std::string>& extensions)
{
  for (const std::string& extension : extensions)
    for (const char* gz : {"", ".gz"}) {
      const fs::path candidate = folder / (stem + extension + gz);
      if (fs::is_regular_file (candidate))
        return candidate.string ();
    }
  return std::string ();
}

/** Static scans in subject folders ROOT/SUBJECT/NAME matching \a pattern (group 1 subject, 2 expression). */
std::vector<BatchItem>
scanStatic (const fs::path& root, const std::regex& pattern, const std::vector<std::string>& landmark_extensions)
{
  std::vector<BatchItem> items;
  for (const fs::directory_entry& subject : fs::directory_iterator (root)) {
    if (!subject.is_directory ())
      continue;
    for (const fs::directory_entry& entry : fs::directory_iterator (subject.path ())) {
      const std::string name = entry.path ().filename ().string ();
      std::smatch match;
      if (!entry.is_regular_file () || !std::regex_match (name, match, pattern))
        continue;
      const std::string stem = name.substr (0, name.find ('.'));
      BatchItem item;
      item.id = subject.path ().filename ().string () + "/" + stem;
      item.input = entry.path ().string ();
      item.landmarks = firstExisting (subject.path (), stem, landmark_extensions);
      item.ground_truth = firstExisting (subject.path (), stem + "_gt", {".obj", ".ply", ".off"});
      item.subject = match[1];
      item.expression = match[2];
      items.push_back (item);
    }
  }
  return items;
}

std::vector<BatchItem>
scanSequences (const fs::path& root)
{
  const fs::path landmarks = root / "landmarks", truth = root / "ground_truth";
  std::vector<BatchItem> items;
  for (const SequenceInput& sequence : findSequences (root, {fs::weakly_canonical (landmarks), fs::weakly_canonical (truth)})) {
    BatchItem item;
    item.id = sequence.relative.empty () ? root.filename ().string () : sequence.relative.generic_string ();
    item.input = (root / sequence.relative).string ();
    if (fs::is_directory (landmarks / sequence.relative))
      item.landmarks = (landmarks / sequence.relative).string ();
    if (fs::is_directory (truth / sequence.relative))
      item.ground_truth = (truth / sequence.relative).string ();
    auto part = sequence.relative.begin ();
    if (part != sequence.relative.end ())
      item.subject = (part++)->string ();
    if (part != sequence.relative.end ())
      item.expression = part->string ();
    items.push_back (item);
  }
  return items;
}

} // namespace

std::vector<BatchItem>
scanDataset (const fs::path& given_root, DatasetLayout layout, DatasetLayout& chosen)
{
  if (!fs::is_directory (given_root))
    throw InvalidInputError (given_root.string () + ": not a folder");
  const fs::path root = fs::weakly_canonical (given_root);
  static const std::regex bu3dfe ("^([FM][0-9]{4})_([A-Z]{2}[0-9]{2})[A-Z]{2}_F3D\\.wrl(\\.gz)?$");
  static const std::regex bosphorus ("^(bs[0-9]{3})_(.+)_[0-9]+\\.bnt(\\.gz)?$");
  std::vector<BatchItem> items;
  if (layout == DatasetLayout::Auto || layout == DatasetLayout::Bu3dfe) {
    items = scanStatic (root, bu3dfe, {".bnd", ".lm3", ".txt"});
    chosen = DatasetLayout::Bu3dfe;
  }
  if (items.empty () && (layout == DatasetLayout::Auto || layout == DatasetLayout::Bosphorus)) {
    items = scanStatic (root, bosphorus, {".lm3", ".txt"});
    chosen = DatasetLayout::Bosphorus;
  }
  if (items.empty () && (layout == DatasetLayout::Auto || layout == DatasetLayout::Bu4dfe)) {
    try {
      items = scanSequences (root);
    }
    catch (const InvalidInputError&) {
      if (layout == DatasetLayout::Bu4dfe)
        throw;
    }
    chosen = DatasetLayout::Bu4dfe;
  }
  if (items.empty ())
    throw InvalidInputError (root.string () + ": no " +
                             (layout == DatasetLayout::Auto ? std::string ("BU-3DFE, Bosphorus or BU-4DFE")
                                                            : toString (layout)) +
                             " data (BU-3DFE F0001/F0001_HA03WH_F3D.wrl, Bosphorus bs000/bs000_E_HAPPY_0.bnt, BU-4DFE "
                             "F001/Happy/000.wrl)");
  std::sort (items.begin (), items.end (), [] (const BatchItem& a, const BatchItem& b) { return a.id < b.id; });
  return items;
}

namespace {

const std::vector<std::string> kColumns = {"item", "input", "landmarks", "ground_truth", "subject", "expression"};

/** Rows of a CSV with a header, as column name -> value; FileError for a row of the wrong width. */
std::vector<std::map<std::string, std::string>>
readCsv (const std::string& path, std::vector<std::string>& header, std::vector<int>& line_numbers)
{
  std::istringstream in (readFileBytes (path));
  std::string line;
  std::vector<std::map<std::string, std::string>> rows;
  int number = 0;
  while (std::getline (in, line)) {
    ++number;
    if (!line.empty () && line.back () == '\r')
      line.pop_back ();
    if (line.empty () || line[0] == '#')
      continue;
    const std::vector<std::string> fields = splitCsvRow (line, path, static_cast<std::size_t> (number));
    if (header.empty ()) {
      header = fields;
      continue;
    }
    if (fields.size () != header.size ())
      throw FileError::atLine (path, number, std::to_string (fields.size ()) + " fields where the header has " +
                                               std::to_string (header.size ()));
    std::map<std::string, std::string> row;
    for (std::size_t c = 0; c < fields.size (); ++c)
      row[header[c]] = fields[c];
    rows.push_back (row);
    line_numbers.push_back (number);
  }
  if (header.empty ())
    throw FileError (path, "empty file (a header line naming the columns is needed)");
  return rows;
}

/** \a path without its last extension(s): "F0001/scan.wrl.gz" -> "F0001/scan". */
std::string
withoutExtensions (const fs::path& path)
{
  const std::string name = path.filename ().string ();
  const std::size_t dot = name.find ('.');
  const fs::path stripped = path.parent_path () / (dot == 0 || dot == std::string::npos ? name : name.substr (0, dot));
  return stripped.generic_string ();
}

} // namespace

std::vector<BatchItem>
loadUserManifest (const std::string& path)
{
  std::vector<std::string> header;
  std::vector<int> numbers;
  const auto rows = readCsv (path, header, numbers);
  for (const std::string& column : header)
    if (std::find (kColumns.begin (), kColumns.end (), column) == kColumns.end ())
      throw FileError::atLine (path, 1, "unknown column '" + column + "' (columns: item, input, landmarks, "
                                        "ground_truth, subject, expression)");
  if (std::find (header.begin (), header.end (), "input") == header.end ())
    throw FileError::atLine (path, 1, "no 'input' column");
  const fs::path base = fs::weakly_canonical (fs::absolute (path)).parent_path ();
  const auto resolve = [&] (const std::string& value) {
    return value.empty () ? value : fs::weakly_canonical (base / value).string ();
  };
  std::vector<BatchItem> items;
  for (std::size_t r = 0; r < rows.size (); ++r) {
    auto row = rows[r];
    BatchItem item;
    if (row["input"].empty ())
      throw FileError::atLine (path, numbers[r], "empty input");
    item.input = resolve (row["input"]);
    item.landmarks = resolve (row["landmarks"]);
    item.ground_truth = resolve (row["ground_truth"]);
    item.subject = row["subject"];
    item.expression = row["expression"];
    item.id = row["item"];
    if (item.id.empty ()) {
      // The input's path below the manifest's folder; an input elsewhere is named by its absolute path.
      fs::path relative = fs::path (item.input).lexically_relative (base);
      if (relative.empty () || *relative.begin () == "..")
        relative = fs::path (item.input).relative_path ();
      item.id = withoutExtensions (relative);
    }
    items.push_back (item);
  }
  validateItems (items, path);
  return items;
}

std::string
formatManifest (const std::vector<BatchItem>& items)
{
  std::string text = "item,input,landmarks,ground_truth,subject,expression\n";
  for (const BatchItem& item : items)
    text += csvField (item.id) + "," + csvField (item.input) + "," + csvField (item.landmarks) + "," +
            csvField (item.ground_truth) + "," + csvField (item.subject) + "," + csvField (item.expression) + "\n";
  return text;
}

std::vector<BatchItem>
loadManifest (const std::string& path)
{
  std::vector<std::string> header;
  std::vector<int> numbers;
  const auto rows = readCsv (path, header, numbers);
  if (header != kColumns)
    throw FileError::atLine (path, 1, "not an mlw_batch manifest header (item,input,landmarks,ground_truth,subject,expression)");
  std::vector<BatchItem> items;
  for (auto row : rows)
    items.push_back ({row["item"], row["input"], row["landmarks"], row["ground_truth"], row["subject"], row["expression"]});
  validateItems (items, path);
  return items;
}

void
validateItems (const std::vector<BatchItem>& items, const std::string& source)
{
  if (items.empty ())
    throw InvalidInputError (source + ": no items");
  static const std::regex clean ("^[A-Za-z0-9._-]+(/[A-Za-z0-9._-]+)*$");
  std::set<std::string> seen;
  for (const BatchItem& item : items) {
    bool dots = false;
    for (const fs::path& part : fs::path (item.id))
      dots = dots || part == "." || part == "..";
    if (!std::regex_match (item.id, clean) || dots)
      throw InvalidInputError (source + ": item id '" + item.id + "' is not a clean relative path ([A-Za-z0-9._-] "
                                        "components separated by /)");
    if (!seen.insert (item.id).second)
      throw InvalidInputError (source + ": item '" + item.id + "' appears twice");
  }
  // An item folder inside another's would mix their outputs.
  for (const std::string& id : seen)
    for (std::size_t slash = id.find ('/'); slash != std::string::npos; slash = id.find ('/', slash + 1))
      if (seen.count (id.substr (0, slash)))
        throw InvalidInputError (source + ": item '" + id + "' lies inside item '" + id.substr (0, slash) + "'");
}

Shard
parseShard (const std::string& text)
{
  const std::size_t slash = text.find ('/');
  Shard shard;
  try {
    std::size_t used_index = 0, used_count = 0;
    if (slash == std::string::npos)
      throw std::invalid_argument (text);
    shard.index = std::stoi (text.substr (0, slash), &used_index);
    shard.count = std::stoi (text.substr (slash + 1), &used_count);
    if (used_index != slash || used_count != text.size () - slash - 1)
      throw std::invalid_argument (text);
  }
  catch (const std::exception&) {
    throw InvalidInputError ("shard '" + text + "': expected I/N, e.g. 0/4");
  }
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count)
    throw InvalidInputError ("shard '" + text + "': needs 0 <= I < N");
  return shard;
}

namespace {

int
environmentInteger (const char* name, bool& present)
{
  const char* value = std::getenv (name);
  present = value && *value;
  if (!present)
    return 0;
  char* end = nullptr;
  const long number = std::strtol (value, &end, 10);
  if (*end != '\0' || number < 0 || number > 1000000000L)
    throw InvalidInputError (std::string ("$") + name + " = '" + value + "' is not a task number");
  return static_cast<int> (number);
}

} // namespace

Shard
resolveShard (const std::string& shard_flag, int shards_flag, std::string& source)
{
  if (!shard_flag.empty ()) {
    source = "--shard " + shard_flag;
    return parseShard (shard_flag);
  }
  bool have_id = false, have_count = false, have_min = false;
  const int id = environmentInteger ("SLURM_ARRAY_TASK_ID", have_id);
  if (!have_id) {
    if (shards_flag > 0)
      throw InvalidInputError ("--shards " + std::to_string (shards_flag) +
                               " needs $SLURM_ARRAY_TASK_ID (outside a job array use --shard I/N)");
    source = "all items (no --shard, not in a job array)";
    return Shard ();
  }
  if (shards_flag > 0) {
    source = "$SLURM_ARRAY_TASK_ID = " + std::to_string (id) + " of --shards " + std::to_string (shards_flag);
    return parseShard (std::to_string (id) + "/" + std::to_string (shards_flag));
  }
  const int count = environmentInteger ("SLURM_ARRAY_TASK_COUNT", have_count);
  const int first = environmentInteger ("SLURM_ARRAY_TASK_MIN", have_min);
  if (!have_count)
    throw InvalidInputError ("$SLURM_ARRAY_TASK_ID is set but $SLURM_ARRAY_TASK_COUNT is not: pass --shards N");
  source = "$SLURM_ARRAY_TASK_ID = " + std::to_string (id) + " of $SLURM_ARRAY_TASK_COUNT = " + std::to_string (count);
  return parseShard (std::to_string (id - first) + "/" + std::to_string (count));
}

} // namespace mlw_app
