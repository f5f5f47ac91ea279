#pragma once
// mlw_batch's batch folder: its settings (batch.yaml) and work list (manifest.csv), written by plan; items run
// shard by shard into items/<id>/, each finished by an item.yaml record written atomically last (so a killed run
// loses at most the item it was on, and a rerun skips what is recorded); and the records collected into one table.
//
//   BATCH/batch.yaml  BATCH/manifest.csv  BATCH/items/<id>/{item.yaml, outputs...}  BATCH/results.{csv,yaml}

#include "batch_manifest.h"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace mlw_app {

/** What every item of a batch is run with (batch.yaml). */
struct BatchSettings
{
  BatchKind kind = BatchKind::Fit;
  std::string model_path;
  /** Launch config: fit_static.yaml (fit) or track_bu4dfe.yaml (track) by default. */
  std::string config_path;
  /** Overrides the config's fit.threads when set: results are reproducible for one thread count. */
  std::optional<unsigned> threads;
  std::string landmark_mapping;  ///< empty: by landmark format
  std::string unit = "mm";       ///< of scans and landmarks (fit): mm, cm, m or auto
  /** Items without landmarks (a fit item's scan, a track item's first frame): search again occlusion-aware when the
    * pose search refuses it (mlw_fit / mlw_track --occluded). batch.yaml says "occluded: true" only when set. */
  bool occluded = false;
  std::string source;            ///< the data root or manifest planned from (for the record)
  std::string layout;            ///< bu3dfe, bosphorus, bu4dfe or manifest
};

std::string
formatBatchSettings (const BatchSettings& settings);

/** Reads batch.yaml (FileError / InvalidInputError naming the file and key). */
BatchSettings
loadBatchSettings (const std::string& path);

/** Writes BATCH/batch.yaml and BATCH/manifest.csv (atomically; the manifest last); refuses a folder that already
  * holds another plan's batch.yaml unless \a replace. */
void
writePlan (const std::filesystem::path& batch, const BatchSettings& settings, const std::vector<BatchItem>& items,
           bool replace);

struct RunOptions
{
  Shard shard;
  bool retry_failed = false;  ///< redo items recorded as failed (killed ones are always redone)
  bool quiet = false;
  std::optional<unsigned> threads;  ///< overrides batch.yaml's
  // Testing the restart: die by SIGKILL after this many items of this process (0: never); or, in shard
  // hold_shard, stop inside its hold_item-th item (outputs written, record not) until killed.
  int stop_after = 0;
  int hold_shard = -1;
  int hold_item = 0;
};

struct RunOutcome
{
  int owned = 0;        ///< items of this shard
  int already_done = 0; ///< recorded before this run
  int ok = 0;           ///< fitted in this run
  int failed = 0;       ///< failed in this run (recorded with the reason)
  int busy = 0;         ///< locked by another running process, left to it
};

/** Runs the shard's items of \a batch that have no record (or a failed one with retry_failed); \a log gets one
  * line per item. */
RunOutcome
runBatch (const std::filesystem::path& batch, const RunOptions& options, const std::function<void (const std::string&)>& log);

struct CollectOutcome
{
  int items = 0, ok = 0, failed = 0, missing = 0;
  std::vector<std::string> written;  ///< the files written
  /** The pooled cumulative error curves of fits (empty for tracking): the fraction of all vertices with a
    * correspondence (scan) or unmasked (ground truth) under each threshold, mm. */
  std::vector<double> thresholds, scan_fraction, ground_truth_fraction;
};

/** Merges the records into OUT/results.csv (one row per manifest item, in manifest order: its labels, status,
  * reason and measures), OUT/results.yaml (counts, failures with reasons, missing items, statistics of every
  * measure over the items that succeeded, cost per item) and, for fits, the pooled cumulative error curves
  * OUT/results_curves.csv (+ .png where charts can be drawn). */
CollectOutcome
collectBatch (const std::filesystem::path& batch, const std::filesystem::path& out,
              const std::function<void (const std::string&)>& log);

} // namespace mlw_app
