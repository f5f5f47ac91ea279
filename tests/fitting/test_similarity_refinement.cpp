#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/similarity_refinement.h>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

using namespace pcl::mlwave;

/** A face-sized curved patch (mm): z = 30 cos, a ridge along y, so that every pose parameter is determined. */
Eigen::Vector3d
surfacePoint (double u, double v)
{
  return {u, v, 30.0 * std::cos (u / 60.0) * std::cos (v / 70.0) + 8.0 * std::exp (-(u * u) / 200.0)};
}

Eigen::Vector3d
surfaceNormal (double u, double v)
{
  const double h = 1e-4;
  const Eigen::Vector3d du = (surfacePoint (u + h, v) - surfacePoint (u - h, v)) / (2 * h);
  const Eigen::Vector3d dv = (surfacePoint (u, v + h) - surfacePoint (u, v - h)) / (2 * h);
  return du.cross (dv).normalized ();
}

SimilarityTransform
truePose ()
{
  SimilarityTransform pose;
  pose.scale = 1.0;
  pose.rotation = Eigen::AngleAxisd (0.3, Eigen::Vector3d (0.2, 1.0, 0.1).normalized ()).toRotationMatrix ();
  pose.translation = Eigen::Vector3d (5.0, -12.0, 640.0);
  return pose;
}

/** The start a wrong landmark similarity gives: 10 % too large and 5 degrees off, 3 mm shifted. */
SimilarityTransform
wrongStart (const SimilarityTransform& truth)
{
  SimilarityTransform start = truth;
  start.scale *= 1.10;
  start.rotation = Eigen::AngleAxisd (5.0 * M_PI / 180.0, Eigen::Vector3d (1.0, 0.4, -0.3).normalized ()) * truth.rotation;
  start.translation += Eigen::Vector3d (3.0, -1.0, 2.0);
  return start;
}

/** Model points on the surface and, as the fitter builds them, targets: the nearest scan points, here the exact
  * images under the true pose with their normals. */
SimilarityRefinementProblem
problemOn (const SimilarityTransform& truth, int grid, double noise, double outlier_fraction, unsigned seed)
{
  std::mt19937 rng (seed);
  std::normal_distribution<double> gauss (0.0, 1.0);
  std::uniform_real_distribution<double> uniform (0.0, 1.0);
  SimilarityRefinementProblem problem;
  problem.model_points.resize (3, grid * grid);
  problem.targets.resize (3, grid * grid);
  problem.normals.resize (3, grid * grid);
  int k = 0;
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j, ++k) {
      const double u = -70.0 + 140.0 * i / (grid - 1), v = -90.0 + 180.0 * j / (grid - 1);
      problem.model_points.col (k) = surfacePoint (u, v);
      const Eigen::Vector3d normal = truth.rotation * surfaceNormal (u, v);
      Eigen::Vector3d target = truth.apply (surfacePoint (u, v)) + noise * gauss (rng) * normal;
      if (uniform (rng) < outlier_fraction)
        target += (8.0 + 2.0 * uniform (rng)) * normal;  // spikes inside tau
      problem.targets.col (k) = target;
      problem.normals.col (k) = normal;
    }
  return problem;
}

double
rotationErrorDeg (const SimilarityTransform& a, const SimilarityTransform& b)
{
  return Eigen::AngleAxisd (a.rotation.transpose () * b.rotation).angle () * 180.0 / M_PI;
}

TEST (SimilarityRefinement, CorrectsATenPercentScaleAndFiveDegreeRotationFromTheSurfaceAlone)
{
  const SimilarityTransform truth = truePose ();
  SimilarityRefinementOptions options;
  options.loss = SurfaceLoss::None;
  options.iterations = 30;
  // Point-to-plane pairs slide along the surface: one refinement of fixed pairs is an ICP step, so the pairs
  // stay those of the true correspondence here and the solve must land on the truth.
  const SimilarityRefinementResult refined = refineSimilarity (wrongStart (truth), problemOn (truth, 40, 0.0, 0.0, 1), options);
  ASSERT_TRUE (refined.refined);
  EXPECT_NEAR (refined.transform.scale, 1.0, 1e-6);
  EXPECT_LT (rotationErrorDeg (refined.transform, truth), 1e-4);
  EXPECT_LT ((refined.transform.translation - truth.translation).norm (), 1e-3);
  EXPECT_LT (refined.final_cost, 1e-8 * refined.initial_cost);
}

