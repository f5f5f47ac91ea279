// mlw_synth: synthetic BU-3DFE, Bosphorus and BU-4DFE-shaped data from ICT-FaceKit.
//
//   mlw_synth database  -o DIR [--seed N] [--count N] [--config YAML]
//   mlw_synth scans     -o DIR --set noisy|occluded [--seed N] [--count N] [--config YAML]
//   mlw_synth sequences -o DIR [--seed N] [--count N] [--frames N] [--config YAML]
//
// The generation itself is pcl/mlwave/synth/synthetic_datasets.h; this file parses flags and the launch config.
#include "app_support.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/common/progress_bar.h>
#include <pcl/mlwave/synth/synthetic_dataset_config.h>
#include <pcl/mlwave/synth/synthetic_datasets.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

using namespace pcl::mlwave;

namespace {
/** The flags every subcommand takes; unset ones leave the config's values. */
struct CommonFlags
{
  std::string out;
  std::string config;
  std::string ict;
  std::string launch_configs;
  std::optional<std::uint64_t> seed;
  std::optional<int> count;
  std::optional<int> first_identity;
  std::optional<unsigned> threads;
  std::optional<int> decimals;
  std::optional<std::string> coupling;
  bool quiet = false;
};

void
addCommonFlags (CLI::App& command, CommonFlags& flags, const std::string& count_meaning)
{
  command.footer (mlw_app::standardFooter ());
  // --out: the spelling before the common flag table, still read.
  mlw_app::addOutputOption (command, flags.out, "output directory (created if missing)", "--out");
  command.add_option (mlw_app::flag::kSeed.names, flags.seed, "random seed: the same seed gives byte-identical files");
  command.add_option ("--count", flags.count, count_meaning)->check (mlw_app::atLeast (1));
  mlw_app::addConfigOption (command, flags.config,
                            "launch config YAML (default: " + mlw_app::dataFile ("launch_configs/synth") + "/<set>.yaml)");
  command.add_option ("--first-identity", flags.first_identity, "index of the first synthetic identity drawn for the seed");
  mlw_app::addThreadsOption (command, flags.threads, "worker threads (0: all cores; the output does not depend on it)");
  command.add_option ("--decimals", flags.decimals, "decimals of coordinates in text files (-1 = exact doubles)");
  mlw_app::addCouplingOption (command, flags.coupling);
  mlw_app::addIctOption (command, flags.ict);
  command.add_option ("--launch-configs", flags.launch_configs,
                      "launch_configs folder with the tables (default: " + mlw_app::dataFile ("launch_configs") + ")");
  mlw_app::addQuietFlag (command, flags.quiet);
}

std::string
fromEnvironment (const std::string& flag, const char* variable, const char* fallback)
{
  if (!flag.empty ())
    return flag;
  const char* value = std::getenv (variable);
  return value && *value ? value : fallback;
}

void
applyCommonFlags (const CommonFlags& flags, SyntheticConfig& config)
{
  SyntheticRunOptions& run = config.runOptions ();
  run.out_dir = flags.out;
  if (flags.seed)
    run.seed = *flags.seed;
  if (flags.count)
    run.count = *flags.count;
  if (flags.first_identity)
    run.first_identity = *flags.first_identity;
  if (flags.threads)
    run.threads = static_cast<int> (*flags.threads);
  if (flags.decimals)
    run.decimals = *flags.decimals;
  if (flags.coupling)
    config.coupling = parseExpressionCoupling (*flags.coupling);
  run.progress = flags.quiet ? ProgressCallback () : progressBars ();
}
} // namespace

