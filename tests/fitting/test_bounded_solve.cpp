// The one bounded Levenberg-Marquardt solve of both fitters (src/fitting/bounded_solve.h): on the level problems'
// conjugate-gradient path it reaches a bounded optimum, and its projected line search costs residuals only, never a
// Jacobian the step does not need.
#include "fitting/bounded_solve.h"

#include <ceres/sized_cost_function.h>

#include <gtest/gtest.h>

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

} // namespace
