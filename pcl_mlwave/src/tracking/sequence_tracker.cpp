#include <pcl/mlwave/tracking/sequence_tracker.h>
#include <pcl/mlwave/common/launch_config.h>

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/face_template.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/common/statistics.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace pcl {
namespace mlwave {

void
TrackingOptions::validate () const
{
  if (identity_frames < 0)
    throw InvalidInputError ("identity_frames must be at least 0 (0: free on every frame), not " +
                             std::to_string (identity_frames));
  for (int passes : tracked_surface_passes)
    if (passes < 0)
      throw InvalidInputError ("track.surface_passes must be >= 0, not " + std::to_string (passes));
  for (int levels : tracked_vertex_sampling_levels)
    if (levels < -1)
      throw InvalidInputError ("track.vertex_sampling_levels_per_level must hold values >= -1, not " +
                               std::to_string (levels));
  const auto nonNegative = [] (double value) { return std::isfinite (value) && value >= 0.0; };
  if (!nonNegative (pose_prior_weight))
    throw InvalidInputError ("track.pose_prior_weight must be finite and >= 0");
  if (!nonNegative (degraded_median_factor) || !nonNegative (degraded_median_jump_mm) ||
      !nonNegative (degraded_coverage_drop))
    throw InvalidInputError ("degraded_median_factor, degraded_median_jump_mm and degraded_coverage_drop must be "
                             "finite and >= 0");
}

TrackingOptions
loadTrackingOptions (const LaunchConfig& config, TrackingOptions options)
{
  config.assign ("track.identity_frames", options.identity_frames);
  config.assign ("track.surface_passes", options.tracked_surface_passes);
  config.assign ("track.vertex_sampling_levels_per_level", options.tracked_vertex_sampling_levels);
  if (const auto weight = config.getDouble ("track.pose_prior_weight"))
    options.pose_prior_weight = *weight;
  return options;
}

std::string
toString (FrameTracking tracking)
{
  switch (tracking) {
    case FrameTracking::First: return "first";
    case FrameTracking::Tracked: return "tracked";
    case FrameTracking::Landmarks: return "landmarks";
    case FrameTracking::Reinitialised: return "reinitialised";
    case FrameTracking::Degraded: return "degraded";
  }
  return "tracked";
}

TrackedFrameQuality
TrackedFrameQuality::of (const FitResult& result, const FaceTemplate& face)
{
  std::vector<double> used;
  for (Eigen::Index g = 0; g < result.vertex_distances.size (); ++g)
    if (result.vertex_has_correspondence[static_cast<std::size_t> (g)])
      used.push_back (result.vertex_distances[g]);
  TrackedFrameQuality quality;
  const double unmasked = static_cast<double> (face.numUnmasked ());
  quality.coverage = unmasked > 0 ? static_cast<double> (used.size ()) / unmasked : 0.0;
  if (!used.empty ())
    quality.median_mm = median (std::move (used));
  return quality;
}

std::string
SequenceTracker::degradation (const TrackedFrameQuality& quality, const TrackedFrameQuality& reference,
                              const TrackingOptions& options)
{
  std::ostringstream reason;
  reason << std::setprecision (3);
  if (!std::isfinite (quality.median_mm))
    return "no vertex has a scan correspondence";
  if (std::isfinite (reference.median_mm) && quality.median_mm > options.degraded_median_factor * reference.median_mm &&
      quality.median_mm > reference.median_mm + options.degraded_median_jump_mm) {
    reason << "median distance " << quality.median_mm << " mm after " << reference.median_mm << " mm";
    return reason.str ();
  }
  if (quality.coverage < reference.coverage - options.degraded_coverage_drop) {
    reason << "coverage " << quality.coverage << " after " << reference.coverage;
    return reason.str ();
  }
  return "";
}

SequenceTracker::SequenceTracker (const MultilinearWaveletFitter& fitter, const TrackingOptions& options)
  : fitter_ (fitter), options_ (options)
{
  options_.validate ();
}

FittingStart
SequenceTracker::nextStart (bool has_landmarks) const
{
  FittingStart start;
  if (state_.empty ())
    return start;
  start.identity_weights = state_.identity_weights;
  start.expression_weights = state_.expression_weights;
  start.similarity = state_.similarity;
  start.run_initialisation = has_landmarks;
  // Identity stays free until K frames are fitted (on every frame for K = 0); then it is their mean.
  start.fit_identity = options_.identityFree (state_.frames_tracked);
  start.fit_expression = true;
  start.previous_shape = previousShape ();
  start.surface_passes = options_.tracked_surface_passes;
  start.vertex_sampling_levels_per_level = options_.tracked_vertex_sampling_levels;
  start.pose_prior_weight = options_.pose_prior_weight;
  if (options_.pose_prior_weight > 0.0)
    start.pose_prior = state_.predictedSimilarity ();
  return start;
}

FittingStart
SequenceTracker::restartStart (bool has_landmarks) const
{
  FittingStart start = nextStart (has_landmarks);
  if (state_.empty ())
    return start;
  // From the last good frame's pose and identity, the expression reset; no temporal term pulls the fit back to where
  // it went wrong, and every level is fitted again (a level the tracked passes leave out would keep the mean).
  start.expression_weights = fitter_.getModel ().getCoefficients ().expression_mean;
  start.previous_shape = Eigen::Matrix3Xd ();
  start.surface_passes.clear ();
  start.vertex_sampling_levels_per_level.clear ();
  return start;
}

Eigen::Matrix3Xd
SequenceTracker::previousShape () const
{
  if (state_.empty ())
    return Eigen::Matrix3Xd ();
  return fitter_.getModel ().synthesise (state_.identity_weights, state_.expression_weights);
}

FitResult
SequenceTracker::track (const FittingTarget& target, const LandmarkSet& landmarks,
                        const std::optional<SimilarityTransform>& first_pose)
{
  if (state_.empty () && landmarks.empty () && !first_pose)
    throw InvalidInputError ("the first frame of a sequence needs landmarks or a pose");
  const FaceTemplate& face = fitter_.getModel ().getFaceTemplate ();
  TrackedFrameOutcome outcome;
  const bool first = state_.empty ();
  FittingStart start = nextStart (!landmarks.empty ());
  if (first && landmarks.empty ()) {
    start.similarity = *first_pose;
    start.run_initialisation = false;
  }
  FitResult result = fitter_.fit (target, landmarks, start);
  outcome.tracking = first ? FrameTracking::First : landmarks.empty () ? FrameTracking::Tracked : FrameTracking::Landmarks;
  outcome.quality = TrackedFrameQuality::of (result, face);
  if (!first)
    outcome.reason = degradation (outcome.quality, state_.reference, options_);
  if (!outcome.reason.empty () && options_.reinitialise_degraded) {
    // A fit that followed a wrong expression or pose into a local minimum starts over (restartStart).
    FitResult refit = fitter_.fit (target, landmarks, restartStart (!landmarks.empty ()));
    outcome.refit_seconds = refit.report.total_seconds;
    const TrackedFrameQuality quality = TrackedFrameQuality::of (refit, face);
    if (std::isfinite (quality.median_mm) &&
        (!std::isfinite (outcome.quality.median_mm) || quality.median_mm < outcome.quality.median_mm)) {
      refit.report.total_seconds += result.report.total_seconds;
      result = std::move (refit);
      outcome.quality = quality;
    }
    else
      result.report.total_seconds += outcome.refit_seconds;
    const std::string still = degradation (outcome.quality, state_.reference, options_);
    outcome.tracking = still.empty () ? FrameTracking::Reinitialised : FrameTracking::Degraded;
    if (!still.empty ())
      outcome.reason = still;
  }
  else if (!outcome.reason.empty ())
    outcome.tracking = FrameTracking::Degraded;
  if (outcome.tracking != FrameTracking::Degraded) {
    advance (state_, result.identity_weights, result.expression_weights, result.similarity, options_);
    state_.reference = outcome.quality;
  }
  outcome_ = outcome;
  return result;
}

std::optional<FirstFrameStart>
SequenceTracker::firstFrameStart (const FittingTarget& target, const LandmarkSet& landmarks,
                                  AutomaticInitialisationOptions options) const
{
  if (!state_.empty () || !landmarks.empty ())
    return std::nullopt;
  FirstFrameStart start;
  if (!options.symmetry_refinement) {
    options.threads = fitter_.getOptions ().threads;
    start.initialisation = initialisePoseAutomatically (fitter_.getModel (), target, options);
    return start;
  }
  // fitScan's landmark-free fit: an empty state starts every frame as a static fit, so its fit from the pose is
  // track ()'s from that pose, and the stage's refit from its landmarks is track ()'s landmarked first frame.
  ScanFit fit = fitScan (fitter_, target, std::nullopt, options);
  start.initialisation = std::move (*fit.initialisation);
  start.symmetry = std::move (fit.symmetry);
  return start;
}

FitResult
SequenceTracker::trackWithLandmarkFallback (const FittingTarget& target, LandmarkSet& landmarks, std::string& dropped,
                                            const std::optional<SimilarityTransform>& first_pose)
{
  dropped.clear ();
  try {
    return track (target, landmarks, first_pose);
  }
  catch (const InvalidInputError& error) {
    if (state_.empty () || landmarks.empty ())
      throw;
    dropped = error.what ();
  }
  landmarks = LandmarkSet ();
  return track (target, landmarks);
}

void
SequenceTracker::advance (TrackingState& state, const Eigen::MatrixXd& identity, const Eigen::MatrixXd& expression,
                          const SimilarityTransform& similarity, const TrackingOptions& options)
{
  const bool identity_free = options.identityFree (state.frames_tracked);
  if (state.frames_tracked > 0)
    state.earlier_similarity = state.similarity;
  ++state.frames_tracked;
  state.expression_weights = expression;
  state.similarity = similarity;
  if (!identity_free)
    return;
  state.identity_weights = identity;
  if (options.identity_frames == TrackingOptions::kIdentityAlwaysFree)
    return;  // never averaged: no history to keep over a long sequence
  state.identity_history.push_back (identity);
  if (state.frames_tracked == options.identity_frames && options.identity_frames > 1) {
    // Summed in frame order, so that a restored state gets the same bits.
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero (identity.rows (), identity.cols ());
    for (const Eigen::MatrixXd& weights : state.identity_history)
      sum += weights;
    state.identity_weights = sum / static_cast<double> (state.identity_history.size ());
  }
}

TrackingState
SequenceTracker::stateAfter (const std::vector<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>>& weights,
                             const SimilarityTransform& last_similarity, const TrackingOptions& options,
                             const std::optional<SimilarityTransform>& earlier_similarity)
{
  options.validate ();
  TrackingState state;
  for (const auto& [identity, expression] : weights)
    advance (state, identity, expression, last_similarity, options);
  state.earlier_similarity = weights.size () >= 2 ? earlier_similarity : std::nullopt;
  return state;
}

SimilarityTransform
TrackingState::predictedSimilarity () const
{
  if (!earlier_similarity)
    return similarity;
  // The last step's motion M = S_last o S_earlier^-1 (scan frame), applied once more: M o S_last.
  return similarity * earlier_similarity->inverse () * similarity;
}

void
SequenceTracker::restore (TrackingState state)
{
  if (!state.empty ()) {
    const MultilinearWaveletModel& model = fitter_.getModel ();
    const auto wrong = [&] (const Eigen::MatrixXd& weights, int rows) {
      return weights.rows () != rows || weights.cols () != model.numCoefficients ();
    };
    if (wrong (state.identity_weights, model.identityRank ()) ||
        wrong (state.expression_weights, model.expressionRank ()))
      throw InvalidInputError ("tracking state: weights of the wrong size for the model (" +
                               std::to_string (model.identityRank ()) + " and " +
                               std::to_string (model.expressionRank ()) + " x " +
                               std::to_string (model.numCoefficients ()) + " expected)");
    for (const Eigen::MatrixXd& weights : state.identity_history)
      if (wrong (weights, model.identityRank ()))
        throw InvalidInputError ("tracking state: identity history of the wrong size for the model");
  }
  state_ = std::move (state);
}

} // namespace mlwave
} // namespace pcl