TEST (SimilarityRefinement, AMotionToleranceStopsOnceAStepMovesThePointsLessAndLandsWithinIt)
{
  // Noisy pairs with spikes under a Huber loss (the fitter's pose step): the reweighting converges step by step, so
  // run to a negligible step the refinement takes several more steps than the ones that move the points; with a
  // tolerance it stops at the first step that moves no point by more than it, within it of the full answer.
  const SimilarityTransform truth = truePose ();
  const SimilarityRefinementProblem problem = problemOn (truth, 40, 0.3, 0.08, 3);
  SimilarityRefinementOptions options;
  options.iterations = 12;
  const SimilarityRefinementResult full = refineSimilarity (wrongStart (truth), problem, options);
  options.min_step_motion = 1e-3;
  const SimilarityRefinementResult stopped = refineSimilarity (wrongStart (truth), problem, options);
  EXPECT_GE (stopped.iterations, 2);
  EXPECT_LT (stopped.iterations, full.iterations);
  const double apart =
    (stopped.transform.apply (problem.model_points) - full.transform.apply (problem.model_points)).colwise ().norm ().maxCoeff ();
  EXPECT_LT (apart, 1e-3) << stopped.iterations << " of " << full.iterations << " steps";
  EXPECT_GE (stopped.final_cost, full.final_cost);
  // Too large a tolerance stops after the first step.
  options.min_step_motion = 1e3;
  EXPECT_EQ (refineSimilarity (wrongStart (truth), problem, options).iterations, 1);
}

TEST (SimilarityRefinement, ARobustLossIgnoresSpikesThatPlainSquaresFollow)
{
  const SimilarityTransform truth = truePose ();
  const SimilarityRefinementProblem problem = problemOn (truth, 50, 0.3, 0.08, 2);
  SimilarityRefinementOptions options;
  options.iterations = 30;
  options.loss = SurfaceLoss::None;
  const SimilarityRefinementResult plain = refineSimilarity (wrongStart (truth), problem, options);
  options.loss = SurfaceLoss::Cauchy;
  options.loss_scale = 1.0;
  const SimilarityRefinementResult robust = refineSimilarity (wrongStart (truth), problem, options);
  // 8 % spikes 8-10 mm along the normal drag the plain solution by more than a millimetre; the robust one stays
  // within the sliding freedom that point-to-plane pairs leave on a smooth patch (the same optimum is reached from
  // the true pose).
  const Eigen::Vector3d nose = surfacePoint (0.0, 0.0);
  const double plain_offset = (plain.transform.apply (nose) - truth.apply (nose)).norm ();
  const double robust_offset = (robust.transform.apply (nose) - truth.apply (nose)).norm ();
  EXPECT_GT (plain_offset, 1.0);
  EXPECT_LT (robust_offset, 0.2);
  EXPECT_LT (robust_offset, 0.15 * plain_offset);
  EXPECT_NEAR (robust.transform.scale, 1.0, 2e-3);
  EXPECT_LT (rotationErrorDeg (robust.transform, truth), 0.1);
}

TEST (SimilarityRefinement, LandmarksAloneGiveTheLeastSquaresSimilarity)
{
  const SimilarityTransform truth = truePose ();
  SimilarityRefinementProblem problem;
  problem.model_points.resize (3, 0);
  problem.targets.resize (3, 0);
  problem.model_landmarks.resize (3, 5);
  problem.data_landmarks.resize (3, 5);
  const double uv[5][2] = {{-30, 20}, {30, 20}, {0, 0}, {-20, -30}, {20, -30}};
  for (int j = 0; j < 5; ++j) {
    problem.model_landmarks.col (j) = surfacePoint (uv[j][0], uv[j][1]);
    problem.data_landmarks.col (j) = truth.apply (surfacePoint (uv[j][0], uv[j][1]));
  }
  problem.landmark_weight = 100.0;
  SimilarityRefinementOptions options;
  options.min_pairs = 0;
  options.iterations = 30;
  const SimilarityRefinementResult refined = refineSimilarity (wrongStart (truth), problem, options);
  EXPECT_NEAR (refined.transform.scale, 1.0, 1e-8);
  EXPECT_LT (rotationErrorDeg (refined.transform, truth), 1e-6);
  EXPECT_LT ((refined.transform.translation - truth.translation).norm (), 1e-6);
}

