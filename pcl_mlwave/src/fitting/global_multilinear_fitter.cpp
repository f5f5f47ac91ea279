#include "../parallel_for.h"
#include "../stopwatch.h"
#include "fitting_support.h"

#include <pcl/mlwave/exceptions.h>
#include <pcl/mlwave/fitting/global_multilinear_fitter.h>

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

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
  LandmarkSet data;
  for (const Landmark& landmark : given)
    if (face.findLandmark (landmark.name))
      data.add (landmark.name, landmark.position);
  if (static_cast<int> (data.size ()) < std::max (3, options_.min_landmarks))
    throw InvalidInputError ("fitting needs at least " + std::to_string (std::max (3, options_.min_landmarks)) +
                             " landmarks the template knows; " + std::to_string (data.size ()) + " of the " +
                             std::to_string (given.size ()) + " given are template landmarks");
  if (options_.max_landmark_surface_distance > 0.0) {
    std::ostringstream far;
    int count = 0;
    for (const Landmark& landmark : data) {
      const double distance = std::sqrt (target.nearest (landmark.position).squared_distance);
      if (distance > options_.max_landmark_surface_distance)
        far << (count++ ? ", " : "") << landmark.name << " (" << std::round (distance * 10.0) / 10.0 << " mm)";
    }
    if (count > 0)
      throw InvalidInputError (std::to_string (count) + " landmark(s) lie farther than " +
                               std::to_string (options_.max_landmark_surface_distance).substr (0, 5) +
                               " mm from every scan point: " + far.str ());
  }
  const auto modelLandmarks = [&] (const Eigen::Matrix3Xd& shape) {
    LandmarkSet result;
    for (const Landmark& landmark : data)
      result.add (landmark.name, face.landmarkPosition (landmark.name, shape));
    return result;
  };
  if (options_.correct_mirrored_landmarks && data.size () >= 4) {
    const MirroredLabellingResult mirror =
      detectMirroredLabelling (modelLandmarks (model.meanShape ()), data, templateLeftRightSwaps ());
    if (mirror.determined && mirror.mirrored) {
      report.warnings.push_back ("the landmarks look mirrored (left and right swapped); using the exchanged labels");
      report.mirrored_landmarks_corrected = true;
      data = swapLabels (data, templateLeftRightSwaps ());
    }
  }
  std::vector<LandmarkTerm> landmarks;
  for (const Landmark& landmark : data)
    landmarks.push_back ({landmark.name, face.findLandmark (landmark.name)->weights, landmark.position});

  SimilarityTransform similarity;
  double similarity_rms = 0.0;
  Eigen::Matrix3Xd shape = model.evaluate (identity, expression);
  const auto solveSimilarity = [&] {
    const SimilarityFit fit = SimilarityEstimation::estimate (modelLandmarks (shape), data);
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
  const double landmark_weight = options_.landmark_weight * unmasked / static_cast<double> (landmarks.size ());
  const unsigned threads = detail::workerCount (options_.threads);
  Eigen::VectorXd reference_identity = identity, reference_expression = expression;

  const auto solve = [&] (FittingStage stage, int pass, const std::vector<SurfaceTerm>& surface) {
    const auto t = Clock::now ();
    ceres::Problem problem;
    problem.AddResidualBlock (new GlobalFitCost (model, similarity, surface, 1.0, landmarks, landmark_weight, threads),
                              nullptr, identity.data (), expression.data ());
    const double lambda =
      stage == FittingStage::Initialisation ? options_.landmark_box_half_width : options_.surface_box_half_width;
    const auto bound = [&] (Eigen::VectorXd& weights, const Eigen::VectorXd& reference,
                            const GlobalMultilinearModel::WeightStatistics& stats) {
      if (!(stats.stddev.maxCoeff () > 0.0)) {
        problem.SetParameterBlockConstant (weights.data ());
        return;
      }
      for (Eigen::Index j = 0; j < weights.size (); ++j) {
        const fitting_detail::WeightBounds bounds =
          fitting_detail::boxBounds (stats.mean[j], stats.stddev[j], lambda, reference[j], weights[j]);
        problem.SetParameterLowerBound (weights.data (), static_cast<int> (j), bounds.lower);
        problem.SetParameterUpperBound (weights.data (), static_cast<int> (j), bounds.upper);
      }
    };
    bound (identity, reference_identity, identity_stats);
    bound (expression, reference_expression, expression_stats);
    ceres::Solver::Options solver_options;
    solver_options.minimizer_type = ceres::TRUST_REGION;
    solver_options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    solver_options.linear_solver_type = ceres::DENSE_QR;  // m2 + m3 parameters: a small dense problem
    solver_options.max_num_iterations = options_.max_solver_iterations;
    solver_options.num_threads = static_cast<int> (threads);
    solver_options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve (solver_options, &problem, &summary);
    if (summary.termination_type == ceres::FAILURE)
      throw MlwException ("global fitting: the solver failed: " + summary.message);
    shape = model.evaluate (identity, expression);
    FitPassReport pass_report;
    pass_report.stage = stage;
    pass_report.pass = pass;
    pass_report.free_coefficients = 1;
    pass_report.surface_terms = static_cast<int> (surface.size ());
    pass_report.landmark_terms = static_cast<int> (landmarks.size ());
    pass_report.initial_cost = summary.initial_cost;
    pass_report.final_cost = summary.final_cost;
    pass_report.iterations = static_cast<int> (summary.iterations.size ()) - 1;
    pass_report.converged = summary.termination_type == ceres::CONVERGENCE;
    pass_report.landmark_rms = landmarkRms ();
    pass_report.seconds = secondsSince (t);
    report.solve_seconds += pass_report.seconds;
    report.passes.push_back (pass_report);
  };

  // Initialisation: the similarity and the landmark term alone, alternately.
  const std::vector<SurfaceTerm> no_surface;
  for (int pass = 0; pass < options_.landmark_passes; ++pass) {
    solveSimilarity ();
    solve (FittingStage::Initialisation, pass, no_surface);
  }
  solveSimilarity ();
  report.similarity_landmark_rms = similarity_rms;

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
  reference_identity = identity;
  reference_expression = expression;
  for (int pass = 0; pass < surface_passes_; ++pass) {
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
    solve (FittingStage::Surface, pass, surface);
  }
  updateCorrespondences ();
  report.landmarks_used = static_cast<int> (landmarks.size ());
  report.total_seconds = secondsSince (start_time);

  FitResult result;
  result.model_shape = shape;
  result.similarity = similarity;
  result.fitted_vertices = similarity.apply (shape);
  result.identity_weights = identity;
  result.expression_weights = expression;
  result.vertex_distances = distances;
  result.vertex_has_correspondence.resize (correspondence.size ());
  for (std::size_t g = 0; g < correspondence.size (); ++g)
    result.vertex_has_correspondence[g] = correspondence[g] >= 0 ? 1 : 0;
  result.report = std::move (report);
  return result;
}

} // namespace mlwave
} // namespace pcl
