// The one bounded Levenberg-Marquardt solve of both fitters (src/fitting/bounded_solve.h): on the level problems'
// conjugate-gradient path it reaches a bounded optimum, and its projected line search costs residuals only, never a
// Jacobian the step does not need.
#include "fitting/bounded_solve.h"

#include <pcl/mlwave/common/exceptions.h>

#include <ceres/sized_cost_function.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

using namespace pcl::mlwave;

/** Rosenbrock's residuals (10 (y - x^2), 1 - x), counting the evaluations that ask for Jacobians. */
class CountingRosenbrock : public ceres::SizedCostFunction<2, 2>
{
public:
  explicit CountingRosenbrock (int& jacobian_evaluations) : jacobian_evaluations_ (jacobian_evaluations) {}

  bool
  Evaluate (double const* const* parameters, double* residuals, double** jacobians) const override
  {
    const double x = parameters[0][0], y = parameters[0][1];
    residuals[0] = 10.0 * (y - x * x);
    residuals[1] = 1.0 - x;
    if (jacobians && jacobians[0]) {
      ++jacobian_evaluations_;
      jacobians[0][0] = -20.0 * x;
      jacobians[0][1] = 10.0;
      jacobians[0][2] = -1.0;
      jacobians[0][3] = 0.0;
    }
    return true;
  }

private:
  int& jacobian_evaluations_;
};

TEST (BoundedSolve, ReachesTheBoundedOptimumEvaluatingOneJacobianPerAcceptedStep)
{
  // Seven independent Rosenbrock pairs: 14 parameters, so the level problems' conjugate-gradient path. The unbounded
  // optimum of each is (1, 1); with x <= 0.5 it is (0.5, 0.25), on the bound.
  constexpr int kPairs = 7;
  double points[kPairs][2];
  int jacobian_evaluations = 0;
  ceres::Problem problem;
  for (int i = 0; i < kPairs; ++i) {
    points[i][0] = -1.2 + 0.1 * i;
    points[i][1] = 1.0;
    problem.AddResidualBlock (new CountingRosenbrock (jacobian_evaluations), nullptr, points[i]);
    problem.SetParameterUpperBound (points[i], 0, 0.5);
  }
  FittingOptions options;
  options.max_solver_iterations = 200;
  options.max_linear_solver_iterations = 50;
  options.solver_function_tolerance = 1e-14;
  options.initial_trust_region_radius = 1e4;  // steps that leave the box: the projected line search works
  const fitting_detail::SolveOutcome outcome = fitting_detail::solveBounded (problem, 2 * kPairs, options, 1);

  // Steps computed without the bound and projected onto it approach the optimum along the bound slowly (Ceres'
  // projected Levenberg-Marquardt): on it in x, within 0.01 in y.
  for (int i = 0; i < kPairs; ++i) {
    EXPECT_DOUBLE_EQ (points[i][0], 0.5) << i;
    EXPECT_NEAR (points[i][1], 0.25, 0.01) << i;
  }
  EXPECT_LT (outcome.final_cost, kPairs * 0.127);  // (1 - x)^2 / 2 = 0.125 per pair at the optimum
  ASSERT_GT (outcome.iterations, 2);
  // One Jacobian per block at the start and after each accepted step. Ceres' default cubic line search also
  // evaluates the gradient at every trial point, about twice as many (docs/ARCHITECTURE.md, "Fitting speed").
  const int accepted_steps = outcome.iterations - outcome.unsuccessful_steps;
  EXPECT_LE (jacobian_evaluations, kPairs * (accepted_steps + 1));
  EXPECT_GE (jacobian_evaluations, kPairs * accepted_steps);
}

/** Seven Rosenbrock pairs with x boxed to [-1.2, 0.5] by the box prior (mean 0, lambda stddev 0.5, widened to hold
  * the start), solved plainly or in active-set rounds with the same iteration budget. */
struct BoxedRosenbrock
{
  static constexpr int kPairs = 7;
  double points[kPairs][2];
  int jacobian_evaluations = 0;
  fitting_detail::BoxPrior box {true};  // before the problem: it owns the problem's manifolds
  ceres::Problem problem;

  BoxedRosenbrock ()
  : problem (options ())
  {
    const double mean[2] = {0.0, 0.0}, stddev[2] = {1.0, 10.0}, reference[2] = {0.0, 0.0};
    for (int i = 0; i < kPairs; ++i) {
      points[i][0] = -1.2 + 0.1 * i;
      points[i][1] = 1.0;
      problem.AddResidualBlock (new CountingRosenbrock (jacobian_evaluations), nullptr, points[i]);
      box.bound (problem, points[i], 2, mean, stddev, reference, 0.5, {true, true});
    }
  }

  static ceres::Problem::Options
  options ()
  {
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    return problem_options;
  }

  double
  worstDistanceToTheOptimum () const
  {
    double worst = 0.0;
    for (int i = 0; i < kPairs; ++i)
      worst = std::max ({worst, std::abs (points[i][0] - 0.5), std::abs (points[i][1] - 0.25)});
    return worst;
  }
};

TEST (BoundedSolve, ActiveSetRoundsReachTheOptimumOnTheBoundThatProjectedStepsOnlyApproach)
{
  FittingOptions options;
  options.max_solver_iterations = 40;
  options.max_linear_solver_iterations = 50;
  options.solver_function_tolerance = 1e-14;
  options.initial_trust_region_radius = 1e4;

  BoxedRosenbrock plain;
  const fitting_detail::SolveOutcome projected =
    fitting_detail::solveBounded (plain.problem, 2 * BoxedRosenbrock::kPairs, options, 1);
  plain.box.restore ();

  BoxedRosenbrock rounds;
  options.active_set_iterations = 4;
  const fitting_detail::SolveOutcome active = fitting_detail::solveBoundedActiveSet (rounds.problem, rounds.box, options, 1);
  rounds.box.restore ();

  // x on its bound either way; y, free along it, only crawls towards 0.25 under projected steps.
  for (int i = 0; i < BoxedRosenbrock::kPairs; ++i) {
    EXPECT_DOUBLE_EQ (plain.points[i][0], 0.5) << i;
    EXPECT_DOUBLE_EQ (rounds.points[i][0], 0.5) << i;
  }
  EXPECT_GT (plain.worstDistanceToTheOptimum (), 1e-4);
  EXPECT_LT (rounds.worstDistanceToTheOptimum (), 1e-7);
  EXPECT_LT (active.final_cost, projected.final_cost);
  EXPECT_LE (active.iterations, options.max_solver_iterations);
  EXPECT_GT (active.iterations, options.active_set_iterations);  // more than one round ran
}

TEST (BoundedSolve, ActiveSetRoundsNeedTheBoxPriorsManifolds)
{
  double point[2] = {0.0, 1.0};
  int evaluations = 0;
  ceres::Problem problem;
  problem.AddResidualBlock (new CountingRosenbrock (evaluations), nullptr, point);
  fitting_detail::BoxPrior box (false);
  const double mean[2] = {0.0, 0.0}, stddev[2] = {1.0, 1.0};
  box.bound (problem, point, 2, mean, stddev, mean, 1.0, {true, true});
  FittingOptions options;
  options.active_set_iterations = 2;
  EXPECT_THROW (fitting_detail::solveBoundedActiveSet (problem, box, options, 1), MlwException);
}

} // namespace
