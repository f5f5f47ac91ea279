#pragma once

#include <pcl/mlwave/fitting/similarity_refinement.h>

#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

class LaunchConfig;

/** \brief How the per-coefficient weights of one level are optimised. */
enum class FittingSolver
{
  /** One Ceres problem per level and pass, holding every coefficient new at that level (multi-threaded). */
  LevelProblem,
  /** The authors' scheme: each coefficient new at the level optimised on its own, one after another, with
    * every other coefficient held at its current value (FACTS.md section 1). */
  PerCoefficient
};

/** \brief Where the temporal term rho_T |X - X_prev|^2 is measured. */
enum class TemporalTerm
{
  /** At every sampled unmasked vertex, 3 rows each (the paper): the term's rows outnumber the surface term's 3:1. */
  Vertices,
  /** At every wavelet coefficient of the level, rho_T d_c |s_c - s_c,prev|^2 with d_c the squared norm of basis
    * function c over the unmasked vertices: the diagonal of |B (S - S_prev)|^2, the vertex form in coefficient
    * space; 3 rows per coefficient on its own block, so it adds almost nothing to a solve. */
  Coefficients
};

/** \brief "level" or "paper". */
std::string
toString (FittingSolver solver);

/** \brief "vertices" or "coefficients". */
std::string
toString (TemporalTerm term);

/** \brief Parses "vertices" / "coefficients"; throws InvalidInputError for anything else. */
TemporalTerm
parseTemporalTerm (const std::string& text);

/** \brief Parses "level" / "paper"; throws InvalidInputError for anything else. */
FittingSolver
parseFittingSolver (const std::string& text);

/** \brief Every parameter of a static fit (paper section 5), with the reference's values as defaults.
  *
  * The fit runs two stages, both coarse to fine over wavelet levels. Initialisation fits landmarks, prior and
  * smoothing on levels 0..landmark_last_level, re-solving the similarity from the landmarks before every
  * pass. Surface fitting then fixes the similarity and fits all terms on levels 0..finest; level j gets
  * surface_passes[j] passes, each starting with a fresh nearest-neighbour search.
  */
struct FittingOptions
{
  FittingSolver solver = FittingSolver::LevelProblem;

  // Initialisation (landmark stage).
  /** Finest level fitted in the landmark stage (the reference: 2). */
  int landmark_last_level = 2;
  /** Passes per level in the landmark stage (the reference: 4). */
  int landmark_passes = 4;
  /** rho_S during initialisation (the reference: 1000). */
  double landmark_smoothing_weight = 1000.0;
  /** Box half-width lambda during initialisation, in training standard deviations (paper: 1). */
  double landmark_box_half_width = 1.0;

  // Surface fitting.
  /** Passes of level j = surface_passes[j]; levels beyond the list get none (the reference: 6 - j). */
  std::vector<int> surface_passes = {6, 5, 4, 3, 2, 1};
  /** rho_S during surface fitting: 0 (fit_static) or 100 (fit_smooth) in the paper. */
  double smoothing_weight = 0.0;
  /** Box half-width lambda during surface fitting (paper: 0.5), widened to include the initialisation. */
  double surface_box_half_width = 0.5;
  /** tau: nearest neighbours farther than this (mm) give no surface term (paper: 10 mm). */
  double max_correspondence_distance = 10.0;
  /** Neighbours whose normal deviates more than this from the model normal are dropped (degrees;
    * 180 disables the test, as in the reference MLW fitter). */
  double max_normal_angle_deg = 180.0;
  /** max_normal_angle_deg per level (index = level) for the searches before that level's passes; levels beyond the
    * list, and a fit's final search, use max_normal_angle_deg. Empty: max_normal_angle_deg everywhere. */
  std::vector<double> max_normal_angle_deg_per_level;
  /** An adaptive gate under tau: a pass keeps only the pairs within max(correspondence_gate_floor,
    * correspondence_gate_factor x the median pair distance); 0 = off (tau only). Why: an occluder (a hand, hair) in
    * front of the face lies a few mm to a few cm off it; once the face is close to its data (median 0.2-0.5 mm),
    * the occluder's points are outliers by that measure, where a fixed tau still pulls the face towards them. */
  double correspondence_gate_factor = 0.0;
  double correspondence_gate_floor = 3.0;  ///< mm

  /** Box half-width per surface level (index = level); levels beyond the list use surface_box_half_width.
    * Empty: surface_box_half_width everywhere. */
  std::vector<double> surface_box_half_width_per_level;
  /** Robust loss of the surface term (Ceres loss in the weight solves, the same kernel in the pose refinement);
    * None is the paper's plain squares inside tau. */
  SurfaceLoss surface_loss = SurfaceLoss::None;
  /** Scale of the robust loss (mm). */
  double surface_loss_scale = 1.0;
  /** rho_L during surface fitting (the paper keeps rho_L = 1 throughout): noisy annotations pull a detailed fit
    * less when the dense surface carries the pose and shape. */
  double surface_landmark_weight = 1.0;

