// mlw_track: fits the multilinear wavelet model to motion sequences (BU-4DFE layout; paper sections 5.3 and 6.4)
// frame by frame with SequenceTracker, resumably, and measures the result against a ground truth when one is given.
#include "app_support.h"
#include "sequence_tracking.h"

#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/model_io.h>

#include <filesystem>
#include <iostream>
#include <optional>

using namespace pcl::mlwave;
using namespace mlw_app;
namespace fs = std::filesystem;

namespace {

const char* kTool = "mlw_track";

} // namespace

int
main (int argc, char** argv)
{
  CLI::App app {"mlw_track: fit the multilinear wavelet face model to motion sequences, frame by frame", kTool};
  app.footer (
    "INPUT is one sequence (frames 000.wrl, 001.wrl, ... directly inside, any mesh format, numeric order) or a "
    "tree of them (F001/Angry/000.wrl ...). Landmarks: ROOT/landmarks/<sequence>/NNN.bnd (as mlw_synth writes), "
    "the --landmarks tree, or NNN.bnd/.lm3/.txt beside the frame; optional: a sequence without any is started from "
    "the automatic initialisation of its first frame.\n"
    "Outputs per sequence (OUTPUT/<sequence>/): NNN.obj (fitted mesh, scan frame), NNN.weights.txt.gz, "
    "NNN.transform.txt, NNN.landmarks.txt (the fitted face's landmarks at the frame's landmark names; every template "
    "landmark on a frame without landmarks: the detected ones), frames.csv (frame,file,status,rms_mm,median_mm,below_1mm,landmarks,"
    "seconds,converged,coverage,tracking); OUTPUT/summary.yaml. The pose is refined from the surface on every frame; "
    "a frame whose fit degrades (median distance jump, coverage drop) is refitted from the last good frame and "
    "flagged in the tracking column (reinitialised, degraded). A rerun resumes after the last frame in frames.csv "
    "with the settings tracking.yaml records (other settings: refused, --force refits; --no-resume starts over); "
    "each sequence folder is locked (flock on .mlw_track.lock) while a run writes it; frames that cannot be read or "
    "fitted are skipped and listed.\n"
    "Exit codes: 0 every sequence got at least one fitted frame, 1 usage error, 2 unreadable or malformed file "
    "(model, config, frames.csv), 3 a sequence with no fitted frame, or invalid input or parameters, 4 other failure.\n" +
    mlw_app::dataDirectoryHelp ());
  std::string input, output, landmarks_dir, ground_truth;
  TrackSettings settings;
  settings.model_path = mlw_app::dataFile ("models/default.mlw.gz");
  std::optional<int> identity_frames;
  std::optional<unsigned> threads;
  std::optional<double> temporal_weight;
  app.add_option ("--input,-i", input, "a sequence folder or a tree of subject/expression sequences")->required ();
  mlw_app::addOutputOption (app, output, "output folder (mirrors the input tree)");
  mlw_app::addModelOption (app, settings.model_path)->capture_default_str ();
  mlw_app::addConfigOption (app, settings.config_path,
                            "launch config (default " + mlw_app::dataFile ("launch_configs/track_bu4dfe.yaml") + ")");
  app.add_option ("--landmarks,-l", landmarks_dir, "landmark tree parallel to INPUT (default INPUT/landmarks)");
  app.add_option ("--ground-truth", ground_truth,
                  "ground-truth meshes NNN.obj in a tree parallel to INPUT, scan frame (default INPUT/ground_truth "
                  "when it exists): the summary then has the error in mm");
  app.add_option ("--identity-frames", identity_frames,
                  "fit identity on the first K frames and fix it to their mean (config track.identity_frames; 1: "
                  "first frame only, as the paper; 0: free on every frame)")
    ->check (mlw_app::atLeast (0));
  app.add_option ("--temporal-weight", temporal_weight, "rho_T of the temporal term (config fit.temporal_weight)");
  mlw_app::addThreadsOption (app, threads, "worker threads (0: all cores; results are reproducible for a fixed count)");
  app.add_flag ("--resume,!--no-resume", settings.resume, "continue after the frames in frames.csv (default)");
  app.add_flag ("--force", settings.force,
                "when a sequence's tracking.yaml records other settings, refit all its frames (default: refuse to resume)");
  app.add_flag ("--occluded", settings.initialisation.occlusion_retry,
                "a sequence without landmarks: its first frame may hold an occluder (a hand); when the pose search "
                "refuses it, search again as mlw_fit --occluded (config initialisation.occluded)");
  mlw_app::addQuietFlag (app, settings.quiet);
  app.add_option ("--stop-after", settings.stop_after, "testing: die by SIGKILL after N frames")->group ("");
  if (const auto done = mlw_app::parse (app, argc, argv))
    return *done;

  return mlw_app::run (kTool, [&] {
    if (settings.config_path.empty ())
      settings.config_path = mlw_app::dataFile ("launch_configs/track_bu4dfe.yaml");
    loadTrackConfig (settings);
    if (identity_frames)
      settings.track.identity_frames = *identity_frames;
    if (threads)
      settings.fit.threads = *threads;
    if (temporal_weight)
      settings.fit.temporal_weight = *temporal_weight;
    settings.fit.validate ();
    settings.track.validate ();

    const fs::path input_root = fs::weakly_canonical (input);
    const fs::path output_root = fs::weakly_canonical (output);
    std::vector<fs::path> landmark_roots;
    if (!landmarks_dir.empty ())
      landmark_roots.push_back (fs::weakly_canonical (landmarks_dir));
    else if (fs::is_directory (input_root / "landmarks"))
      landmark_roots.push_back (input_root / "landmarks");
    fs::path gt_root;
    if (!ground_truth.empty ())
      gt_root = fs::weakly_canonical (ground_truth);
    else if (fs::is_directory (input_root / "ground_truth"))
      gt_root = input_root / "ground_truth";
    std::vector<fs::path> excluded = {output_root, input_root / "landmarks", input_root / "ground_truth"};
    excluded.insert (excluded.end (), landmark_roots.begin (), landmark_roots.end ());
    if (!gt_root.empty ())
      excluded.push_back (gt_root);
    std::vector<SequenceInput> sequences = findSequences (input_root, excluded);
    for (SequenceInput& sequence : sequences) {
      sequence.name = sequence.relative.empty () ? input_root.filename ().string () : sequence.relative.generic_string ();
      for (const fs::path& root : landmark_roots)
        sequence.landmark_dirs.push_back (root / sequence.relative);
      if (!gt_root.empty ())
        sequence.ground_truth_dir = gt_root / sequence.relative;
    }

    const auto model = std::make_shared<const MultilinearWaveletModel> (loadModel (settings.model_path));
    MultilinearWaveletFitter fitter (model);
    fitter.setOptions (settings.fit);
    if (!settings.quiet)
      std::cout << kTool << ": " << sequences.size () << " sequence(s) under " << input_root.string () << "; rho_T = "
                << settings.fit.temporal_weight << ", identity "
                << (settings.track.identity_frames == TrackingOptions::kIdentityAlwaysFree
                      ? std::string ("free on every frame")
                      : "from " + std::to_string (settings.track.identity_frames) + " frame(s)")
                << "\n";

    fs::create_directories (output_root);
    std::vector<SequenceSummary> summaries;
    bool every_sequence_fitted = true;
    for (const SequenceInput& sequence : sequences) {
      summaries.push_back (
        trackSequence (sequence, output_root / sequence.relative, fitter, settings));
      every_sequence_fitted = every_sequence_fitted && summaries.back ().fitted > 0;
      if (!settings.quiet || !summaries.back ().skipped.empty ())
        printSummary (settings.quiet ? std::cerr : std::cout, summaries.back ());
    }
    writeFileAtomically ((output_root / "summary.yaml").string (), formatSummary (summaries, settings));
    if (!every_sequence_fitted) {
      std::cerr << kTool << ": error: a sequence has no fitted frame\n";
      return mlw_app::kBadInput;
    }
    return mlw_app::kOk;
  });
}
