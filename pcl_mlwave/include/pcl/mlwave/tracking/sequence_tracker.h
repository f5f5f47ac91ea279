#pragma once

#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/fitting/scan_fit.h>
#include <pcl/mlwave/common/landmark_set.h>

#include <Eigen/Core>

#include <limits>
#include <string>
#include <optional>
#include <vector>

namespace pcl {
namespace mlwave {

class FaceTemplate;
class LaunchConfig;

/** \brief How a first frame without landmarks starts (SequenceTracker::firstFrameStart). */
struct FirstFrameStart
{
  /** The face found on the scan: the pose the frame is fitted from, unless the symmetry stage redid the fit. */
  AutomaticInitialisation initialisation;
  /** The symmetry stage on the fit from that pose, when the options ask for it. */
  std::optional<SymmetryStage> symmetry;

  /** The landmarks the frame is fitted from: the stage's symmetric ones where it redid the fit (a landmarked first
    * frame, as mlw_fit's result), none otherwise (the frame fitted from initialisation.similarity). */
  LandmarkSet
  landmarks () const
  {
    return symmetry && symmetry->refit ? symmetry->landmarks : LandmarkSet ();
  }
};

/** \brief How a sequence is tracked (paper section 5.3); the temporal weight rho_T is
  * FittingOptions::temporal_weight of the fitter. */
struct TrackingOptions
{
  /** K: identity is fitted on the first K frames and then fixed to the mean of their identity weights (the
    * paper's suggested extension); 1 fits it on the first frame only, as the paper does; kIdentityAlwaysFree (0)
    * keeps it free on every frame, starting from the previous frame's, so that the identity space can take what
    * an expression the model never saw needs (the drift is measured, not prevented). */
  int identity_frames = 1;
  static constexpr int kIdentityAlwaysFree = 0;

  /** Surface passes per level of every frame after the first (FittingOptions::surface_passes' meaning), but a
    * degraded frame's refit (restartStart: the fitter's own); empty: the fitter's, as for the first frame. A tracked
    * frame starts from the previous frame's answer, so a level may get none (its weights stay the previous frame's). */
  std::vector<int> tracked_surface_passes;
  /** Vertex sampling per level of every frame after the first (FittingOptions::vertex_sampling_levels_per_level's
    * meaning; levels beyond the list sample as the fitter's options say), but a degraded frame's refit; empty: the
    * fitter's. */
  std::vector<int> tracked_vertex_sampling_levels;

  /** rho_P (FittingStart::pose_prior_weight): the pose steps of every frame after the first are pulled towards the
    * pose the last two frames' motion predicts (constant velocity; the previous frame's pose after one); 0: none.
    * Why: on a smooth face the surface holds the pose only loosely in some directions, and from frame to frame the
    * pose and the shape can trade within them (the face sliding along itself), which shows as jitter. */
  double pose_prior_weight = 0.0;

  /** \brief Whether the identity is fitted on a frame after \a frames_tracked fitted ones. */
  bool identityFree (int frames_tracked) const
  {
    return identity_frames == kIdentityAlwaysFree || frames_tracked < identity_frames;
  }

  /** A later frame is degraded when its median distance to the scan (nearest points, corresponded vertices) exceeds
    * both degraded_median_factor x and degraded_median_jump_mm + the last good frame's, or its coverage (fraction of
    * fitted vertices with a correspondence) falls more than degraded_coverage_drop below the last good frame's:
    * the signature of a lost pose. */
  double degraded_median_factor = 2.0;
  double degraded_median_jump_mm = 0.3;
  double degraded_coverage_drop = 0.1;
  /** Refit a degraded frame once from the last good frame's pose with the expression reset to the training mean and
    * no temporal term (landmarks re-solve the pose when the frame has them); the better fit is kept. */
  bool reinitialise_degraded = true;

  /** \brief Throws InvalidInputError when identity_frames < 0, a tracked pass count is negative, or the pose prior
    * weight or a degradation threshold is negative or not finite. */
  void validate () const;
};

/** \brief \a defaults with the `track:` keys of \a config applied: identity_frames, surface_passes
  * (tracked_surface_passes), vertex_sampling_levels_per_level (tracked_vertex_sampling_levels), pose_prior_weight;
  * FileError naming the config for a malformed value. Other track keys (landmark_mapping) are the caller's. */
TrackingOptions
loadTrackingOptions (const LaunchConfig& config, TrackingOptions defaults = TrackingOptions ());

/** \brief How one frame was tracked (frames.csv's tracking column). */
enum class FrameTracking
{
  First,          ///< the sequence's first fitted frame: a static fit from its landmarks
  Tracked,        ///< from the previous frame, pose refined from the surface
  Landmarks,      ///< from the previous frame with the similarity re-solved from the frame's landmarks
  Reinitialised,  ///< degraded, refitted from the last good frame (expression reset) and good again
  Degraded        ///< degraded even after the refit: kept but flagged, the next frame starts from the last good one
};

/** \brief "first", "tracked", "landmarks", "reinitialised", "degraded". */
std::string
toString (FrameTracking tracking);

/** \brief The fit measures the degradation test compares. */
struct TrackedFrameQuality
{
  double median_mm = std::numeric_limits<double>::quiet_NaN ();  ///< of the corresponded vertices' distances
  double coverage = 0.0;  ///< fraction of unmasked vertices with a correspondence

