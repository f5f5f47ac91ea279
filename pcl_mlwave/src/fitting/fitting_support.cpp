#include "fitting_support.h"

#include <pcl/mlwave/common/statistics.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

Correspondences
findCorrespondences (const FaceTemplate& face, const Eigen::Matrix3Xd& fitted, const FittingTarget& target,
                     const FittingOptions& options, FarDistances far, int level, const std::vector<int>& hints)
{
  const std::vector<NearestTargetPoint> nearest =
    target.nearest (fitted, options.threads, face.mask (),
                    far == FarDistances::Skipped ? options.max_correspondence_distance
                                                 : std::numeric_limits<double>::infinity (),
                    hints);
  const double tau2 = options.max_correspondence_distance * options.max_correspondence_distance;
  const double angle = options.maxNormalAngleDeg (level);
  const bool check_normals = angle < 180.0;
  const double min_cos = std::cos (angle * M_PI / 180.0);
  const GridSize& grid = face.grid ();
  Correspondences result;
  result.index.assign (static_cast<std::size_t> (fitted.cols ()), -1);
  result.distances.setConstant (fitted.cols (), std::numeric_limits<double>::quiet_NaN ());
  result.nearest = indicesOf (nearest);  // -1 where masked (not searched) or beyond the bound
  for (Eigen::Index g = 0; g < fitted.cols (); ++g) {
    if (face.isMasked (g))
      continue;
    const NearestTargetPoint& p = nearest[static_cast<std::size_t> (g)];
    result.distances[g] = std::sqrt (p.squared_distance);
    if (p.index < 0 || p.squared_distance > tau2)
      continue;
    if (check_normals && target.hasNormal (p.index)) {
      const int r = grid.rowOf (g), c = grid.colOf (g);
      const auto at = [&] (int rr, int cc) {
        return fitted.col (grid.index (std::clamp (rr, 0, grid.rows - 1), std::clamp (cc, 0, grid.cols - 1)));
      };
      const Eigen::Vector3d normal = (at (r, c + 1) - at (r, c - 1)).cross (at (r + 1, c) - at (r - 1, c));
      const double length = normal.norm ();
      if (length > 0.0 && std::abs (normal.dot (target.normals ().col (p.index))) < min_cos * length)
        continue;
    }
    result.index[static_cast<std::size_t> (g)] = p.index;
  }
  if (options.correspondence_gate_factor > 0.0) {
    std::vector<double> paired;
    for (Eigen::Index g = 0; g < fitted.cols (); ++g)
      if (result.index[static_cast<std::size_t> (g)] >= 0)
        paired.push_back (result.distances[g]);
    if (!paired.empty ()) {
      const double gate = std::max (options.correspondence_gate_floor, options.correspondence_gate_factor * median (paired));
      for (Eigen::Index g = 0; g < fitted.cols (); ++g)
        if (result.distances[g] > gate)
          result.index[static_cast<std::size_t> (g)] = -1;
    }
  }
  return result;
}

WeightBounds
boxBounds (double mean, double stddev, double lambda, double reference, double value, bool fit)
{
  const double half = lambda * stddev;
  WeightBounds bounds {std::min (mean - half, reference), std::max (mean + half, reference), false};
  if (!fit || !(bounds.upper > bounds.lower)) {
    const double epsilon = 1e-12 * std::max (1.0, std::abs (value));
    return {value - epsilon, value + epsilon, true};
  }
  bounds.lower = std::min (bounds.lower, value);
  bounds.upper = std::max (bounds.upper, value);
  return bounds;
}

FitResult
assembleFitResult (Eigen::Matrix3Xd model_shape, const SimilarityTransform& similarity, Eigen::MatrixXd identity_weights,
                   Eigen::MatrixXd expression_weights, Eigen::VectorXd distances, const std::vector<int>& correspondence,
                   FitReport report)
{
  FitResult result;
  result.fitted_vertices = similarity.apply (model_shape);
  result.model_shape = std::move (model_shape);
  result.similarity = similarity;
  result.identity_weights = std::move (identity_weights);
  result.expression_weights = std::move (expression_weights);
  result.vertex_distances = std::move (distances);
  result.vertex_has_correspondence.resize (correspondence.size ());
  for (std::size_t g = 0; g < correspondence.size (); ++g)
    result.vertex_has_correspondence[g] = correspondence[g] >= 0 ? 1 : 0;
  result.report = std::move (report);
  return result;
}

SimilarityRefinementProblem
surfaceSimilarityProblem (const Eigen::Matrix3Xd& model_shape, const std::vector<int>& correspondence,
                          const FittingTarget& target, const Eigen::Matrix3Xd& model_landmarks,
                          const Eigen::Matrix3Xd& data_landmarks, int unmasked, const FittingOptions& options,
                          const PosePrior& prior)
{
  Eigen::Index pairs = 0;
  for (int p : correspondence)
    pairs += p >= 0 ? 1 : 0;
  SimilarityRefinementProblem problem;
  problem.model_points.resize (3, pairs);
  problem.targets.resize (3, pairs);
  const bool normals = target.normals ().cols () > 0;
  if (normals)
    problem.normals.resize (3, pairs);
  Eigen::Index k = 0;
  for (std::size_t g = 0; g < correspondence.size (); ++g) {
    const int p = correspondence[g];
    if (p < 0)
      continue;
    problem.model_points.col (k) = model_shape.col (static_cast<Eigen::Index> (g));
    problem.targets.col (k) = target.points ().col (p);
    if (normals)
      problem.normals.col (k) = target.normals ().col (p);
    ++k;
  }
  problem.model_landmarks = model_landmarks;
  problem.data_landmarks = data_landmarks;
  problem.landmark_weight =
    model_landmarks.cols () > 0 ? options.surface_landmark_weight * unmasked / static_cast<double> (model_landmarks.cols ()) : 0.0;
  if (options.scale_prior_sigma > 0.0)
    problem.scale_prior_weight = 2.0 * unmasked / (options.scale_prior_sigma * options.scale_prior_sigma);
  if (prior.reference && prior.weight > 0.0 && prior.points.cols () > 0) {
    problem.prior_points = prior.points;
    problem.prior_targets = prior.reference->apply (prior.points);
    problem.prior_weight = prior.weight * unmasked / static_cast<double> (prior.points.cols ());
  }
  return problem;
}

SimilarityRefinementOptions
surfaceSimilarityOptions (const FittingOptions& options)
{
  SimilarityRefinementOptions refinement;
  refinement.iterations = options.similarity_refinement_iterations;
  // The pose is refined robustly even when the weight solves use plain squares: a few spikes or an occluder
  // inside tau would otherwise tilt the whole face.
  refinement.loss = options.surface_loss == SurfaceLoss::None ? SurfaceLoss::Huber : options.surface_loss;
  refinement.loss_scale = options.surface_loss_scale;
  refinement.fit_scale = options.similarity_refinement_scale;
  refinement.min_step_motion = kPoseStepMotionMm;
  return refinement;
}

SimilarityRefinementResult
refineSurfaceSimilarity (const SimilarityTransform& similarity, const Eigen::Matrix3Xd& model_shape,
                         const std::vector<int>& correspondence, const FittingTarget& target,
                         const Eigen::Matrix3Xd& model_landmarks, const Eigen::Matrix3Xd& data_landmarks, int unmasked,
                         const FittingOptions& options, const PosePrior& prior)
{
  return refineSimilarity (similarity,
                           surfaceSimilarityProblem (model_shape, correspondence, target, model_landmarks,
                                                     data_landmarks, unmasked, options, prior),
                           surfaceSimilarityOptions (options));
}

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