  /** Pose from the surface: before every surface pass of levels 0..this, the similarity (rotation, translation,
    * scale) is refined from the dense robust point-to-plane correspondences with the landmarks as a term, and the
    * correspondences are searched again; -1 keeps the landmark similarity fixed (the paper). */
  int similarity_refinement_last_level = -1;
  /** Gauss-Newton steps of each pose refinement. */
  int similarity_refinement_iterations = 5;
  /** Refine the scale too (false: rigid refinement only). */
  bool similarity_refinement_scale = true;
  /** Prior on the refined scale: sigma of ln s (0.02: 2 %); 0 leaves the scale free. Scans in known units hold faces
    * at scale 1, so a size the landmarks misjudge is better explained by identity weights than by the similarity. The
    * term costs |X| (ln s / sigma)^2 mm^2, as if every vertex were 1 mm off at one sigma. */
  double scale_prior_sigma = 0.0;

  /** Vertex terms (surface, smoothing, temporal) of a level-l problem are taken at the grid vertices of
    * level l + this (weighted up to stand for all vertices): coarse coefficients are smooth, so a sparser
    * sample determines them at a fraction of the cost. -1 uses every vertex, as the reference. A level with an
    * entry in vertex_sampling_levels_per_level takes that entry instead (fit_static.yaml has one for levels 0-3). */
  int vertex_sampling_levels = 2;
  /** vertex_sampling_levels per level (index = level); levels beyond the list use vertex_sampling_levels. Empty:
    * vertex_sampling_levels everywhere. */
  std::vector<int> vertex_sampling_levels_per_level;

  // Both stages.
  /** rho_L in rho_L |X| / |L| (paper: 1). */
  double landmark_weight = 1.0;
  /** rho_T of the temporal term (tracking; 0 = off). */
  double temporal_weight = 0.0;
  /** Where the temporal term is measured (the previous shape's coefficients come from the wavelet analysis). */
  TemporalTerm temporal_term = TemporalTerm::Vertices;
  /** Levenberg-Marquardt iterations per Ceres solve (each pass repeats the solve). */
  int max_solver_iterations = 10;
  /** A solve stops when an iteration lowers the cost by less than this fraction (Ceres' function tolerance):
    * passes repeat, so polishing one pass's correspondences far is wasted. */
  double solver_function_tolerance = 1e-6;
  /** Levenberg-Marquardt's first trust region (Ceres' default is 1e4). Small: with the box bounds, large
    * steps are projected onto the box and rejected, which on the sample scan cost half of all iterations;
    * 0.1 left one rejection in 330 and gave the best fit. */
  double initial_trust_region_radius = 0.1;
  /** Level problems (solver: level): 0 runs each solve as one Ceres solve. N > 0 runs it in rounds of N iterations
    * (max_solver_iterations in all), holding before each round the weights that sit on a bound of their box while
    * the cost pushes them out of it, the trust region carried from round to round (fitting_detail::
    * solveBoundedActiveSet). Ceres projects steps computed without the bounds onto the box, and on a face fit a
    * third or more of the weights end on a bound, so the projected steps keep little of the decrease they promised
    * and the trust region shrinks; fit_smooth.yaml uses it (docs/ARCHITECTURE.md, "Fitting speed"). */
  int active_set_iterations = 0;
  /** Conjugate-gradient iterations per Levenberg-Marquardt step of a level problem. */
  int max_linear_solver_iterations = 20;
  /** Worker threads (nearest neighbours, Ceres); 0 = all cores. */
  unsigned threads = 0;

  // Landmarks and their checks.
  /** Fewest landmarks shared by template and data (at least 3 for the similarity). */
  int min_landmarks = 4;
  /** A data landmark farther than this from every scan point (mm) is an error (0 disables the check). */
  double max_landmark_surface_distance = 15.0;
  /** Detect a left/right mirrored landmark labelling, warn and correct it. */
  bool correct_mirrored_landmarks = true;

  /** \brief Throws InvalidInputError naming the first parameter out of its range. */
  void validate () const;

  /** \brief The surface stage's box half-width at \a level. */
  double surfaceBoxHalfWidth (int level) const;
  /** \brief The normal test's angle for the searches before a pass of \a level (-1: a fit's final search). */
  double maxNormalAngleDeg (int level) const;
  /** \brief How many levels finer than \a level its problem takes its vertex terms (-1: every vertex). */
  int vertexSamplingLevels (int level) const;
};

/** \brief The calibrated static fit (launch_configs/fit_static.yaml, docs/fitting/prior_calibration.md): the
  * defaults above, which are the paper's, with the pose refined from the surface on every level, a scale prior of
  * 2 %, a box of 3 standard deviations, rho_L = 0.03 during surface fitting, level 3 sampled one level finer
  * with 5 passes, and a 50 degree normal test from level 2 on. The registration class starts from these. */
FittingOptions
recommendedFittingOptions ();

/** \brief \a defaults with every key of the `fit:` section of \a config applied (keys named as the fields,
  * solver as "level"/"paper"); throws InvalidInputError naming the file and key for a value of the wrong
  * type or range, and for any unknown key under `fit:`. */
FittingOptions
loadFittingOptions (const LaunchConfig& config, FittingOptions defaults = FittingOptions ());

} // namespace mlwave
} // namespace pcl