  /** \brief From the fit's final correspondences (the definition of frames.csv's median_mm). */
  static TrackedFrameQuality of (const FitResult& result, const FaceTemplate& face);
};

/** \brief What track () did with the last frame. */
struct TrackedFrameOutcome
{
  FrameTracking tracking = FrameTracking::First;
  TrackedFrameQuality quality;
  /** Why the frame was degraded (empty when it was not); says so for a frame refitted successfully too. */
  std::string reason;
  /** Seconds of the refit, when there was one (included in the result's report). */
  double refit_seconds = 0.0;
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
  /** The similarity of the frame before the last (none before two frames): with the last, the motion so far. */
  std::optional<SimilarityTransform> earlier_similarity;
  /** \brief The pose a constant motion predicts for the next frame (the last pose when there is no earlier one). */
  SimilarityTransform predictedSimilarity () const;
  /** Identity weights of the first min (frames_tracked, K) fitted frames, in order. */
  std::vector<Eigen::MatrixXd> identity_history;
  /** The last good (not degraded) frame's quality: the reference of the degradation test. */
  TrackedFrameQuality reference;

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
    * fitted frame) and advances the state. With landmarks the similarity is re-solved from them, otherwise it
    * starts from the previous one and is refined from the surface when the fitter's options say so
    * (similarity_refinement_last_level). A degraded frame (TrackingOptions) is refitted from the last good frame;
    * when it stays degraded it is returned flagged (lastOutcome ()) and the state keeps the last good frame. Throws
    * what the fitter throws, and InvalidInputError for the first frame without landmarks and without
    * \a first_pose; the state is then unchanged.
    *
    * \a first_pose (model -> scan, used only while no frame is tracked) places the first frame when it has no
    * landmarks, e.g. from initialisePoseAutomatically (fitting/automatic_initialisation.h): the landmark stage is
    * skipped and the surface stage starts from that pose. */
  FitResult
  track (const FittingTarget& target, const LandmarkSet& landmarks,
         const std::optional<SimilarityTransform>& first_pose = std::nullopt);

  /** \brief The retry policy of a tracked frame's landmarks: track (), and when a later frame's landmarks are rejected
    * (InvalidInputError: too few template landmarks, one far from the scan) once more without them, from the
    * previous similarity, so that one bad landmark file does not cost the frame. Then \a landmarks is cleared and
    * \a dropped says why (it is empty when the landmarks were used). The first frame, and a frame without
    * landmarks, throw as track () does. */
  FitResult
  trackWithLandmarkFallback (const FittingTarget& target, LandmarkSet& landmarks, std::string& dropped,
                             const std::optional<SimilarityTransform>& first_pose = std::nullopt);

  /** \brief Where a first frame without landmarks starts, when the next frame is one; nothing otherwise: the face
    * found on \a target (initialisePoseAutomatically, on the fitter's threads) and, with options.symmetry_refinement,
    * the symmetry stage on the fit from that pose (refitBySymmetry, as fitScan runs it). Track the frame with
    * track (target, start.landmarks (), start.initialisation.similarity). Throws NoFaceError when the scan holds no
    * face. mlw_track and Python start landmark-free sequences this way. With the stage it costs one fit more than the
    * frame's own, two where the stage redid the fit (track () fits the frame again: the same fit, not kept here). */
  std::optional<FirstFrameStart>
  firstFrameStart (const FittingTarget& target, const LandmarkSet& landmarks,
                   AutomaticInitialisationOptions options = AutomaticInitialisationOptions ()) const;

  /** \brief How the last track () went. */
  const TrackedFrameOutcome& lastOutcome () const { return outcome_; }

  /** \brief Where the next frame's fit starts, given whether it has landmarks. */
  FittingStart
  nextStart (bool has_landmarks) const;

  /** \brief Where the refit of a degraded frame starts: nextStart's pose and identity with the expression reset to
    * the training mean, no temporal term, and the fitter's own surface passes (the first frame's), since every level's
    * expression starts over; the tracked frames' passes may leave a level out (track_bu4dfe.yaml: level 5). */
  FittingStart
  restartStart (bool has_landmarks) const;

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
              const SimilarityTransform& last_similarity, const TrackingOptions& options,
              const std::optional<SimilarityTransform>& earlier_similarity = std::nullopt);

  /** \brief Whether \a quality is degraded against \a reference (empty: why not; otherwise the reason). */
  static std::string
  degradation (const TrackedFrameQuality& quality, const TrackedFrameQuality& reference, const TrackingOptions& options);

  const TrackingOptions& getOptions () const { return options_; }

private:
  /** \brief Adds one fitted frame to \a state (shared by track () and stateAfter ()). */
  static void
  advance (TrackingState& state, const Eigen::MatrixXd& identity, const Eigen::MatrixXd& expression,
           const SimilarityTransform& similarity, const TrackingOptions& options);

  const MultilinearWaveletFitter& fitter_;
  TrackingOptions options_;
  TrackingState state_;
  TrackedFrameOutcome outcome_;
};

} // namespace mlwave
} // namespace pcl
