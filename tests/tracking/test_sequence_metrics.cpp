// The sequence measures of tracking/sequence_metrics.h (what frames.csv and summary.yaml report) on data with known
// answers, and the landmark retry policy of SequenceTracker on the small fitting-test model.
#include "fitting/small_model.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/tracking/sequence_metrics.h>
#include <pcl/mlwave/tracking/sequence_tracker.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

using namespace pcl::mlwave;

namespace {

FitResult
resultWithDistances (const std::vector<double>& distances, const std::vector<std::uint8_t>& corresponded)
{
  FitResult result;
  result.vertex_distances = Eigen::Map<const Eigen::VectorXd> (distances.data (), static_cast<Eigen::Index> (distances.size ()));
  result.vertex_has_correspondence = corresponded;
  return result;
}

TrackedFrame
row (int frame, const std::string& status, const std::string& tracking, double seconds, double median_mm)
{
  TrackedFrame r;
  r.frame = frame;
  r.status = status;
  r.tracking = tracking;
  r.seconds = seconds;
  r.median_mm = median_mm;
  return r;
}

} // namespace

TEST (SequenceMetrics, FrameDistancesCountOnlyCorrespondedVertices)
{
  const TrackedFrameDistances d = trackedFrameDistances (resultWithDistances ({0.5, 2.0, 100.0, 0.25, 1.5}, {1, 1, 0, 1, 1}));
  EXPECT_EQ (d.count, 4);
  EXPECT_DOUBLE_EQ (d.rms_mm, std::sqrt ((0.25 + 4.0 + 0.0625 + 2.25) / 4.0));
  EXPECT_EQ (d.median_mm, 1.0);  // (0.5 + 1.5) / 2: the true median
  EXPECT_DOUBLE_EQ (d.mean_mm, 4.25 / 4.0);
  EXPECT_EQ (d.below_1mm, 0.5);

  const TrackedFrameDistances none = trackedFrameDistances (resultWithDistances ({3.0}, {0}));
  EXPECT_EQ (none.count, 0);
  EXPECT_TRUE (std::isnan (none.rms_mm));
  EXPECT_EQ (none.median_mm, 0.0);
  EXPECT_EQ (none.below_1mm, 0.0);
}

TEST (SequenceMetrics, GroundTruthMeasureOfOneFrame)
{
  Eigen::VectorXd distances (4);
  distances << 0.5, 1.5, 3.0, 0.1;
  const FrameMeasure m = groundTruthMeasure (7, distances);
  EXPECT_EQ (m.frame, 7);
  EXPECT_DOUBLE_EQ (m.gt_rms, std::sqrt ((0.25 + 2.25 + 9.0 + 0.01) / 4.0));
  EXPECT_EQ (m.gt_median, 1.0);
  EXPECT_EQ (m.gt_below_1mm, 0.5);
  EXPECT_EQ (m.count, 4);
  EXPECT_EQ (m.gt_below_1mm_all, 0.5);

  // Over the vertices with a correspondence, as mlw_eval fit; the far vertex (3 mm) only in the _all figures.
  const FrameMeasure paired = groundTruthMeasure (7, distances, {1, 1, 0, 1});
  EXPECT_EQ (paired.count, 3);
  EXPECT_DOUBLE_EQ (paired.gt_rms, std::sqrt ((0.25 + 2.25 + 0.01) / 3.0));
  EXPECT_EQ (paired.gt_median, 0.5);
  EXPECT_DOUBLE_EQ (paired.gt_below_1mm, 2.0 / 3.0);
  EXPECT_EQ (paired.count_all, 4);
  EXPECT_EQ (paired.gt_median_all, 1.0);
  EXPECT_EQ (paired.gt_below_1mm_all, 0.5);
  EXPECT_THROW (groundTruthMeasure (7, distances, {1, 0}), InvalidInputError);
}

TEST (SequenceMetrics, FrameRowsGiveCountsTimingsAndMeans)
{
  SequenceMetrics metrics;
  summariseFrameRows ({row (0, "ok", "first", 2.0, 0.4), row (1, "skipped: no points", "", 0.1, std::nan ("")),
                       row (2, "ok", "reinitialised", 4.0, 0.6), row (3, "ok", "degraded", 3.0, 0.8)},
                      metrics);
  EXPECT_EQ (metrics.fitted, 3);
  ASSERT_EQ (metrics.skipped.size (), 1u);
  EXPECT_EQ (metrics.skipped[0].first, 1);
  EXPECT_EQ (metrics.skipped[0].second, "skipped: no points");
  EXPECT_DOUBLE_EQ (metrics.fit_seconds_mean, 3.0);
  EXPECT_DOUBLE_EQ (metrics.median_mm_mean, 0.6);
  EXPECT_EQ (metrics.reinitialised, 1);
  EXPECT_EQ (metrics.degraded, 1);
  ASSERT_EQ (metrics.timings.size (), 4u);
  EXPECT_EQ (metrics.timings[1].tracking, "");
  EXPECT_EQ (metrics.timings[2].tracking, "reinitialised");
  EXPECT_EQ (metrics.timings[1].seconds, 0.1);

  SequenceMetrics empty;
  summariseFrameRows ({}, empty);
  EXPECT_EQ (empty.fitted, 0);
  EXPECT_TRUE (std::isnan (empty.median_mm_mean));
}

