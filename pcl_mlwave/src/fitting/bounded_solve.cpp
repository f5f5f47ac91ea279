#include "bounded_solve.h"
#include "fitting_support.h"

#include <pcl/mlwave/common/exceptions.h>

#include <ceres/solver.h>

#include <algorithm>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

int
BoxPrior::bound (ceres::Problem& problem, double* block, int size, const double* mean, const double* stddev,
                 const double* reference, double lambda, const std::vector<bool>& fit)
{
  bounded_.push_back ({block, lower_.size (), size});
  int free_components = 0;
  std::vector<int> held;
  for (int j = 0; j < size; ++j) {
    const WeightBounds bounds = boxBounds (mean[j], stddev[j], lambda, reference[j], block[j], fit[static_cast<std::size_t> (j)]);
    if (bounds.held) {
      held_.emplace_back (block + j, block[j]);
      held.push_back (j);
    }
    else
      ++free_components;
    problem.SetParameterLowerBound (block, j, bounds.lower);
    problem.SetParameterUpperBound (block, j, bounds.upper);
    lower_.push_back (bounds.lower);
    upper_.push_back (bounds.upper);
    free_.push_back (bounds.held ? 0 : 1);
  }
  hold (problem, block, size, held, free_components);
  return free_components;
}

void
BoxPrior::hold (ceres::Problem& problem, double* block, int size, const std::vector<int>& held, int free_components)
{
  if (free_components == 0)
    problem.SetParameterBlockConstant (block);
  else if (hold_by_manifold_ && !held.empty ()) {
    std::unique_ptr<ceres::Manifold>& manifold = manifolds_[held];
    if (!manifold)
      manifold = std::make_unique<ceres::SubsetManifold> (size, held);
    problem.SetManifold (block, manifold.get ());
  }
}

int
BoxPrior::holdPushedOut (ceres::Problem& problem, unsigned threads)
{
  if (!hold_by_manifold_)
    throw MlwException ("fitting: holding weights on their bounds needs the box prior's manifolds");
  // Every block variable and without a manifold, so that the gradient has every component.
  ceres::Problem::EvaluateOptions evaluate;
  evaluate.num_threads = static_cast<int> (std::max (1u, threads));
  for (const Bounded& bounded : bounded_) {
    problem.SetParameterBlockVariable (bounded.block);
    problem.SetManifold (bounded.block, nullptr);
    evaluate.parameter_blocks.push_back (bounded.block);
  }
  // A component off its bounds stays free whatever the gradient: where none is on one (a level's first pass
  // starts inside its box), the gradient is not needed. Flat entry i = b.offset + j is block b's component j.
  const auto onLower = [&] (std::size_t i, double x) { return x <= lower_[i] + 1e-9 * (upper_[i] - lower_[i]); };
  const auto onUpper = [&] (std::size_t i, double x) { return x >= upper_[i] - 1e-9 * (upper_[i] - lower_[i]); };
  bool any_on_bound = false;
  for (const Bounded& b : bounded_)
    for (int j = 0; j < b.size && !any_on_bound; ++j) {
      const std::size_t i = b.offset + static_cast<std::size_t> (j);
      any_on_bound = free_[i] && (onLower (i, b.block[j]) || onUpper (i, b.block[j]));
    }
  std::vector<double> gradient;
  if (any_on_bound && !problem.Evaluate (evaluate, nullptr, nullptr, &gradient, nullptr))
    throw MlwException ("fitting: the cost's gradient could not be evaluated");
  // The gradient lists the blocks in evaluate.parameter_blocks' order, bounded_'s, so its entries are the flat ones.
  int free_components = 0;
  std::vector<int> held;
  for (const Bounded& b : bounded_) {
    int free_here = 0;
    held.clear ();
    for (int j = 0; j < b.size; ++j) {
      const std::size_t i = b.offset + static_cast<std::size_t> (j);
      const double g = any_on_bound ? gradient[i] : 0.0;
      // Descent moves along -g: out through the lower bound when g > 0, through the upper one when g < 0.
      const bool pushed_out = (g > 0.0 && onLower (i, b.block[j])) || (g < 0.0 && onUpper (i, b.block[j]));
      if (free_[i] && !pushed_out)
        ++free_here;
      else
        held.push_back (j);
    }
    hold (problem, b.block, b.size, held, free_here);
    free_components += free_here;
  }
  return free_components;
}

void
BoxPrior::restore () const
{
  for (const auto& [component, value] : held_)
    *component = value;
}

void
recordOutcome (const SolveOutcome& outcome, FitPassReport& pass)
{
  pass.initial_cost = outcome.initial_cost;
  pass.final_cost = outcome.final_cost;
  pass.iterations = outcome.iterations;
  pass.unsuccessful_steps = outcome.unsuccessful_steps;
  pass.converged = outcome.converged;
  pass.last_relative_decrease = outcome.last_relative_decrease;
  pass.preprocess_seconds = outcome.preprocess_seconds;
  pass.evaluation_seconds = outcome.evaluation_seconds;
  pass.linear_solver_seconds = outcome.linear_solver_seconds;
}

