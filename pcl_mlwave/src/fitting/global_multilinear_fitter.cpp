#include "../parallel_for.h"
#include "../stopwatch.h"
#include "bounded_solve.h"
#include "fit_landmarks.h"
#include "fit_schedule.h"
#include "fitting_support.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/global_multilinear_fitter.h>
#include <pcl/mlwave/fitting/similarity_estimation.h>

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl {
namespace mlwave {

namespace {

using detail::Clock;
using detail::secondsSince;

/** A surface term: grid vertex g against target point p, along the unit normal n (NaN: point-to-point). */
struct SurfaceTerm
{
  int vertex = 0;
  Eigen::Vector3d target;
  Eigen::Vector3d normal;
  bool has_normal = false;
};

/** A landmark term: its grid weights and data position. */
struct LandmarkTerm
{
  std::string name;
  std::vector<GridWeight> weights;
  Eigen::Vector3d target;
};

/** Every residual of one problem in one cost function: sqrt (w_S) n . (A x_g + t - p) per surface term (3 rows
  * without a normal) and sqrt (w_L) (A x_l + t - y) per landmark, A = s R; parameters (w2, w3). One model
  * evaluation gives all vertices and both Jacobians, which per-vertex blocks would repeat per vertex. */
class GlobalFitCost : public ceres::CostFunction
{
public:
  GlobalFitCost (const GlobalMultilinearModel& model, const SimilarityTransform& similarity,
                 const std::vector<SurfaceTerm>& surface, double surface_weight, const std::vector<LandmarkTerm>& landmarks,
                 double landmark_weight, unsigned threads)
  : model_ (model), linear_ (similarity.linear ()), translation_ (similarity.translation), surface_ (surface),
    landmarks_ (landmarks), surface_scale_ (std::sqrt (surface_weight)), landmark_scale_ (std::sqrt (landmark_weight)),
    threads_ (threads)
  {
    int rows = 0;
    offsets_.reserve (surface_.size ());
    for (const SurfaceTerm& term : surface_) {
      offsets_.push_back (rows);
      rows += term.has_normal ? 1 : 3;
    }
    landmark_offset_ = rows;
    rows += 3 * static_cast<int> (landmarks_.size ());
    set_num_residuals (rows);
    mutable_parameter_block_sizes ()->push_back (model_.identityRank ());
    mutable_parameter_block_sizes ()->push_back (model_.expressionRank ());
  }

  bool
  Evaluate (double const* const* parameters, double* residuals, double** jacobians) const override
  {
    const int m2 = model_.identityRank (), m3 = model_.expressionRank ();
    const Eigen::Map<const Eigen::VectorXd> identity (parameters[0], m2), expression (parameters[1], m3);
    const bool want = jacobians != nullptr && (jacobians[0] != nullptr || jacobians[1] != nullptr);
    Eigen::Matrix3Xd shape;
    Eigen::MatrixXd j2, j3;
    model_.evaluate (identity, expression, shape, want ? &j2 : nullptr, want ? &j3 : nullptr);
    using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    const auto write = [&] (int row, int count, const Eigen::Matrix3d& projection, const Eigen::Vector3d& value,
                            const Eigen::Matrix3Xd& identity_jacobian, const Eigen::Matrix3Xd& expression_jacobian) {
      const Eigen::MatrixXd r = projection.topRows (count) * value;
      for (int k = 0; k < count; ++k)
        residuals[row + k] = r (k);
      if (!want)
        return;
      if (jacobians[0])
        Eigen::Map<RowMajor> (jacobians[0] + static_cast<std::ptrdiff_t> (row) * m2, count, m2) =
          projection.topRows (count) * identity_jacobian;
      if (jacobians[1])
        Eigen::Map<RowMajor> (jacobians[1] + static_cast<std::ptrdiff_t> (row) * m3, count, m3) =
          projection.topRows (count) * expression_jacobian;
    };
    constexpr int kBlock = 2048;
    const int blocks = static_cast<int> ((surface_.size () + kBlock - 1) / kBlock);
    detail::parallelFor<int> (blocks, threads_, [&] (int block) {
      Eigen::Matrix3d projection;
      Eigen::Matrix3Xd ji (3, m2), je (3, m3);
      const int end = std::min (static_cast<int> (surface_.size ()), (block + 1) * kBlock);
      for (int i = block * kBlock; i < end; ++i) {
        const SurfaceTerm& term = surface_[static_cast<std::size_t> (i)];
        const int g = term.vertex;
        const Eigen::Vector3d value = linear_ * shape.col (g) + translation_ - term.target;
        if (term.has_normal) {
          projection.setZero ();
          projection.row (0) = surface_scale_ * term.normal.transpose ();
        }
        else
          projection = surface_scale_ * Eigen::Matrix3d::Identity ();
        if (want) {
          ji = linear_ * j2.middleRows (3 * static_cast<Eigen::Index> (g), 3);
          je = linear_ * j3.middleRows (3 * static_cast<Eigen::Index> (g), 3);
        }
        write (offsets_[static_cast<std::size_t> (i)], term.has_normal ? 1 : 3, projection, value, ji, je);
      }
    });
    for (std::size_t l = 0; l < landmarks_.size (); ++l) {
      const LandmarkTerm& term = landmarks_[l];
      Eigen::Vector3d x = Eigen::Vector3d::Zero ();
      Eigen::Matrix3Xd ji = Eigen::Matrix3Xd::Zero (3, m2), je = Eigen::Matrix3Xd::Zero (3, m3);
      for (const GridWeight& w : term.weights) {
        x += w.weight * shape.col (w.vertex);
        if (want) {
          ji += w.weight * j2.middleRows (3 * static_cast<Eigen::Index> (w.vertex), 3);
          je += w.weight * j3.middleRows (3 * static_cast<Eigen::Index> (w.vertex), 3);
        }
      }
      ji = linear_ * ji;
      je = linear_ * je;
      write (landmark_offset_ + 3 * static_cast<int> (l), 3, landmark_scale_ * Eigen::Matrix3d::Identity (),
             linear_ * x + translation_ - term.target, ji, je);
    }
    return true;
  }

private:
  const GlobalMultilinearModel& model_;
  Eigen::Matrix3d linear_;
  Eigen::Vector3d translation_;
  const std::vector<SurfaceTerm>& surface_;
  const std::vector<LandmarkTerm>& landmarks_;
  std::vector<int> offsets_;
  int landmark_offset_ = 0;
  double surface_scale_;
  double landmark_scale_;
  unsigned threads_;
};

} // namespace

GlobalMultilinearFitter::GlobalMultilinearFitter (GlobalMultilinearModel::ConstPtr model)
: model_ (std::move (model))
{
  if (!model_)
    throw InvalidInputError ("global multilinear fitter: no model");
}

void
GlobalMultilinearFitter::setOptions (const FittingOptions& options)
{
  options.validate ();
  options_ = options;
}

void
GlobalMultilinearFitter::setSurfacePasses (int passes)
{
  if (passes < 0)
    throw InvalidInputError ("global multilinear fitter: surface passes must be at least 0, not " + std::to_string (passes));
  surface_passes_ = passes;
}

FitResult
GlobalMultilinearFitter::fit (const FittingTarget& target, const LandmarkSet& given) const
{
  const auto start_time = Clock::now ();
  const GlobalMultilinearModel& model = *model_;
  const FaceTemplate& face = model.getFaceTemplate ();
  const GlobalMultilinearModel::WeightStatistics& identity_stats = model.getIdentityStatistics ();
  const GlobalMultilinearModel::WeightStatistics& expression_stats = model.getExpressionStatistics ();
  Eigen::VectorXd identity = identity_stats.mean, expression = expression_stats.mean;
  FitReport report;

  // Landmarks: template names only, checked against the scan, a mirrored labelling corrected.
  const auto modelLandmarks = [&] (const LandmarkSet& names, const Eigen::Matrix3Xd& shape) {
    LandmarkSet result;
    for (const Landmark& landmark : names)
      result.add (landmark.name, face.landmarkPosition (landmark.name, shape));
    return result;
  };
  fitting_detail::CheckedLandmarks checked = fitting_detail::checkLandmarks (
    face, target, given, options_, std::max (3, options_.min_landmarks),
    [&] (const LandmarkSet& names) { return modelLandmarks (names, model.meanShape ()); });
  report.warnings = std::move (checked.warnings);
  report.mirrored_landmarks_corrected = checked.mirrored;
  const LandmarkSet data = std::move (checked.data);
  std::vector<LandmarkTerm> landmarks;
  for (const Landmark& landmark : data)
    landmarks.push_back ({landmark.name, face.findLandmark (landmark.name)->weights, landmark.position});

  SimilarityTransform similarity;
  double similarity_rms = 0.0;
  Eigen::Matrix3Xd shape = model.evaluate (identity, expression);
  const auto solveSimilarity = [&] {
    const SimilarityFit fit = SimilarityEstimation::estimate (modelLandmarks (data, shape), data);
    similarity = fit.transform;
    similarity_rms = fit.rms_error;
  };
  const auto landmarkRms = [&] {
    double sum = 0.0;
    for (const LandmarkTerm& term : landmarks)
      sum += (similarity.apply (face.landmarkPosition (term.name, shape)) - term.target).squaredNorm ();
    return std::sqrt (sum / static_cast<double> (landmarks.size ()));
  };

  const int unmasked = static_cast<int> (face.numUnmasked ());
  const auto landmarkWeight = [&] (FittingStage stage) {
    const double rho = stage == FittingStage::Surface ? options_.surface_landmark_weight : options_.landmark_weight;
    return rho * unmasked / static_cast<double> (landmarks.size ());
  };
  const unsigned threads = detail::workerCount (options_.threads);
  Eigen::VectorXd reference_identity = identity, reference_expression = expression;

  const auto solve = [&] (FittingStage stage, int pass, const std::vector<SurfaceTerm>& surface) {
    const auto t = Clock::now ();
    ceres::Problem problem;
    problem.AddResidualBlock (new GlobalFitCost (model, similarity, surface, 1.0, landmarks, landmarkWeight (stage), threads),
                              nullptr, identity.data (), expression.data ());
    const double lambda =
      stage == FittingStage::Initialisation ? options_.landmark_box_half_width : options_.surfaceBoxHalfWidth (0);
    fitting_detail::BoxPrior box;
    int free_parameters = 0;
    const auto bound = [&] (Eigen::VectorXd& weights, const Eigen::VectorXd& reference,
                            const GlobalMultilinearModel::WeightStatistics& stats) {
      if (!(stats.stddev.maxCoeff () > 0.0)) {
        problem.SetParameterBlockConstant (weights.data ());
        return;
      }
      free_parameters += box.bound (problem, weights.data (), static_cast<int> (weights.size ()), stats.mean.data (),
                                    stats.stddev.data (), reference.data (), lambda,
                                    std::vector<bool> (static_cast<std::size_t> (weights.size ()), true));
    };
    bound (identity, reference_identity, identity_stats);
    bound (expression, reference_expression, expression_stats);
    // m2 + m3 parameters: a small dense problem.
    const fitting_detail::SolveOutcome outcome =
      free_parameters > 0 ? fitting_detail::solveBounded (problem, free_parameters, options_, threads,
                                                          fitting_detail::LinearSolverChoice::Dense)
                          : fitting_detail::SolveOutcome ();
    box.restore ();
    shape = model.evaluate (identity, expression);
    FitPassReport pass_report;
    pass_report.stage = stage;
    pass_report.pass = pass;
    pass_report.free_coefficients = 1;
    pass_report.surface_terms = static_cast<int> (surface.size ());
    pass_report.landmark_terms = static_cast<int> (landmarks.size ());
    fitting_detail::recordOutcome (outcome, pass_report);
    pass_report.similarity_scale = similarity.scale;
    pass_report.landmark_rms = landmarkRms ();
    pass_report.seconds = secondsSince (t);
    report.solve_seconds += pass_report.seconds;
    report.passes.push_back (pass_report);
  };

  // Surface passes: nearest neighbours of the fitted vertices, then all weights at once.
  std::vector<int> correspondence;
  Eigen::VectorXd distances;
  const auto updateCorrespondences = [&] {
    const auto t = Clock::now ();
    fitting_detail::Correspondences found =
      fitting_detail::findCorrespondences (face, similarity.apply (shape), target, options_);
    correspondence = std::move (found.index);
    distances = std::move (found.distances);
    report.correspondence_seconds += secondsSince (t);
  };
  const auto refinePose = [&] {
    Eigen::Matrix3Xd model_landmarks (3, static_cast<Eigen::Index> (landmarks.size ()));
    Eigen::Matrix3Xd data_landmarks (3, model_landmarks.cols ());
    for (std::size_t i = 0; i < landmarks.size (); ++i) {
      model_landmarks.col (static_cast<Eigen::Index> (i)) = face.landmarkPosition (landmarks[i].name, shape);
      data_landmarks.col (static_cast<Eigen::Index> (i)) = landmarks[i].target;
    }
    const SimilarityRefinementResult refined = fitting_detail::refineSurfaceSimilarity (
      similarity, shape, correspondence, target, model_landmarks, data_landmarks, unmasked, options_);
    if (!refined.refined)
      return false;
    similarity = refined.transform;
    ++report.similarity_refinements;
    return true;
  };
  // The schedule of a model of one level: initialisation (the similarity and the landmark term alone,
  // alternately), then surface passes (nearest neighbours, the pose, all weights at once).
  const std::vector<SurfaceTerm> no_surface;
  bool surface_started = false;
  const auto finishInitialisation = [&] {
    solveSimilarity ();
    report.similarity_landmark_rms = similarity_rms;
    reference_identity = identity;
    reference_expression = expression;
  };
  for (const fitting_detail::ScheduledPass& step : fitting_detail::buildSchedule (options_, 1, true, surface_passes_)) {
    if (step.stage == FittingStage::Initialisation) {
      solveSimilarity ();
      solve (FittingStage::Initialisation, step.pass, no_surface);
      continue;
    }
    if (!surface_started) {
      surface_started = true;
      finishInitialisation ();
    }
    updateCorrespondences ();
    if (step.refine_pose && refinePose ())
      updateCorrespondences ();
    std::vector<SurfaceTerm> surface;
    for (std::size_t g = 0; g < correspondence.size (); ++g) {
      const int p = correspondence[g];
      if (p < 0)
        continue;
      SurfaceTerm term;
      term.vertex = static_cast<int> (g);
      term.target = target.points ().col (p);
      term.has_normal = target.hasNormal (p);
      term.normal = term.has_normal ? Eigen::Vector3d (target.normals ().col (p).normalized ()) : Eigen::Vector3d::Zero ();
      surface.push_back (term);
    }
    solve (FittingStage::Surface, step.pass, surface);
  }
  if (!surface_started)
    finishInitialisation ();
  updateCorrespondences ();
  report.landmarks_used = static_cast<int> (landmarks.size ());
  report.total_seconds = secondsSince (start_time);

  return fitting_detail::assembleFitResult (shape, similarity, identity, expression, distances, correspondence,
                                            std::move (report));
}

} // namespace mlwave
} // namespace pcl
