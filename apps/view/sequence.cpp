#include "sequence.h"

#include <pcl/mlwave/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/mesh_io.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

namespace pcl {
namespace mlwave {
namespace view {

namespace {

std::string_view
trim (std::string_view text)
{
  while (!text.empty () && (text.front () == ' ' || text.front () == '\t'))
    text.remove_prefix (1);
  while (!text.empty () && (text.back () == ' ' || text.back () == '\t' || text.back () == '\r'))
    text.remove_suffix (1);
  return text;
}

/** Splits one CSV row; a field may be quoted ("a, b"), with "" for a quote inside. */
std::vector<std::string>
splitRow (std::string_view line, const std::string& source, std::size_t line_number)
{
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size (); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size () && line[i + 1] == '"') {
        field += '"';
        ++i;
      }
      else if (c == '"')
        quoted = false;
      else
        field += c;
    }
    else if (c == '"')
      quoted = true;
    else if (c == ',') {
      fields.emplace_back (trim (field));
      field.clear ();
    }
    else
      field += c;
  }
  if (quoted)
    throw FileError::atLine (source, line_number, "unterminated quoted field");
  fields.emplace_back (trim (field));
  return fields;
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

/** The frame number of a name such as "012.obj" or "7.ply.gz", or -1 when it is not a frame mesh. */
int
frameNumberOf (const std::string& name)
{
  const std::size_t dot = name.find ('.');
  if (dot == std::string::npos || dot > 9 || !allDigits (std::string_view (name).substr (0, dot)))
    return -1;
  const std::string extension = formatExtension (name);
  const std::string rest = lowerCase (name.substr (dot));
  const auto readable = readableMeshExtensions ();
  if (std::find (readable.begin (), readable.end (), extension) == readable.end () ||
      (rest != extension && rest != extension + ".gz"))
    return -1;
  return std::stoi (name.substr (0, dot));
}

} // namespace

std::map<int, FrameRecord>
parseFramesCsv (std::string_view text, const std::string& source)
{
  if (text.find ('\0') != std::string_view::npos)
    throw FileError (source, "binary data in a CSV file");
  std::map<int, FrameRecord> records;
  std::vector<std::string> header;
  int frame_column = -1, status_column = -1, rms_column = -1;
  std::size_t line_number = 0;
  while (!text.empty ()) {
    const std::size_t end = std::min (text.find ('\n'), text.size ());
    const std::string_view line = trim (text.substr (0, end));
    text.remove_prefix (std::min (end + 1, text.size ()));
    ++line_number;
    if (line.empty ())
      continue;
    std::vector<std::string> fields = splitRow (line, source, line_number);
    if (header.empty ()) {
      header = std::move (fields);
      for (std::size_t c = 0; c < header.size (); ++c) {
        const std::string name = lowerCase (header[c]);
        if (name == "frame")
          frame_column = static_cast<int> (c);
        else if (name == "status")
          status_column = static_cast<int> (c);
        else if (name == "rms_mm")
          rms_column = static_cast<int> (c);
      }
      if (frame_column < 0)
        throw FileError::atLine (source, line_number, "the header has no 'frame' column");
      continue;
    }
    if (fields.size () != header.size ())
      throw FileError::atLine (source, line_number,
                               std::to_string (fields.size ()) + " fields where the header has " +
                                   std::to_string (header.size ()));
    FrameRecord record;
    const std::string& frame = fields[static_cast<std::size_t> (frame_column)];
    const auto parsed = std::from_chars (frame.data (), frame.data () + frame.size (), record.frame);
    if (!allDigits (frame) || parsed.ec != std::errc () || parsed.ptr != frame.data () + frame.size ())
      throw FileError::atLine (source, line_number, "frame '" + frame + "' is not a frame number");
    if (status_column >= 0)
      record.status = fields[static_cast<std::size_t> (status_column)];
    if (rms_column >= 0 && record.ok ()) {
      const std::string& rms = fields[static_cast<std::size_t> (rms_column)];
      if (!rms.empty () && lowerCase (rms) != "nan") {
        double value = 0.0;
        const auto result = std::from_chars (rms.data (), rms.data () + rms.size (), value);
        if (result.ec != std::errc () || result.ptr != rms.data () + rms.size () || !std::isfinite (value) ||
            value < 0.0)
          throw FileError::atLine (source, line_number, "rms_mm '" + rms + "' is not a distance in mm");
        record.rms_mm = value;
      }
    }
    if (!records.emplace (record.frame, record).second)
      throw FileError::atLine (source, line_number, "frame " + frame + " appears twice");
  }
  if (header.empty ())
    throw FileError (source, "empty file");
  return records;
}

std::map<int, FrameRecord>
loadFramesCsv (const std::string& path)
{
  return parseFramesCsv (readFileBytes (path), path);
}

std::vector<FrameFiles>
listFrameFiles (const std::string& directory)
{
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_directory (directory, error))
    throw FileError (directory, "not a folder");
  std::map<int, FrameFiles> frames;
  for (fs::directory_iterator it (directory, error), end; !error && it != end; it.increment (error)) {
    if (!it->is_regular_file (error))
      continue;
    const std::string name = it->path ().filename ().string ();
    const int frame = frameNumberOf (name);
    if (frame < 0)
      continue;
    FrameFiles files;
    files.frame = frame;
    files.mesh = it->path ().string ();
    const fs::path landmarks = it->path ().parent_path () / (name.substr (0, name.find ('.')) + ".landmarks.txt");
    if (fs::is_regular_file (landmarks, error))
      files.landmarks = landmarks.string ();
    const auto [where, inserted] = frames.emplace (frame, files);
    if (!inserted)
      throw FileError (directory, "two meshes for frame " + std::to_string (frame) + ": " +
                                      fs::path (where->second.mesh).filename ().string () + " and " + name);
  }
  if (error)
    throw FileError (directory, "cannot list the folder: " + error.message ());
  if (frames.empty ())
    throw FileError (directory, "no frame meshes (named by frame number: 000.obj, 001.obj, ... or .ply)");
  std::vector<FrameFiles> result;
  result.reserve (frames.size ());
  for (auto& [frame, files] : frames)
    result.push_back (std::move (files));
  return result;
}

