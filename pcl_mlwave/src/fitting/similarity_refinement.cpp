#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/similarity_refinement.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <cmath>

namespace pcl {
namespace mlwave {

std::string
toString (SurfaceLoss loss)
{
  switch (loss) {
    case SurfaceLoss::None: return "none";
    case SurfaceLoss::Huber: return "huber";
    case SurfaceLoss::Cauchy: return "cauchy";
  }
  return "none";
}

SurfaceLoss
parseSurfaceLoss (const std::string& text)
{
  if (text == "none")
    return SurfaceLoss::None;
  if (text == "huber")
    return SurfaceLoss::Huber;
  if (text == "cauchy")
    return SurfaceLoss::Cauchy;
  throw InvalidInputError ("unknown surface loss '" + text + "' (none, huber or cauchy)");
}

namespace {

/** rho (s) of a squared residual s: the cost of one residual is rho (s) / 2. */
double
robustCost (SurfaceLoss loss, double scale, double s)
{
  switch (loss) {
    case SurfaceLoss::None: return s;
    case SurfaceLoss::Huber: {
      const double k2 = scale * scale;
      return s <= k2 ? s : 2.0 * scale * std::sqrt (s) - k2;
    }
    case SurfaceLoss::Cauchy: {
      const double k2 = scale * scale;
      return k2 * std::log1p (s / k2);
    }
  }
  return s;
}

using Vector7d = Eigen::Matrix<double, 7, 1>;
using Matrix7d = Eigen::Matrix<double, 7, 7>;

/** The similarity after the update (ds, w, dt) about \a centre. */
SimilarityTransform
applyStep (const SimilarityTransform& current, const Vector7d& step, const Eigen::Vector3d& centre)
{
  const double growth = std::exp (step[0]);
  const Eigen::Vector3d w = step.segment<3> (1);
  const double angle = w.norm ();
  const Eigen::Matrix3d rotation =
    angle > 0.0 ? Eigen::AngleAxisd (angle, w / angle).toRotationMatrix () : Eigen::Matrix3d::Identity ();
  SimilarityTransform next;
  next.scale = current.scale * growth;
  next.rotation = rotation * current.rotation;
  next.translation = growth * (rotation * (current.translation - centre)) + centre + step.segment<3> (4);
  return next;
}

} // namespace

double
robustWeight (SurfaceLoss loss, double scale, double r)
{
  const double s = r * r;
  switch (loss) {
    case SurfaceLoss::None: return 1.0;
    case SurfaceLoss::Huber: return s <= scale * scale ? 1.0 : scale / std::sqrt (s);
    case SurfaceLoss::Cauchy: return 1.0 / (1.0 + s / (scale * scale));
  }
  return 1.0;
}

SimilarityRefinementResult
refineSimilarity (const SimilarityTransform& start, const SimilarityRefinementProblem& problem,
                  const SimilarityRefinementOptions& options)
{
  const Eigen::Index pairs = problem.model_points.cols ();
  if (problem.targets.cols () != pairs || (problem.normals.size () && problem.normals.cols () != pairs) ||
      problem.model_landmarks.cols () != problem.data_landmarks.cols () ||
      problem.prior_points.cols () != problem.prior_targets.cols ())
    throw InvalidInputError ("similarity refinement: point, target, normal, landmark and prior counts differ");
  if (options.loss != SurfaceLoss::None && !(options.loss_scale > 0.0))
    throw InvalidInputError ("similarity refinement: the loss scale must be positive");
  SimilarityRefinementResult result;
  result.transform = start;
  if (pairs < options.min_pairs || (pairs == 0 && problem.model_landmarks.cols () < 3))
    return result;
  const bool normals = problem.normals.size () > 0;
  const double landmark_weight = problem.model_landmarks.cols () > 0 ? problem.landmark_weight : 0.0;

  const auto cost = [&] (const SimilarityTransform& transform) {
    double sum = 0.0;
    for (Eigen::Index i = 0; i < pairs; ++i) {
      const Eigen::Vector3d d = transform.apply (Eigen::Vector3d (problem.model_points.col (i))) - problem.targets.col (i);
      const double s = normals && !std::isnan (problem.normals (0, i)) ? std::pow (problem.normals.col (i).dot (d), 2)
                                                                        : d.squaredNorm ();
      sum += robustCost (options.loss, options.loss_scale, s);
    }
    for (Eigen::Index j = 0; j < problem.model_landmarks.cols (); ++j)
      sum += landmark_weight *
             (transform.apply (Eigen::Vector3d (problem.model_landmarks.col (j))) - problem.data_landmarks.col (j)).squaredNorm ();
    for (Eigen::Index j = 0; j < problem.prior_points.cols (); ++j)
      sum += problem.prior_weight *
             (transform.apply (Eigen::Vector3d (problem.prior_points.col (j))) - problem.prior_targets.col (j)).squaredNorm ();
    sum += problem.scale_prior_weight * std::pow (std::log (transform.scale), 2);
    return 0.5 * sum;
  };

  double current_cost = cost (start);
  result.initial_cost = current_cost;
  for (int iteration = 0; iteration < options.iterations; ++iteration) {
    const Eigen::Matrix3Xd moved = result.transform.apply (problem.model_points);
    // Rotating about the data's centroid keeps rotation and translation apart (the scan frame's origin may lie
    // a camera distance away).
    const Eigen::Vector3d centre = pairs > 0 ? Eigen::Vector3d (moved.rowwise ().mean ())
                                             : Eigen::Vector3d (result.transform.apply (problem.model_landmarks).rowwise ().mean ());
    Matrix7d normal_matrix = Matrix7d::Zero ();
    Vector7d gradient = Vector7d::Zero ();
    const auto accumulate = [&] (const Eigen::Matrix<double, 3, 7>& point_jacobian, const Eigen::Vector3d& residual,
                                 const Eigen::Vector3d* normal, double weight) {
      if (normal) {
        const Eigen::Matrix<double, 1, 7> row = normal->transpose () * point_jacobian;
        const double r = normal->dot (residual);
        normal_matrix.noalias () += weight * row.transpose () * row;
        gradient.noalias () += weight * r * row.transpose ();
      }
      else {
        normal_matrix.noalias () += weight * point_jacobian.transpose () * point_jacobian;
        gradient.noalias () += weight * point_jacobian.transpose () * residual;
      }
    };
    const auto jacobianAt = [&] (const Eigen::Vector3d& y) {
      const Eigen::Vector3d a = y - centre;
      Eigen::Matrix<double, 3, 7> j;
      j.col (0) = a;
      // d (w x a) / d w = -[a]x
      j.block<3, 3> (0, 1) << 0.0, a.z (), -a.y (), -a.z (), 0.0, a.x (), a.y (), -a.x (), 0.0;
      j.block<3, 3> (0, 4).setIdentity ();
      return j;
    };
    for (Eigen::Index i = 0; i < pairs; ++i) {
      const Eigen::Vector3d y = moved.col (i);
      const Eigen::Vector3d residual = y - problem.targets.col (i);
      const bool has_normal = normals && !std::isnan (problem.normals (0, i));
      const Eigen::Vector3d normal = has_normal ? Eigen::Vector3d (problem.normals.col (i)) : Eigen::Vector3d::Zero ();
      const double r = has_normal ? normal.dot (residual) : residual.norm ();
      accumulate (jacobianAt (y), residual, has_normal ? &normal : nullptr,
                  robustWeight (options.loss, options.loss_scale, r));
    }
    for (Eigen::Index j = 0; j < problem.model_landmarks.cols (); ++j) {
      const Eigen::Vector3d y = result.transform.apply (Eigen::Vector3d (problem.model_landmarks.col (j)));
      accumulate (jacobianAt (y), y - problem.data_landmarks.col (j), nullptr, landmark_weight);
    }
    for (Eigen::Index j = 0; j < problem.prior_points.cols (); ++j) {
      const Eigen::Vector3d y = result.transform.apply (Eigen::Vector3d (problem.prior_points.col (j)));
      accumulate (jacobianAt (y), y - problem.prior_targets.col (j), nullptr, problem.prior_weight);
    }
    // The scale prior on ln s: s' = s e^ds, so d (ln s') / d ds = 1.
    normal_matrix (0, 0) += problem.scale_prior_weight;
    gradient[0] += problem.scale_prior_weight * std::log (result.transform.scale);
    if (!options.fit_scale) {
      normal_matrix.row (0).setZero ();
      normal_matrix.col (0).setZero ();
      normal_matrix (0, 0) = 1.0;
      gradient[0] = 0.0;
    }
    // A tiny ridge keeps a degenerate configuration (a plane's in-plane rotation) solvable.
    normal_matrix.diagonal ().array () += 1e-9 * normal_matrix.diagonal ().maxCoeff () + 1e-12;
    Vector7d step = -normal_matrix.ldlt ().solve (gradient);
    if (!step.allFinite ())
      break;
    bool accepted = false;
    for (int halving = 0; halving < 5; ++halving) {
      const SimilarityTransform candidate = applyStep (result.transform, step, centre);
      const double candidate_cost = cost (candidate);
      if (candidate_cost <= current_cost) {
        result.transform = candidate;
        current_cost = candidate_cost;
        accepted = true;
        break;
      }
      step *= 0.5;
    }
    ++result.iterations;
    if (!accepted)
      break;
    if (std::abs (step[0]) < 1e-8 && step.segment<3> (1).norm () < 1e-8 && step.segment<3> (4).norm () < 1e-6)
      break;
    if (options.min_step_motion > 0.0 && pairs > 0) {
      // x' = e^ds R (x - c) + c + dt moves x by at most (|e^ds - 1| + e^ds |w|) |x - c| + |dt|.
      const double radius = std::sqrt ((moved.colwise () - centre).colwise ().squaredNorm ().maxCoeff ());
      const double growth = std::exp (step[0]);
      const double motion = (std::abs (growth - 1.0) + growth * step.segment<3> (1).norm ()) * radius +
                            step.segment<3> (4).norm ();
      if (motion < options.min_step_motion)
        break;
    }
  }
  result.final_cost = current_cost;
  result.refined = true;
  return result;
}

} // namespace mlwave
} // namespace pcl
