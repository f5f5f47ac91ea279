#pragma once
// Sequence mode: a folder of per-frame meshes named by frame number (000.obj, 001.obj, ... or .ply) and an
// optional frames.csv of per-frame results, as mlw_track writes them.

#include "scene_source.h"

#include <pcl/mlwave/io/sequence_io.h>

#include <limits>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace pcl {
namespace mlwave {
namespace view {

/** \brief One row of frames.csv (pcl/mlwave/io/sequence_io.h). A frame whose status is not "ok" was skipped. */
using FrameRecord = TrackedFrame;

/** \brief Parses frames.csv (pcl::mlwave::parseFramesCsv: a `frame` column is required, the others are read when
  * present, unknown ones ignored), by frame number. Throws FileError with the line as that reader does. */
std::map<int, FrameRecord>
parseFramesCsv (std::string_view text, const std::string& source);

std::map<int, FrameRecord>
loadFramesCsv (const std::string& path);

/** \brief A frame's files in a sequence folder. */
struct FrameFiles
{
  int frame = 0;
  std::string mesh;
  std::string landmarks;  ///< NNN.landmarks.txt beside the mesh, or empty
};

/** \brief The frame meshes of \a directory (names that are a frame number and a mesh extension: 7.obj,
  * 012.ply, 013.obj.gz), in numeric order (2 before 10). Throws FileError when \a directory is not a folder, holds
  * no frame mesh, or holds two meshes for one frame. */
std::vector<FrameFiles>
listFrameFiles (const std::string& directory);

/** \brief Mean over vertices of |x_{t+1} - 2 x_t + x_{t-1}| (mm) for every frame of \a frames (3 x vertices each)
  * but the first and last, NaN there and wherever the three frames' vertex counts differ: the jitter mlw_track's
  * summary reports per sequence, per frame. */
std::vector<double>
frameJitter (const std::vector<Eigen::Matrix3Xd>& frames);

/** \brief Plays a sequence folder: space plays and pauses, the arrows step, frames the tracker skipped (status
  * other than ok in frames.csv) are left out. The caption shows the frame number and its residual; a plot under the
  * view the residual (frames.csv rms_mm) and the jitter (frameJitter of the frame meshes, every frame read once at
  * the start) of every played frame, the current one marked. */
class SequenceSource : public SceneSource
{
public:
  /** \brief Lists \a directory and loads its first frame; throws FileError as listFrameFiles and
    * loadFramesCsv do, and when every frame was skipped. */
  explicit SequenceSource (const std::string& directory);

  /** \brief Colours every frame by its distance to the ground truth of the same frame number in \a directory
    * (NNN.obj or any mesh listFrameFiles finds there, in the frames' coordinates, as mlw_synth writes
    * ground_truth/F001/Happy), with the caption's face line (regionSummary); a frame without one stays plain.
    * Throws FileError as listFrameFiles does. */
  void setGroundTruth (const std::string& directory);

  const Scene& scene () const override { return scene_; }
  std::vector<KeyBinding> keyBindings () const override;
  bool handleKey (const std::string& keysym) override;
  bool playing () const override { return playing_; }
  bool advance () override;
  void pause () override { playing_ = false; }

  /** \brief The frame numbers that are played, in order. */
  std::vector<int> frames () const;
  int currentFrame () const { return frames_[current_].frame; }
  /** \brief Shows frame number \a frame; throws InvalidInputError naming the frames there are when it is not
    * one of them (or was skipped by the tracker). */
  void selectFrame (int frame);
  /** \brief The csv record of \a frame, or nullptr. */
  const FrameRecord* record (int frame) const;

private:
  void load (std::size_t index);

  std::string directory_;
  std::vector<FrameFiles> frames_;  ///< the played ones
  std::map<int, FrameRecord> records_;
  std::map<int, std::string> ground_truth_;  ///< frame number -> mesh
  ScenePlot plot_;
  std::size_t skipped_ = 0;
  std::size_t current_ = 0;
  bool playing_ = false;
  Scene scene_;
};

} // namespace view
} // namespace mlwave
} // namespace pcl
