#include "sequence.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/sequence_io.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <system_error>

namespace pcl {
namespace mlwave {
namespace view {

std::map<int, FrameRecord>
parseFramesCsv (std::string_view text, const std::string& source)
{
  std::map<int, FrameRecord> records;
  for (TrackedFrame& frame : pcl::mlwave::parseFramesCsv (text, source).frames) {
    const int number = frame.frame;
    records.emplace (number, std::move (frame));  // numbers are unique: the reader refuses a frame twice
  }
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
    const int frame = frameNumber (name);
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
  // The plot: the tracker's residual per played frame, and the jitter of the meshes themselves.
  ScenePlot::Series residual {"residual rms", {}, {0, 190, 255}};
  for (const FrameFiles& files : frames_) {
    const FrameRecord* found = record (files.frame);
    residual.values.push_back (found ? found->rms_mm : std::numeric_limits<double>::quiet_NaN ());
  }
  if (std::any_of (residual.values.begin (), residual.values.end (), [] (double v) { return std::isfinite (v); }))
    plot_.series.push_back (std::move (residual));
  if (frames_.size () >= 3) {
    std::vector<Eigen::Matrix3Xd> vertices;
    for (const FrameFiles& files : frames_)
      vertices.push_back (loadMesh (files.mesh).vertices);
    ScenePlot::Series jitter {"jitter", frameJitter (vertices), palette::kDataLandmark};
    if (std::any_of (jitter.values.begin (), jitter.values.end (), [] (double v) { return std::isfinite (v); }))
      plot_.series.push_back (std::move (jitter));
  }
  load (0);
}

void
SequenceSource::setGroundTruth (const std::string& directory)
{
  ground_truth_.clear ();
  for (const FrameFiles& files : listFrameFiles (directory))
    ground_truth_[files.frame] = files.mesh;
  load (current_);
}

std::vector<double>
frameJitter (const std::vector<Eigen::Matrix3Xd>& frames)
{
  std::vector<double> jitter (frames.size (), std::numeric_limits<double>::quiet_NaN ());
  for (std::size_t t = 1; t + 1 < frames.size (); ++t) {
    const Eigen::Index n = frames[t].cols ();
    if (n == 0 || frames[t - 1].cols () != n || frames[t + 1].cols () != n)
      continue;
    jitter[t] = (frames[t + 1] - 2.0 * frames[t] + frames[t - 1]).colwise ().norm ().mean ();
  }
  return jitter;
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
  if (const auto truth = ground_truth_.find (files.frame); truth != ground_truth_.end ()) {
    const Mesh reference = loadMesh (truth->second);
    if (reference.numVertices () == 0)
      throw FileError (truth->second, "the ground truth has no vertices");
    scene.fit_scalars = distancesToData (scene.fit.vertices, reference);
    if (scene.fit.hasMask ())
      for (Eigen::Index v = 0; v < scene.fit_scalars.size (); ++v)
        if (scene.fit.mask[static_cast<std::size_t> (v)])
          scene.fit_scalars[v] = std::numeric_limits<double>::quiet_NaN ();
    scene.scalar_name = "distance to the ground truth";
    scene.histogram_vertices = measuredVertices (scene.fit);
    scene.caption.push_back ("colour: distance to the ground truth " +
                             std::filesystem::path (truth->second).filename ().string () + " (exact, to the surface)");
    for (const std::string& line : regionSummary (scene.fit_scalars, scene.histogram_vertices, {}, 10.0))
      scene.caption.push_back (line);
  }
  scene.plot = plot_;
  scene.plot.marker = static_cast<int> (index);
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