TEST (SequenceMetrics, GroundTruthSummarySkipsFramesWithoutATruth)
{
  SequenceMetrics metrics;
  FrameMeasure a, b, missing;
  a.gt_rms = 1.0, a.gt_median = 0.5, a.gt_below_1mm = 0.9;
  b.gt_rms = 3.0, b.gt_median = 1.5, b.gt_below_1mm = 0.7;
  metrics.measures = {a, missing, b};
  summariseGroundTruth (metrics);
  EXPECT_DOUBLE_EQ (metrics.gt_rms_mean, 2.0);
  EXPECT_DOUBLE_EQ (metrics.gt_median_mean, 1.0);
  EXPECT_DOUBLE_EQ (metrics.gt_below_1mm_mean, 0.8);
  EXPECT_DOUBLE_EQ (metrics.gt_below_1mm_min, 0.7);

  SequenceMetrics none;
  none.measures = {missing};
  summariseGroundTruth (none);
  EXPECT_TRUE (std::isnan (none.gt_rms_mean));
  EXPECT_TRUE (std::isnan (none.gt_below_1mm_min));
}

TEST (SequenceMetrics, JitterIsTheSecondDifferencePerFrameIntervalSquared)
{
  // x (t) = t^2 v: the second difference is 2 |v| whatever the spacing; uniform motion has none.
  const Eigen::Vector3d v (3.0, 0.0, 4.0);
  const auto at = [&] (double t, double velocity_only) {
    Eigen::Matrix3Xd shape (3, 2);
    shape.col (0) = velocity_only ? Eigen::Vector3d (t * v) : Eigen::Vector3d (t * t * v);
    shape.col (1) = shape.col (0) + Eigen::Vector3d (1.0, 1.0, 1.0);
    return shape;
  };
  EXPECT_DOUBLE_EQ (sequenceJitter ({0, 1, 2}, {at (0, 0), at (1, 0), at (2, 0)}), 10.0);
  EXPECT_NEAR (sequenceJitter ({0, 1, 3, 4}, {at (0, 0), at (1, 0), at (3, 0), at (4, 0)}), 10.0, 1e-12);
  EXPECT_NEAR (sequenceJitter ({0, 1, 3}, {at (0, 1), at (1, 1), at (3, 1)}), 0.0, 1e-12);
  EXPECT_TRUE (std::isnan (sequenceJitter ({0, 1}, {at (0, 0), at (1, 0)})));
  // Triples with a missing or differently sized shape (ground truth without one vertex order) are left out.
  EXPECT_TRUE (std::isnan (sequenceJitter ({0, 1, 2}, {at (0, 0), Eigen::Matrix3Xd (), at (2, 0)})));
  EXPECT_DOUBLE_EQ (sequenceJitter ({0, 1, 2, 3}, {Eigen::Matrix3Xd (3, 5), at (1, 0), at (2, 0), at (3, 0)}), 10.0);
}