TEST (SimilarityRefinement, RigidModeKeepsTheScale)
{
  const SimilarityTransform truth = truePose ();
  SimilarityTransform start = truth;
  start.rotation = Eigen::AngleAxisd (0.05, Eigen::Vector3d::UnitX ()) * truth.rotation;
  start.scale = 1.02;
  SimilarityRefinementOptions options;
  options.fit_scale = false;
  const SimilarityRefinementResult refined = refineSimilarity (start, problemOn (truth, 30, 0.0, 0.0, 3), options);
  EXPECT_DOUBLE_EQ (refined.transform.scale, 1.02);
  EXPECT_LT (rotationErrorDeg (refined.transform, truth), 0.5);
}

TEST (SimilarityRefinement, APosePriorHoldsTheDirectionsTheSurfaceLeavesOpen)
{
  // A plane z = 0 seen 2 mm higher: the data fix z, two tilts and the scale, but not the slide within the plane.
  SimilarityRefinementProblem problem;
  const int n = 20;
  problem.model_points.resize (3, n * n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      problem.model_points.col (r * n + c) << 4.0 * c - 40.0, 4.0 * r - 40.0, 0.0;
  problem.targets = problem.model_points;
  problem.targets.row (2).array () += 2.0;
  problem.normals = Eigen::Matrix3Xd::Zero (3, n * n);
  problem.normals.row (2).setOnes ();
  SimilarityRefinementOptions options;
  options.loss = SurfaceLoss::None;
  options.fit_scale = false;
  options.iterations = 10;
  SimilarityTransform start;  // the previous frame's pose, 3 mm along x from where the prior holds it
  start.translation = Eigen::Vector3d (3.0, 0.0, 0.0);
  const SimilarityRefinementResult free = refineSimilarity (start, problem, options);
  EXPECT_NEAR (free.transform.translation.z (), 2.0, 1e-6);
  EXPECT_NEAR (free.transform.translation.x (), 3.0, 1e-6);  // nothing in the data moves it
  // The prior, at the weight of a tenth of the surface pairs, pulls the open direction to its reference and
  // leaves the determined one nearly where the data put it.
  problem.prior_points = problem.model_points;
  problem.prior_targets = problem.prior_points;
  problem.prior_weight = 0.1;
  const SimilarityRefinementResult held = refineSimilarity (start, problem, options);
  EXPECT_NEAR (held.transform.translation.x (), 0.0, 1e-3);
  EXPECT_NEAR (held.transform.translation.y (), 0.0, 1e-3);
  EXPECT_NEAR (held.transform.translation.z (), 2.0 / 1.1, 1e-2);  // data 1 : prior 0.1 on z
  problem.prior_targets.conservativeResize (3, 10);
  EXPECT_THROW (refineSimilarity (start, problem, options), InvalidInputError);
}

TEST (SimilarityRefinement, TooFewPairsKeepTheStartAndBadSizesThrow)
{
  const SimilarityTransform truth = truePose ();
  SimilarityRefinementProblem problem = problemOn (truth, 4, 0.0, 0.0, 4);  // 16 pairs < 30
  const SimilarityRefinementResult kept = refineSimilarity (wrongStart (truth), problem);
  EXPECT_FALSE (kept.refined);
  EXPECT_DOUBLE_EQ (kept.transform.scale, wrongStart (truth).scale);
  problem.targets.conservativeResize (3, 10);
  EXPECT_THROW (refineSimilarity (truth, problem), InvalidInputError);
  EXPECT_EQ (parseSurfaceLoss ("cauchy"), SurfaceLoss::Cauchy);
  EXPECT_EQ (toString (SurfaceLoss::Huber), "huber");
  EXPECT_THROW (parseSurfaceLoss ("tukey"), InvalidInputError);
  EXPECT_DOUBLE_EQ (robustWeight (SurfaceLoss::Huber, 1.0, 4.0), 0.25);
  EXPECT_DOUBLE_EQ (robustWeight (SurfaceLoss::Cauchy, 1.0, 1.0), 0.5);
}

} // namespace
