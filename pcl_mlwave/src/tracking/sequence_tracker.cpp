#include <pcl/mlwave/tracking/sequence_tracker.h>

#include <pcl/mlwave/exceptions.h>
#include <pcl/mlwave/fitting/fitting_target.h>

namespace pcl {
namespace mlwave {

void
TrackingOptions::validate () const
{
  if (identity_frames < 1)
    throw InvalidInputError ("identity_frames must be at least 1, not " + std::to_string (identity_frames));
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
  // Identity stays free until K frames are fitted; then it is their mean.
  start.fit_identity = state_.frames_tracked < options_.identity_frames;
  start.fit_expression = true;
  start.previous_shape = previousShape ();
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
SequenceTracker::track (const FittingTarget& target, const LandmarkSet& landmarks)
{
  if (state_.empty () && landmarks.empty ())
    throw InvalidInputError ("the first frame of a sequence needs landmarks");
  FitResult result = fitter_.fit (target, landmarks, nextStart (!landmarks.empty ()));
  advance (state_, result.identity_weights, result.expression_weights, result.similarity, options_);
  return result;
}

void
SequenceTracker::advance (TrackingState& state, const Eigen::MatrixXd& identity, const Eigen::MatrixXd& expression,
                          const SimilarityTransform& similarity, const TrackingOptions& options)
{
  const bool identity_free = state.frames_tracked < options.identity_frames;
  ++state.frames_tracked;
  state.expression_weights = expression;
  state.similarity = similarity;
  if (!identity_free)
    return;
  state.identity_history.push_back (identity);
  state.identity_weights = identity;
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
                             const SimilarityTransform& last_similarity, const TrackingOptions& options)
{
  options.validate ();
  TrackingState state;
  for (const auto& [identity, expression] : weights)
    advance (state, identity, expression, last_similarity, options);
  return state;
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
