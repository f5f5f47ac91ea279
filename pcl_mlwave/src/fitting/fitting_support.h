#pragma once
// Internal: what the multilinear wavelet fitter and the global multilinear fitter share: the surface term's
// correspondence search and the box prior's bounds.

#include <pcl/mlwave/template/face_template.h>
#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/fitting_options.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/fitting/similarity_refinement.h>

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

/** \brief The nearest target point of every grid vertex, and which ones the surface term uses. */
struct Correspondences
{
  std::vector<int> index;     ///< per grid vertex: the target point, or -1 (masked, beyond tau, normal test)
  Eigen::VectorXd distances;  ///< per grid vertex: distance to the nearest target point; NaN where masked
  /** per grid vertex: the nearest target point found (within the search's bound), or -1; the next search's hints */
  std::vector<int> nearest;
};

/** \brief What a correspondence search reports of the vertices farther than tau from the scan. */
enum class FarDistances
{
  Measured,  ///< their distance to the nearest target point (a fit's final report)
  Skipped    ///< infinity: the search stops at tau (between passes, where only the pairs are used)
};

/** \brief Nearest neighbours of the unmasked \a fitted grid vertices (scan frame): dropped beyond
  * max_correspondence_distance and, when max_normal_angle_deg < 180, where the grid normal (central
  * differences, orientation ignored) and the target normal differ by more. Masked vertices are not searched;
  * \a far says what the vertices beyond tau report (their pairs are the same either way). The normal test is that of
  * \a level (FittingOptions::maxNormalAngleDeg; -1: a fit's final search). \a hints (empty: none): the previous
  * search's Correspondences::nearest, which bounds each vertex's search (FittingTarget::nearest) without changing
  * what it finds. */
Correspondences
findCorrespondences (const FaceTemplate& face, const Eigen::Matrix3Xd& fitted, const FittingTarget& target,
                     const FittingOptions& options, FarDistances far = FarDistances::Measured, int level = -1,
                     const std::vector<int>& hints = {});

/** \brief The bounds of one weight component. */
struct WeightBounds
{
  double lower = 0.0;
  double upper = 0.0;
  bool held = false;  ///< no room: a box of rounding width around the value (Ceres wants lower < upper)
};

/** \brief The box prior of one weight: mean +/- lambda stddev, widened to hold \a reference (its value when the
  * stage began) and \a value; a component without room (or \a fit false) is held at \a value. */
WeightBounds
boxBounds (double mean, double stddev, double lambda, double reference, double value, bool fit = true);

/** \brief A fit's result from its final state: the model shape, the similarity, the weights, the last
  * correspondences (index per grid vertex, -1 none) and their distances, and the report. */
FitResult
assembleFitResult (Eigen::Matrix3Xd model_shape, const SimilarityTransform& similarity, Eigen::MatrixXd identity_weights,
                   Eigen::MatrixXd expression_weights, Eigen::VectorXd distances, const std::vector<int>& correspondence,
                   FitReport report);

/** \brief A pull of the refined pose towards \a reference: \a points (model frame) should land where \a reference puts
  * them, the whole set weighing \a weight x the unmasked vertex count (rho_P |X|, as rho_L |X| for the landmarks). */
struct PosePrior
{
  std::optional<SimilarityTransform> reference;
  Eigen::Matrix3Xd points;
  double weight = 0.0;
};

/** A pose step stops once its last step moves the face by less (mm): the correspondences it feeds are searched on
  * scans with ~1 mm point spacing and 0.3 mm noise, and each further step moves it about ten times less. */
constexpr double kPoseStepMotionMm = 1e-3;

/** \brief The problem of the surface stage's pose step: every vertex of \a model_shape (model frame) with a
  * correspondence, the landmarks (model frame, data frame) weighted as the surface stage's landmark term,
  * rho_L |X| / |L| with |X| = \a unmasked, the options' scale prior, and the pull of \a prior. */
SimilarityRefinementProblem
surfaceSimilarityProblem (const Eigen::Matrix3Xd& model_shape, const std::vector<int>& correspondence,
                          const FittingTarget& target, const Eigen::Matrix3Xd& model_landmarks,
                          const Eigen::Matrix3Xd& data_landmarks, int unmasked, const FittingOptions& options,
                          const PosePrior& prior = PosePrior ());

/** \brief How the surface stage's pose step runs: the options' iterations and scale, robustly (Huber where the weight
  * solves use plain squares), stopped at kPoseStepMotionMm. */
SimilarityRefinementOptions
surfaceSimilarityOptions (const FittingOptions& options);

/** \brief The pose step of the surface stage: \a similarity refined on surfaceSimilarityProblem as
  * surfaceSimilarityOptions say. Returns \a similarity unchanged when it has too few pairs. */
SimilarityRefinementResult
refineSurfaceSimilarity (const SimilarityTransform& similarity, const Eigen::Matrix3Xd& model_shape,
                         const std::vector<int>& correspondence, const FittingTarget& target,
                         const Eigen::Matrix3Xd& model_landmarks, const Eigen::Matrix3Xd& data_landmarks, int unmasked,
                         const FittingOptions& options, const PosePrior& prior = PosePrior ());

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
