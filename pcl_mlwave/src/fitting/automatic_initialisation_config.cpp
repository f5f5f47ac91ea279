#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/common/launch_config.h>

#include <climits>
#include <string>

namespace pcl {
namespace mlwave {

AutomaticInitialisationOptions
loadAutomaticInitialisationOptions (const LaunchConfig& config, AutomaticInitialisationOptions options)
{
  const std::string section = "initialisation.";
  const auto number = [&] (const char* key, double& field) {
    if (const auto value = config.getDouble (section + key))
      field = *value;
  };
  const auto integer = [&] (const char* key, int& field) {
    if (const auto value = config.getInteger (section + key)) {
      if (*value < INT_MIN || *value > INT_MAX)
        throw FileError (config.source (), "'" + section + key + "' is out of range");
      field = static_cast<int> (*value);
    }
  };
  // The British spelling is the section's name; a config written with the American one would otherwise be ignored.
  for (const std::string& key : config.unusedKeys ())
    if (key == "initialization" || key.rfind ("initialization.", 0) == 0)
      throw FileError (config.source (), "unknown section 'initialization' (the pose search's section is 'initialisation')");
  const auto flag = [&] (const char* key, bool& field) {
    if (const auto value = config.getBool (section + key))
      field = *value;
  };
  flag ("occluded", options.occlusion_retry);
  flag ("occlusion_aware", options.occlusion_aware);
  flag ("rank_by_close_residual", options.rank_by_close_residual);
  number ("core_radius", options.core_radius);
  number ("centre_shift", options.centre_shift);
  number ("trim_min_fraction", options.trim_min_fraction);
  number ("residual_truncation", options.residual_truncation);
  number ("close_truncation", options.close_truncation);
  integer ("roll_steps", options.roll_steps);
  number ("tilt_deg", options.tilt_deg);
  integer ("refined_hypotheses", options.refined_hypotheses);
  number ("distinct_rotation_deg", options.distinct_rotation_deg);
  integer ("coarse_points", options.coarse_points);
  integer ("fine_points", options.fine_points);
  integer ("coarse_rounds", options.coarse_rounds);
  integer ("fine_rounds", options.fine_rounds);
  number ("occluder_gap", options.occluder_gap);
  number ("hidden_cost", options.hidden_cost);
  number ("scale_prior_sigma", options.scale_prior_sigma);
  number ("inlier_distance", options.inlier_distance);
  number ("min_coverage", options.min_coverage);
  number ("min_scan_coverage", options.min_scan_coverage);
  number ("max_residual", options.max_residual);
  number ("max_close_residual", options.max_close_residual);
  number ("min_scale", options.min_scale);
  number ("max_scale", options.max_scale);
  number ("ambiguity_ratio", options.ambiguity_ratio);
  number ("ambiguity_rotation_deg", options.ambiguity_rotation_deg);
  config.rejectUnknownKeys (section, "initialisation parameter");
  try {
    options.validate ();
  }
  catch (const InvalidInputError& error) {
    throw FileError (config.source (), error.what ());
  }
  return options;
}

} // namespace mlwave
} // namespace pcl
