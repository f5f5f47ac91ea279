#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/synth/synthetic_dataset_config.h>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>

namespace pcl {
namespace mlwave {

namespace {
constexpr const char* kFormat = "pcl_mlwave_synth_config";

/** Reads one YAML node with the file name and line for every error. */
class ConfigReader
{
public:
  explicit ConfigReader (std::string source) : source_ (std::move (source)) {}

  [[noreturn]] void
  fail (const YAML::Node& node, const std::string& message) const
  {
    const int line = node.Mark ().line;
    if (line < 0)
      throw FileError (source_, message);
    throw FileError::atLine (source_, static_cast<std::size_t> (line) + 1, message);
  }

  template <typename T> T
  scalar (const YAML::Node& node, const std::string& key) const
  {
    if (!node.IsScalar ())
      fail (node, "'" + key + "' must be a plain value");
    try {
      return node.as<T> ();
    }
    catch (const YAML::Exception&) {
      fail (node, "'" + key + "': '" + node.Scalar () + "' is not a valid value");
    }
  }

  double
  number (const YAML::Node& node, const std::string& key, double min, double max) const
  {
    const double value = scalar<double> (node, key);
    if (!std::isfinite (value) || value < min || value > max)
      fail (node, "'" + key + "' must be a number in [" + format (min) + ", " + format (max) + "]");
    return value;
  }

  int
  integer (const YAML::Node& node, const std::string& key, int min, int max) const
  {
    const int value = scalar<int> (node, key);
    if (value < min || value > max)
      fail (node, "'" + key + "' must be an integer in [" + std::to_string (min) + ", " + std::to_string (max) + "]");
    return value;
  }

  std::vector<std::string>
  names (const YAML::Node& node, const std::string& key) const
  {
    if (!node.IsSequence () || node.size () == 0)
      fail (node, "'" + key + "' must be a non-empty list");
    std::vector<std::string> values;
    for (const YAML::Node& item : node)
      values.push_back (scalar<std::string> (item, key));
    return values;
  }

  /** [min, max] with 0 <= min <= max <= \a max. */
  std::pair<double, double>
  range (const YAML::Node& node, const std::string& key, double max) const
  {
    if (!node.IsSequence () || node.size () != 2)
      fail (node, "'" + key + "' must be a list [min, max]");
    const double lo = number (node[0], key, 0.0, max), hi = number (node[1], key, 0.0, max);
    if (lo > hi)
      fail (node, "'" + key + "': min is larger than max");
    return {lo, hi};
  }

  using Handler = std::function<void (const YAML::Node&, const std::string&)>;

  /** Calls the handler of every key of the map \a node; unknown keys are errors. */
  void
  walk (const YAML::Node& node, const std::string& what, const std::map<std::string, Handler>& handlers) const
  {
    if (!node.IsMap ())
      fail (node, "'" + what + "' must be a map");
    for (const auto& entry : node) {
      const std::string key = scalar<std::string> (entry.first, what + " key");
      const auto handler = handlers.find (key);
      if (handler == handlers.end ())
        fail (entry.first, "unknown key '" + key + "' in " + what);
      handler->second (entry.second, key);
    }
  }

private:
  static std::string
  format (double value)
  {
    std::string text = std::to_string (value);
    while (text.size () > 1 && text.back () == '0')
      text.pop_back ();
    if (!text.empty () && text.back () == '.')
      text.pop_back ();
    return text;
  }

