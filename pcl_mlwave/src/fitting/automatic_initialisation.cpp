#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include "scan_view.h"
#include <pcl/mlwave/fitting/similarity_refinement.h>
#include <pcl/mlwave/common/statistics.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <sstream>

namespace pcl {
namespace mlwave {

namespace {

constexpr double kPi = 3.14159265358979323846;
/** Cell of the scan's depth buffers (mm): a few scan points each at the 0.5 to 1 mm spacing of face scans. */
constexpr double kDepthCell = 2.0;

void
require (bool condition, const std::string& field, const std::string& range)
{
  if (!condition)
    throw InvalidInputError ("automatic initialisation: " + field + " must be " + range);
}

/** Centroid, principal axes (columns, variance descending) and RMS radius of a point set. */
struct PrincipalFrame
{
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity ();
  double rms_radius = 0.0;
};

PrincipalFrame
principalFrame (const Eigen::Matrix3Xd& points)
{
  PrincipalFrame frame;
  frame.centroid = points.rowwise ().mean ();
  const Eigen::Matrix3Xd centred = points.colwise () - frame.centroid;
  const Eigen::Matrix3d covariance = centred * centred.transpose () / static_cast<double> (points.cols ());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver (covariance);
  for (int k = 0; k < 3; ++k)
    frame.axes.col (k) = solver.eigenvectors ().col (2 - k);  // eigenvalues come ascending
  frame.rms_radius = std::sqrt (covariance.trace ());
  return frame;
}

/** Every \a step-th column, about \a wanted in all. */
Eigen::Matrix3Xd
thinned (const Eigen::Matrix3Xd& points, int wanted)
{
  const Eigen::Index n = points.cols ();
  if (wanted <= 0 || n <= wanted)
    return points;
  Eigen::Matrix3Xd out (3, wanted);
  for (int i = 0; i < wanted; ++i)
    out.col (i) = points.col (static_cast<Eigen::Index> ((static_cast<double> (i) + 0.5) * n / wanted));
  return out;
}

/** The unmasked vertices of the model's mean face. */
Eigen::Matrix3Xd
meanFacePoints (const MultilinearWaveletModel& model)
{
  const Eigen::Matrix3Xd mean = model.meanShape ();
  const FaceTemplate& face = model.getFaceTemplate ();
  Eigen::Matrix3Xd points (3, mean.cols ());
  Eigen::Index kept = 0;
  for (Eigen::Index g = 0; g < mean.cols (); ++g)
    if (!face.isMasked (g))
      points.col (kept++) = mean.col (g);
  points.conservativeResize (3, kept);
  return points;
}

struct Score
{
  double residual = 0.0;
  double coverage = 0.0;       ///< of the mean face by the scan
  double scan_coverage = 0.0;  ///< of the scan sample by the mean face
  double median = 0.0;
  double close_residual = 0.0;  ///< posed core to the scan only, truncated at close_truncation (mm^2)
};

/** What occlusion-aware scoring needs: the scan seen along its viewing axis from both sides (the sensor's side is
  * taken to be the one the posed face looks towards), the model's viewing axis, and the options' gap and cost. */
struct SensorView
{
  std::vector<fitting_detail::DepthBuffer> sides;  ///< along +axis and -axis
  Eigen::Vector3d model_depth = Eigen::Vector3d::UnitZ ();
  double gap = 0.0;          ///< AutomaticInitialisationOptions::occluder_gap
  double hidden_cost = 0.0;  ///< AutomaticInitialisationOptions::hidden_cost

