#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/fitting_options.h>
#include <pcl/mlwave/common/launch_config.h>

#include <cmath>
#include <limits>
#include <type_traits>

namespace pcl {
namespace mlwave {

std::string
toString (FittingSolver solver)
{
  return solver == FittingSolver::PerCoefficient ? "paper" : "level";
}

FittingSolver
parseFittingSolver (const std::string& text)
{
  if (text == "level")
    return FittingSolver::LevelProblem;
  if (text == "paper")
    return FittingSolver::PerCoefficient;
  throw InvalidInputError ("fitting solver '" + text + "' is neither 'level' nor 'paper'");
}

std::string
toString (TemporalTerm term)
{
  return term == TemporalTerm::Coefficients ? "coefficients" : "vertices";
}

TemporalTerm
parseTemporalTerm (const std::string& text)
{
  if (text == "vertices")
    return TemporalTerm::Vertices;
  if (text == "coefficients")
    return TemporalTerm::Coefficients;
  throw InvalidInputError ("temporal term '" + text + "' is neither 'vertices' nor 'coefficients'");
}

namespace {

void
require (bool condition, const std::string& what)
{
  if (!condition)
    throw InvalidInputError ("fitting option " + what);
}

bool
nonNegative (double value)
{
  return value >= 0.0 && std::isfinite (value);
}

/** \a per_level's entry for \a level, or \a otherwise where the list has none (a negative level included). */
template <class T>
T
entryFor (const std::vector<T>& per_level, int level, T otherwise)
{
  return level >= 0 && level < static_cast<int> (per_level.size ()) ? per_level[static_cast<std::size_t> (level)]
                                                                    : otherwise;
}

} // namespace

void
FittingOptions::validate () const
{
  require (landmark_last_level >= -1, "landmark_last_level must be -1 (no landmark stage) or a level");
  require (landmark_passes >= 0, "landmark_passes must be >= 0");
  require (nonNegative (landmark_smoothing_weight), "landmark_smoothing_weight must be finite and >= 0");
  require (landmark_box_half_width > 0.0 && std::isfinite (landmark_box_half_width),
           "landmark_box_half_width must be finite and > 0");
  for (int passes : surface_passes)
    require (passes >= 0, "surface_passes must be >= 0");
  require (nonNegative (smoothing_weight), "smoothing_weight must be finite and >= 0");
  require (surface_box_half_width > 0.0 && std::isfinite (surface_box_half_width),
           "surface_box_half_width must be finite and > 0");
  for (double width : surface_box_half_width_per_level)
    require (width > 0.0 && std::isfinite (width), "surface_box_half_width_per_level must hold finite values > 0");
  require (surface_loss_scale > 0.0 && std::isfinite (surface_loss_scale), "surface_loss_scale must be finite and > 0 (mm)");
  require (nonNegative (surface_landmark_weight), "surface_landmark_weight must be finite and >= 0");
  require (similarity_refinement_last_level >= -1, "similarity_refinement_last_level must be -1 (off) or a level");
  require (nonNegative (scale_prior_sigma), "scale_prior_sigma must be finite and >= 0 (0: no prior)");
  require (similarity_refinement_iterations >= 1, "similarity_refinement_iterations must be >= 1");
  require (max_correspondence_distance > 0.0 && std::isfinite (max_correspondence_distance),
           "max_correspondence_distance must be finite and > 0 (mm)");
  require (max_normal_angle_deg > 0.0 && max_normal_angle_deg <= 180.0, "max_normal_angle_deg must be in (0, 180]");
  for (double angle : max_normal_angle_deg_per_level)
    require (angle > 0.0 && angle <= 180.0, "max_normal_angle_deg_per_level must hold values in (0, 180]");
  require (nonNegative (correspondence_gate_factor), "correspondence_gate_factor must be finite and >= 0");
  require (correspondence_gate_floor > 0.0 && std::isfinite (correspondence_gate_floor),
           "correspondence_gate_floor must be finite and > 0 (mm)");
  require (vertex_sampling_levels >= -1, "vertex_sampling_levels must be -1 (every vertex) or >= 0");
  for (int levels : vertex_sampling_levels_per_level)
    require (levels >= -1, "vertex_sampling_levels_per_level must hold values >= -1");
  require (nonNegative (landmark_weight), "landmark_weight must be finite and >= 0");
  require (nonNegative (temporal_weight), "temporal_weight must be finite and >= 0");
  require (max_solver_iterations >= 1, "max_solver_iterations must be >= 1");
  require (solver_function_tolerance > 0.0 && solver_function_tolerance < 1.0,
           "solver_function_tolerance must be in (0, 1)");
  require (initial_trust_region_radius > 0.0 && std::isfinite (initial_trust_region_radius),
           "initial_trust_region_radius must be finite and > 0");
  require (max_linear_solver_iterations >= 1, "max_linear_solver_iterations must be >= 1");
  require (active_set_iterations >= 0, "active_set_iterations must be >= 0 (0: one solve per pass)");
  require (min_landmarks >= 3, "min_landmarks must be >= 3 (a similarity needs 3 points)");
  require (nonNegative (max_landmark_surface_distance), "max_landmark_surface_distance must be finite and >= 0");
}

FittingOptions
recommendedFittingOptions ()
{
  FittingOptions options;
  options.surface_box_half_width = 3.0;
  options.surface_landmark_weight = 0.03;
  options.similarity_refinement_last_level = 5;
  options.scale_prior_sigma = 0.02;
  options.solver_function_tolerance = 1e-3;
  // Level 3 sampled one level finer instead of two, with two more passes: the validation fits' accuracy at four
  // fifths of the time (docs/ARCHITECTURE.md, "Fitting speed").
  options.surface_passes = {6, 5, 4, 5, 2, 1};
  options.vertex_sampling_levels_per_level = {2, 2, 2, 1};
  // The normal test from level 2 on: pairs with an occluder resting on the face (docs/fitting/prior_calibration.md).
  options.max_normal_angle_deg = 50.0;
  options.max_normal_angle_deg_per_level = {180.0, 180.0};
  return options;
}

int
FittingOptions::vertexSamplingLevels (int level) const
{
  return entryFor (vertex_sampling_levels_per_level, level, vertex_sampling_levels);
}

double
FittingOptions::maxNormalAngleDeg (int level) const
{
  return entryFor (max_normal_angle_deg_per_level, level, max_normal_angle_deg);
}

double
FittingOptions::surfaceBoxHalfWidth (int level) const
{
  return entryFor (surface_box_half_width_per_level, level, surface_box_half_width);
}

FittingOptions
loadFittingOptions (const LaunchConfig& config, FittingOptions options)
{
  // A number, integer (range-checked), bool or list of numbers, read as the field's type.
  const auto set = [&] (const char* key, auto& field) { config.assign (std::string ("fit.") + key, field); };
  // A named value parsed by \a parse; its InvalidInputError becomes a FileError naming the config.
  const auto named = [&] (const char* key, const auto& parse, auto& field) {
    if (const auto text = config.getString (std::string ("fit.") + key)) {
      try {
        field = parse (*text);
      }
      catch (const InvalidInputError& error) {
        throw FileError (config.source (), error.what ());
      }
    }
  };
  named ("solver", parseFittingSolver, options.solver);
  set ("landmark_last_level", options.landmark_last_level);
  set ("landmark_passes", options.landmark_passes);
  set ("landmark_smoothing_weight", options.landmark_smoothing_weight);
  set ("landmark_box_half_width", options.landmark_box_half_width);
  named ("surface_loss", parseSurfaceLoss, options.surface_loss);
  set ("surface_loss_scale", options.surface_loss_scale);
  set ("surface_landmark_weight", options.surface_landmark_weight);
  set ("similarity_refinement_last_level", options.similarity_refinement_last_level);
  set ("similarity_refinement_iterations", options.similarity_refinement_iterations);
  set ("scale_prior_sigma", options.scale_prior_sigma);
  set ("similarity_refinement_scale", options.similarity_refinement_scale);
  set ("surface_box_half_width_per_level", options.surface_box_half_width_per_level);
  set ("surface_passes", options.surface_passes);
  set ("smoothing_weight", options.smoothing_weight);
  set ("surface_box_half_width", options.surface_box_half_width);
  set ("max_correspondence_distance", options.max_correspondence_distance);
  set ("max_normal_angle_deg", options.max_normal_angle_deg);
  set ("max_normal_angle_deg_per_level", options.max_normal_angle_deg_per_level);
  set ("correspondence_gate_factor", options.correspondence_gate_factor);
  set ("correspondence_gate_floor", options.correspondence_gate_floor);
  set ("vertex_sampling_levels", options.vertex_sampling_levels);
  set ("vertex_sampling_levels_per_level", options.vertex_sampling_levels_per_level);
  set ("landmark_weight", options.landmark_weight);
  set ("temporal_weight", options.temporal_weight);
  named ("temporal_term", parseTemporalTerm, options.temporal_term);
  set ("max_solver_iterations", options.max_solver_iterations);
  set ("max_linear_solver_iterations", options.max_linear_solver_iterations);
  set ("solver_function_tolerance", options.solver_function_tolerance);
  set ("initial_trust_region_radius", options.initial_trust_region_radius);
  set ("active_set_iterations", options.active_set_iterations);
  if (const auto threads = config.getInteger ("fit.threads")) {
    if (*threads < 0 || *threads > std::numeric_limits<unsigned>::max ())
      throw FileError (config.source (), "'fit.threads' must be >= 0 and fit an unsigned int");
    options.threads = static_cast<unsigned> (*threads);
  }
  set ("min_landmarks", options.min_landmarks);
  set ("max_landmark_surface_distance", options.max_landmark_surface_distance);
  set ("correct_mirrored_landmarks", options.correct_mirrored_landmarks);
  config.rejectUnknownKeys ("fit.", "fitting parameter");
  return config.validated (options);
}

} // namespace mlwave
} // namespace pcl
