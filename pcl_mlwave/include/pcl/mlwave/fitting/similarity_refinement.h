#pragma once

#include <pcl/mlwave/common/similarity_transform.h>

#include <Eigen/Core>

#include <string>

namespace pcl {
namespace mlwave {

/** \brief The robust loss of the surface term, shared by the weight solves (a Ceres loss) and the pose refinement
  * (iteratively reweighted least squares with the same kernel), so both minimise one energy. */
enum class SurfaceLoss
{
  None,    ///< plain squares: the paper's term
  Huber,   ///< quadratic up to the scale, linear beyond
  Cauchy   ///< log (1 + (r / scale)^2): outliers (spikes, occluders inside tau) lose their pull entirely
};

/** \brief "none", "huber" or "cauchy". */
std::string toString (SurfaceLoss loss);
/** \brief Parses toString's names; throws InvalidInputError otherwise. */
SurfaceLoss parseSurfaceLoss (const std::string& text);

/** \brief The IRLS weight of a residual \a r under \a loss with \a scale (> 0): rho'(r^2), 1 for None. */
double robustWeight (SurfaceLoss loss, double scale, double r);

/** \brief The dense correspondences a pose is refined from, all in the scan frame's units (mm).
  *
  * Surface pairs: model-frame points (the current fitted shape before the similarity), their targets and the
  * targets' unit normals (a NaN column: point-to-point). Landmarks: model-frame template landmarks and their data
  * positions, each weighted as \a landmark_weight surface pairs (the fitting energy's rho_L |X| / |L|).
  */
struct SimilarityRefinementProblem
{
  Eigen::Matrix3Xd model_points;
  Eigen::Matrix3Xd targets;
  Eigen::Matrix3Xd normals;  ///< empty or 3 x pairs; NaN columns have no normal
  Eigen::Matrix3Xd model_landmarks;
  Eigen::Matrix3Xd data_landmarks;
  double landmark_weight = 0.0;
  /** A prior on the scale, w (ln s)^2 / 2 added to the cost (0: none): scans in known units hold faces at scale 1,
    * and the model's identity space, not the similarity, should explain a face's size. */
  double scale_prior_weight = 0.0;
  /** A prior on the pose (none when empty): model-frame points and where a reference pose puts them, each weighted as
    * \a prior_weight surface pairs. A tracked frame holds the previous frame's pose this way in the directions
    * its surface leaves open (the face sliding along itself while the shape makes up for it). */
  Eigen::Matrix3Xd prior_points;
  Eigen::Matrix3Xd prior_targets;
  double prior_weight = 0.0;
};

/** \brief How the refinement runs. */
struct SimilarityRefinementOptions
{
  int iterations = 5;                   ///< Gauss-Newton steps (each reweights the residuals)
  SurfaceLoss loss = SurfaceLoss::Huber;
  double loss_scale = 1.0;              ///< mm
  bool fit_scale = true;                ///< false: rotation and translation only
  int min_pairs = 30;                   ///< fewer surface pairs (and no landmarks): the start is kept
  /** Stop once an accepted step moves no point by more than this (mm, a bound over the points' extent about the
    * centroid); 0: only when the step itself is negligible (1e-8 in scale and rotation, 1e-6 mm in translation). The
    * reweighting converges linearly, about tenfold per step, so the last steps of a converged pose move microns. */
  double min_step_motion = 0.0;
};

/** \brief What a refinement did. */
struct SimilarityRefinementResult
{
  SimilarityTransform transform;
  double initial_cost = 0.0;  ///< robust cost sum rho (r^2) / 2 before and after
  double final_cost = 0.0;
  int iterations = 0;
  bool refined = false;       ///< false: too few pairs, the start returned unchanged
};

/** \brief Refines a similarity (rotation, translation, scale) from dense point-to-plane surface correspondences
  * and landmarks: the pose step of the fit's alternation between pose and shape ("pose from the surface").
  *
  * Minimises sum_i rho (n_i . (T x_i - p_i)) + w_L sum_j |T l_j - d_j|^2 by Gauss-Newton on a 7-parameter
  * update about the centroid of the transformed points, T' = (e^ds R_w (T x - c) + c + dt), with the robust
  * weights recomputed every step (IRLS). A step that raises the cost is halved up to four times, then the
  * refinement stops. The landmarks are a term, not a constraint: a wrong initial scale of 10 % or 5 degrees of
  * rotation from noisy landmarks is corrected by the surface.
  */
SimilarityRefinementResult
refineSimilarity (const SimilarityTransform& start, const SimilarityRefinementProblem& problem,
                  const SimilarityRefinementOptions& options = SimilarityRefinementOptions ());

} // namespace mlwave
} // namespace pcl
