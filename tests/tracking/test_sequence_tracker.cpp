// SequenceTracker on the small fitting-test model: where each frame starts (the state restored from saved weights),
// and identity averaging over K frames. Fitting whole frames is tested end to end in test_mlw_track.
#include "fitting/small_model.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/common/launch_config.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/tracking/sequence_tracker.h>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace pcl::mlwave;

namespace {

class SequenceTrackerTest : public ::testing::Test
{
protected:
  void
  SetUp () override
  {
    model_ = std::make_shared<const MultilinearWaveletModel> (fitting_test::smallModel ());
    fitter_ = std::make_unique<MultilinearWaveletFitter> (model_);
    FittingOptions options;
    options.temporal_weight = 1.0;
    options.threads = 1;
    options.min_landmarks = 3;
    fitter_->setOptions (options);
    fitting_test::randomWeights (*model_, 0.5, 7, identity_, expression_);
  }

  MultilinearWaveletModel::ConstPtr model_;
  std::unique_ptr<MultilinearWaveletFitter> fitter_;
  Eigen::MatrixXd identity_, expression_;
};

TEST_F (SequenceTrackerTest, FirstFrameWithoutLandmarksIsRejectedAndLeavesTheStateEmpty)
{
  SequenceTracker tracker (*fitter_);
  EXPECT_THROW (tracker.track (FittingTarget (model_->synthesise (identity_, expression_)), LandmarkSet ()), InvalidInputError);
  EXPECT_TRUE (tracker.state ().empty ());
  const FittingStart start = tracker.nextStart (true);
  EXPECT_TRUE (start.fit_identity);
  EXPECT_TRUE (start.run_initialisation);
  EXPECT_EQ (start.identity_weights.size (), 0);
  EXPECT_EQ (start.previous_shape.cols (), 0);
  EXPECT_FALSE (start.similarity.has_value ());
}

TEST_F (SequenceTrackerTest, OnlyAFirstFrameWithoutLandmarksSearchesForTheFace)
{
  SequenceTracker tracker (*fitter_);
  const FittingTarget target (model_->synthesise (identity_, expression_));
  LandmarkSet one;
  one.add ("nose_tip", Eigen::Vector3d::Zero ());
  EXPECT_FALSE (tracker.firstFrameStart (target, one).has_value ());  // the landmarks place it
  // A first frame without landmarks: the face is searched for on the scan (here the model's own shape, unposed).
  AutomaticInitialisationOptions options;
  options.symmetry_refinement = false;
  const std::optional<FirstFrameStart> found = tracker.firstFrameStart (target, LandmarkSet (), options);
  ASSERT_TRUE (found.has_value ());
  EXPECT_NEAR (found->initialisation.similarity.scale, 1.0, 0.05);
  EXPECT_FALSE (found->initialisation.method.empty ());
  EXPECT_FALSE (found->symmetry.has_value ());
  EXPECT_TRUE (found->landmarks ().empty ());  // fitted from the pose alone
  // With the symmetry stage: the small template has no landmarks, so the stage cannot place the plane (no nose tip),
  // keeps the pose and says why, and the frame is still fitted from the pose alone.
  const std::optional<FirstFrameStart> with_stage = tracker.firstFrameStart (target, LandmarkSet ());
  ASSERT_TRUE (with_stage.has_value () && with_stage->symmetry.has_value ());
  EXPECT_FALSE (with_stage->symmetry->refit);
  EXPECT_EQ (with_stage->symmetry->outcome.rfind ("kept: ", 0), 0u) << with_stage->symmetry->outcome;
  EXPECT_NE (with_stage->symmetry->outcome.find ("nose_tip"), std::string::npos) << with_stage->symmetry->outcome;
  EXPECT_TRUE (with_stage->landmarks ().empty ());
  tracker.track (target, with_stage->landmarks (), with_stage->initialisation.similarity);
  EXPECT_EQ (tracker.lastOutcome ().tracking, FrameTracking::First);
  EXPECT_FALSE (tracker.firstFrameStart (target, LandmarkSet ()).has_value ());  // later frames follow the last one
}

TEST (FirstFrameStart, FitsFromTheSymmetricLandmarksOnlyWhereTheStageRedidTheFit)
{
  FirstFrameStart start;
  EXPECT_TRUE (start.landmarks ().empty ());  // no stage: from the pose
  start.symmetry = SymmetryStage ();
  for (const char* name : {"nose_tip", "eye_left_inner_corner", "eye_right_inner_corner", "nose_saddle_left"})
    start.symmetry->landmarks.add (name, Eigen::Vector3d::UnitX ());
  EXPECT_TRUE (start.landmarks ().empty ());  // the stage kept the pose: its landmarks are not used
  start.symmetry->refit = true;
  const LandmarkSet used = start.landmarks ();
  ASSERT_EQ (used.size (), 4u);
  EXPECT_NE (used.find ("nose_saddle_left"), nullptr);
}

TEST_F (SequenceTrackerTest, LaterFramesStartFromThePreviousFrameWithIdentityFixed)
{
  SequenceTracker tracker (*fitter_);
  SimilarityTransform similarity;
  similarity.scale = 1.02;
  similarity.translation = Eigen::Vector3d (1.0, -2.0, 3.0);
  tracker.restore (SequenceTracker::stateAfter ({{identity_, expression_}}, similarity, TrackingOptions ()));

  const FittingStart without = tracker.nextStart (false);
  EXPECT_FALSE (without.fit_identity);
  EXPECT_TRUE (without.fit_expression);
  EXPECT_FALSE (without.run_initialisation);
  ASSERT_TRUE (without.similarity.has_value ());
  EXPECT_EQ (without.similarity->scale, 1.02);
  EXPECT_EQ (without.similarity->translation, similarity.translation);
  EXPECT_EQ (without.identity_weights, identity_);
  EXPECT_EQ (without.expression_weights, expression_);
  EXPECT_EQ (without.previous_shape, model_->synthesise (identity_, expression_));
  EXPECT_TRUE (tracker.nextStart (true).run_initialisation);
}

TEST_F (SequenceTrackerTest, ThePosePriorIsTheConstantMotionPrediction)
{
  // S_k = M^k o S_0 for a fixed motion M (a turn of 2 degrees, a shift, 1 % growth): after S_0 and S_1 the
  // prediction is S_2 exactly; after one frame it is S_0 itself; without a weight there is no prior.
  SimilarityTransform motion;
  motion.scale = 1.01;
  motion.rotation = Eigen::AngleAxisd (2.0 * M_PI / 180.0, Eigen::Vector3d (0.1, 1.0, 0.2).normalized ()).toRotationMatrix ();
  motion.translation = Eigen::Vector3d (1.0, -0.5, 0.5);
  SimilarityTransform s0;
  s0.scale = 0.98;
  s0.rotation = Eigen::AngleAxisd (0.3, Eigen::Vector3d::UnitX ()).toRotationMatrix ();
  s0.translation = Eigen::Vector3d (1.0, 2.0, 3.0);
  const SimilarityTransform s1 = motion * s0, s2 = motion * s1;
  TrackingOptions options;
  options.identity_frames = TrackingOptions::kIdentityAlwaysFree;
  options.pose_prior_weight = 0.05;
  const TrackingState two =
    SequenceTracker::stateAfter ({{identity_, expression_}, {identity_, expression_}}, s1, options, s0);
  const SimilarityTransform predicted = two.predictedSimilarity ();
  EXPECT_NEAR (predicted.scale, s2.scale, 1e-12);
  EXPECT_LT ((predicted.rotation - s2.rotation).norm (), 1e-12);
  EXPECT_LT ((predicted.translation - s2.translation).norm (), 1e-9);

  SequenceTracker tracker (*fitter_, options);
  tracker.restore (two);
  const FittingStart start = tracker.nextStart (false);
  EXPECT_EQ (start.pose_prior_weight, 0.05);
  ASSERT_TRUE (start.pose_prior.has_value ());
  EXPECT_LT ((start.pose_prior->translation - s2.translation).norm (), 1e-9);
  EXPECT_EQ (start.similarity->translation, s1.translation);  // the fit starts from the last pose
  // One frame: the prediction is that frame's pose; the earlier similarity of a one-frame state is dropped.
  const TrackingState one = SequenceTracker::stateAfter ({{identity_, expression_}}, s0, options, s1);
  EXPECT_FALSE (one.earlier_similarity.has_value ());
  EXPECT_EQ (one.predictedSimilarity ().translation, s0.translation);
  options.pose_prior_weight = 0.0;
  SequenceTracker without (*fitter_, options);
  without.restore (two);
  EXPECT_FALSE (without.nextStart (false).pose_prior.has_value ());
  options.pose_prior_weight = -1.0;
  EXPECT_THROW (SequenceTracker (*fitter_, options), InvalidInputError);

  // The fitter honours the prior: the face seen 3 mm beside the prediction is fitted there without the prior and
  // pulled towards the prediction with it.
  FittingOptions fitting = fitter_->getOptions ();
  fitting.similarity_refinement_last_level = 10;
  fitting.temporal_weight = 0.0;
  MultilinearWaveletFitter posed (model_);
  posed.setOptions (fitting);
  SimilarityTransform seen = s2;
  seen.translation += Eigen::Vector3d (3.0, 0.0, 0.0);
  const FittingTarget target (seen.apply (model_->synthesise (identity_, expression_)));
  const auto trackedPose = [&] (double weight) {
    TrackingOptions tracking = options;
    tracking.pose_prior_weight = weight;
    SequenceTracker tracker (posed, tracking);
    tracker.restore (two);
    return tracker.track (target, LandmarkSet ()).similarity;
  };
  const SimilarityTransform free = trackedPose (0.0), held = trackedPose (1.0);
  EXPECT_LT ((free.translation - seen.translation).norm (), 1.0);
  EXPECT_LT ((held.translation - s2.translation).norm (), (free.translation - s2.translation).norm () - 0.5);
}

TEST_F (SequenceTrackerTest, IdentityIsFixedToTheMeanOfTheFirstKFrames)
{
  TrackingOptions options;
  options.identity_frames = 2;
  const Eigen::MatrixXd a = identity_, b = identity_ * 1.5, c = identity_ * 3.0;
  const SimilarityTransform none;
  const TrackingState one = SequenceTracker::stateAfter ({{a, expression_}}, none, options);
  EXPECT_EQ (one.identity_weights, a);
  const TrackingState three =
    SequenceTracker::stateAfter ({{a, expression_}, {b, expression_}, {c, 2.0 * expression_}}, none, options);
  EXPECT_EQ (three.frames_tracked, 3);
  ASSERT_EQ (three.identity_history.size (), 2u);
  EXPECT_TRUE (three.identity_weights.isApprox (1.25 * identity_, 1e-14));
  EXPECT_EQ (three.expression_weights, 2.0 * expression_);

  SequenceTracker tracker (*fitter_, options);
  tracker.restore (SequenceTracker::stateAfter ({{a, expression_}}, none, options));
  EXPECT_TRUE (tracker.nextStart (false).fit_identity);  // frame 1 < K still fits identity
  tracker.restore (three);
  EXPECT_FALSE (tracker.nextStart (false).fit_identity);

  TrackingOptions invalid;
  invalid.identity_frames = -1;
  EXPECT_THROW (SequenceTracker (*fitter_, invalid), InvalidInputError);
}

TEST_F (SequenceTrackerTest, IdentityAlwaysFreeFollowsTheLastFrameAndKeepsNoHistory)
{
  TrackingOptions options;
  options.identity_frames = TrackingOptions::kIdentityAlwaysFree;
  const Eigen::MatrixXd a = identity_, b = identity_ * 1.5, c = identity_ * 3.0;
  const SimilarityTransform none;
  const TrackingState three =
    SequenceTracker::stateAfter ({{a, expression_}, {b, expression_}, {c, 2.0 * expression_}}, none, options);
  EXPECT_EQ (three.frames_tracked, 3);
  EXPECT_TRUE (three.identity_history.empty ());
  EXPECT_EQ (three.identity_weights, c);  // the last frame's, not a mean
  SequenceTracker tracker (*fitter_, options);
  tracker.restore (three);
  const FittingStart start = tracker.nextStart (false);
  EXPECT_TRUE (start.fit_identity);
  EXPECT_EQ (start.identity_weights, c);
}

/** The surface passes of \a result per level (surface stage only). */
std::vector<int>
surfacePassesPerLevel (const FitResult& result, int levels)
{
  std::vector<int> passes (static_cast<std::size_t> (levels), 0);
  for (const FitPassReport& pass : result.report.passes)
    if (pass.stage == FittingStage::Surface)
      ++passes.at (static_cast<std::size_t> (pass.level));
  return passes;
}

TEST_F (SequenceTrackerTest, TrackedFramesRunTheirOwnSurfacePassesAndTheFirstFrameTheFittersOwn)
{
  TrackingOptions options;
  options.tracked_surface_passes = {2, 1};
  options.tracked_vertex_sampling_levels = {0, 1};
  SequenceTracker tracker (*fitter_, options);
  const int levels = model_->getHierarchy ().numLevels ();
  ASSERT_GE (levels, 3);
  const FittingTarget target (model_->synthesise (identity_, expression_));
  const FitResult first = tracker.track (target, LandmarkSet (), SimilarityTransform ());
  std::vector<int> expected (static_cast<std::size_t> (levels), 0);
  for (int level = 0; level < levels && level < static_cast<int> (fitter_->getOptions ().surface_passes.size ()); ++level)
    expected[static_cast<std::size_t> (level)] = fitter_->getOptions ().surface_passes[static_cast<std::size_t> (level)];
  EXPECT_EQ (surfacePassesPerLevel (first, levels), expected);
  EXPECT_EQ (tracker.nextStart (false).surface_passes, options.tracked_surface_passes);
  EXPECT_EQ (tracker.nextStart (false).vertex_sampling_levels_per_level, options.tracked_vertex_sampling_levels);

  const FitResult second = tracker.track (target, LandmarkSet ());
  expected.assign (static_cast<std::size_t> (levels), 0);
  expected[0] = 2;
  expected[1] = 1;  // levels the list does not reach get none, as FittingOptions::surface_passes
  EXPECT_EQ (surfacePassesPerLevel (second, levels), expected);

  // A degraded frame's refit starts every level's expression over, so it runs the fitter's own passes, from the
  // last good frame's pose and identity, without the temporal term.
  const FittingStart restart = tracker.restartStart (false);
  EXPECT_TRUE (restart.surface_passes.empty ());
  EXPECT_TRUE (restart.vertex_sampling_levels_per_level.empty ());
  EXPECT_TRUE (restart.expression_weights.isApprox (model_->getCoefficients ().expression_mean));
  EXPECT_EQ (restart.previous_shape.size (), 0);
  EXPECT_TRUE (restart.identity_weights.isApprox (second.identity_weights));
  ASSERT_TRUE (restart.similarity);
  EXPECT_TRUE (restart.similarity->rotation.isApprox (second.similarity.rotation));

  options.tracked_surface_passes = {1, -1};
  EXPECT_THROW (SequenceTracker (*fitter_, options), InvalidInputError);
  options.tracked_surface_passes = {1};
  options.tracked_vertex_sampling_levels = {-1, -2};  // -1: every vertex; below: no meaning
  EXPECT_THROW (SequenceTracker (*fitter_, options), InvalidInputError);
}

TEST_F (SequenceTrackerTest, ADegradedFramesRefitRunsEveryLevel)
{
  // Tracked frames fit level 0 only; every frame whose median exceeds the last good one's counts as degraded, so the
  // second frame (another expression) is refitted, and its refit must fit every level, as the first frame does.
  TrackingOptions options;
  options.tracked_surface_passes = {1};
  options.degraded_median_factor = 0.0;
  options.degraded_median_jump_mm = 0.0;
  SequenceTracker tracker (*fitter_, options);
  const int levels = model_->getHierarchy ().numLevels ();
  tracker.track (FittingTarget (model_->synthesise (identity_, expression_)), LandmarkSet (), SimilarityTransform ());
  Eigen::MatrixXd other_identity, other_expression;
  fitting_test::randomWeights (*model_, 1.0, 8, other_identity, other_expression);
  const FitResult second = tracker.track (FittingTarget (model_->synthesise (identity_, other_expression)), LandmarkSet ());
  EXPECT_FALSE (tracker.lastOutcome ().reason.empty ());
  EXPECT_GT (tracker.lastOutcome ().refit_seconds, 0.0);
  std::vector<int> expected (static_cast<std::size_t> (levels), 0);
  for (int level = 0; level < levels && level < static_cast<int> (fitter_->getOptions ().surface_passes.size ()); ++level)
    expected[static_cast<std::size_t> (level)] = fitter_->getOptions ().surface_passes[static_cast<std::size_t> (level)];
  EXPECT_EQ (surfacePassesPerLevel (second, levels), expected) << "the refit (the better fit) is the result";
}

TEST (TrackingOptionsConfig, ReadsTheTrackSectionAndNamesTheConfigForABadValue)
{
  const TrackingOptions read =
    loadTrackingOptions (LaunchConfig::parse ("track:\n  identity_frames: 3\n  surface_passes: [3, 2, 1]\n"
                                              "  vertex_sampling_levels_per_level: [2, 1]\n"
                                              "  pose_prior_weight: 0.02\n", "t.yaml"));
  EXPECT_EQ (read.identity_frames, 3);
  EXPECT_EQ (read.pose_prior_weight, 0.02);
  EXPECT_EQ (read.tracked_surface_passes, (std::vector<int> {3, 2, 1}));
  EXPECT_EQ (read.tracked_vertex_sampling_levels, (std::vector<int> {2, 1}));
  TrackingOptions defaults;
  defaults.identity_frames = TrackingOptions::kIdentityAlwaysFree;
  EXPECT_EQ (loadTrackingOptions (LaunchConfig::parse ("fit:\n  temporal_weight: 1\n", "t.yaml"), defaults).identity_frames,
             TrackingOptions::kIdentityAlwaysFree);
  try {
    loadTrackingOptions (LaunchConfig::parse ("track:\n  surface_passes: [3, two]\n", "bad.yaml"));
    FAIL () << "a word among the passes was accepted";
  }
  catch (const FileError& error) {
    EXPECT_NE (std::string (error.what ()).find ("bad.yaml"), std::string::npos) << error.what ();
    EXPECT_NE (std::string (error.what ()).find ("'two'"), std::string::npos) << error.what ();
  }
  // Beyond int's range: refused, not wrapped round to 1.
  EXPECT_THROW (loadTrackingOptions (LaunchConfig::parse ("track:\n  identity_frames: 4294967297\n", "w.yaml")), FileError);

  // The shipped tracked frames: level 5 kept from the previous frame, levels 3 and 4 sampled a level sparser.
  const TrackingOptions shipped = loadTrackingOptions (LaunchConfig::load (MLW_SOURCE_DIR "/launch_configs/track_bu4dfe.yaml"));
  EXPECT_EQ (shipped.tracked_surface_passes, (std::vector<int> {6, 5, 4, 1, 1, 0}));
  EXPECT_EQ (shipped.tracked_vertex_sampling_levels, (std::vector<int> {2, 2, 2, 1, 0}));
}

TEST_F (SequenceTrackerTest, FrameQualityIsTheTrueMedianOverCorrespondedVertices)
{
  const FaceTemplate& face = model_->getFaceTemplate ();
  FitResult result;
  const Eigen::Index n = static_cast<Eigen::Index> (face.mask ().size ());
  result.vertex_distances = Eigen::VectorXd::Constant (n, 100.0);
  result.vertex_has_correspondence.assign (static_cast<std::size_t> (n), 0);
  const double used[] = {0.4, 0.1, 0.3, 0.2};  // an even count: (0.2 + 0.3) / 2, where the upper median said 0.3
  for (Eigen::Index g = 0; g < 4; ++g) {
    result.vertex_distances[g] = used[g];
    result.vertex_has_correspondence[static_cast<std::size_t> (g)] = 1;
  }
  const TrackedFrameQuality quality = TrackedFrameQuality::of (result, face);
  EXPECT_EQ (quality.median_mm, 0.5 * (0.2 + 0.3));
  EXPECT_DOUBLE_EQ (quality.coverage, 4.0 / static_cast<double> (face.numUnmasked ()));
}

TEST (SequenceTrackerDegradation, AMedianJumpOrACoverageDropDegradesAFrame)
{
  TrackingOptions options;  // factor 2 and 0.3 mm, coverage drop 0.1
  TrackedFrameQuality reference;
  reference.median_mm = 0.4;
  reference.coverage = 0.95;
  TrackedFrameQuality quality = reference;
  EXPECT_EQ (SequenceTracker::degradation (quality, reference, options), "");
  quality.median_mm = 0.79;  // under twice the reference
  EXPECT_EQ (SequenceTracker::degradation (quality, reference, options), "");
  quality.median_mm = 0.81;
  EXPECT_EQ (SequenceTracker::degradation (quality, reference, options), "median distance 0.81 mm after 0.4 mm");
  reference.median_mm = 0.1;  // twice a tiny reference is not yet a jump: 0.3 mm more is needed too
  quality.median_mm = 0.35;
  EXPECT_EQ (SequenceTracker::degradation (quality, reference, options), "");
  quality.coverage = 0.84;
  EXPECT_EQ (SequenceTracker::degradation (quality, reference, options), "coverage 0.84 after 0.95");
  quality.median_mm = std::nan ("");
  EXPECT_EQ (SequenceTracker::degradation (quality, reference, options), "no vertex has a scan correspondence");
  EXPECT_EQ (toString (FrameTracking::Reinitialised), "reinitialised");

  options.degraded_coverage_drop = -0.1;
  EXPECT_THROW (options.validate (), InvalidInputError);
}

} // namespace
