#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/common/launch_config.h>

#include <string>

namespace pcl {
namespace mlwave {

AutomaticInitialisationOptions
loadAutomaticInitialisationOptions (const LaunchConfig& config, AutomaticInitialisationOptions options)
{
  const std::string section = "initialisation.";
  // The British spelling is the section's name; a config written with the American one would otherwise be ignored.
  for (const std::string& key : config.unusedKeys ())
    if (key == "initialization" || key.rfind ("initialization.", 0) == 0)
      throw FileError (config.source (), "unknown section 'initialization' (the pose search's section is 'initialisation')");
  const auto set = [&] (const char* key, auto& field) { config.assign (section + key, field); };
  set ("occluded", options.occlusion_retry);
  set ("occlusion_aware", options.occlusion_aware);
  set ("rank_by_close_residual", options.rank_by_close_residual);
  set ("core_radius", options.core_radius);
  set ("centre_shift", options.centre_shift);
  set ("trim_min_fraction", options.trim_min_fraction);
  set ("residual_truncation", options.residual_truncation);
  set ("close_truncation", options.close_truncation);
  set ("roll_steps", options.roll_steps);
  set ("tilt_deg", options.tilt_deg);
  set ("refined_hypotheses", options.refined_hypotheses);
  set ("distinct_rotation_deg", options.distinct_rotation_deg);
  set ("coarse_points", options.coarse_points);
  set ("fine_points", options.fine_points);
  set ("coarse_rounds", options.coarse_rounds);
  set ("fine_rounds", options.fine_rounds);
  set ("occluder_gap", options.occluder_gap);
  set ("hidden_cost", options.hidden_cost);
  set ("scale_prior_sigma", options.scale_prior_sigma);
  set ("inlier_distance", options.inlier_distance);
  set ("min_coverage", options.min_coverage);
  set ("min_scan_coverage", options.min_scan_coverage);
  set ("max_residual", options.max_residual);
  set ("max_close_residual", options.max_close_residual);
  set ("min_scale", options.min_scale);
  set ("max_scale", options.max_scale);
  set ("ambiguity_ratio", options.ambiguity_ratio);
  set ("ambiguity_rotation_deg", options.ambiguity_rotation_deg);
  set ("symmetry_refinement", options.symmetry_refinement);
  set ("symmetry_radius", options.symmetry.radius);
  set ("symmetry_below_nose_tip", options.symmetry.below_nose_tip);
  set ("symmetry_min_inlier_share", options.symmetry.min_inlier_share);
  config.rejectUnknownKeys (section, "initialisation parameter");
  return config.validated (options);
}

} // namespace mlwave
} // namespace pcl
