#pragma once
// The sequence tracking of mlw_track, shared with mlw_batch: motion sequences found in a BU-4DFE-style tree, each
// tracked frame by frame (SequenceTracker) into one output folder, resumably, and summarised.

#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/fitting_options.h>
#include <pcl/mlwave/tracking/sequence_metrics.h>
#include <pcl/mlwave/tracking/sequence_tracker.h>

#include <cmath>
#include <filesystem>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace pcl {
namespace mlwave {
class MultilinearWaveletFitter;
}
} // namespace pcl

namespace mlw_app {

/** One input frame: its number (the digits before the first dot) and file. */
struct FrameFile
{
  int number = 0;
  std::string stem;  ///< "000": names the outputs
  std::filesystem::path path;
};

/** One sequence: frames in numeric order, where its landmarks and ground truth are, and its name. */
struct SequenceInput
{
  /** The folder relative to the input root ("" for a single sequence). */
  std::filesystem::path relative;
  std::vector<FrameFile> frames;
  /** Shown in messages and the summary: "F001/Happy". */
  std::string name;
  /** Folders searched for NNN.bnd/.lm3/.txt before the frame's own folder. */
  std::vector<std::filesystem::path> landmark_dirs;
  /** NNN.obj ground-truth meshes (scan frame); empty when there is none. */
  std::filesystem::path ground_truth_dir;
};

/** The frame meshes directly inside \a folder, sorted by number (1 < 10); two files for one number is an error. */
std::vector<FrameFile>
framesIn (const std::filesystem::path& folder);

/** Every folder under \a root holding frames (root itself when it does), sorted by relative path, leaving out
  * \a excluded (canonical paths: landmark, ground-truth and output trees). Throws InvalidInputError when there is
  * none. Only relative and frames are set. */
std::vector<SequenceInput>
findSequences (const std::filesystem::path& root, const std::vector<std::filesystem::path>& excluded);

/** The summary of one sequence: the library's metrics (tracking/sequence_metrics.h) and what this run did. */
struct SequenceSummary : pcl::mlwave::SequenceMetrics
{
  std::string name;
  int frames = 0;
  double wall_seconds_per_frame = std::nan ("");    ///< this run: load + fit + write
  int frames_this_run = 0;
  bool has_ground_truth = false;
};

struct TrackSettings
{
  std::string tool = "mlw_track";  ///< names the messages
  std::string model_path;
  std::string config_path;
  pcl::mlwave::FittingOptions fit;
  pcl::mlwave::TrackingOptions track;
  std::string landmark_mapping;  ///< empty: by landmark format (fit_support's defaultLandmarkMapping)
  /** The pose search of a first frame without landmarks: the config's `initialisation:` section (mlw_track
    * --occluded turns its occlusion-aware retry on). */
  pcl::mlwave::AutomaticInitialisationOptions initialisation;
  bool resume = true;
  /** Resuming where the folder's tracking.yaml records other settings: refit every frame (true) instead of refusing. */
  bool force = false;
  bool quiet = false;
  int stop_after = 0;  ///< testing: SIGKILL itself after this many frames of this process (0: never)
};

/** settings.fit, settings.track and settings.initialisation from the launch config settings.config_path (`fit:` with
  * temporal_weight 1 by default, `track:` identity_frames and landmark_mapping, `initialisation:`); unknown keys are
  * errors. A retry already turned on in settings.initialisation (--occluded) stays on. */
void
loadTrackConfig (TrackSettings& settings);

/** Tracks \a sequence into \a out_dir (NNN.obj, NNN.weights.txt.gz, NNN.transform.txt, NNN.landmarks.txt,
  * frames.csv, tracking.yaml), resuming after the frames in frames.csv when settings.resume.
  *
  * Holds an exclusive lock (flock) on out_dir/.mlw_track.lock while it runs: a second run on the same folder fails
  * at once with InvalidInputError naming the folder. Resuming where tracking.yaml records other settings than
  * \a settings throws InvalidInputError (nothing written) unless settings.force, which refits every frame. A sequence
  * whose frames have no landmark file at all starts from the automatic initialisation of its first frame. */
SequenceSummary
trackSequence (const SequenceInput& sequence, const std::filesystem::path& out_dir,
               const pcl::mlwave::MultilinearWaveletFitter& fitter, const TrackSettings& settings);

/** summary.yaml of \a summaries. */
std::string
formatSummary (const std::vector<SequenceSummary>& summaries, const TrackSettings& settings);

void
printSummary (std::ostream& out, const SequenceSummary& summary, const std::string& tool = "mlw_track");

/** \a text as a double-quoted YAML scalar. */
std::string
yamlString (const std::string& text);

/** \a value with \a precision significant digits; "nan" for NaN and infinities. */
std::string
formatNumber (double value, int precision = 6);

} // namespace mlw_app