  std::string source_;
};

std::string
resolve (const std::string& base_dir, const std::string& path)
{
  const std::filesystem::path file (path);
  return file.is_absolute () ? path : (std::filesystem::path (base_dir) / file).lexically_normal ().string ();
}

void
addScanSettingHandlers (std::map<std::string, ConfigReader::Handler>& handlers, const ConfigReader& reader,
                        ScanSettings& scan)
{
  handlers["pose"] = [&] (const YAML::Node& node, const std::string&) {
    reader.walk (node, "pose", {
      {"max_rotation_deg", [&] (const YAML::Node& n, const std::string& k) { scan.max_rotation_deg = reader.number (n, k, 0, 90); }},
      {"max_translation", [&] (const YAML::Node& n, const std::string& k) { scan.max_translation = reader.number (n, k, 0, 500); }},
      {"max_scale_change", [&] (const YAML::Node& n, const std::string& k) { scan.max_scale_change = reader.number (n, k, 0, 0.5); }},
    });
  };
  handlers["camera"] = [&] (const YAML::Node& node, const std::string&) {
    reader.walk (node, "camera", {
      {"distance", [&] (const YAML::Node& n, const std::string& k) { scan.camera_distance = reader.number (n, k, 200, 10000); }},
      {"target_valid_points", [&] (const YAML::Node& n, const std::string& k) { scan.target_valid_points = reader.integer (n, k, 100, 10000000); }},
    });
  };
  handlers["noise"] = [&] (const YAML::Node& node, const std::string&) {
    ScanNoise& noise = scan.noise;
    reader.walk (node, "noise", {
      {"depth_sigma", [&] (const YAML::Node& n, const std::string& k) { noise.depth_sigma = reader.number (n, k, 0, 100); }},
      {"outlier_fraction", [&] (const YAML::Node& n, const std::string& k) { noise.outlier_fraction = reader.number (n, k, 0, 1); }},
      {"outlier_max_offset", [&] (const YAML::Node& n, const std::string& k) { noise.outlier_max_offset = reader.number (n, k, 0, 1000); }},
      {"holes", [&] (const YAML::Node& n, const std::string& k) { noise.holes = reader.integer (n, k, 0, 1000); }},
      {"hole_radius_px", [&] (const YAML::Node& n, const std::string& k) { noise.hole_radius_px = reader.number (n, k, 0, 1000); }},
      {"grazing_dropout_cos", [&] (const YAML::Node& n, const std::string& k) { noise.grazing_dropout_cos = reader.number (n, k, 0, 1); }},
      {"bump_scale_px", [&] (const YAML::Node& n, const std::string& k) { noise.bump_scale_px = reader.number (n, k, 0, 100); }},
    });
  };
  handlers["facial_hair_amplitude"] = [&] (const YAML::Node& n, const std::string& k) {
    scan.facial_hair_amplitude = reader.number (n, k, 0, 20);
  };
}
} // namespace

std::string
toString (ExpressionCoupling coupling)
{
  return coupling == ExpressionCoupling::Additive ? "additive" : "identity_dependent";
}

ExpressionCoupling
parseExpressionCoupling (const std::string& text)
{
  if (text == "identity_dependent")
    return ExpressionCoupling::IdentityDependent;
  if (text == "additive")
    return ExpressionCoupling::Additive;
  throw InvalidInputError ("unknown expression coupling '" + text + "' (expected identity_dependent or additive)");
}

SyntheticRunOptions&
SyntheticConfig::runOptions ()
{
  if (set == "database")
    return database;
  if (set == "scans")
    return scans;
  if (set == "sequences")
    return sequences;
  throw InvalidInputError ("unknown synthetic set '" + set + "' (expected database, scans or sequences)");
}

SyntheticConfig
defaultSyntheticConfig (const std::string& set, const std::string& launch_config_dir)
{
  SyntheticConfig config;
  config.set = set;
  config.runOptions ();  // checks the name
  config.paths.recipes = resolve (launch_config_dir, "synth/expressions.yaml");
  config.paths.bnd_layout = resolve (launch_config_dir, "synth/bu3dfe_83_on_ict.yaml");
  config.paths.bosphorus_landmarks = resolve (launch_config_dir, "landmarks/bosphorus.yaml");
  return config;
}

SyntheticConfig
parseSyntheticConfig (std::string_view text, const std::string& source, const std::string& base_dir,
                      const std::string& launch_config_dir)
{
  YAML::Node root;
  try {
    root = YAML::Load (std::string (text));
  }
  catch (const YAML::Exception& error) {
    throw FileError::atLine (source, static_cast<std::size_t> (error.mark.line + 1), error.msg);
  }
  const ConfigReader reader (source);
  if (!root.IsMap ())
    throw FileError (source, "an mlw_synth config must be a YAML map with format, version and set");
  for (const char* key : {"format", "version", "set"})
    if (!root[key])
      reader.fail (root, std::string ("missing key '") + key + "'");
  if (reader.scalar<std::string> (root["format"], "format") != kFormat)
    reader.fail (root["format"], std::string ("format must be '") + kFormat + "'");
  if (reader.scalar<std::string> (root["version"], "version") != "1")
    reader.fail (root["version"], "unsupported config version (this build reads 1)");
  const std::string set = reader.scalar<std::string> (root["set"], "set");
  if (set != "database" && set != "scans" && set != "sequences")
    reader.fail (root["set"], "set must be database, scans or sequences");

  SyntheticConfig config = defaultSyntheticConfig (set, launch_config_dir);
  SyntheticRunOptions& run = config.runOptions ();
  using Handler = ConfigReader::Handler;
  std::map<std::string, Handler> handlers = {
    {"format", [] (const YAML::Node&, const std::string&) {}},
    {"version", [] (const YAML::Node&, const std::string&) {}},
    {"set", [] (const YAML::Node&, const std::string&) {}},
    {"seed", [&] (const YAML::Node& n, const std::string& k) { run.seed = reader.scalar<std::uint64_t> (n, k); }},
    {"count", [&] (const YAML::Node& n, const std::string& k) { run.count = reader.integer (n, k, 1, 1000000); }},
    {"first_identity", [&] (const YAML::Node& n, const std::string& k) { run.first_identity = reader.integer (n, k, 0, 1 << 30); }},
    {"threads", [&] (const YAML::Node& n, const std::string& k) { run.threads = reader.integer (n, k, 0, 1024); }},
    {"decimals", [&] (const YAML::Node& n, const std::string& k) { run.decimals = reader.integer (n, k, -1, 12); }},
    {"identity_modes", [&] (const YAML::Node& n, const std::string& k) { config.identity_modes = reader.integer (n, k, 0, 100); }},
    {"coupling", [&] (const YAML::Node& n, const std::string& k) {
       try {
         config.coupling = parseExpressionCoupling (reader.scalar<std::string> (n, k));
       }
       catch (const InvalidInputError& error) {
         reader.fail (n, error.what ());
       }
     }},
    {"recipes", [&] (const YAML::Node& n, const std::string& k) { config.paths.recipes = resolve (base_dir, reader.scalar<std::string> (n, k)); }},
    {"bnd_layout", [&] (const YAML::Node& n, const std::string& k) { config.paths.bnd_layout = resolve (base_dir, reader.scalar<std::string> (n, k)); }},
    {"bosphorus_landmarks", [&] (const YAML::Node& n, const std::string& k) {
       config.paths.bosphorus_landmarks = resolve (base_dir, reader.scalar<std::string> (n, k));
     }},
  };
  if (set == "database") {
    DatabaseOptions& database = config.database;
    handlers["subject_prefix"] = [&] (const YAML::Node& n, const std::string& k) { database.subject_prefix = reader.scalar<std::string> (n, k); };
    handlers["race_code"] = [&] (const YAML::Node& n, const std::string& k) { database.race_code = reader.scalar<std::string> (n, k); };
  }
  else if (set == "scans") {
    ScanSetOptions& scans = config.scans;
    addScanSettingHandlers (handlers, reader, scans.scan);
    handlers["scan_set"] = [&] (const YAML::Node& n, const std::string& k) {
      try {
        scans.set = parseScanSet (reader.scalar<std::string> (n, k));
      }
      catch (const InvalidInputError& error) {
        reader.fail (n, error.what ());
      }
    };
    handlers["expressions"] = [&] (const YAML::Node& n, const std::string& k) { scans.expressions = reader.names (n, k); };
    handlers["intensity"] = [&] (const YAML::Node& n, const std::string& k) {
      std::tie (scans.intensity_min, scans.intensity_max) = reader.range (n, k, 1.5);
    };
    handlers["facial_hair_fraction"] = [&] (const YAML::Node& n, const std::string& k) { scans.facial_hair_fraction = reader.number (n, k, 0, 1); };
    handlers["occlusions"] = [&] (const YAML::Node& n, const std::string& k) {
      scans.occlusions.clear ();
      for (const std::string& name : reader.names (n, k)) {
        try {
          scans.occlusions.push_back (parseOcclusion (name));
        }
        catch (const InvalidInputError& error) {
          reader.fail (n, error.what ());
        }
      }
    };
    handlers["mild_expression_probability"] = [&] (const YAML::Node& n, const std::string& k) {
      scans.mild_expression_probability = reader.number (n, k, 0, 1);
    };
    handlers["mild_intensity"] = [&] (const YAML::Node& n, const std::string& k) {
      std::tie (scans.mild_intensity_min, scans.mild_intensity_max) = reader.range (n, k, 1.5);
    };
    handlers["occluded_expressions"] = [&] (const YAML::Node& n, const std::string& k) {
      scans.occluded_expressions = reader.names (n, k);
    };
    handlers["landmark_noise"] = [&] (const YAML::Node& n, const std::string& k) { scans.landmark_noise = reader.number (n, k, 0, 20); };
    handlers["wide_identity_fraction"] = [&] (const YAML::Node& n, const std::string& k) {
      scans.wide_identity_fraction = reader.number (n, k, 0, 1);
    };
    handlers["wide_identity_factor"] = [&] (const YAML::Node& n, const std::string& k) {
      scans.wide_identity_factor = reader.number (n, k, 0.1, 10);
    };
    handlers["frame_max_yaw_deg"] = [&] (const YAML::Node& n, const std::string& k) { scans.frame_max_yaw_deg = reader.number (n, k, 0, 180); };
    handlers["frame_max_pitch_deg"] = [&] (const YAML::Node& n, const std::string& k) {
      scans.frame_max_pitch_deg = reader.number (n, k, 0, 90);
    };
    handlers["unit"] = [&] (const YAML::Node& n, const std::string& k) {
      try {
        scans.unit = parseLengthUnit (reader.scalar<std::string> (n, k));
      }
      catch (const InvalidInputError& error) {
        reader.fail (n, k + ": " + error.what ());
      }
    };
    handlers["true_landmarks"] = [&] (const YAML::Node& n, const std::string& k) { scans.true_landmarks = reader.scalar<bool> (n, k); };
  }
  else {
    SequenceOptions& sequences = config.sequences;
    addScanSettingHandlers (handlers, reader, sequences.scan);
    handlers["frames"] = [&] (const YAML::Node& n, const std::string& k) { sequences.frames = reader.integer (n, k, 8, 100000); };
    handlers["fps"] = [&] (const YAML::Node& n, const std::string& k) { sequences.fps = reader.number (n, k, 1, 1000); };
    handlers["expressions"] = [&] (const YAML::Node& n, const std::string& k) { sequences.expressions = reader.names (n, k); };
    handlers["subject_prefix"] = [&] (const YAML::Node& n, const std::string& k) { sequences.subject_prefix = reader.scalar<std::string> (n, k); };
    handlers["blinks_per_minute"] = [&] (const YAML::Node& n, const std::string& k) {
      sequences.blinks_per_minute = reader.number (n, k, 0, 600);
    };
    handlers["speech"] = [&] (const YAML::Node& n, const std::string& k) { sequences.speech = reader.scalar<bool> (n, k); };
    handlers["landmark_frames"] = [&] (const YAML::Node& n, const std::string& k) {
      const std::string text = reader.scalar<std::string> (n, k);
      try {
        sequences.landmark_frames = parseLandmarkFrames (text);
      }
      catch (const InvalidInputError& error) {
        reader.fail (n, error.what ());
      }
    };
    handlers["head_motion"] = [&] (const YAML::Node& node, const std::string&) {
      HeadMotion::Amplitudes& motion = sequences.head_motion;
      reader.walk (node, "head_motion", {
        {"yaw_deg", [&] (const YAML::Node& n, const std::string& k) { motion.yaw_deg = reader.number (n, k, 0, 90); }},
        {"pitch_deg", [&] (const YAML::Node& n, const std::string& k) { motion.pitch_deg = reader.number (n, k, 0, 90); }},
        {"roll_deg", [&] (const YAML::Node& n, const std::string& k) { motion.roll_deg = reader.number (n, k, 0, 90); }},
        {"translation", [&] (const YAML::Node& n, const std::string& k) { motion.translation = reader.number (n, k, 0, 500); }},
      });
    };
  }
  reader.walk (root, "the config", handlers);
  return config;
}

SyntheticConfig
loadSyntheticConfig (const std::string& path, const std::string& launch_config_dir)
{
  const std::filesystem::path file (path);
  return parseSyntheticConfig (readFileBytes (path), path, file.parent_path ().empty () ? "." : file.parent_path ().string (),
                               launch_config_dir);
}

} // namespace mlwave
} // namespace pcl
