// The sequence tracking of mlw_track, shared with mlw_batch: sequence discovery (BU-4DFE layout), resumable
// frame-by-frame tracking with SequenceTracker into one output folder, and the per-sequence summary.
#include "sequence_tracking.h"
#include "app_support.h"
#include "fit_support.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/face_openings.h>
#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/fit_evaluation.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/fit_result_io.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/sequence_io.h>
#include <pcl/mlwave/common/launch_config.h>
#include <pcl/mlwave/common/progress_bar.h>
#include <pcl/mlwave/common/statistics.h>
#include <pcl/mlwave/tracking/sequence_metrics.h>
#include <pcl/mlwave/tracking/sequence_tracker.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

using namespace pcl::mlwave;
namespace fs = std::filesystem;

namespace mlw_app {

/** The frame meshes directly inside \a folder, sorted by number; two files for one number is an error. */
std::vector<FrameFile>
framesIn (const fs::path& folder)
{
  std::vector<FrameFile> frames;
  for (const fs::directory_entry& entry : fs::directory_iterator (folder)) {
    if (!entry.is_regular_file ())
      continue;
    FrameFile frame;
    frame.number = frameNumber (entry.path ().filename ().string (), &frame.stem);
    if (frame.number < 0)
      continue;
    frame.path = entry.path ();
    frames.push_back (frame);
  }
  std::sort (frames.begin (), frames.end (), [] (const FrameFile& a, const FrameFile& b) { return a.number < b.number; });
  for (std::size_t k = 1; k < frames.size (); ++k)
    if (frames[k].number == frames[k - 1].number)
      throw InvalidInputError (folder.string () + ": two files for frame " + std::to_string (frames[k].number) + ": " +
                               frames[k - 1].path.filename ().string () + " and " + frames[k].path.filename ().string ());
  return frames;
}

/** Every folder under \a root holding frames (root itself when it does), leaving out the landmark, ground-truth
  * and output trees. */
std::vector<SequenceInput>
findSequences (const fs::path& root, const std::vector<fs::path>& excluded)
{
  if (!fs::is_directory (root))
    throw InvalidInputError (root.string () + ": not a folder");
  std::vector<SequenceInput> sequences;
  std::vector<fs::path> pending = {root};
  while (!pending.empty ()) {
    const fs::path folder = pending.back ();
    pending.pop_back ();
    std::vector<FrameFile> frames = framesIn (folder);
    if (!frames.empty ()) {
      sequences.push_back ({fs::relative (folder, root), std::move (frames)});
      if (sequences.back ().relative == ".")
        sequences.back ().relative.clear ();
      continue;
    }
    for (const fs::directory_entry& entry : fs::directory_iterator (folder)) {
      if (!entry.is_directory ())
        continue;
      const fs::path canonical = fs::weakly_canonical (entry.path ());
      if (std::find (excluded.begin (), excluded.end (), canonical) == excluded.end ())
        pending.push_back (entry.path ());
    }
  }
  std::sort (sequences.begin (), sequences.end (),
             [] (const SequenceInput& a, const SequenceInput& b) { return a.relative < b.relative; });
  if (sequences.empty ())
    throw InvalidInputError (root.string () + ": no frames (meshes named by frame number: 000.wrl, 001.wrl, ...)");
  return sequences;
}

namespace {

/** The landmark file of a frame: in \a landmark_dirs or next to the frame; empty when none. */
std::string
findLandmarkFile (const FrameFile& frame, const std::vector<fs::path>& landmark_dirs)
{
  std::vector<fs::path> folders = landmark_dirs;
  folders.push_back (frame.path.parent_path ());
  for (const fs::path& folder : folders)
    for (const char* extension : {".bnd", ".lm3", ".txt"}) {
      const fs::path candidate = folder / (frame.stem + extension);
      if (fs::is_regular_file (candidate))
        return candidate.string ();
    }
  return std::string ();
}

} // namespace

std::string
formatNumber (double value, int precision)
{
  if (!std::isfinite (value))
    return "nan";
  std::ostringstream out;
  out << std::setprecision (precision) << value;
  return out.str ();
}

namespace {

/** Reads a frames.csv written by mlw_track (pcl/mlwave/io/sequence_io.h): FileError naming the line otherwise. */
std::vector<TrackedFrame>
loadTrackedFrames (const std::string& path)
{
  FramesCsv csv = loadFramesCsv (path);
  if (csv.columns != framesCsvColumns ())
    throw FileError::atLine (path, 1, "not an mlw_track frames.csv header");
  return std::move (csv.frames);
}

/** Ground-truth error, jitter and identity drift of a sequence's fitted frames, from the files on disk (so that
  * a resumed run measures all of them). */
void
measureSequence (SequenceSummary& summary, const MultilinearWaveletModel& model, const FittingOptions& options,
                 const fs::path& out_dir, const std::vector<FrameFile>& frames, const std::vector<TrackedFrame>& rows,
                 const fs::path& gt_dir)
{
  const FaceTemplate& face = model.getFaceTemplate ();
  std::vector<Eigen::Index> unmasked;
  for (Eigen::Index g = 0; g < static_cast<Eigen::Index> (face.mask ().size ()); ++g)
    if (!face.isMasked (g))
      unmasked.push_back (g);
  const auto select = [&] (const Eigen::Matrix3Xd& vertices) {
    Eigen::Matrix3Xd chosen (3, static_cast<Eigen::Index> (unmasked.size ()));
    for (std::size_t k = 0; k < unmasked.size (); ++k)
      chosen.col (static_cast<Eigen::Index> (k)) = vertices.col (unmasked[k]);
    return chosen;
  };
  std::map<int, const FrameFile*> by_number;
  for (const FrameFile& frame : frames)
    by_number[frame.number] = &frame;

  std::vector<int> numbers;
  std::vector<Eigen::Matrix3Xd> fitted;
  std::vector<Eigen::Matrix3Xd> identity_shapes;
  std::vector<Eigen::Matrix3Xd> truths;  // ground-truth vertices per fitted frame (empty where none)
  std::optional<TruthAnchors> anchors;   // on the first fitted frame's truth
  const Eigen::MatrixXd& neutral_expression = model.getCoefficients ().expression_mean;
  summary.has_ground_truth = !gt_dir.empty ();
  for (const TrackedFrame& row : rows) {
    if (!row.ok ())
      continue;
    const FrameFile& frame = *by_number.at (row.frame);
    const std::string base = (out_dir / frame.stem).string ();
    const FitWeights weights = loadFitWeights (base + ".weights.txt.gz");
    const SimilarityTransform similarity = loadSimilarity (base + ".transform.txt");
    numbers.push_back (row.frame);
    const Eigen::Matrix3Xd shape = similarity.apply (model.synthesise (weights.identity, weights.expression));
    fitted.push_back (select (shape));
    identity_shapes.push_back (select (model.synthesise (weights.identity, neutral_expression)));
    truths.emplace_back ();
    if (!summary.has_ground_truth)
      continue;
    FrameMeasure measure;
    measure.frame = row.frame;
    const fs::path gt = gt_dir / (frame.stem + ".obj");
    if (fs::is_regular_file (gt)) {
      const Mesh truth = loadMesh (gt.string ());
      const TriangleMeshSearch truth_search (truth);
      truths.back () = truth.vertices;
      if (!anchors)
        anchors = anchorOnTruth (fitted.back (), truth_search, truth.vertices.cols ());
      // The vertices with a correspondence, as mlw_eval fit counts them: the surface term's test on the fitted
      // shape against the frame's scan.
      Mesh scan = loadMesh (frame.path.string ());
      scan.convertTo (LengthUnit::Millimetre);
      const std::vector<std::uint8_t> paired =
        surfaceCorrespondenceFlags (face, shape, FittingTarget::fromMesh (scan), options);
      std::vector<std::uint8_t> paired_unmasked;
      paired_unmasked.reserve (unmasked.size ());
      for (Eigen::Index g : unmasked)
        paired_unmasked.push_back (paired[static_cast<std::size_t> (g)]);
      measure = groundTruthMeasure (row.frame, truth_search.distances (fitted.back ()), paired_unmasked);
    }
    summary.measures.push_back (measure);
  }
  if (summary.has_ground_truth)
    summariseGroundTruth (summary);
  summary.jitter_mm = sequenceJitter (numbers, fitted);
  // The ground truth's own acceleration (head motion and expression) against the fit's, at the same surface points
  // and on the frames that have a truth of the anchor frame's vertex order.
  if (anchors) {
    std::vector<Eigen::Matrix3Xd> fitted_at_anchors (fitted.size ()), truth_at_anchors (fitted.size ());
    for (std::size_t k = 0; k < fitted.size (); ++k) {
      truth_at_anchors[k] = pointsOnTruth (*anchors, truths[k]);
      if (truth_at_anchors[k].cols () > 0)
        fitted_at_anchors[k] = anchoredVertices (*anchors, fitted[k]);
    }
    summary.anchored_jitter_mm = sequenceJitter (numbers, fitted_at_anchors);
    summary.ground_truth_jitter_mm = sequenceJitter (numbers, truth_at_anchors);
    summary.jitter_vertices = static_cast<int> (anchors->vertices.size ());
  }
  const IdentityDrift drift = identityDrift (identity_shapes);
  summary.identity_drift_rms_mm = drift.rms_mm;
  summary.identity_drift_max_mm = drift.max_mm;
}

} // namespace

std::string
yamlString (const std::string& text)
{
  std::string quoted = "\"";
  for (char c : text)
    quoted += c == '"' || c == '\\' ? std::string ("\\") + c : std::string (1, c);
  return quoted + "\"";
}

namespace {

/** An exclusive flock on FOLDER/.mlw_track.lock for the life of the object: two runs writing one sequence's folder
  * would interleave frames of different settings in one record. The kernel drops the lock when the process dies. */
class OutputFolderLock
{
public:
  OutputFolderLock (const fs::path& folder, const std::string& tool)
  {
    const std::string path = (folder / ".mlw_track.lock").string ();
    fd_ = ::open (path.c_str (), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw FileError (path, std::string ("cannot open the lock file: ") + std::strerror (errno));
    if (::flock (fd_, LOCK_EX | LOCK_NB) != 0) {
      const int error = errno;
      ::close (fd_);
      if (error == EWOULDBLOCK)
        throw InvalidInputError (folder.string () + ": another " + tool +
                                 " run is writing this output folder (it holds " + path + "); wait for it or use another --output");
      throw FileError (path, std::string ("cannot lock: ") + std::strerror (error));
    }
  }
  ~OutputFolderLock () { ::close (fd_); }
  OutputFolderLock (const OutputFolderLock&) = delete;
  OutputFolderLock& operator= (const OutputFolderLock&) = delete;

private:
  int fd_ = -1;
};

/** FNV-1a of \a text: names the config's contents in tracking.yaml. */
std::string
checksum (const std::string& text)
{
  std::uint64_t hash = 1469598103934665603ull;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  std::ostringstream out;
  out << std::hex << std::setw (16) << std::setfill ('0') << hash;
  return out.str ();
}

/** tracking.yaml: everything a frame's fit depends on besides its input (the config by path and contents). */
std::string
trackingSettingsText (const TrackSettings& settings)
{
  std::ostringstream text;
  const std::string config_bytes = fs::is_regular_file (settings.config_path) ? readFileBytes (settings.config_path) : "";
  text << std::setprecision (17) << "model: " << yamlString (settings.model_path)
       << "\nconfig: " << yamlString (settings.config_path) << "\nconfig_fnv1a: " << checksum (config_bytes)
       << "\ntemporal_weight: " << settings.fit.temporal_weight << "\nidentity_frames: " << settings.track.identity_frames
       << "\nthreads: " << settings.fit.threads << "\nlandmark_mapping: " << yamlString (settings.landmark_mapping)
       << "\ndegraded_median_factor: " << settings.track.degraded_median_factor
       << "\ndegraded_median_jump_mm: " << settings.track.degraded_median_jump_mm
       << "\ndegraded_coverage_drop: " << settings.track.degraded_coverage_drop
       << "\nreinitialise_degraded: " << (settings.track.reinitialise_degraded ? "true" : "false") << "\n";
  if (settings.initialisation.occlusion_retry)  // only when set: earlier tracking.yaml files stay valid
    text << "occluded: true\n";
  return text.str ();
}

/** The first line where \a recorded and \a now differ, as "recorded 'a', now 'b'". */
std::string
firstDifference (const std::string& recorded, const std::string& now)
{
  if (recorded.empty ())
    return "no record of them";
  std::istringstream a (recorded), b (now);
  std::string line_a, line_b;
  while (true) {
    const bool more_a = static_cast<bool> (std::getline (a, line_a));
    const bool more_b = static_cast<bool> (std::getline (b, line_b));
    if (!more_a && !more_b)
      return "they differ";
    if (!more_a)
      line_a.clear ();
    if (!more_b)
      line_b.clear ();
    if (line_a != line_b)
      return "recorded '" + line_a + "', now '" + line_b + "'";
  }
}

/** The fit of one frame written: mesh last, so that a mesh on disk means the frame's files are complete. */
void
saveFrame (const fs::path& out_dir, const FrameFile& frame, const MultilinearWaveletFitter& fitter,
           const FitResult& result, const LandmarkSet& landmarks)
{
  const std::string base = (out_dir / frame.stem).string ();
  saveFitWeights (base + ".weights.txt.gz", {result.identity_weights, result.expression_weights});
  saveSimilarity (base + ".transform.txt", result.similarity);
  // The model's landmarks at the frame's own names, for comparison with them; without any (BU-4DFE ships none),
  // every template landmark on the fitted face, as mlw_fit writes without --landmarks: the detected landmarks.
  saveLandmarks (base + ".landmarks.txt", fitter.reportedLandmarks (result.fitted_vertices, landmarks));
  // The same clean mesh as mlw_fit's default: eye and mouth openings kept, the other masked vertices filled.
  Mesh mesh = outputMesh (fitter.getModel ().getFaceTemplate (), result.fitted_vertices, HoleMode::Keep);
  mesh.unit = LengthUnit::Millimetre;
  saveMesh (base + ".obj", mesh);
}

int frames_this_process = 0;  // frames fitted in this run, for --stop-after

} // namespace

SequenceSummary
trackSequence (const SequenceInput& sequence, const fs::path& out_dir, const MultilinearWaveletFitter& fitter,
               const TrackSettings& settings)
{
  const std::string& kTool = settings.tool;
  SequenceSummary summary;
  summary.name = sequence.name;
  summary.frames = static_cast<int> (sequence.frames.size ());
  fs::create_directories (out_dir);
  const OutputFolderLock lock (out_dir, kTool);
  const std::string csv_path = (out_dir / "frames.csv").string ();

  SequenceTracker tracker (fitter, settings.track);
  std::vector<TrackedFrame> rows;
  std::size_t next = 0;
  // What the results depend on besides the frames: a resume must fit with exactly these.
  const std::string settings_text = trackingSettingsText (settings);
  const std::string settings_path = (out_dir / "tracking.yaml").string ();
  bool resuming = settings.resume && fs::is_regular_file (csv_path);
  if (resuming) {
    const std::string recorded = fs::is_regular_file (settings_path) ? readFileBytes (settings_path) : std::string ();
    if (recorded != settings_text) {
      if (!settings.force)
        throw InvalidInputError (
          settings_path + ": the frames in " + csv_path + " were fitted with other settings (" +
          firstDifference (recorded, settings_text) +
          "); resuming would mix them: rerun with the same settings, or with --force to refit every frame");
      std::cerr << kTool << ": " << summary.name << ": other settings than " << settings_path
                << " records: --force refits every frame\n";
      resuming = false;
    }
  }
  // A sequence without any landmark file (BU-4DFE ships none) starts from the automatic initialisation of its first
  // frame (fitting/automatic_initialisation.h); a first frame that holds no face is skipped like a bad frame.
  bool any_landmarks = false;
  for (const FrameFile& frame : sequence.frames)
    any_landmarks = any_landmarks || !findLandmarkFile (frame, sequence.landmark_dirs).empty ();
  if (!any_landmarks && !resuming && !settings.quiet)
    std::cout << kTool << ": " << summary.name << ": no landmark file; the first frame's pose is found automatically\n";
  writeFileAtomically (settings_path, settings_text);
  if (resuming) {
    rows = loadTrackedFrames (csv_path);
    // Rows are a prefix of the frame list; the state is rebuilt from the fitted frames' saved files.
    std::vector<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>> weights;
    SimilarityTransform last_similarity;
    std::optional<SimilarityTransform> earlier_similarity;  // the fitted frame before the last (pose prediction)
    TrackedFrameQuality reference;
    for (const TrackedFrame& row : rows) {
      while (next < sequence.frames.size () && sequence.frames[next].number != row.frame)
        ++next;
      if (next == sequence.frames.size ())
        throw InvalidInputError (csv_path + ": frame " + std::to_string (row.frame) +
                                 " is not an input frame, or out of order (use --no-resume to start over)");
      // A degraded frame is kept on disk but not tracked from (SequenceTracker::track).
      if (row.ok () && row.tracking != toString (FrameTracking::Degraded)) {
        const std::string base = (out_dir / sequence.frames[next].stem).string ();
        const FitWeights saved = loadFitWeights (base + ".weights.txt.gz");
        if (!weights.empty ())
          earlier_similarity = last_similarity;
        weights.emplace_back (saved.identity, saved.expression);
        last_similarity = loadSimilarity (base + ".transform.txt");
        reference.median_mm = row.median_mm;
        reference.coverage = row.coverage;
      }
      ++next;
    }
    TrackingState state = SequenceTracker::stateAfter (weights, last_similarity, settings.track, earlier_similarity);
    state.reference = reference;
    tracker.restore (std::move (state));
    if (!settings.quiet && !rows.empty ())
      std::cout << kTool << ": " << summary.name << ": resuming after frame " << rows.back ().frame << " ("
                << tracker.state ().frames_tracked << " fitted)\n";
  }

  const auto wall_start = std::chrono::steady_clock::now ();
  {
    ProgressBar progress (summary.name, sequence.frames.size () - next, "frames", !settings.quiet);
    for (; next < sequence.frames.size (); ++next) {
      const FrameFile& frame = sequence.frames[next];
      TrackedFrame row;
      row.frame = frame.number;
      row.file = frame.path.filename ().string ();
      const auto frame_start = std::chrono::steady_clock::now ();
      try {
        Mesh scan = loadMesh (frame.path.string ());
        if (scan.vertices.cols () == 0)
          throw InvalidInputError (frame.path.string () + ": the scan has no points");
        scan.convertTo (LengthUnit::Millimetre);
        LandmarkSet landmarks;
        const std::string landmark_file = findLandmarkFile (frame, sequence.landmark_dirs);
        if (!landmark_file.empty ()) {
          landmarks = mlw_app::mapLandmarks (loadLandmarks (landmark_file), landmark_file, settings.landmark_mapping);
          landmarks.convertTo (LengthUnit::Millimetre);
        }
        const FittingTarget target = FittingTarget::fromMesh (scan);
        std::optional<SimilarityTransform> first_pose;
        LandmarkSet fit_landmarks = landmarks;  // the frame's own; a landmark-free first frame's symmetric ones
        // NoFaceError: the frame fails like any bad frame.
        if (const std::optional<FirstFrameStart> found = tracker.firstFrameStart (target, landmarks, settings.initialisation)) {
          if (!settings.quiet)
            std::cout << kTool << ": " << frame.path.string () << ": pose found without landmarks ("
                      << found->initialisation.method << ")"
                      << (found->symmetry ? "; symmetry " + found->symmetry->outcome : std::string ()) << "\n";
          first_pose = found->initialisation.similarity;
          fit_landmarks = found->landmarks ();
        }
        // Bad landmarks on a later frame: tracked from the previous similarity instead.
        std::string landmarks_dropped;
        const FitResult result = tracker.trackWithLandmarkFallback (target, fit_landmarks, landmarks_dropped, first_pose);
        if (!landmarks_dropped.empty ())
          std::cerr << kTool << ": warning: " << frame.path.string () << ": landmarks not used (" << landmarks_dropped
                    << ")\n";
        for (const std::string& warning : result.report.warnings)
          std::cerr << kTool << ": warning: " << frame.path.string () << ": " << warning << "\n";
        const TrackedFrameOutcome& outcome = tracker.lastOutcome ();
        if (!outcome.reason.empty ())
          std::cerr << kTool << ": warning: " << frame.path.string () << ": fit degraded (" << outcome.reason << "), "
                    << (outcome.tracking == FrameTracking::Reinitialised
                          ? "refitted from the last good frame"
                          : "still after a refit from the last good frame: flagged, the next frame starts from the last good one")
                    << "\n";
        row.tracking = toString (outcome.tracking);
        row.coverage = outcome.quality.coverage;
        // The frame's own landmarks, unless they were dropped: then every template landmark, as without any.
        saveFrame (out_dir, frame, fitter, result, landmarks_dropped.empty () ? landmarks : LandmarkSet ());
        const TrackedFrameDistances distances = trackedFrameDistances (result);
        row.status = "ok";
        row.rms_mm = distances.rms_mm;
        row.median_mm = distances.median_mm;
        row.below_1mm = distances.below_1mm;
        row.landmarks = result.report.landmarks_used;
        row.seconds = result.report.total_seconds;
        row.converged = result.report.converged ();
      }
      catch (const std::bad_alloc&) {
        throw;
      }
      catch (const std::exception& error) {
        row.status = std::string ("skipped: ") + error.what ();
        row.seconds =
          std::chrono::duration<double> (std::chrono::steady_clock::now () - frame_start).count ();
        std::cerr << "\n" << kTool << ": " << frame.path.string () << ": frame skipped: " << error.what () << "\n";
      }
      rows.push_back (row);
      saveFramesCsv (csv_path, rows);
      ++summary.frames_this_run;
      progress.advance ();
      if (settings.stop_after > 0 && ++frames_this_process >= settings.stop_after)
        std::raise (SIGKILL);  // testing the restart: dies as a killed process would
    }
  }
  if (summary.frames_this_run > 0)
    summary.wall_seconds_per_frame =
      std::chrono::duration<double> (std::chrono::steady_clock::now () - wall_start).count () / summary.frames_this_run;

  summariseFrameRows (rows, summary);
  fs::path gt_dir;
  if (!sequence.ground_truth_dir.empty () && fs::is_directory (sequence.ground_truth_dir))
    gt_dir = sequence.ground_truth_dir;
  measureSequence (summary, fitter.getModel (), fitter.getOptions (), out_dir, sequence.frames, rows, gt_dir);
  return summary;
}

std::string
formatSummary (const std::vector<SequenceSummary>& summaries, const TrackSettings& settings)
{
  std::ostringstream out;
  out << "# mlw_track summary\nmodel: " << yamlString (settings.model_path) << "\nconfig: "
      << yamlString (settings.config_path) << "\ntemporal_weight: " << settings.fit.temporal_weight
      << "\nidentity_frames: " << settings.track.identity_frames << "\nsequences:\n";
  for (const SequenceSummary& s : summaries) {
    out << "  - name: " << yamlString (s.name) << "\n    frames: " << s.frames << "\n    fitted: " << s.fitted
        << "\n    skipped:" << (s.skipped.empty () ? " []\n" : "\n");
    for (const auto& [frame, status] : s.skipped)
      out << "      - {frame: " << frame << ", status: " << yamlString (status) << "}\n";
    out << "    fit_seconds_per_frame: " << formatNumber (s.fit_seconds_mean, 4)
        << "\n    wall_seconds_per_frame: " << formatNumber (s.wall_seconds_per_frame, 4)
        << "\n    frames_this_run: " << s.frames_this_run << "\n    jitter_mm: " << formatNumber (s.jitter_mm)
        << "\n    identity_drift_rms_mm: " << formatNumber (s.identity_drift_rms_mm)
        << "\n    identity_drift_max_mm: " << formatNumber (s.identity_drift_max_mm)
        << "\n    reinitialised_frames: " << s.reinitialised << "\n    degraded_frames: " << s.degraded
        << "\n    per_frame:" << (s.timings.empty () ? " []\n" : "\n");
    for (const FrameTiming& t : s.timings)
      out << "      - {frame: " << t.frame << ", tracking: " << yamlString (t.tracking)
          << ", seconds: " << formatNumber (t.seconds, 4) << "}\n";
    if (s.has_ground_truth) {
      out << "    ground_truth:\n      rms_mm_mean: " << formatNumber (s.gt_rms_mean)
          << "\n      jitter_mm: " << formatNumber (s.ground_truth_jitter_mm)
          << "\n      fit_jitter_mm: " << formatNumber (s.anchored_jitter_mm)
          << "\n      jitter_ratio: " << formatNumber (s.anchored_jitter_mm / s.ground_truth_jitter_mm)
          << "\n      jitter_vertices: " << s.jitter_vertices
          << "\n      median_mm_mean: " << formatNumber (s.gt_median_mean)
          << "\n      below_1mm_mean: " << formatNumber (s.gt_below_1mm_mean)
          << "\n      below_1mm_worst: " << formatNumber (s.gt_below_1mm_min)
          << "\n      below_1mm_all_mean: " << formatNumber (s.gt_below_1mm_all_mean)
          << "\n      below_1mm_all_worst: " << formatNumber (s.gt_below_1mm_all_min) << "\n      per_frame:\n";
      for (const FrameMeasure& m : s.measures)
        out << "        - {frame: " << m.frame << ", rms_mm: " << formatNumber (m.gt_rms)
            << ", median_mm: " << formatNumber (m.gt_median) << ", below_1mm: " << formatNumber (m.gt_below_1mm)
            << ", vertices: " << m.count << ", median_mm_all: " << formatNumber (m.gt_median_all)
            << ", below_1mm_all: " << formatNumber (m.gt_below_1mm_all) << ", vertices_all: " << m.count_all << "}\n";
    }
  }
  return out.str ();
}

void
printSummary (std::ostream& out, const SequenceSummary& s, const std::string& kTool)
{
  out << kTool << ": " << s.name << ": " << s.fitted << " of " << s.frames << " frames fitted, "
      << formatNumber (s.fit_seconds_mean, 3) << " s per fit";
  if (std::isfinite (s.wall_seconds_per_frame))
    out << " (" << formatNumber (s.wall_seconds_per_frame, 3) << " s per frame with I/O)";
  out << "; jitter " << formatNumber (s.jitter_mm, 4) << " mm, identity drift " << formatNumber (s.identity_drift_rms_mm, 4)
      << " mm";
  if (s.has_ground_truth)
    out << "; ground truth: RMS " << formatNumber (s.gt_rms_mean, 4) << " mm, median " << formatNumber (s.gt_median_mean, 4)
        << " mm, worst frame " << formatNumber (100.0 * s.gt_below_1mm_min, 3) << " % within 1 mm, jitter "
        << formatNumber (s.anchored_jitter_mm, 4) << " mm against the truth's " << formatNumber (s.ground_truth_jitter_mm, 4)
        << " mm at the same points";
  out << "\n";
  for (const auto& [frame, status] : s.skipped)
    out << kTool << ": " << s.name << ": frame " << frame << " " << status << "\n";
}

void
loadTrackConfig (TrackSettings& settings)
{
  const LaunchConfig config = LaunchConfig::load (settings.config_path);
  FittingOptions defaults;
  defaults.temporal_weight = 1.0;
  settings.fit = loadFittingOptions (config, defaults);
  settings.track = loadTrackingOptions (config, settings.track);
  const bool occluded = settings.initialisation.occlusion_retry;
  settings.initialisation = loadAutomaticInitialisationOptions (config, settings.initialisation);
  settings.initialisation.occlusion_retry = settings.initialisation.occlusion_retry || occluded;
  if (const auto mapping = config.getString ("track.landmark_mapping"))
    settings.landmark_mapping = *mapping == "auto" ? std::string () : *mapping;
  const std::vector<std::string> unused = config.unusedKeys ();
  if (!unused.empty ())
    throw InvalidInputError (config.source () + ": unknown key '" + unused.front () + "'");
}

} // namespace mlw_app