  const fitting_detail::DepthBuffer& facing (const SimilarityTransform& transform) const
  {
    return (transform.rotation * model_depth).dot (sides.front ().view ()) >= 0.0 ? sides.front () : sides.back ();
  }
};

/** Per column of \a posed: 1 where the scan passes more than the gap in front of it; empty without a \a view. */
std::vector<std::uint8_t>
hiddenPoints (const SensorView* view, const SimilarityTransform& transform, const Eigen::Matrix3Xd& posed)
{
  if (!view)
    return {};
  std::vector<std::uint8_t> hidden (static_cast<std::size_t> (posed.cols ()), 0);
  const fitting_detail::DepthBuffer& buffer = view->facing (transform);
  for (Eigen::Index i = 0; i < posed.cols (); ++i)
    hidden[static_cast<std::size_t> (i)] = buffer.inFront (posed.col (i)) > view->gap;
  return hidden;
}

/** Truncated mean squared distance and the share within the inlier distance, of queries whose nearest surface
  * points are \a nearest. Queries flagged in \a hidden (empty: none) cost \a hidden_cost instead, where that is
  * less, and are left out of the coverage. */
void
oneWay (const std::vector<NearestTargetPoint>& nearest, const AutomaticInitialisationOptions& options,
        double& residual, double& coverage, double* median, double* close,
        const std::vector<std::uint8_t>& hidden = {}, double hidden_cost = 0.0)
{
  const double cap = options.residual_truncation * options.residual_truncation;
  const double close_cap = options.close_truncation * options.close_truncation;
  const double inlier = options.inlier_distance * options.inlier_distance;
  residual = 0.0;
  double close_sum = 0.0, visible = 0.0;
  std::vector<double> covered;
  for (std::size_t i = 0; i < nearest.size (); ++i) {
    const double d2 = nearest[i].squared_distance;
    if (!hidden.empty () && hidden[i]) {
      residual += std::min ({d2, cap, hidden_cost});
      close_sum += std::min ({d2, close_cap, hidden_cost});
      continue;
    }
    visible += 1.0;
    residual += std::min (d2, cap);
    close_sum += std::min (d2, close_cap);
    if (d2 < inlier)
      covered.push_back (std::sqrt (d2));
  }
  const double count = static_cast<double> (std::max<std::size_t> (1, nearest.size ()));
  residual /= count;
  coverage = static_cast<double> (covered.size ()) / std::max (1.0, visible);
  if (close)
    *close = close_sum / count;
  if (median && !covered.empty ())
    *median = pcl::mlwave::median (std::move (covered));
}

/** Both ways: the posed core of the mean face to the scan, and the scan points near the posed core (within the core
  * radius of its centre, in the model frame through the inverse pose) back to the whole mean face, so that a pose
  * leaving the scan's face outside the model scores as badly as one leaving the model off the scan. The residual is
  * the mean of both (mm^2, scan frame). With a \a view, hidden model points and scan points in front of the posed face
  * (an occluder's) cost its hidden_cost. */
Score
score (const FittingTarget& target, const FittingTarget& mean_face, const Eigen::Matrix3Xd& model_points,
       const Eigen::Vector3d& core_centre, double core_radius, const Eigen::Matrix3Xd& scan_sample,
       const SimilarityTransform& transform, const AutomaticInitialisationOptions& options,
       const SensorView* view = nullptr)
{
  Score result;
  double forward = 0.0, backward = 0.0;
  const Eigen::Matrix3Xd posed = transform.apply (model_points);
  // oneWay truncates every distance at the largest of these, so the searches may stop there.
  const double reach = std::max ({options.residual_truncation, options.close_truncation, options.inlier_distance});
  oneWay (target.nearest (posed, options.threads, {}, reach), options, forward, result.coverage, &result.median,
          &result.close_residual, hiddenPoints (view, transform, posed), view ? view->hidden_cost : 0.0);
  const Eigen::Matrix3Xd back_points = transform.inverse ().apply (scan_sample);
  Eigen::Matrix3Xd near (3, back_points.cols ());
  Eigen::Index kept = 0;
  for (Eigen::Index i = 0; i < back_points.cols (); ++i)
    if ((back_points.col (i) - core_centre).squaredNorm () < core_radius * core_radius)
      near.col (kept++) = back_points.col (i);
  near.conservativeResize (3, kept);
  // Back in the model frame distances shrink by the scale: the gates follow, the residual is scaled back to scan mm.
  AutomaticInitialisationOptions back = options;
  back.residual_truncation /= transform.scale;
  back.inlier_distance /= transform.scale;
  if (kept > 0) {
    // Occlusion-aware, a far scan point may still be an occluder's (cheaper than far): its nearest point is needed.
    const double back_reach = view ? std::numeric_limits<double>::infinity ()
                                   : std::max (back.residual_truncation, back.inlier_distance);
    const std::vector<NearestTargetPoint> nearest = mean_face.nearest (near, options.threads, {}, back_reach);
    std::vector<std::uint8_t> occluding;
    if (view) {
      // A scan point in front of the mean face's nearest point, along the face's viewing axis, is an occluder's.
      occluding.resize (nearest.size (), 0);
      for (std::size_t i = 0; i < nearest.size (); ++i)
        occluding[i] = nearest[i].index >= 0 &&
                       view->model_depth.dot (near.col (static_cast<Eigen::Index> (i)) -
                                              mean_face.points ().col (nearest[i].index)) * transform.scale > view->gap;
    }
    oneWay (nearest, back, backward, result.scan_coverage, nullptr, nullptr, occluding,
            view ? view->hidden_cost / (transform.scale * transform.scale) : 0.0);
  } else
    backward = back.residual_truncation * back.residual_truncation;
  result.residual = 0.5 * (forward + backward * transform.scale * transform.scale);
  return result;
}

/** The squared distance below which the best pairs of a trimmed ICP round lie (Chetverikov's TrICP): of the pairs
  * within \a gate_squared, sorted, the share xi in [min_fraction, 1] minimising e(xi) / xi^3, e the mean squared
  * distance of the best xi. An occluder (a hand) is a block of far pairs; trimming them keeps it from pulling the pose.
  * Infinity when min_fraction is 1 (no trimming). */
double
trimmedSquaredDistance (const std::vector<NearestTargetPoint>& nearest, double gate_squared, double min_fraction)
{
  if (min_fraction >= 1.0)
    return std::numeric_limits<double>::infinity ();
  std::vector<double> distances;
  distances.reserve (nearest.size ());
  for (const NearestTargetPoint& n : nearest)
    if (n.index >= 0 && n.squared_distance <= gate_squared)
      distances.push_back (n.squared_distance);
  if (distances.size () < 30)
    return std::numeric_limits<double>::infinity ();
  std::sort (distances.begin (), distances.end ());
  const std::size_t total = distances.size ();
  const std::size_t first = std::max<std::size_t> (1, static_cast<std::size_t> (std::ceil (min_fraction * total)));
  double sum = 0.0, best = std::numeric_limits<double>::infinity ();
  std::size_t best_count = total;
  for (std::size_t m = 1; m <= total; ++m) {
    sum += distances[m - 1];
    if (m < first)
      continue;
    const double xi = static_cast<double> (m) / total;
    const double objective = (sum / m + 1e-6) / (xi * xi * xi);
    if (objective < best) {
      best = objective;
      best_count = m;
    }
  }
  return distances[best_count - 1];
}

/** Robust ICP: \a rounds of nearest neighbours within a gate shrinking geometrically from \a first_gate to
  * \a last_gate (mm), each followed by two Gauss-Newton steps of refineSimilarity (Cauchy, point-to-plane where
  * the scan has normals). The scale is refined from round \a scale_from on (never when negative). */
SimilarityTransform
robustIcp (const FittingTarget& target, const Eigen::Matrix3Xd& model_points, SimilarityTransform transform, int rounds,
           double first_gate, double last_gate, int scale_from, const AutomaticInitialisationOptions& options,
           const SensorView* view = nullptr)
{
  const bool has_normals = target.normals ().cols () > 0;
  std::vector<int> hints;  // the last round's nearest points: they bound this round's searches
  for (int round = 0; round < rounds; ++round) {
    const double t = rounds > 1 ? static_cast<double> (round) / (rounds - 1) : 1.0;
    const double gate = first_gate * std::pow (last_gate / first_gate, t);
    const Eigen::Matrix3Xd posed = transform.apply (model_points);
    // Only pairs within the gate are used, so the search stops there (the same pairs, found faster).
    const std::vector<NearestTargetPoint> nearest = target.nearest (posed, options.threads, {}, gate, hints);
    hints = indicesOf (nearest);
    const std::vector<std::uint8_t> hidden = hiddenPoints (view, transform, posed);
    SimilarityRefinementProblem problem;
    problem.model_points.resize (3, model_points.cols ());
    problem.targets.resize (3, model_points.cols ());
    if (has_normals)
      problem.normals.resize (3, model_points.cols ());
    const double keep_below = trimmedSquaredDistance (nearest, gate * gate, options.trim_min_fraction);
    Eigen::Index pairs = 0;
    for (Eigen::Index i = 0; i < model_points.cols (); ++i) {
      const NearestTargetPoint& n = nearest[static_cast<std::size_t> (i)];
      if (n.index < 0 || n.squared_distance > gate * gate || n.squared_distance > keep_below ||
          (!hidden.empty () && hidden[static_cast<std::size_t> (i)]))
        continue;
      problem.model_points.col (pairs) = model_points.col (i);
      problem.targets.col (pairs) = target.points ().col (n.index);
      if (has_normals)
        problem.normals.col (pairs) = target.normals ().col (n.index);
      ++pairs;
    }
    problem.model_points.conservativeResize (3, pairs);
    problem.targets.conservativeResize (3, pairs);
    if (has_normals)
      problem.normals.conservativeResize (3, pairs);
    SimilarityRefinementOptions refinement;
    refinement.iterations = 2;
    refinement.loss = SurfaceLoss::Cauchy;
    refinement.loss_scale = std::max (1.0, 0.25 * gate);
    refinement.fit_scale = scale_from >= 0 && round >= scale_from && options.scale_prior_sigma > 0.0;
    refinement.min_pairs = 30;
    // The fitter's convention: the prior costs as much as every pair 1 mm off at one sigma.
    if (refinement.fit_scale)
      problem.scale_prior_weight = 2.0 * static_cast<double> (pairs) /
                                   (options.scale_prior_sigma * options.scale_prior_sigma);
    const SimilarityRefinementResult result = refineSimilarity (transform, problem, refinement);
    if (!result.refined)
      break;
    transform = result.transform;
  }
  return transform;
}

Eigen::Matrix3d
axisRotation (const Eigen::Vector3d& axis, double degrees)
{
  return Eigen::AngleAxisd (degrees * kPi / 180.0, axis.normalized ()).toRotationMatrix ();
}

struct Candidate
{
  SimilarityTransform transform;
  Score score;
  std::string start;
};

std::string
formatNumber (double value, int precision)
{
  std::ostringstream out;
  out << std::fixed << std::setprecision (precision) << value;
  return out.str ();
}

} // namespace

void
AutomaticInitialisationOptions::validate () const
{
  require (roll_steps >= 1 && roll_steps <= 360, "roll_steps", "in [1, 360]");
  require (core_radius >= 0.0, "core_radius", ">= 0");
  require (centre_shift >= 0.0, "centre_shift", ">= 0");
  require (tilt_deg >= 0.0 && tilt_deg < 90.0, "tilt_deg", "in [0, 90)");
  require (coarse_points >= 30 && fine_points >= 30, "coarse_points and fine_points", ">= 30");
  require (coarse_rounds >= 1 && fine_rounds >= 1, "coarse_rounds and fine_rounds", ">= 1");
  require (refined_hypotheses >= 1, "refined_hypotheses", ">= 1");
  require (distinct_rotation_deg >= 0.0, "distinct_rotation_deg", ">= 0");
  require (residual_truncation > 0.0 && inlier_distance > 0.0, "residual_truncation and inlier_distance", "> 0");
  require (min_coverage >= 0.0 && min_coverage <= 1.0, "min_coverage", "in [0, 1]");
  require (min_scan_coverage >= 0.0 && min_scan_coverage <= 1.0, "min_scan_coverage", "in [0, 1]");
  require (min_scale > 0.0 && min_scale <= 1.0 && max_scale >= 1.0, "min_scale / max_scale", "0 < min <= 1 <= max");
  require (max_residual > 0.0 && max_close_residual > 0.0, "max_residual and max_close_residual", "> 0");
  require (ambiguity_ratio >= 1.0, "ambiguity_ratio", ">= 1");
  require (ambiguity_rotation_deg > 0.0, "ambiguity_rotation_deg", "> 0");
  require (scale_prior_sigma >= 0.0, "scale_prior_sigma", ">= 0");
  require (trim_min_fraction > 0.0 && trim_min_fraction <= 1.0, "trim_min_fraction", "in (0, 1]");
  require (close_truncation > 0.0, "close_truncation", "> 0");
  require (occluder_gap > 0.0 && hidden_cost >= 0.0, "occluder_gap and hidden_cost", "> 0 and >= 0");
  symmetry.validate ();
}

double
rotationAngleDeg (const Eigen::Matrix3d& a, const Eigen::Matrix3d& b)
{
  const double cosine = std::clamp (0.5 * ((a.transpose () * b).trace () - 1.0), -1.0, 1.0);
  return std::acos (cosine) * 180.0 / kPi;
}

std::optional<LengthUnit>
estimateScanUnit (const MultilinearWaveletModel& model, const Eigen::Matrix3Xd& scan_points)
{
  if (scan_points.cols () < 3)
    return std::nullopt;
  const double model_radius = principalFrame (meanFacePoints (model)).rms_radius;
  const double ratio = principalFrame (scan_points).rms_radius / model_radius;
  for (LengthUnit unit : {LengthUnit::Millimetre, LengthUnit::Centimetre, LengthUnit::Metre}) {
    const double expected = 1.0 / millimetresPer (unit);
    if (ratio > expected / 2.5 && ratio < expected * 2.5)
      return unit;
  }
  return std::nullopt;
}

namespace {

/** One search with \a options as they are (initialisePoseAutomatically adds the occlusion-aware retry). */
AutomaticInitialisation
searchPose (const MultilinearWaveletModel& model, const FittingTarget& target, const AutomaticInitialisationOptions& options)
{
  if (target.size () < 30)
    throw NoFaceError ("the scan has " + std::to_string (target.size ()) + " points: too few to hold a face");
  const Eigen::Matrix3Xd face_points = meanFacePoints (model);
  const FaceTemplate& face = model.getFaceTemplate ();
  // The core of the face, about the nose tip: what a frontal scan measures (not the ears, neck and sides).
  const Eigen::Vector3d core_centre = face.findLandmark ("nose_tip")
                                        ? face.landmarkPosition ("nose_tip", model.meanShape ())
                                        : Eigen::Vector3d (face_points.rowwise ().mean ());
  Eigen::Matrix3Xd core (3, face_points.cols ());
  Eigen::Index in_core = 0;
  for (Eigen::Index i = 0; i < face_points.cols (); ++i)
    if (options.core_radius <= 0.0 || (face_points.col (i) - core_centre).norm () < options.core_radius)
      core.col (in_core++) = face_points.col (i);
  core.conservativeResize (3, in_core);
  if (in_core < 100)
    core = face_points;
  const double core_radius = options.core_radius > 0.0 ? options.core_radius : std::numeric_limits<double>::infinity ();
  const Eigen::Matrix3Xd coarse = thinned (core, options.coarse_points);
  const Eigen::Matrix3Xd fine = thinned (core, options.fine_points);
  const PrincipalFrame model_frame = principalFrame (core);
  const PrincipalFrame scan_frame = principalFrame (target.points ());
  const FittingTarget mean_face (face_points);
  const Eigen::Matrix3Xd scan_coarse = thinned (target.points (), options.coarse_points);
  const Eigen::Matrix3Xd scan_fine = thinned (target.points (), options.fine_points);

  // The model's viewing axis points out of the face: towards the nose tip where the template names one, else +z.
  Eigen::Vector3d model_depth = model_frame.axes.col (2);
  const Eigen::Vector3d front = face.findLandmark ("nose_tip")
                                  ? Eigen::Vector3d (face.landmarkPosition ("nose_tip", model.meanShape ()) - model_frame.centroid)
                                  : Eigen::Vector3d::UnitZ ();
  if (model_depth.dot (front) < 0.0)
    model_depth = -model_depth;
  Eigen::Matrix3d model_basis;
  model_basis.col (0) = model_frame.axes.col (0);
  model_basis.col (1) = model_depth.cross (model_basis.col (0)).normalized ();
  model_basis.col (2) = model_depth;
  std::optional<SensorView> sensor_view;
  if (options.occlusion_aware) {
    sensor_view.emplace ();
    const Eigen::Vector3d axis = fitting_detail::viewingAxis (target, scan_frame.axes.col (2));
    for (double way : {1.0, -1.0})
      sensor_view->sides.emplace_back (target.points (), way * axis, kDepthCell);
    sensor_view->model_depth = model_depth;
    sensor_view->gap = options.occluder_gap;
    sensor_view->hidden_cost = options.hidden_cost;
  }
  const SensorView* view = sensor_view ? &*sensor_view : nullptr;

  // Coarse search: viewing axes (the scan's thinnest axis both ways, and tilted), rolls about each.
  std::vector<std::pair<Eigen::Matrix3d, std::string>> tilts = {{Eigen::Matrix3d::Identity (), "0"}};
  if (options.tilt_deg > 0.0)
    for (int k = 0; k < 2; ++k)
      for (double sign : {1.0, -1.0})
        tilts.emplace_back (axisRotation (scan_frame.axes.col (k), sign * options.tilt_deg),
                            std::string (sign > 0 ? "+" : "-") + (k == 0 ? "a" : "b"));
  // Centres: the scan's centroid, and shifted along its two largest axes (an occluding hand or hair moves the centroid).
  std::vector<Eigen::Vector3d> offsets = {Eigen::Vector3d::Zero ()};
  if (options.centre_shift > 0.0)
    for (int k = 0; k < 2; ++k)
      for (double sign : {1.0, -1.0})
        offsets.push_back (sign * options.centre_shift * scan_frame.axes.col (k));
  std::vector<Candidate> candidates;
  for (double way : {1.0, -1.0})
    for (const auto& [tilt, tilt_name] : tilts) {
      const Eigen::Vector3d depth = tilt * (way * scan_frame.axes.col (2));
      Eigen::Vector3d across = scan_frame.axes.col (0) - scan_frame.axes.col (0).dot (depth) * depth;
      if (across.norm () < 1e-6)
        across = scan_frame.axes.col (1) - scan_frame.axes.col (1).dot (depth) * depth;
      Eigen::Matrix3d scan_basis;
      scan_basis.col (0) = across.normalized ();
      scan_basis.col (1) = depth.cross (scan_basis.col (0)).normalized ();
      scan_basis.col (2) = depth;
      for (int r = 0; r < options.roll_steps; ++r)
        for (std::size_t o = 0; o < offsets.size (); ++o) {
          const double roll = 360.0 * r / options.roll_steps;
          Candidate candidate;
          candidate.transform.rotation = scan_basis * axisRotation (Eigen::Vector3d::UnitZ (), roll) * model_basis.transpose ();
          candidate.transform.translation = scan_frame.centroid + offsets[o] - candidate.transform.rotation * model_frame.centroid;
          candidate.transform = robustIcp (target, coarse, candidate.transform, options.coarse_rounds, 40.0, 12.0, -1, options, view);
          candidate.score = score (target, mean_face, coarse, core_centre, core_radius, scan_coarse, candidate.transform, options, view);
          candidate.start = std::string ("axis ") + (way > 0 ? "+" : "-") + tilt_name + " roll " + formatNumber (roll, 0) +
                            (o == 0 ? std::string () : " shift " + std::to_string (o));
          candidates.push_back (std::move (candidate));
        }
    }
  const bool by_close = options.rank_by_close_residual;
  const auto ranking = [by_close] (const Score& s) { return by_close ? s.close_residual : s.residual; };
  const auto byResidual = [&] (const Candidate& a, const Candidate& b) { return ranking (a.score) < ranking (b.score); };
  std::sort (candidates.begin (), candidates.end (), byResidual);

  // Refinement of the best distinct starts: more points, tighter gates, the scale free under its prior.
  std::vector<Candidate> refined;
  std::vector<Eigen::Matrix3d> chosen;
  std::vector<Candidate> given;
  for (std::size_t g = 0; g < options.additional_starts.size (); ++g) {
    Candidate candidate;
    candidate.transform = options.additional_starts[g];
    candidate.start = "given " + std::to_string (g);
    given.push_back (std::move (candidate));
  }
  for (const Candidate& candidate : given) {
    Candidate result = candidate;
    result.transform = robustIcp (target, fine, candidate.transform, options.fine_rounds, 20.0, 4.0,
                                  options.fine_rounds / 5, options, view);
    result.score = score (target, mean_face, fine, core_centre, core_radius, scan_fine, result.transform, options, view);
    refined.push_back (std::move (result));
  }
  for (const Candidate& candidate : candidates) {
    if (static_cast<int> (chosen.size ()) >= options.refined_hypotheses)
      break;
    const bool distinct = std::none_of (chosen.begin (), chosen.end (), [&] (const Eigen::Matrix3d& rotation) {
      return rotationAngleDeg (rotation, candidate.transform.rotation) < options.distinct_rotation_deg;
    });
    if (!distinct)
      continue;
    chosen.push_back (candidate.transform.rotation);
    Candidate result = candidate;
    result.transform = robustIcp (target, fine, candidate.transform, options.fine_rounds, 20.0, 4.0,
                                  options.fine_rounds / 5, options, view);
    result.score = score (target, mean_face, fine, core_centre, core_radius, scan_fine, result.transform, options, view);
    refined.push_back (std::move (result));
  }
  std::sort (refined.begin (), refined.end (), byResidual);

  AutomaticInitialisation outcome;
  const Candidate& best = refined.front ();
  outcome.similarity = best.transform;
  outcome.coverage = best.score.coverage;
  outcome.scan_coverage = best.score.scan_coverage;
  outcome.median_distance = best.score.median;
  outcome.robust_residual = best.score.residual;
  for (const Candidate& candidate : refined) {
    outcome.hypotheses.push_back ({candidate.transform, candidate.score.residual, candidate.score.coverage,
                                   candidate.score.scan_coverage, candidate.score.median, candidate.start,
                                   candidate.score.close_residual});
    if (outcome.runner_up_ratio == 0.0 &&
        rotationAngleDeg (candidate.transform.rotation, best.transform.rotation) > options.ambiguity_rotation_deg)
      outcome.runner_up_ratio = ranking (best.score) / std::max (ranking (candidate.score), 1e-12);
  }
  outcome.method = "automatic: " + std::to_string (candidates.size ()) + " starts, " + std::to_string (refined.size ()) +
                   " refined, best from " + best.start;

  const std::string found = "mean face at its best pose: " + formatNumber (100.0 * outcome.coverage, 1) +
                            " % within " + formatNumber (options.inlier_distance, 1) + " mm of the scan, " +
                            formatNumber (100.0 * outcome.scan_coverage, 1) + " % of the scan near it, scale " +
                            formatNumber (outcome.similarity.scale, 3);
  if (outcome.coverage < options.min_coverage || outcome.scan_coverage < options.min_scan_coverage)
    throw NoFaceError ("no face found: " + found + " (a face: at least " + formatNumber (100.0 * options.min_coverage, 0) +
                       " % and " + formatNumber (100.0 * options.min_scan_coverage, 0) + " %)");
  // An occluder (glasses, a hand) costs the robust residual up to residual_truncation^2 for each of its points, the
  // close residual only close_truncation^2: a pose that still fits its uncovered part closely is accepted.
  outcome.close_residual = best.score.close_residual;
  if (outcome.robust_residual > options.max_residual && outcome.close_residual > options.max_close_residual)
    throw NoFaceError ("no face found: the best pose fits with a robust residual of " +
                       formatNumber (outcome.robust_residual, 1) + " mm^2 and a close residual of " +
                       formatNumber (outcome.close_residual, 2) + " mm^2 (a face: at most " +
                       formatNumber (options.max_residual, 1) + " or " + formatNumber (options.max_close_residual, 1) +
                       "); " + found);
  if (outcome.similarity.scale < options.min_scale || outcome.similarity.scale > options.max_scale)
    throw NoFaceError ("no face found: " + found + " (a face in mm has a scale in [" + formatNumber (options.min_scale, 2) +
                       ", " + formatNumber (options.max_scale, 2) + "]; wrong --unit?)");
  if (outcome.runner_up_ratio * options.ambiguity_ratio > 1.0)
    throw NoFaceError ("no face found: the pose is ambiguous, a hypothesis " +
                       formatNumber (options.ambiguity_rotation_deg, 0) + "+ degrees away fits almost as well (residual ratio " +
                       formatNumber (outcome.runner_up_ratio, 3) + "); " + found);

  // The model's landmarks under the pose, each moved onto the scan where the scan is near.
  const LandmarkSet on_mean = face.landmarkPositions (model.meanShape ());
  for (const Landmark& landmark : on_mean) {
    Eigen::Vector3d position = outcome.similarity.apply (landmark.position);
    const NearestTargetPoint nearest = target.nearest (position);
    if (nearest.index >= 0 && nearest.squared_distance < options.residual_truncation * options.residual_truncation)
      position = target.points ().col (nearest.index);
    outcome.landmarks.add (landmark.name, position);
  }
  return outcome;
}

} // namespace

AutomaticInitialisation
initialisePoseAutomatically (const MultilinearWaveletModel& model, const FittingTarget& target,
                             const AutomaticInitialisationOptions& options)
{
  options.validate ();
  try {
    return searchPose (model, target, options);
  }
  catch (const NoFaceError& refused) {
    if (!options.occlusion_retry || options.occlusion_aware || target.size () < 30)
      throw;
    AutomaticInitialisationOptions occlusion_aware = options;
    occlusion_aware.occlusion_aware = true;
    try {
      AutomaticInitialisation found = searchPose (model, target, occlusion_aware);
      found.occlusion_aware = true;
      found.method += " (occlusion-aware, after " + std::string (refused.what ()) + ")";
      return found;
    }
    catch (const NoFaceError& again) {
      throw NoFaceError (std::string (refused.what ()) + "; occlusion-aware: " + again.what ());
    }
  }
}

} // namespace mlwave
} // namespace pcl
