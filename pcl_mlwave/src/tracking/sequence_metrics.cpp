#include <pcl/mlwave/tracking/sequence_metrics.h>
#include <pcl/mlwave/tracking/sequence_tracker.h>
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/common/statistics.h>
#include <pcl/mlwave/fitting/fit_evaluation.h>

#include <algorithm>
#include <cmath>

namespace pcl {
namespace mlwave {

TrackedFrameDistances
trackedFrameDistances (const FitResult& result)
{
  std::vector<double> used = selectErrors (result.vertex_distances, result.vertex_has_correspondence);
  TrackedFrameDistances distances;
  distances.count = static_cast<int> (used.size ());
  if (used.empty ())
    return distances;
  const ErrorSummary summary = summariseErrors (std::move (used));
  distances.rms_mm = summary.rms;
  distances.median_mm = summary.median;
  distances.mean_mm = summary.mean;
  distances.below_1mm = summary.below_1mm;
  return distances;
}

FrameMeasure
groundTruthMeasure (int frame, const Eigen::VectorXd& distances, const std::vector<std::uint8_t>& with_correspondence)
{
  if (!with_correspondence.empty () && with_correspondence.size () != static_cast<std::size_t> (distances.size ()))
    throw InvalidInputError ("ground-truth measure: " + std::to_string (with_correspondence.size ()) +
                             " correspondence flags for " + std::to_string (distances.size ()) + " distances");
  FrameMeasure measure;
  measure.frame = frame;
  std::vector<double> all (distances.data (), distances.data () + distances.size ());
  const ErrorSummary summary = summariseErrors (with_correspondence.empty () ? all : selectErrors (distances, with_correspondence));
  const ErrorSummary summary_all = summariseErrors (std::move (all));
  measure.count = summary.count;
  measure.gt_rms = summary.rms;
  measure.gt_median = summary.median;
  measure.gt_below_1mm = summary.below_1mm;
  measure.count_all = summary_all.count;
  measure.gt_median_all = summary_all.median;
  measure.gt_below_1mm_all = summary_all.below_1mm;
  return measure;
}

void
summariseFrameRows (const std::vector<TrackedFrame>& rows, SequenceMetrics& metrics)
{
  for (const TrackedFrame& row : rows) {
    metrics.timings.push_back ({row.frame, row.ok () ? row.tracking : std::string (), row.seconds});
    metrics.reinitialised += row.tracking == toString (FrameTracking::Reinitialised) ? 1 : 0;
    metrics.degraded += row.tracking == toString (FrameTracking::Degraded) ? 1 : 0;
  }
  double fit_seconds = 0.0, median_sum = 0.0;
  for (const TrackedFrame& row : rows)
    if (row.ok ()) {
      ++metrics.fitted;
      fit_seconds += row.seconds;
      median_sum += row.median_mm;
    }
    else
      metrics.skipped.emplace_back (row.frame, row.status);
  if (metrics.fitted > 0) {
    metrics.fit_seconds_mean = fit_seconds / metrics.fitted;
    metrics.median_mm_mean = median_sum / metrics.fitted;
  }
}

void
summariseGroundTruth (SequenceMetrics& metrics)
{
  double rms = 0.0, med = 0.0;
  int count = 0;
  for (const FrameMeasure& measure : metrics.measures)
    if (std::isfinite (measure.gt_rms)) {
      rms += measure.gt_rms;
      med += measure.gt_median;
      ++count;
    }
  if (count > 0) {
    metrics.gt_rms_mean = rms / count;
    metrics.gt_median_mean = med / count;
  }
  const auto mean_and_worst = [&] (double FrameMeasure::*fraction, double& mean, double& worst) {
    double sum = 0.0, lowest = 2.0;
    int measured = 0;
    for (const FrameMeasure& measure : metrics.measures)
      if (std::isfinite (measure.*fraction)) {
        sum += measure.*fraction;
        lowest = std::min (lowest, measure.*fraction);
        ++measured;
      }
    if (measured > 0) {
      mean = sum / measured;
      worst = lowest;
    }
  };
  mean_and_worst (&FrameMeasure::gt_below_1mm, metrics.gt_below_1mm_mean, metrics.gt_below_1mm_min);
  mean_and_worst (&FrameMeasure::gt_below_1mm_all, metrics.gt_below_1mm_all_mean, metrics.gt_below_1mm_all_min);
}

double
sequenceJitter (const std::vector<int>& frames, const std::vector<Eigen::Matrix3Xd>& shapes)
{
  double acceleration = 0.0;
  int triples = 0;
  for (std::size_t k = 1; k + 1 < shapes.size () && k + 1 < frames.size (); ++k) {
    const Eigen::Index n = shapes[k].cols ();
    if (n == 0 || shapes[k - 1].cols () != n || shapes[k + 1].cols () != n)
      continue;
    const double h1 = frames[k] - frames[k - 1], h2 = frames[k + 1] - frames[k];
    acceleration += (2.0 * ((shapes[k + 1] - shapes[k]) / h2 - (shapes[k] - shapes[k - 1]) / h1) / (h1 + h2))
                      .colwise ()
                      .norm ()
                      .mean ();
    ++triples;
  }
  return triples > 0 ? acceleration / triples : std::numeric_limits<double>::quiet_NaN ();
}

TruthAnchors
anchorOnTruth (const Eigen::Matrix3Xd& fitted, const TriangleMeshSearch& truth, Eigen::Index truth_vertices,
               double radius)
{
  TruthAnchors anchors;
  anchors.truth_vertices = truth_vertices;
  std::vector<SurfacePoint> kept;
  for (Eigen::Index v = 0; v < fitted.cols (); ++v) {
    const SurfacePoint closest = truth.closestPoint (fitted.col (v));
    if (closest.triangle >= 0 && closest.distance <= radius) {
      anchors.vertices.push_back (v);
      kept.push_back (closest);
    }
  }
  anchors.corners.resize (3, static_cast<Eigen::Index> (kept.size ()));
  anchors.barycentric.resize (3, static_cast<Eigen::Index> (kept.size ()));
  for (std::size_t k = 0; k < kept.size (); ++k) {
    anchors.corners.col (static_cast<Eigen::Index> (k)) = kept[k].corners;
    anchors.barycentric.col (static_cast<Eigen::Index> (k)) = kept[k].barycentric;
  }
  return anchors;
}

Eigen::Matrix3Xd
pointsOnTruth (const TruthAnchors& anchors, const Eigen::Matrix3Xd& truth_vertices)
{
  if (truth_vertices.cols () != anchors.truth_vertices)
    return Eigen::Matrix3Xd ();
  Eigen::Matrix3Xd points (3, anchors.corners.cols ());
  for (Eigen::Index k = 0; k < anchors.corners.cols (); ++k)
    points.col (k) = anchors.barycentric (0, k) * truth_vertices.col (anchors.corners (0, k)) +
                     anchors.barycentric (1, k) * truth_vertices.col (anchors.corners (1, k)) +
                     anchors.barycentric (2, k) * truth_vertices.col (anchors.corners (2, k));
  return points;
}

Eigen::Matrix3Xd
anchoredVertices (const TruthAnchors& anchors, const Eigen::Matrix3Xd& fitted)
{
  Eigen::Matrix3Xd chosen (3, static_cast<Eigen::Index> (anchors.vertices.size ()));
  for (std::size_t k = 0; k < anchors.vertices.size (); ++k)
    chosen.col (static_cast<Eigen::Index> (k)) = fitted.col (anchors.vertices[k]);
  return chosen;
}

IdentityDrift
identityDrift (const std::vector<Eigen::Matrix3Xd>& identity_shapes)
{
  IdentityDrift drift;
  if (identity_shapes.empty ())
    return drift;
  Eigen::Matrix3Xd mean = Eigen::Matrix3Xd::Zero (3, identity_shapes.front ().cols ());
  for (const Eigen::Matrix3Xd& shape : identity_shapes)
    mean += shape;
  mean /= static_cast<double> (identity_shapes.size ());
  double squared = 0.0, largest = 0.0;
  for (const Eigen::Matrix3Xd& shape : identity_shapes) {
    const double rms = std::sqrt ((shape - mean).colwise ().squaredNorm ().mean ());
    squared += rms * rms;
    largest = std::max (largest, rms);
  }
  drift.rms_mm = std::sqrt (squared / static_cast<double> (identity_shapes.size ()));
  drift.max_mm = largest;
  return drift;
}

} // namespace mlwave
} // namespace pcl