int
main (int argc, char** argv)
{
  CLI::App app ("mlw_synth: seeded synthetic face data sets from ICT-FaceKit, in the layouts of BU-3DFE "
                "(database), Bosphorus (scans) and BU-4DFE (sequences)", "mlw_synth");
  app.require_subcommand (1);
  app.footer (mlw_app::standardFooter ());
  CommonFlags flags;

  CLI::App* database = app.add_subcommand ("database", "BU-3DFE-shaped training database: identities x 25 expressions");
  CLI::App* scans = app.add_subcommand ("scans", "Bosphorus-shaped test scans with ground truth");
  CLI::App* sequences = app.add_subcommand ("sequences", "BU-4DFE-shaped expression sequences with ground truth");
  addCommonFlags (*database, flags, "identities (default 100)");
  addCommonFlags (*scans, flags, "held-out identities (default 20)");
  addCommonFlags (*sequences, flags, "subjects (default 2)");

  std::optional<std::string> scan_set;
  std::optional<double> depth_sigma;
  scans->add_option ("--set", scan_set,
                     "noisy (expressions, noise, facial hair), occluded (hands, glasses, hair), or unseen_noisy / "
                     "unseen_occluded: expressions, identities, landmark noise and poses no training saw "
                     "(launch_configs/synth/scans_<set>.yaml)")
    ->check (CLI::IsMember ({"noisy", "occluded", "unseen_noisy", "unseen_occluded", "validation"}));
  for (CLI::App* command : {scans, sequences})
    command->add_option ("--depth-sigma", depth_sigma, "depth noise along the rays, mm (default 0.3)")
      ->check (CLI::NonNegativeNumber);
  std::optional<double> frame_yaw, frame_pitch;
  std::optional<std::string> scan_unit;
  bool true_landmarks = false;
  scans->add_option ("--frame-yaw", frame_yaw, "store each scan turned by a random yaw in +/- DEG about y (default 0)")
    ->check (CLI::Range (0.0, 180.0));
  scans->add_option ("--frame-pitch", frame_pitch, "then by a random pitch in +/- DEG about x (default 0)")
    ->check (CLI::Range (0.0, 90.0));
  scans->add_option ("--unit", scan_unit, "unit of the written coordinates: mm (default), cm or m")
    ->check (CLI::IsMember ({"mm", "cm", "m"}));
  scans->add_flag ("--true-landmarks", true_landmarks, "also write the exact landmarks (no annotation noise) as STEM_gt.lm3");
  std::optional<int> frames;
  std::optional<std::string> expressions;
  sequences->add_option ("--frames", frames, "frames per sequence (default 100, at 25 fps)")->check (CLI::Range (8, 100000));
  sequences->add_option ("--expressions", expressions, "comma-separated BU codes or names, e.g. HA,SU (default all six)");

  if (const auto done = mlw_app::parse (app, argc, argv))
    return *done;

  return mlw_app::run ("mlw_synth", [&] {
    const std::string set = database->parsed () ? "database" : scans->parsed () ? "scans" : "sequences";
    const std::string launch_configs =
      flags.launch_configs.empty () ? mlw_app::dataFile ("launch_configs") : flags.launch_configs;
    std::string config_path = flags.config;
    if (config_path.empty ()) {
      const std::string file = set == "scans" ? "scans_" + scan_set.value_or ("noisy") + ".yaml" : set + ".yaml";
      config_path = (std::filesystem::path (launch_configs) / "synth" / file).string ();
    }
    SyntheticConfig config = loadSyntheticConfig (config_path, launch_configs);
    if (config.set != set)
      throw InvalidInputError (config_path + " is a config for '" + config.set + "', not for '" + set + "'");
    applyCommonFlags (flags, config);
    if (scan_set)
      config.scans.set = *scan_set == "validation" ? ScanSet::Noisy
                         : parseScanSet (scan_set->rfind ("unseen_", 0) == 0 ? scan_set->substr (7) : *scan_set);
    if (frame_yaw)
      config.scans.frame_max_yaw_deg = *frame_yaw;
    if (frame_pitch)
      config.scans.frame_max_pitch_deg = *frame_pitch;
    if (scan_unit)
      config.scans.unit = parseLengthUnit (*scan_unit);
    if (true_landmarks)
      config.scans.true_landmarks = true;
    if (depth_sigma)
      (set == "scans" ? config.scans.scan : config.sequences.scan).noise.depth_sigma = *depth_sigma;
    if (frames)
      config.sequences.frames = *frames;
    if (expressions) {
      config.sequences.expressions.clear ();
      std::size_t begin = 0;
      while (begin <= expressions->size ()) {
        const std::size_t end = std::min (expressions->find (',', begin), expressions->size ());
        if (end > begin)
          config.sequences.expressions.push_back (expressions->substr (begin, end - begin));
        begin = end + 1;
      }
    }

    config.paths.ict_dir = fromEnvironment (flags.ict, "MLW_ICT_DIR", MLW_DEFAULT_ICT_DIR);
    const auto start = std::chrono::steady_clock::now ();
    SyntheticFaceSource source;
    try {
      source = SyntheticFaceSource::load (config.paths, config.coupling, config.identity_modes);
    }
    catch (const FileError& error) {
      if (error.getFile () == config.paths.ict_dir)
        throw FileError (error.getFile (), error.getMessage () +
                                             "; pass --ict DIR or set MLW_ICT_DIR to an ICT-FaceKit checkout");
      throw;
    }
    if (!flags.quiet)
      std::fprintf (stderr, "mlw_synth: ICT-FaceKit loaded from %s in %.1f s (%d identity modes, %s expressions)\n",
                    config.paths.ict_dir.c_str (),
                    std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count (),
                    source.kit->numIdentityModes (), toString (config.coupling).c_str ());

    SyntheticRunSummary summary;
    std::string what = set;
    if (set == "database")
      summary = generateDatabase (source, config.database);
    else if (set == "scans") {
      summary = generateScans (source, config.scans);
      what = toString (config.scans.set) + " scans";
    }
    else
      summary = generateSequences (source, config.sequences);
    std::printf ("mlw_synth %s: %zu %s, %zu files, %.1f MB in %.1f s -> %s\n", set.c_str (), summary.items,
                 set == "database" ? "faces" : set == "scans" ? (what + "").c_str () : "frames", summary.files,
                 static_cast<double> (summary.bytes) / 1e6, summary.seconds, config.runOptions ().out_dir.c_str ());
    return 0;
  });
}