SolveOutcome
solveBounded (ceres::Problem& problem, int free_parameters, const FittingOptions& options, unsigned threads,
              LinearSolverChoice choice)
{
  ceres::Solver::Options solver_options;
  solver_options.minimizer_type = ceres::TRUST_REGION;
  solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  if (choice == LinearSolverChoice::Dense || free_parameters <= 12)
    solver_options.linear_solver_type = ceres::DENSE_QR;
  else {
    solver_options.linear_solver_type = ceres::CGNR;
    solver_options.preconditioner_type = ceres::JACOBI;
    solver_options.max_linear_solver_iterations = options.max_linear_solver_iterations;
    // No column scaling: the block-Jacobi preconditioner already normalises every block, and Ceres' scaling pass
    // (two sweeps over the Jacobian per iteration, on one thread in Ceres 2.1) changed no figure of the validation
    // sets (docs/ARCHITECTURE.md, "Fitting speed").
    solver_options.jacobi_scaling = false;
    // A bounded problem runs Ceres' projected Armijo line search along every step. With Ceres' default cubic
    // interpolation its first trial also evaluates the gradient (every Jacobian) at the candidate, which only a
    // later contraction would use; bisection needs the cost alone, and where the full step is accepted the step is
    // the same (docs/ARCHITECTURE.md, "Fitting speed"). The small dense problems (the per-coefficient reference
    // solver, the global baseline) keep Ceres' default, and with it their documented figures.
    solver_options.line_search_interpolation_type = ceres::BISECTION;
  }
  solver_options.max_num_iterations = options.max_solver_iterations;
  solver_options.function_tolerance = options.solver_function_tolerance;
  solver_options.initial_trust_region_radius = options.initial_trust_region_radius;
  solver_options.num_threads = static_cast<int> (threads);
  solver_options.logging_type = ceres::SILENT;
  solver_options.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve (solver_options, &problem, &summary);
  if (summary.termination_type == ceres::FAILURE)
    throw MlwException ("fitting: the solver failed: " + summary.message);
  SolveOutcome outcome;
  outcome.initial_cost = summary.initial_cost;
  outcome.final_cost = summary.final_cost;
  outcome.iterations = static_cast<int> (summary.iterations.size ()) - 1;
  outcome.unsuccessful_steps = summary.num_unsuccessful_steps;
  outcome.converged = summary.termination_type == ceres::CONVERGENCE;
  outcome.preprocess_seconds = summary.preprocessor_time_in_seconds;
  outcome.evaluation_seconds = summary.residual_evaluation_time_in_seconds + summary.jacobian_evaluation_time_in_seconds;
  outcome.linear_solver_seconds = summary.linear_solver_time_in_seconds;
  outcome.ceres_seconds = summary.total_time_in_seconds;
  outcome.final_trust_region_radius =
    summary.iterations.empty () ? options.initial_trust_region_radius : summary.iterations.back ().trust_region_radius;
  for (auto it = summary.iterations.rbegin (); it != summary.iterations.rend (); ++it)
    if (it->iteration > 0 && it->step_is_successful) {
      const double before = it->cost + it->cost_change;
      outcome.last_relative_decrease = before > 0.0 ? it->cost_change / before : 0.0;
      break;
    }
  return outcome;
}

SolveOutcome
solveBoundedActiveSet (ceres::Problem& problem, BoxPrior& box, const FittingOptions& options, unsigned threads)
{
  SolveOutcome total;
  FittingOptions round = options;
  bool first = true;
  for (int done = 0; done < options.max_solver_iterations;) {
    const int free_parameters = box.holdPushedOut (problem, threads);
    if (free_parameters == 0)
      break;
    round.max_solver_iterations = std::min (options.active_set_iterations, options.max_solver_iterations - done);
    const SolveOutcome outcome = solveBounded (problem, free_parameters, round, threads);
    box.restore ();
    if (first)
      total.initial_cost = outcome.initial_cost;
    first = false;
    total.final_cost = outcome.final_cost;
    total.iterations += outcome.iterations;
    total.unsuccessful_steps += outcome.unsuccessful_steps;
    total.converged = outcome.converged;
    if (outcome.last_relative_decrease > 0.0)
      total.last_relative_decrease = outcome.last_relative_decrease;
    total.preprocess_seconds += outcome.preprocess_seconds;
    total.evaluation_seconds += outcome.evaluation_seconds;
    total.linear_solver_seconds += outcome.linear_solver_seconds;
    total.ceres_seconds += outcome.ceres_seconds;
    total.final_trust_region_radius = outcome.final_trust_region_radius;
    round.initial_trust_region_radius = outcome.final_trust_region_radius;
    done += outcome.iterations;
    if (outcome.converged || outcome.iterations == 0)
      break;
  }
  return total;
}

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