TEST (SequenceMetrics, JitterAgainstTheTruthIsMeasuredAtTheSameSurfacePoints)
{
  // The truth: a 40 mm square (10 x 10 quads) turning about the y axis with an accelerating angle. The fit: points on
  // that square plus points 60-70 mm out (ears beyond the truth's region), all moving exactly as the truth does.
  Mesh truth;
  const int n = 10;
  truth.vertices.resize (3, (n + 1) * (n + 1));
  for (int r = 0; r <= n; ++r)
    for (int c = 0; c <= n; ++c)
      truth.vertices.col (r * (n + 1) + c) << 40.0 * (c / double (n) - 0.5), 40.0 * (r / double (n) - 0.5), 0.0;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const int a = r * (n + 1) + c;
      truth.faces.add ({a, a + 1, a + n + 2, a + n + 1});
    }
  Eigen::Matrix3Xd fitted (3, 35);
  fitted.leftCols (30) = 19.0 * Eigen::Matrix3Xd::Random (3, 30);
  fitted.leftCols (30).row (2).setZero ();
  fitted.rightCols (5) = Eigen::Matrix3Xd::Random (3, 5);
  fitted.rightCols (5).row (0).array () += 65.0;
  const auto turned = [] (const Eigen::Matrix3Xd& points, int frame) {
    return Eigen::Matrix3Xd (Eigen::AngleAxisd (0.02 * frame * frame, Eigen::Vector3d::UnitY ()).toRotationMatrix () * points);
  };
  const TruthAnchors anchors = anchorOnTruth (fitted, TriangleMeshSearch (truth), truth.vertices.cols ());
  ASSERT_EQ (anchors.vertices.size (), 30u);
  EXPECT_EQ (anchors.vertices.back (), 29);
  EXPECT_EQ (anchors.truth_vertices, truth.vertices.cols ());
  EXPECT_LT ((pointsOnTruth (anchors, truth.vertices) - anchoredVertices (anchors, fitted)).cwiseAbs ().maxCoeff (), 1e-9);
  EXPECT_EQ (pointsOnTruth (anchors, Eigen::Matrix3Xd::Zero (3, 7)).cols (), 0);

  const std::vector<int> frames {0, 1, 2, 3};
  std::vector<Eigen::Matrix3Xd> fits, truths, fits_at_anchors, truths_at_anchors;
  for (int f : frames) {
    fits.push_back (turned (fitted, f));
    truths.push_back (turned (truth.vertices, f));
    fits_at_anchors.push_back (anchoredVertices (anchors, fits.back ()));
    truths_at_anchors.push_back (pointsOnTruth (anchors, truths.back ()));
  }
  // A fit that moves exactly as the truth has the truth's jitter at the same points...
  const double truth_jitter = sequenceJitter (frames, truths_at_anchors);
  EXPECT_GT (truth_jitter, 0.1);
  EXPECT_NEAR (sequenceJitter (frames, fits_at_anchors) / truth_jitter, 1.0, 1e-9);
  // ...while over the two vertex sets the points far from the axis make it look 1.6x as jittery (measured 1.62).
  EXPECT_GT (sequenceJitter (frames, fits) / sequenceJitter (frames, truths), 1.4);
}

TEST (SequenceMetrics, IdentityDriftIsTheSpreadAroundTheMeanIdentityShape)
{
  Eigen::Matrix3Xd base = Eigen::Matrix3Xd::Random (3, 6);
  const Eigen::Vector3d offset (0.0, 0.3, 0.4);  // 0.5 mm
  const IdentityDrift drift =
    identityDrift ({base.colwise () + offset, base.colwise () - offset, base.colwise () + offset, base.colwise () - offset});
  EXPECT_NEAR (drift.rms_mm, 0.5, 1e-12);
  EXPECT_NEAR (drift.max_mm, 0.5, 1e-12);
  EXPECT_NEAR (identityDrift ({base, base}).rms_mm, 0.0, 1e-15);
  EXPECT_TRUE (std::isnan (identityDrift ({}).rms_mm));
}

TEST (SequenceTrackerRetry, ALaterFrameWithBadLandmarksIsTrackedWithoutThem)
{
  const auto model = fitting_test::landmarkedModel ();
  Eigen::MatrixXd identity, expression;
  fitting_test::randomWeights (*model, 0.3, 21, identity, expression);
  const Eigen::Matrix3Xd shape = model->synthesise (identity, expression);
  const SimilarityTransform similarity = fitting_test::knownSimilarity ();
  const FittingTarget target = fitting_test::cleanScan (model->getFaceTemplate (), shape, similarity);
  const LandmarkSet good = fitting_test::landmarksOn (model->getFaceTemplate (), shape, similarity);
  LandmarkSet bad;
  for (const Landmark& landmark : good)
    bad.add (landmark.name, landmark.name == "nose_tip" ? Eigen::Vector3d (landmark.position + Eigen::Vector3d (0, 0, 100))
                                                        : landmark.position);
  MultilinearWaveletFitter fitter (model);
  FittingOptions options;
  options.vertex_sampling_levels = -1;
  options.max_correspondence_distance = 15.0;
  options.threads = 1;
  options.min_landmarks = 3;
  fitter.setOptions (options);
  SequenceTracker tracker (fitter);

  // The first frame has nothing to fall back on: its landmarks' error is the frame's.
  LandmarkSet first = bad;
  std::string dropped;
  EXPECT_THROW (tracker.trackWithLandmarkFallback (target, first, dropped), InvalidInputError);
  EXPECT_TRUE (tracker.state ().empty ());

  LandmarkSet landmarks = good;
  tracker.trackWithLandmarkFallback (target, landmarks, dropped);
  EXPECT_EQ (dropped, "");
  EXPECT_EQ (landmarks.size (), good.size ());
  EXPECT_EQ (tracker.lastOutcome ().tracking, FrameTracking::First);

  landmarks = bad;
  const FitResult later = tracker.trackWithLandmarkFallback (target, landmarks, dropped);
  EXPECT_NE (dropped.find ("nose_tip"), std::string::npos) << dropped;
  EXPECT_TRUE (landmarks.empty ());
  EXPECT_EQ (tracker.lastOutcome ().tracking, FrameTracking::Tracked);
  EXPECT_EQ (tracker.state ().frames_tracked, 2);
  EXPECT_EQ (later.report.landmarks_used, 0);
}