SequenceSource::SequenceSource (const std::string& directory) : directory_ (directory)
{
  std::vector<FrameFiles> all = listFrameFiles (directory);
  const std::filesystem::path csv = std::filesystem::path (directory) / "frames.csv";
  std::error_code error;
  if (std::filesystem::is_regular_file (csv, error))
    records_ = loadFramesCsv (csv.string ());
  for (FrameFiles& files : all) {
    const FrameRecord* found = record (files.frame);
    if (found && !found->ok ())
      ++skipped_;
    else
      frames_.push_back (std::move (files));
  }
  if (frames_.empty ())
    throw FileError (csv.string (), "every frame of the sequence was skipped by the tracker");
  load (0);
}

std::vector<int>
SequenceSource::frames () const
{
  std::vector<int> numbers;
  for (const FrameFiles& files : frames_)
    numbers.push_back (files.frame);
  return numbers;
}

const FrameRecord*
SequenceSource::record (int frame) const
{
  const auto found = records_.find (frame);
  return found == records_.end () ? nullptr : &found->second;
}

void
SequenceSource::selectFrame (int frame)
{
  for (std::size_t k = 0; k < frames_.size (); ++k)
    if (frames_[k].frame == frame) {
      load (k);
      return;
    }
  const FrameRecord* found = record (frame);
  if (found && !found->ok ())
    throw InvalidInputError ("frame " + std::to_string (frame) + " of " + directory_ +
                             " was skipped by the tracker (status '" + found->status + "')");
  throw InvalidInputError ("no frame " + std::to_string (frame) + " in " + directory_ + " (frames " +
                           std::to_string (frames_.front ().frame) + " to " + std::to_string (frames_.back ().frame) +
                           ")");
}

void
SequenceSource::load (std::size_t index)
{
  const FrameFiles& files = frames_[index];
  Scene scene;
  scene.fit = loadMesh (files.mesh);
  if (scene.fit.numVertices () == 0)
    throw FileError (files.mesh, "the frame mesh has no vertices");
  if (!files.landmarks.empty ())
    scene.fit_landmarks = loadLandmarks (files.landmarks);
  char line[160];
  std::snprintf (line, sizeof (line), "frame %d   (%zu of %zu%s)", files.frame, index + 1, frames_.size (),
                 skipped_ ? (", " + std::to_string (skipped_) + " skipped").c_str () : "");
  scene.caption.push_back (line);
  const FrameRecord* found = record (files.frame);
  if (found && std::isfinite (found->rms_mm))
    std::snprintf (line, sizeof (line), "residual %.3f mm rms", found->rms_mm);
  else
    std::snprintf (line, sizeof (line), "residual n/a");
  scene.caption.push_back (line);
  scene.caption.push_back (std::filesystem::path (files.mesh).filename ().string () +
                           (playing_ ? "   playing" : "   paused"));
  scene_ = std::move (scene);
  current_ = index;
}

std::vector<KeyBinding>
SequenceSource::keyBindings () const
{
  return {{"space", "play or pause"}, {"Left Right", "previous or next frame"}, {"Home End", "first or last frame"}};
}

bool
SequenceSource::handleKey (const std::string& key)
{
  std::size_t next = current_;
  if (key == "space") {
    playing_ = !playing_;
  }
  else if (key == "Right")
    next = (current_ + 1) % frames_.size ();
  else if (key == "Left")
    next = (current_ + frames_.size () - 1) % frames_.size ();
  else if (key == "Home")
    next = 0;
  else if (key == "End")
    next = frames_.size () - 1;
  else
    return false;
  if (key != "space")
    playing_ = false;
  load (next);
  return true;
}

bool
SequenceSource::advance ()
{
  if (!playing_ || frames_.size () < 2)
    return false;
  load ((current_ + 1) % frames_.size ());
  return true;
}

} // namespace view
} // namespace mlwave
} // namespace pcl
