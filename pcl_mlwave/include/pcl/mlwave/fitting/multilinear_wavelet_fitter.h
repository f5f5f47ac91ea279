#pragma once

#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/fitting_options.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <vector>

namespace pcl {
namespace mlwave {

class VertexCoefficientMap;

/** \brief Where a fit starts and what it may change; the defaults are a fresh static fit.
  *
  * Tracking starts each frame from the previous one: its weights and similarity, identity held fixed, the
  * previous shape for the temporal term.
  */
struct FittingStart
{
  /** m2 x coefficients and m3 x coefficients; empty: the training means (the box centres). */
  Eigen::MatrixXd identity_weights;
  Eigen::MatrixXd expression_weights;
  /** Used when the initialisation stage is skipped, or when too few landmarks are given to solve one. */
  std::optional<SimilarityTransform> similarity;
  /** Run the landmark stage (it needs landmarks); otherwise the similarity above is kept. */
  bool run_initialisation = true;
  bool fit_identity = true;
  bool fit_expression = true;
  /** The previous frame's model shape (3 x grid vertices) for the temporal term; empty: none. */
  Eigen::Matrix3Xd previous_shape;
  /** Surface passes per level for this fit (FittingOptions::surface_passes' meaning); empty: the options'. A tracked
    * frame starts next to its answer and may need fewer. */
  std::vector<int> surface_passes;
  /** Vertex sampling per level for this fit (FittingOptions::vertex_sampling_levels_per_level's meaning); levels
    * beyond the list, and every level when it is empty, sample as the options say. A tracked frame may sample a
    * level more sparsely than a static fit, whose pairs must move the face from the mean. */
  std::vector<int> vertex_sampling_levels_per_level;
  /** rho_P: every surface pose step is pulled towards \a pose_prior (a tracked frame: the pose its motion so far
    * predicts), weighted as rho_L is against the surface; 0 (or no pose_prior): no pull. */
  double pose_prior_weight = 0.0;
  std::optional<SimilarityTransform> pose_prior;
};

/** \brief Fits a MultilinearWaveletModel to a scan (paper section 5): landmark, point-to-plane surface,
  * bi-Laplacian smoothing and temporal terms as Ceres residual blocks, the box prior as parameter bounds,
  * coarse to fine.
  *
  * FittingOptions::solver picks one Ceres problem per level (every coefficient new at the level, all
  * cores) or the authors' per-coefficient scheme. Every problem optimises only the coefficients of its
  * level; the share of all other coefficients in a term is folded into the term's constant. A fitter is
  * built once per model and may fit many scans (from several threads: fit () is const).
  */
class MultilinearWaveletFitter
{
public:
  using Ptr = std::shared_ptr<MultilinearWaveletFitter>;

  /** \brief Throws InvalidInputError for a null model. */
  explicit MultilinearWaveletFitter (MultilinearWaveletModel::ConstPtr model);
  ~MultilinearWaveletFitter ();

  /** \brief Sets the options; throws InvalidInputError when they are out of range. */
  void setOptions (const FittingOptions& options);
  const FittingOptions& getOptions () const { return options_; }
  const MultilinearWaveletModel& getModel () const { return *model_; }

  /** \brief Fits \a target (scan frame, mm) given \a landmarks (template names, scan frame, mm; names the
    * template lacks are ignored).
    *
    * Throws InvalidInputError when fewer than min_landmarks landmarks are shared with the template (unless
    * the initialisation is skipped with a similarity given), when a landmark lies farther than
    * max_landmark_surface_distance from the scan, or when \a start has weights of the wrong size. A
    * mirrored left/right labelling is corrected with a warning in the report when the option is on.
    */
  FitResult
  fit (const FittingTarget& target, const LandmarkSet& landmarks, const FittingStart& start = FittingStart ()) const;

  /** \brief The template landmarks in the order and names of \a landmarks that the template has. */
  LandmarkSet modelLandmarks (const Eigen::Matrix3Xd& model_shape, const LandmarkSet& landmarks) const;
  /** \brief The landmarks to report on a fit of a frame with \a given landmarks: modelLandmarks at their names, or
    * without any every template landmark (the detected ones), as mlw_fit writes them without --landmarks. */
  LandmarkSet reportedLandmarks (const Eigen::Matrix3Xd& model_shape, const LandmarkSet& given) const;

private:
  struct Term;
  struct Precomputed;
  class Run;

  /** The smoothing stencils of every grid vertex of levels 0 to \a up_to_level, computed on first use, one level at a
    * time (fit_static.yaml smooths only in its initialisation, at the vertices of levels 0-4). Safe to call from
    * concurrent fits. */
  const Precomputed& smoothingTerms (int up_to_level) const;
  /** Every level's stencils and, for each coefficient, the vertices whose stencil it enters (the paper solver's). */
  const Precomputed& smoothingIndex () const;

  MultilinearWaveletModel::ConstPtr model_;
  FittingOptions options_;
  /** The synthesis basis transposed (grid vertex -> coefficients); internal (src/fitting). */
  std::unique_ptr<const VertexCoefficientMap> map_;
  std::unique_ptr<Precomputed> smoothing_;  ///< filled lazily by smoothingTerms (its parts are once-guarded)
};

} // namespace mlwave
} // namespace pcl
