#pragma once

#include <pcl/mlwave/common/similarity_transform.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The fitting stage a pass belongs to. */
enum class FittingStage
{
  Initialisation,  ///< landmarks, prior, smoothing; similarity re-solved
  Surface          ///< all terms; similarity fixed
};

/** \brief What one pass (one Ceres problem, or one sweep of per-coefficient problems) did. */
struct FitPassReport
{
  FittingStage stage = FittingStage::Initialisation;
  int level = 0;
  int pass = 0;
  int free_coefficients = 0;     ///< coefficients optimised in the pass
  int surface_terms = 0;         ///< vertices with a correspondence within tau
  int landmark_terms = 0;
  double initial_cost = 0.0;     ///< Ceres cost 1/2 |r|^2 before and after (sums over problems for "paper")
  double final_cost = 0.0;
  int iterations = 0;            ///< Levenberg-Marquardt iterations (summed over problems for "paper")
  int unsuccessful_steps = 0;    ///< of those, steps the trust region rejected
  bool converged = true;         ///< every solve ended by a convergence test, not the iteration cap
  /** Cost decrease of the last successful solver iteration relative to the cost before it (the largest over the
    * problems of a per-coefficient pass): small when more iterations would barely help. */
  double last_relative_decrease = 0.0;
  double landmark_rms = 0.0;     ///< RMS landmark error after the pass (mm, scan frame)
  double similarity_scale = 1.0; ///< the similarity's scale during the pass (refined from the surface or not)
  double seconds = 0.0;
  /** Where the pass's seconds went: building its terms (ours), then Ceres' own figures for the solve
    * (Solver::Summary): preprocessing, residual and Jacobian evaluation, and the linear solves. */
  double build_seconds = 0.0;
  double preprocess_seconds = 0.0;
  double evaluation_seconds = 0.0;
  double linear_solver_seconds = 0.0;
};

/** \brief A fit's outcome in one place: convergence report, timings and warnings. */
struct FitReport
{
  std::vector<FitPassReport> passes;
  std::vector<std::string> warnings;  ///< e.g. a mirrored landmark labelling that was corrected
  int landmarks_used = 0;
  bool mirrored_landmarks_corrected = false;
  double similarity_landmark_rms = 0.0;  ///< RMS of the similarity fit at the end of initialisation (mm)
  int similarity_refinements = 0;        ///< pose steps from the surface correspondences
  double correspondence_seconds = 0.0;   ///< nearest-neighbour searches
  double solve_seconds = 0.0;            ///< building and solving problems
  double total_seconds = 0.0;
  /** \brief True when every pass converged. */
  bool converged () const;
  /** \brief True when the fit came to rest: the last pass ended on the solver's convergence test, or its last
    * iteration lowered the cost by less than \a relative_change (further iterations would barely move it). */
  bool settled (double relative_change = 1e-4) const;
};

/** \brief A fitted face.
  *
  * Vertex order is the template's row-major grid; weights are per coefficient (hierarchy order), as the
  * model stores them. The similarity maps model coordinates to scan coordinates.
  */
struct FitResult
{
  Eigen::Matrix3Xd model_shape;      ///< 3 x grid vertices, model frame (mm)
  Eigen::Matrix3Xd fitted_vertices;  ///< similarity applied: 3 x grid vertices, scan frame
  SimilarityTransform similarity;
  Eigen::MatrixXd identity_weights;    ///< m2 x coefficients
  Eigen::MatrixXd expression_weights;  ///< m3 x coefficients
  /** \brief Per grid vertex: distance (mm) from the fitted vertex to its nearest scan point at the end; NaN
    * for masked vertices. */
  Eigen::VectorXd vertex_distances;
  /** \brief Per grid vertex: 1 where the final surface term used the vertex (unmasked, within tau). */
  std::vector<std::uint8_t> vertex_has_correspondence;
  FitReport report;
};

} // namespace mlwave
} // namespace pcl
