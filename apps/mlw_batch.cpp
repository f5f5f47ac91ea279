// mlw_batch: fits or tracks a whole data set as independent items that a Slurm job array (or GNU parallel) runs
// shard by shard, resumably, and merges their results into one table. plan / run / collect.
#include "app_support.h"
#include "batch_manifest.h"
#include "batch_run.h"
#include "chart_png.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>

using namespace pcl::mlwave;
using namespace mlw_app;
namespace fs = std::filesystem;

namespace {

const char* kTool = "mlw_batch";

/** "SHARD:ITEM" for the hidden testing flag --hold. */
void
parseHold (const std::string& text, RunOptions& options)
{
  const std::size_t colon = text.find (':');
  try {
    if (colon == std::string::npos)
      throw std::invalid_argument (text);
    options.hold_shard = std::stoi (text.substr (0, colon));
    options.hold_item = std::stoi (text.substr (colon + 1));
  }
  catch (const std::exception&) {
    throw InvalidInputError ("--hold '" + text + "': expected SHARD:ITEM");
  }
}

} // namespace

int
main (int argc, char** argv)
{
  CLI::App app {"mlw_batch: fit or track a whole data set, split into items for a Slurm job array", kTool};
  app.require_subcommand (1);
  const std::string footer =
    "A batch folder holds batch.yaml (the settings), manifest.csv (the items), items/<id>/ (each item's outputs and, "
    "written last, item.yaml: its record) and results.{csv,yaml} (collect). A killed run loses at most the item it "
    "was on; a rerun skips recorded items.\nSlurm: sbatch --array=0-$((N-1))%K scripts/slurm/mlw_batch.sbatch BATCH N "
    "(N shards). GNU parallel: parallel --joblog BATCH/joblog --resume mlw_batch run --batch BATCH --shard {}/N "
    "::: $(seq 0 $((N-1))).\nExit codes: 0 success, 1 usage error, 2 unreadable or malformed file, 3 invalid input, "
    "or (run, collect) an item failed or (collect) is missing, 4 other failure.\n" +
    dataDirectoryHelp ();
  app.footer (footer);

  // plan
  CLI::App* plan = app.add_subcommand ("plan", "write the work list of a data set (one item per scan or sequence)");
  std::string input, manifest, batch, layout = "auto", kind, unit = "mm", landmark_mapping, config_path;
  std::string model_path = dataFile ("models/default.mlw.gz");
  std::optional<unsigned> plan_threads;
  bool replace = false, occluded = false;
  auto* input_option = plan->add_option ("--input,-i", input,
                                         "data-set root in its native layout: BU-3DFE F0001/F0001_HA03WH_F3D.wrl, "
                                         "Bosphorus bs000/bs000_E_HAPPY_0.bnt, BU-4DFE F001/Happy/000.wrl");
  auto* manifest_option = plan->add_option ("--manifest", manifest,
                                            "CSV with a header: input (required), item, landmarks, ground_truth, "
                                            "subject, expression; relative paths from the manifest's folder");
  input_option->excludes (manifest_option);
  plan->footer (footer);
  plan->add_option ("--batch,-b", batch, "batch folder to write")->required ();
  plan->add_option ("--layout", layout, "auto (default), bu3dfe, bosphorus or bu4dfe")
    ->check (CLI::IsMember ({"auto", "bu3dfe", "bosphorus", "bu4dfe"}));
  plan->add_option ("--kind", kind, "fit (static scans) or track (sequences); default: track for BU-4DFE, else fit")
    ->check (CLI::IsMember ({"fit", "track"}));
  addModelOption (*plan, model_path)->capture_default_str ();
  addConfigOption (*plan, config_path,
                   "launch config (default " + dataFile ("launch_configs/fit_static.yaml") +
                     ", or track_bu4dfe.yaml beside it for track)");
  addThreadsOption (*plan, plan_threads, "threads per item (overrides the config; results are reproducible for one count)");
  addLandmarkMappingOption (*plan, landmark_mapping);
  plan->add_option ("--unit", unit, "unit of the scans and landmarks (fit): mm (default), cm, m or auto")
    ->check (CLI::IsMember ({"mm", "cm", "m", "auto"}));
  plan->add_flag ("--occluded", occluded,
                  "items without landmarks (a scan, or a sequence's first frame): they may hold occluders (as mlw_fit --occluded)");
  plan->add_flag ("--replace", replace, "overwrite another plan in BATCH (its item records no longer match)");

  // run
  CLI::App* run_command = app.add_subcommand ("run", "run the items of one shard that are not recorded yet");
  std::string run_batch, shard;
  int shards = 0;
  RunOptions run_options;
  std::string hold;
  run_command->footer (footer);
  run_command->add_option ("--batch,-b", run_batch, "batch folder written by plan")->required ();
  run_command->add_option ("--shard", shard, "I/N: items k with k mod N = I (default: from $SLURM_ARRAY_TASK_ID)");
  run_command->add_option ("--shards", shards, "N, with I from $SLURM_ARRAY_TASK_ID (what the job script passes)")
    ->check (atLeast (1));
  addThreadsOption (*run_command, run_options.threads, "threads per item (overrides batch.yaml)");
  run_command->add_flag ("--retry-failed", run_options.retry_failed, "redo items recorded as failed");
  run_command->add_flag (flag::kQuiet.names, run_options.quiet, "print warnings, failures and the summary only");
  run_command->add_option ("--stop-after", run_options.stop_after, "testing: die by SIGKILL after N items")->group ("");
  run_command->add_option ("--hold", hold, "testing: SHARD:ITEM stays inside its ITEM-th item until killed")->group ("");

  // collect
  CLI::App* collect = app.add_subcommand ("collect", "merge the item records into results.csv and results.yaml");
  std::string collect_batch, collect_output;
  bool no_plots = false;
  collect->footer (footer);
  collect->add_option ("--batch,-b", collect_batch, "batch folder")->required ();
  collect->add_option (flag::kOutput.names, collect_output, "folder for the results (default: BATCH)");
  collect->add_flag ("--no-plots", no_plots, "tables only");

  if (const auto done = mlw_app::parse (app, argc, argv))
    return *done;

  return mlw_app::run (kTool, [&] {
    if (plan->parsed ()) {
      if (input.empty () == manifest.empty ())
        throw InvalidInputError ("plan needs --input ROOT or --manifest FILE");
      BatchSettings settings;
      std::vector<BatchItem> items;
      if (!input.empty ()) {
        DatasetLayout chosen = DatasetLayout::Auto;
        items = scanDataset (input, parseDatasetLayout (layout), chosen);
        settings.layout = toString (chosen);
        settings.source = fs::weakly_canonical (input).string ();
        settings.kind = kind.empty () ? (chosen == DatasetLayout::Bu4dfe ? BatchKind::Track : BatchKind::Fit)
                                      : parseBatchKind (kind);
        if ((settings.kind == BatchKind::Track) != (chosen == DatasetLayout::Bu4dfe))
          throw InvalidInputError (input + ": a " + toString (chosen) + " layout holds " +
                                   (chosen == DatasetLayout::Bu4dfe ? "sequences (--kind track)" : "static scans (--kind fit)"));
      }
      else {
        items = loadUserManifest (manifest);
        settings.layout = "manifest";
        settings.source = fs::weakly_canonical (manifest).string ();
        settings.kind = kind.empty () ? BatchKind::Fit : parseBatchKind (kind);
      }
      if (!fs::is_regular_file (model_path))
        throw FileError (model_path, "no such model file");
      settings.model_path = fs::weakly_canonical (model_path).string ();
      settings.config_path = config_path.empty () ? dataFile (settings.kind == BatchKind::Fit
                                                                ? "launch_configs/fit_static.yaml"
                                                                : "launch_configs/track_bu4dfe.yaml")
                                                  : config_path;
      if (!fs::is_regular_file (settings.config_path))
        throw FileError (settings.config_path, "no such launch config");
      settings.config_path = fs::weakly_canonical (settings.config_path).string ();
      settings.threads = plan_threads;
      settings.landmark_mapping = landmark_mapping;
      settings.unit = unit;
      settings.occluded = occluded;
      writePlan (batch, settings, items, replace);
      int without_landmarks = 0, absent = 0;
      std::string first_absent;
      for (const BatchItem& item : items) {
        without_landmarks += settings.kind == BatchKind::Fit && item.landmarks.empty () ? 1 : 0;
        if (!fs::exists (item.input) && absent++ == 0)
          first_absent = item.input;
      }
      if (absent > 0)
        std::cerr << kTool << ": warning: " << absent << " input(s) do not exist (first: " << first_absent
                  << "): those items will fail\n";
      std::cout << kTool << ": " << items.size () << " " << (settings.kind == BatchKind::Fit ? "scans" : "sequences")
                << " (" << settings.layout << ") planned in " << batch << "/manifest.csv\n";
      if (without_landmarks > 0)
        std::cerr << kTool << ": warning: " << without_landmarks
                  << " scan(s) without a landmark file: fitted without landmarks, the face found on the scan (listed with "
                     "empty landmarks in the manifest)\n";
      std::cout << kTool << ": submit with: sbatch --array=0-" << (items.size () < 64 ? items.size () - 1 : 63)
                << "%16 scripts/slurm/mlw_batch.sbatch " << batch << " " << (items.size () < 64 ? items.size () : 64)
                << "\n";
      return kOk;
    }
    if (run_command->parsed ()) {
      if (!hold.empty ())
        parseHold (hold, run_options);
      std::string source;
      run_options.shard = resolveShard (shard, shards, source);
      const auto log = [&] (const std::string& line) {
        const bool important = line.rfind ("warning", 0) == 0 || line.find (": failed: ") != std::string::npos ||
                               line.find ("lock") != std::string::npos;
        if (important || !run_options.quiet)
          (important ? std::cerr : std::cout) << kTool << ": " << line << std::endl;
      };
      const RunOutcome outcome = runBatch (run_batch, run_options, log);
      std::cout << kTool << ": shard " << run_options.shard.index << "/" << run_options.shard.count << " (" << source
                << "): " << outcome.owned << " items, " << outcome.already_done << " already recorded, " << outcome.ok
                << " done now, " << outcome.failed << " failed, " << outcome.busy << " held by another process\n";
      return outcome.failed > 0 ? kBadInput : kOk;
    }
    const fs::path out = collect_output.empty () ? fs::path (collect_batch) : fs::path (collect_output);
    const CollectOutcome outcome = collectBatch (collect_batch, out, [] (const std::string& line) {
      std::cout << kTool << ": " << line << "\n";
    });
    if (!outcome.thresholds.empty () && !no_plots) {
      std::string reason;
      if (!plot::chartsAvailable (reason))
        std::cerr << kTool << ": plots skipped: " << reason << "\n";
      else {
        std::vector<plot::LineSeries> lines;
        std::vector<double> percent_scan, percent_truth;
        for (double f : outcome.scan_fraction)
          percent_scan.push_back (100.0 * f);
        for (double f : outcome.ground_truth_fraction)
          percent_truth.push_back (100.0 * f);
        lines.push_back ({"to the nearest scan point", outcome.thresholds, percent_scan});
        if (!outcome.ground_truth_fraction.empty () && std::isfinite (outcome.ground_truth_fraction.front ()))
          lines.push_back ({"to the ground truth", outcome.thresholds, percent_truth});
        const std::string path = (out / "results_curves.png").string ();
        if (plot::writeLineChart (path, "Cumulative error over the batch", "distance (mm)", "vertices below (%)", lines,
                                  reason))
          std::cout << kTool << ": wrote " << path << "\n";
        else
          std::cerr << kTool << ": plot not written: " << reason << "\n";
      }
    }
    for (const std::string& path : outcome.written)
      std::cout << kTool << ": wrote " << path << "\n";
    return outcome.failed + outcome.missing > 0 ? kBadInput : kOk;
  });
}
