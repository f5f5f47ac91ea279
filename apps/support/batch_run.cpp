#include "batch_run.h"
#include "app_support.h"
#include "fit_support.h"
#include "sequence_tracking.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/fit_evaluation.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/fitting/scan_fit.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/io/csv.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/common/launch_config.h>
#include <pcl/mlwave/common/statistics.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

using namespace pcl::mlwave;
namespace fs = std::filesystem;

namespace mlw_app {

namespace {

const char* kRecordName = "item.yaml";

/** The measures of a record, in table order: per kind, then the cost columns both share. */
const std::vector<std::string> kFitMeasures = {
  "points", "landmarks_used", "landmark_rms_mm", "scale", "scan_median_mm", "scan_mean_mm", "scan_below_1mm",
  "gt_median_mm", "gt_rms_mm", "gt_below_1mm", "converged"};
const std::vector<std::string> kTrackMeasures = {
  "frames", "fitted", "skipped", "median_mm_mean", "jitter_mm", "identity_drift_rms_mm", "gt_rms_mm_mean",
  "gt_median_mm_mean", "gt_jitter_mm"};
const std::vector<std::string> kCostMeasures = {"fit_seconds", "seconds", "peak_rss_mb"};
/** Columns that differ between two runs of the same item (time, machine, job): not results. */
const std::vector<std::string> kRunColumns = {"fit_seconds", "seconds", "peak_rss_mb", "host", "job"};

/** Cumulative curve thresholds, mm: 0.1 .. 5.0. */
std::vector<double>
curveThresholds ()
{
  std::vector<double> thresholds;
  for (int k = 1; k <= 50; ++k)
    thresholds.push_back (0.1 * k);
  return thresholds;
}

const std::vector<std::string>&
measuresOf (BatchKind kind)
{
  return kind == BatchKind::Fit ? kFitMeasures : kTrackMeasures;
}

/** One item's record: ordered key -> scalar text. */
using Record = std::vector<std::pair<std::string, std::string>>;

std::string
formatRecord (const Record& record)
{
  std::string text = "# mlw_batch item record: written last, so its presence means the item's outputs are complete\n";
  for (const auto& [key, value] : record)
    text += key + ": " + value + "\n";
  return text;
}

/** Counts of \a distances under each threshold (NaN never counts), as a YAML flow list. */
std::string
curveCounts (const std::vector<double>& distances)
{
  std::ostringstream out;
  out << "[";
  const std::vector<double> thresholds = curveThresholds ();
  for (std::size_t t = 0; t < thresholds.size (); ++t)
    out << (t ? ", " : "")
        << std::count_if (distances.begin (), distances.end (), [&] (double d) { return d < thresholds[t]; });
  out << "]";
  return out.str ();
}

double
peakRssMegabytes ()
{
  rusage usage {};
  getrusage (RUSAGE_SELF, &usage);
  return static_cast<double> (usage.ru_maxrss) / 1024.0;  // kB on Linux
}

std::string
jobName ()
{
  const char* job = std::getenv ("SLURM_ARRAY_JOB_ID");
  const char* task = std::getenv ("SLURM_ARRAY_TASK_ID");
  if (job && task)
    return yamlString (std::string (job) + "_" + task);
  if (const char* plain = std::getenv ("SLURM_JOB_ID"))
    return yamlString (plain);
  return yamlString ("pid " + std::to_string (getpid ()));
}

std::string
hostName ()
{
  char name[256] = {};
  gethostname (name, sizeof name - 1);
  return yamlString (name);
}

/** An exclusive lock on a file, released when destroyed; !held () when another process has it. */
class ItemLock
{
public:
  explicit ItemLock (const fs::path& path)
  {
    fd_ = ::open (path.c_str (), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw FileError (path.string (), "cannot open the item's lock file");
    held_ = ::flock (fd_, LOCK_EX | LOCK_NB) == 0;
  }
  ~ItemLock ()
  {
    if (fd_ >= 0)
      ::close (fd_);  // releases the lock
  }
  ItemLock (const ItemLock&) = delete;
  ItemLock& operator= (const ItemLock&) = delete;
  bool held () const { return held_; }

private:
  int fd_ = -1;
  bool held_ = false;
};

/** Everything loaded once per run: the model, the fitter and the options the items share. */
struct BatchContext
{
  BatchSettings settings;
  std::shared_ptr<const MultilinearWaveletModel> model;
  std::unique_ptr<MultilinearWaveletFitter> fitter;
  FittingOptions fit_options;
  /** The pose search of items without landmarks: the config's `initialisation:` section, --occluded over it. */
  AutomaticInitialisationOptions initialisation;
  TrackSettings track;
  bool quiet = false;
};

BatchContext
makeContext (const BatchSettings& settings, const RunOptions& options)
{
  BatchContext context;
  context.settings = settings;
  context.quiet = options.quiet;
  const std::optional<unsigned> threads = options.threads ? options.threads : settings.threads;
  if (settings.kind == BatchKind::Fit) {
    const LaunchConfig config = LaunchConfig::load (settings.config_path);
    context.fit_options = loadFittingOptions (config);
    context.initialisation = loadAutomaticInitialisationOptions (config);
    context.initialisation.occlusion_retry = context.initialisation.occlusion_retry || settings.occluded;
    if (threads)
      context.fit_options.threads = *threads;
    context.fit_options.validate ();
  }
  else {
    context.track.tool = "mlw_batch";
    context.track.model_path = settings.model_path;
    context.track.config_path = settings.config_path;
    context.track.initialisation.occlusion_retry = settings.occluded;  // loadTrackConfig keeps it on
    loadTrackConfig (context.track);
    if (threads)
      context.track.fit.threads = *threads;
    if (!settings.landmark_mapping.empty ())
      context.track.landmark_mapping = settings.landmark_mapping;
    context.track.fit.validate ();
    context.track.track.validate ();
    context.track.quiet = true;
    context.fit_options = context.track.fit;
  }
  context.model = std::make_shared<const MultilinearWaveletModel> (loadModel (settings.model_path));
  context.fitter = std::make_unique<MultilinearWaveletFitter> (context.model);
  context.fitter->setOptions (context.fit_options);
  return context;
}

/** Testing the restart: stays inside the item (outputs written, record not) until the process is killed. */
void
holdUntilKilled (const fs::path& batch, const Shard& shard)
{
  writeFileAtomically ((batch / (".hold." + std::to_string (shard.index))).string (), std::to_string (getpid ()) + "\n");
  for (int second = 0; second < 600; ++second)
    std::this_thread::sleep_for (std::chrono::seconds (1));
  throw std::runtime_error ("testing hold: not killed within 600 s");
}

Record
runFitItem (const BatchContext& context, const BatchItem& item, const fs::path& dir,
            const std::function<void ()>& before_record, const std::function<void (const std::string&)>& log)
{
  const MultilinearWaveletModel& model = *context.model;
  ScanFlags flags;
  flags.scan = item.input;
  flags.landmarks = item.landmarks;
  flags.landmark_mapping = context.settings.landmark_mapping;
  flags.unit = context.settings.unit;
  const ScanInput input = loadScanInput (flags, model);
  for (const std::string& warning : input.warnings)
    log ("warning: " + item.id + ": " + warning);
  const FittingTarget target = FittingTarget::fromMesh (input.scan);
  // An item without a landmark file is fitted as mlw_fit without --landmarks: the face found on the scan (a scan
  // without one fails the item with NoFaceError's reason), every template landmark reported on the fit.
  const ScanFit fit = fitScan (*context.fitter, target,
                               item.landmarks.empty () ? std::nullopt : std::optional<LandmarkSet> (input.landmarks),
                               context.initialisation);
  const FitResult& result = fit.result;
  for (const std::string& warning : result.report.warnings)
    log ("warning: " + item.id + ": " + warning);
  const FitQuality quality = saveFitOutputs ((dir / "fit.obj").string (), *context.fitter, result, fit.reported_landmarks, false,
                                            flags, context.settings.model_path, context.settings.config_path,
                                            context.fit_options, input.scan, {}, poseReportYaml (fit));
  for (const std::string& warning : quality.warnings)
    log ("warning: " + item.id + ": " + warning);
  // The one distance definition of every tool: exact, to the scan surface, every unmasked fitted vertex.
  std::vector<double> to_scan;
  for (Eigen::Index g = 0; g < quality.vertex_distances.size (); ++g)
    if (std::isfinite (quality.vertex_distances[g]))
      to_scan.push_back (quality.vertex_distances[g]);
  const ErrorSummary scan = summariseErrors (to_scan);
  std::vector<double> to_truth;
  if (!item.ground_truth.empty ()) {
    // The fitted surface's unmasked vertices against the true surface (scan frame).
    const FaceTemplate& face = model.getFaceTemplate ();
    std::vector<Eigen::Index> unmasked;
    for (Eigen::Index g = 0; g < static_cast<Eigen::Index> (face.mask ().size ()); ++g)
      if (!face.isMasked (g))
        unmasked.push_back (g);
    Eigen::Matrix3Xd queries (3, static_cast<Eigen::Index> (unmasked.size ()));
    for (std::size_t k = 0; k < unmasked.size (); ++k)
      queries.col (static_cast<Eigen::Index> (k)) = result.fitted_vertices.col (unmasked[k]);
    const Eigen::VectorXd distances = TriangleMeshSearch (loadMesh (item.ground_truth)).distances (queries);
    to_truth.assign (distances.data (), distances.data () + distances.size ());
  }
  const ErrorSummary truth = summariseErrors (to_truth);
  before_record ();
  return {{"points", std::to_string (target.size ())},
          {"landmarks_used", std::to_string (result.report.landmarks_used)},
          {"landmark_rms_mm", formatNumber (result.report.similarity_landmark_rms)},
          {"scale", formatNumber (result.similarity.scale)},
          {"scan_median_mm", formatNumber (scan.median)},
          {"scan_mean_mm", formatNumber (scan.mean)},
          {"scan_below_1mm", formatNumber (scan.below_1mm)},
          {"gt_median_mm", formatNumber (truth.median)},
          {"gt_rms_mm", formatNumber (truth.rms)},
          {"gt_below_1mm", formatNumber (truth.below_1mm)},
          {"converged", result.report.converged () ? "true" : "false"},
          {"fit_seconds", formatNumber (result.report.total_seconds, 4)},
          {"scan_vertices", std::to_string (to_scan.size ())},
          {"scan_curve", curveCounts (to_scan)},
          {"gt_vertices", std::to_string (to_truth.size ())},
          {"gt_curve", curveCounts (to_truth)}};
}

Record
runTrackItem (const BatchContext& context, const BatchItem& item, const fs::path& dir,
              const std::function<void ()>& before_record)
{
  SequenceInput sequence;
  if (!fs::is_directory (item.input))
    throw InvalidInputError (item.input + ": not a folder of frames");
  sequence.frames = framesIn (item.input);
  if (sequence.frames.empty ())
    throw InvalidInputError (item.input + ": no frames (meshes named by frame number: 000.wrl, 001.wrl, ...)");
  sequence.name = item.id;
  if (!item.landmarks.empty ())
    sequence.landmark_dirs.push_back (item.landmarks);
  sequence.ground_truth_dir = item.ground_truth;
  // A sequence cut off by a kill resumes after its last recorded frame (mlw_track's resume).
  const SequenceSummary summary = trackSequence (sequence, dir, *context.fitter, context.track);
  writeFileAtomically ((dir / "summary.yaml").string (), formatSummary ({summary}, context.track));
  if (summary.fitted == 0)
    throw InvalidInputError (item.input + ": no frame fitted (first: " +
                             (summary.skipped.empty () ? std::string ("none") : summary.skipped.front ().second) + ")");
  before_record ();
  return {{"frames", std::to_string (summary.frames)},
          {"fitted", std::to_string (summary.fitted)},
          {"skipped", std::to_string (summary.skipped.size ())},
          {"median_mm_mean", formatNumber (summary.median_mm_mean)},
          {"jitter_mm", formatNumber (summary.jitter_mm)},
          {"identity_drift_rms_mm", formatNumber (summary.identity_drift_rms_mm)},
          {"gt_rms_mm_mean", formatNumber (summary.gt_rms_mean)},
          {"gt_median_mm_mean", formatNumber (summary.gt_median_mean)},
          {"gt_jitter_mm", formatNumber (summary.ground_truth_jitter_mm)},
          {"fit_seconds", formatNumber (summary.fit_seconds_mean * summary.fitted, 4)}};
}

fs::path
itemDir (const fs::path& batch, const BatchItem& item)
{
  return batch / "items" / fs::path (item.id);
}

/** The record's status ("ok", "failed"), or empty when the item has none. */
std::string
recordedStatus (const fs::path& record)
{
  if (!fs::is_regular_file (record))
    return std::string ();
  return LaunchConfig::load (record.string ()).getString ("status").value_or ("");
}

} // namespace

std::string
formatBatchSettings (const BatchSettings& s)
{
  std::ostringstream out;
  out << "# mlw_batch plan: what every item runs with (mlw_batch plan writes it; run and collect read it)\n"
      << "format: mlw_batch\nversion: 1\nkind: " << toString (s.kind) << "\nmodel: " << yamlString (s.model_path)
      << "\nconfig: " << yamlString (s.config_path) << "\n";
  if (s.threads)
    out << "threads: " << *s.threads << "\n";
  out << "landmark_mapping: " << yamlString (s.landmark_mapping) << "\nunit: " << s.unit << "\n";
  if (s.occluded)
    out << "occluded: true\n";
  out << "source: " << yamlString (s.source) << "\nlayout: " << s.layout << "\n";
  return out.str ();
}

BatchSettings
loadBatchSettings (const std::string& path)
{
  if (!fs::is_regular_file (path))
    throw FileError (path, "no batch plan here (run mlw_batch plan first)");
  const LaunchConfig config = LaunchConfig::load (path);
  if (config.getString ("format").value_or ("") != "mlw_batch" || config.getInteger ("version").value_or (0) != 1)
    throw FileError (path, "not an mlw_batch plan (format: mlw_batch, version: 1)");
  BatchSettings s;
  s.kind = parseBatchKind (config.getString ("kind").value_or (""));
  s.model_path = config.getString ("model").value_or ("");
  s.config_path = config.getString ("config").value_or ("");
  if (const auto threads = config.getInteger ("threads")) {
    if (*threads < 0 || *threads > 4096)
      throw InvalidInputError (path + ": threads " + std::to_string (*threads) + " out of range 0..4096");
    s.threads = static_cast<unsigned> (*threads);
  }
  s.landmark_mapping = config.getString ("landmark_mapping").value_or ("");
  s.unit = config.getString ("unit").value_or ("mm");
  s.occluded = config.getBool ("occluded").value_or (false);
  s.source = config.getString ("source").value_or ("");
  s.layout = config.getString ("layout").value_or ("");
  const std::vector<std::string> unused = config.unusedKeys ();
  if (!unused.empty ())
    throw InvalidInputError (path + ": unknown key '" + unused.front () + "'");
  if (s.model_path.empty () || s.config_path.empty ())
    throw InvalidInputError (path + ": model and config are required");
  return s;
}

void
writePlan (const fs::path& batch, const BatchSettings& settings, const std::vector<BatchItem>& items, bool replace)
{
  fs::create_directories (batch);
  const std::string settings_path = (batch / "batch.yaml").string ();
  const std::string text = formatBatchSettings (settings);
  const std::string manifest = formatManifest (items);
  if (!replace && fs::is_regular_file (settings_path) &&
      (readFileBytes (settings_path) != text ||
       !fs::is_regular_file (batch / "manifest.csv") || readFileBytes ((batch / "manifest.csv").string ()) != manifest))
    throw InvalidInputError (batch.string () + ": holds another plan (batch.yaml or manifest.csv differ); its records "
                                               "would not match: use another folder, or --replace");
  writeFileAtomically (settings_path, text);
  writeFileAtomically ((batch / "manifest.csv").string (), manifest);
}

RunOutcome
runBatch (const fs::path& batch, const RunOptions& options, const std::function<void (const std::string&)>& log)
{
  const BatchSettings settings = loadBatchSettings ((batch / "batch.yaml").string ());
  const std::vector<BatchItem> items = loadManifest ((batch / "manifest.csv").string ());
  RunOutcome outcome;
  std::vector<std::size_t> mine;
  for (std::size_t k = 0; k < items.size (); ++k)
    if (options.shard.owns (k))
      mine.push_back (k);
  outcome.owned = static_cast<int> (mine.size ());
  std::vector<std::size_t> todo;
  for (std::size_t k : mine) {
    const std::string status = recordedStatus (itemDir (batch, items[k]) / kRecordName);
    if (status == "ok" || (status == "failed" && !options.retry_failed))
      ++outcome.already_done;
    else
      todo.push_back (k);
  }
  if (todo.empty ())
    return outcome;
  const BatchContext context = makeContext (settings, options);

  int started = 0;
  for (std::size_t k : todo) {
    const BatchItem& item = items[k];
    const fs::path dir = itemDir (batch, item);
    fs::create_directories (dir);
    const ItemLock lock (dir / ".lock");
    const fs::path record_path = dir / kRecordName;
    const std::string status = lock.held () ? recordedStatus (record_path) : std::string ();
    if (!lock.held () || status == "ok" || (status == "failed" && !options.retry_failed)) {
      // Another process has it, or finished it since this run looked.
      ++(lock.held () ? outcome.already_done : outcome.busy);
      if (!lock.held ())
        log ("item " + item.id + ": left to the process that holds its lock");
      continue;
    }
    ++started;
    const auto start = std::chrono::steady_clock::now ();
    const bool hold = options.hold_shard == options.shard.index && options.hold_item == started;
    const auto before_record = [&] {
      if (hold)
        holdUntilKilled (batch, options.shard);
    };
    Record record = {{"item", yamlString (item.id)}, {"kind", toString (settings.kind)}};
    Record measures;
    std::string reason;
    try {
      measures = settings.kind == BatchKind::Fit ? runFitItem (context, item, dir, before_record, log)
                                                 : runTrackItem (context, item, dir, before_record);
    }
    catch (const std::bad_alloc&) {
      reason = "out of memory";
    }
    catch (const std::exception& error) {
      reason = error.what ();
    }
    const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count ();
    record.emplace_back ("status", reason.empty () ? "ok" : "failed");
    record.emplace_back ("reason", yamlString (reason));
    record.insert (record.end (), measures.begin (), measures.end ());
    record.emplace_back ("seconds", formatNumber (seconds, 4));
    record.emplace_back ("peak_rss_mb", formatNumber (peakRssMegabytes (), 4));
    record.emplace_back ("host", hostName ());
    record.emplace_back ("job", jobName ());
    writeFileAtomically (record_path.string (), formatRecord (record));
    std::ostringstream line;
    line << "item " << item.id << ": " << (reason.empty () ? "done" : "failed: " + reason) << " ("
         << std::fixed << std::setprecision (2) << seconds << " s)";
    log (line.str ());
    ++(reason.empty () ? outcome.ok : outcome.failed);
    if (options.stop_after > 0 && started >= options.stop_after)
      std::raise (SIGKILL);  // testing the restart: dies as a killed node would
  }
  return outcome;
}

namespace {

double
number (const std::string& text)
{
  if (text == "true")
    return 1.0;
  if (text == "false")
    return 0.0;
  char* end = nullptr;
  const double value = std::strtod (text.c_str (), &end);
  return end != text.c_str () && *end == '\0' ? value : std::nan ("");
}

std::vector<double>
numberList (const LaunchConfig& record, const std::string& key, const std::string& source)
{
  std::vector<double> values;
  for (const std::string& text : record.getStringList (key).value_or (std::vector<std::string> ())) {
    const double value = number (text);
    if (!std::isfinite (value))
      throw FileError (source, "'" + key + "' holds '" + text + "', not a number");
    values.push_back (value);
  }
  return values;
}

} // namespace

CollectOutcome
collectBatch (const fs::path& batch, const fs::path& out, const std::function<void (const std::string&)>& log)
{
  const BatchSettings settings = loadBatchSettings ((batch / "batch.yaml").string ());
  const std::vector<BatchItem> items = loadManifest ((batch / "manifest.csv").string ());
  const std::vector<std::string>& measures = measuresOf (settings.kind);
  CollectOutcome outcome;
  outcome.items = static_cast<int> (items.size ());

  std::string csv = "item,subject,expression,status,reason";
  for (const std::string& column : measures)
    csv += "," + column;
  for (const std::string& column : kRunColumns)
    csv += "," + column;
  csv += "\n";
  std::map<std::string, std::vector<double>> values;  // measure -> over ok items
  std::vector<std::pair<std::string, std::string>> failures;
  std::vector<std::string> missing;
  const std::vector<double> thresholds = curveThresholds ();
  std::vector<double> scan_counts (thresholds.size (), 0.0), truth_counts (thresholds.size (), 0.0);
  double scan_total = 0.0, truth_total = 0.0;
  for (const BatchItem& item : items) {
    const fs::path record_path = itemDir (batch, item) / kRecordName;
    std::string status = "missing", reason;
    std::map<std::string, std::string> fields;
    if (fs::is_regular_file (record_path)) {
      const LaunchConfig record = LaunchConfig::load (record_path.string ());
      status = record.getString ("status").value_or ("");
      reason = record.getString ("reason").value_or ("");
      if (status != "ok" && status != "failed")
        throw FileError (record_path.string (), "status '" + status + "' is neither ok nor failed");
      for (const std::vector<std::string>* columns : {&measures, &kRunColumns})
        for (const std::string& column : *columns)
          if (record.has (column))
            fields[column] = record.getString (column).value_or ("");
      if (status == "ok" && settings.kind == BatchKind::Fit) {
        const std::vector<double> scan = numberList (record, "scan_curve", record_path.string ());
        const std::vector<double> truth = numberList (record, "gt_curve", record_path.string ());
        if (scan.size () != thresholds.size () || truth.size () != thresholds.size ())
          throw FileError (record_path.string (), "curves of another length than " + std::to_string (thresholds.size ()));
        for (std::size_t t = 0; t < thresholds.size (); ++t) {
          scan_counts[t] += scan[t];
          truth_counts[t] += truth[t];
        }
        scan_total += number (record.getString ("scan_vertices").value_or ("0"));
        truth_total += number (record.getString ("gt_vertices").value_or ("0"));
      }
    }
    if (status == "ok") {
      ++outcome.ok;
      for (const std::vector<std::string>* columns : {&measures, &kCostMeasures})
        for (const std::string& column : *columns) {
          const double value = number (fields[column]);
          if (std::isfinite (value))
            values[column].push_back (value);
        }
    }
    else if (status == "failed") {
      ++outcome.failed;
      failures.emplace_back (item.id, reason);
    }
    else {
      ++outcome.missing;
      missing.push_back (item.id);
    }
    csv += csvField (item.id) + "," + csvField (item.subject) + "," + csvField (item.expression) + "," + status + "," +
           csvField (reason);
    for (const std::vector<std::string>* columns : {&measures, &kRunColumns})
      for (const std::string& column : *columns)
        csv += "," + csvField (fields[column]);
    csv += "\n";
  }

  std::ostringstream yaml;
  yaml << "# mlw_batch collect: " << batch.string () << "\nkind: " << toString (settings.kind)
       << "\nmodel: " << yamlString (settings.model_path) << "\nconfig: " << yamlString (settings.config_path)
       << "\nitems: " << outcome.items << "\nok: " << outcome.ok << "\nfailed: " << outcome.failed
       << "\nmissing: " << outcome.missing << "\nfailures:" << (failures.empty () ? " []\n" : "\n");
  for (const auto& [id, reason] : failures)
    yaml << "  - {item: " << yamlString (id) << ", reason: " << yamlString (reason) << "}\n";
  yaml << "missing_items:" << (missing.empty () ? " []\n" : "\n");
  for (const std::string& id : missing)
    yaml << "  - " << yamlString (id) << "\n";
  yaml << "# over the items that succeeded: count, mean, median, min, max\nstatistics:\n";
  for (const std::vector<std::string>* columns : {&measures, &kCostMeasures})
    for (const std::string& column : *columns) {
      std::vector<double> v = values[column];
      yaml << "  " << column << ": {count: " << v.size ();
      if (!v.empty ()) {
        std::sort (v.begin (), v.end ());
        double sum = 0.0;
        for (double x : v)
          sum += x;
        yaml << ", mean: " << formatNumber (sum / static_cast<double> (v.size ())) << ", median: "
             << formatNumber (median (v)) << ", min: " << formatNumber (v.front ()) << ", max: "
             << formatNumber (v.back ());
      }
      yaml << "}\n";
    }
  fs::create_directories (out);
  const std::string csv_path = (out / "results.csv").string (), yaml_path = (out / "results.yaml").string ();
  if (settings.kind == BatchKind::Fit) {
    outcome.thresholds = thresholds;
    std::string curves = "threshold_mm,scan_fraction,ground_truth_fraction\n";
    yaml << "# fraction of all fitted vertices (pooled over items) closer than the threshold: to the nearest scan "
            "point, and to the ground truth surface where there is one\ncurves:\n";
    for (std::size_t t = 0; t < thresholds.size (); ++t) {
      const double scan = scan_total > 0 ? scan_counts[t] / scan_total : std::nan ("");
      const double truth = truth_total > 0 ? truth_counts[t] / truth_total : std::nan ("");
      outcome.scan_fraction.push_back (scan);
      outcome.ground_truth_fraction.push_back (truth);
      curves += formatNumber (thresholds[t], 3) + "," + formatNumber (scan) + "," + formatNumber (truth) + "\n";
      yaml << "  - {threshold_mm: " << formatNumber (thresholds[t], 3) << ", scan: " << formatNumber (scan)
           << ", ground_truth: " << formatNumber (truth) << "}\n";
    }
    const std::string curves_path = (out / "results_curves.csv").string ();
    writeFileAtomically (curves_path, curves);
    outcome.written.push_back (curves_path);
  }
  writeFileAtomically (csv_path, csv);
  writeFileAtomically (yaml_path, yaml.str ());
  outcome.written.insert (outcome.written.begin (), {csv_path, yaml_path});
  log (std::to_string (outcome.items) + " items: " + std::to_string (outcome.ok) + " ok, " +
       std::to_string (outcome.failed) + " failed, " + std::to_string (outcome.missing) + " missing");
  return outcome;
}

} // namespace mlw_app
