#pragma once
// Internal: the box prior as Ceres parameter bounds, and the one bounded Levenberg-Marquardt solve both fitters
// run (Problem and Solver kept apart, as Ceres does: the fitters build problems, this solves them).

#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/fitting_options.h>

#include <ceres/manifold.h>
#include <ceres/problem.h>

#include <map>
#include <memory>
#include <utility>
#include <vector>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

/** \brief The box prior of one problem: every weight component bounded to mean +/- lambda stddev, widened to hold
  * its value when the stage began and now (boxBounds); components without room, or not fitted, are held at their
  * value by a rounding-width box and restored exactly after the solve. */
class BoxPrior
{
public:
  /** \brief With \a hold_by_manifold, a block with some components held gets a ceres::SubsetManifold over them,
    * so the solver works in the free components only (tracking holds every identity weight: half the unknowns
    * of every linear solve). The prior owns those manifolds: it must outlive the problem, and the problem must
    * not take ownership of manifolds (Problem::Options::manifold_ownership = DO_NOT_TAKE_OWNERSHIP). */
  explicit BoxPrior (bool hold_by_manifold = false) : hold_by_manifold_ (hold_by_manifold) {}

  /** \brief Bounds the \a size components of \a block (in \a problem) and returns how many are free; a block with
    * none free is set constant. \a fit (size components) says which components may move. */
  int bound (ceres::Problem& problem, double* block, int size, const double* mean, const double* stddev,
             const double* reference, double lambda, const std::vector<bool>& fit);
  /** \brief Holds, besides the components bound () holds, every free component that sits on a bound of its box
    * while the cost's gradient pushes it out of the box, and frees the others again; returns how many are free.
    * The gradient is evaluated at the blocks' current values (one Problem::Evaluate). Needs hold_by_manifold. */
  int holdPushedOut (ceres::Problem& problem, unsigned threads);
  /** \brief Puts the held components back to their values (the solver may move them by the rounding width). */
  void restore () const;

private:
  /** One bounded block; its components' boxes and free flags are entries [offset, offset + size) of lower_,
    * upper_ and free_ (flat, so that bounding a level's thousands of blocks allocates nothing per block). */
  struct Bounded
  {
    double* block = nullptr;
    std::size_t offset = 0;
    int size = 0;
  };

  /** Holds the components \a held of \a block: constant when none is free, else by a SubsetManifold. */
  void hold (ceres::Problem& problem, double* block, int size, const std::vector<int>& held, int free_components);

  bool hold_by_manifold_ = false;
  std::vector<std::pair<double*, double>> held_;
  std::vector<Bounded> bounded_;
  std::vector<double> lower_, upper_;
  std::vector<char> free_;  ///< 1: bound () left the component free
  std::map<std::vector<int>, std::unique_ptr<ceres::Manifold>> manifolds_;  ///< one per pattern of held components
};

/** \brief Outcome of one Ceres solve. */
struct SolveOutcome
{
  double initial_cost = 0.0;
  double final_cost = 0.0;
  int iterations = 0;
  int unsuccessful_steps = 0;
  bool converged = true;
  /** Cost decrease of the last successful iteration relative to the cost before it (0: none). */
  double last_relative_decrease = 0.0;
  double preprocess_seconds = 0.0;     ///< Ceres' figures (Solver::Summary)
  double evaluation_seconds = 0.0;     ///< residuals and Jacobians
  double linear_solver_seconds = 0.0;
  double ceres_seconds = 0.0;          ///< all of Ceres::Solve
  double final_trust_region_radius = 0.0;
};

/** \brief Copies the solver's figures of \a outcome into \a pass. */
void
recordOutcome (const SolveOutcome& outcome, FitPassReport& pass);

/** \brief How to solve a problem of \a free_parameters parameters: small ones dense (DENSE_QR), large sparse ones by
  * conjugate gradients on the normal equations with a block-Jacobi preconditioner (the level problems couple
  * thousands of blocks only through shared vertices; a sparse Cholesky took 10x longer on level 5). */
enum class LinearSolverChoice { Automatic, Dense };

/** \brief Levenberg-Marquardt on \a problem with the options' iteration cap, function tolerance and initial trust
  * region, on \a threads threads. Throws MlwException when Ceres fails. */
SolveOutcome
solveBounded (ceres::Problem& problem, int free_parameters, const FittingOptions& options, unsigned threads,
              LinearSolverChoice choice = LinearSolverChoice::Automatic);

/** \brief solveBounded in rounds of options.active_set_iterations iterations (max_solver_iterations in all): before
  * each round \a box holds the components its bounds stop (BoxPrior::holdPushedOut), and each round starts from the
  * trust region the last one ended with. Why: Ceres computes every step without the bounds and projects it onto
  * the box; with a third or more of the weights on a bound, the projection removes most of the decrease the step
  * was predicted to give, so the trust region shrinks and the solve crawls. Held, those weights leave the step,
  * and the step the solver computes is the one it takes. Ends early when a round converges. */
SolveOutcome
solveBoundedActiveSet (ceres::Problem& problem, BoxPrior& box, const FittingOptions& options, unsigned threads);

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
