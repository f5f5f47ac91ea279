#pragma once

#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/landmark_set.h>

#include <Eigen/Core>

#include <vector>

namespace pcl {
namespace mlwave {

class FittingTarget;

/** \brief How a sequence is tracked (paper section 5.3); the temporal weight rho_T is
  * FittingOptions::temporal_weight of the fitter. */
struct TrackingOptions
{
  /** K: identity is fitted on the first K frames and then fixed to the mean of their identity weights (the
    * paper's suggested extension); 1 fits it on the first frame only, as the paper does. */
  int identity_frames = 1;

  /** \brief Throws InvalidInputError when identity_frames < 1. */
  void validate () const;
};

/** \brief Everything the next frame's fit starts from: enough to resume a sequence from files on disk. */
struct TrackingState
{
  /** Frames fitted so far (skipped frames do not count). */
  int frames_tracked = 0;
  /** The identity the next frame starts from: the last fit's, or the mean over the first K frames. */
  Eigen::MatrixXd identity_weights;
  /** The last fitted frame's expression weights and similarity. */
  Eigen::MatrixXd expression_weights;
  SimilarityTransform similarity;
  /** Identity weights of the first min (frames_tracked, K) fitted frames, in order. */
  std::vector<Eigen::MatrixXd> identity_history;

  bool empty () const { return frames_tracked == 0; }
};

/** \brief Fits a sequence frame by frame (paper section 5.3): the first frame statically; every later one
  * from the previous frame's weights and similarity, identity fixed, with the temporal term pulling towards the
  * previous shape.
  *
  * The state is only weights and a similarity, and the previous shape is always synthesised from them, so a
  * tracker restored from the saved files of a frame continues exactly as the uninterrupted run does. A frame
  * that fails (an exception from track ()) leaves the state as it was: the next frame starts from the last
  * good one.
  */
class SequenceTracker
{
public:
  /** \brief Throws InvalidInputError for invalid \a options. The fitter must outlive the tracker. */
  SequenceTracker (const MultilinearWaveletFitter& fitter, const TrackingOptions& options = TrackingOptions ());

  /** \brief Fits the next frame (scan frame, mm; landmarks under template names, may be empty after the first
    * fitted frame) and advances the state. With landmarks the similarity is re-solved from them, otherwise the
    * previous one is kept. Throws what the fitter throws, and InvalidInputError for the first frame without
    * landmarks; the state is then unchanged. */
  FitResult
  track (const FittingTarget& target, const LandmarkSet& landmarks);

  /** \brief Where the next frame's fit starts, given whether it has landmarks. */
  FittingStart
  nextStart (bool has_landmarks) const;

  /** \brief The previous frame's model shape as the temporal term sees it: the synthesis of the state's weights
    * (empty before the first frame). */
  Eigen::Matrix3Xd
  previousShape () const;

  const TrackingState& state () const { return state_; }

  /** \brief Continues from \a state (e.g. rebuilt from saved files by stateAfter ()). Throws InvalidInputError
    * for weights of the wrong size. */
  void restore (TrackingState state);

  /** \brief The state after fitted frames whose weights are \a weights (in order; identity, expression) and
    * whose last similarity is \a last_similarity: what track () would have left. */
  static TrackingState
  stateAfter (const std::vector<std::pair<Eigen::MatrixXd, Eigen::MatrixXd>>& weights,
              const SimilarityTransform& last_similarity, const TrackingOptions& options);

  const TrackingOptions& getOptions () const { return options_; }

private:
  /** \brief Adds one fitted frame to \a state (shared by track () and stateAfter ()). */
  static void
  advance (TrackingState& state, const Eigen::MatrixXd& identity, const Eigen::MatrixXd& expression,
           const SimilarityTransform& similarity, const TrackingOptions& options);

  const MultilinearWaveletFitter& fitter_;
  TrackingOptions options_;
  TrackingState state_;
};

} // namespace mlwave
} // namespace pcl
