#pragma once
// What a tracked sequence is measured by: each frame's distances to its scan (frames.csv's rms_mm, median_mm,
// below_1mm) and to its ground truth, and the sequence's counts, means, jitter and identity drift, from the rows of
// frames.csv and the fitted shapes. mlw_track and mlw_batch write these; the tests bound them.

#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/io/sequence_io.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief One fit's distances to its scan over the vertices with a correspondence (nearest points). */
struct TrackedFrameDistances
{
  int count = 0;                                             ///< vertices with a correspondence
  double rms_mm = std::numeric_limits<double>::quiet_NaN ();  ///< NaN without any
  double median_mm = 0.0;                                    ///< 0 without any, as frames.csv has always had
  double mean_mm = 0.0;
  double below_1mm = 0.0;                                    ///< fraction in [0, 1]
};

/** \brief The distances frames.csv records for \a result (its final correspondences). */
TrackedFrameDistances
trackedFrameDistances (const FitResult& result);

/** \brief One fitted frame against its ground-truth mesh (NaN where the frame has none). The headline figures are over
  * the vertices with a correspondence in the surface term, the definition of mlw_eval fit's "% < 1 mm (ground
  * truth)" and of the paper's tables; the _all figures over every unmasked vertex, those far from any scan point
  * (ears, neck, the side turned away) included. */
struct FrameMeasure
{
  int frame = 0;
  int count = 0;                                                   ///< vertices with a correspondence
  double gt_rms = std::numeric_limits<double>::quiet_NaN ();
  double gt_median = std::numeric_limits<double>::quiet_NaN ();
  double gt_below_1mm = std::numeric_limits<double>::quiet_NaN ();  ///< fraction of them within 1 mm
  int count_all = 0;                                               ///< unmasked vertices
  double gt_median_all = std::numeric_limits<double>::quiet_NaN ();
  double gt_below_1mm_all = std::numeric_limits<double>::quiet_NaN ();
};

/** \brief The measure of \a frame from \a distances (the fitted unmasked vertices' distances to the true surface) and
  * \a with_correspondence (one flag per entry of \a distances; empty: every vertex has one). Throws
  * InvalidInputError when the sizes differ. */
FrameMeasure
groundTruthMeasure (int frame, const Eigen::VectorXd& distances, const std::vector<std::uint8_t>& with_correspondence = {});

/** \brief One recorded frame of the summary's per-frame list. */
struct FrameTiming
{
  int frame = 0;
  std::string tracking;                                       ///< frames.csv's tracking column ("" for a skipped frame)
  double seconds = std::numeric_limits<double>::quiet_NaN ();  ///< the fit's own time (with a refit)
};

/** \brief The measures of one tracked sequence. */
struct SequenceMetrics
{
  int fitted = 0;
  std::vector<std::pair<int, std::string>> skipped;  ///< frame, status
  double fit_seconds_mean = 0.0;                    ///< the fits' own time, over fitted frames
  std::vector<FrameTiming> timings;                 ///< every recorded frame, in order
  int reinitialised = 0;                            ///< frames refitted from the last good one
  int degraded = 0;                                 ///< frames still degraded after the refit (kept, flagged)
  double median_mm_mean = std::numeric_limits<double>::quiet_NaN ();  ///< mean over fitted frames of median_mm

  std::vector<FrameMeasure> measures;  ///< per fitted frame, where a ground truth folder is given
  double gt_rms_mean = std::numeric_limits<double>::quiet_NaN ();
  double gt_median_mean = std::numeric_limits<double>::quiet_NaN ();
  double gt_below_1mm_min = std::numeric_limits<double>::quiet_NaN ();  ///< the worst frame's fraction within 1 mm
  double gt_below_1mm_mean = std::numeric_limits<double>::quiet_NaN ();
  double gt_below_1mm_all_min = std::numeric_limits<double>::quiet_NaN ();  ///< the same over every unmasked vertex
  double gt_below_1mm_all_mean = std::numeric_limits<double>::quiet_NaN ();

  /** sequenceJitter of the fitted shapes (every unmasked vertex). */
  double jitter_mm = std::numeric_limits<double>::quiet_NaN ();
  /** With a ground truth, the two jitters compared on the same surface points (TruthAnchors): the fit's, at the
    * vertices anchored on the truth, and the truth's own at their anchors, on the frames that have both. */
  double anchored_jitter_mm = std::numeric_limits<double>::quiet_NaN ();
  double ground_truth_jitter_mm = std::numeric_limits<double>::quiet_NaN ();
  int jitter_vertices = 0;  ///< the anchored vertices
  /** identityDrift of the fitted frames' identity shapes. */
  double identity_drift_rms_mm = std::numeric_limits<double>::quiet_NaN ();
  double identity_drift_max_mm = std::numeric_limits<double>::quiet_NaN ();
};

/** \brief Sets the counts, timings and means of \a metrics from frames.csv's \a rows. */
void
summariseFrameRows (const std::vector<TrackedFrame>& rows, SequenceMetrics& metrics);

/** \brief Sets the ground-truth means and the worst frame of \a metrics from its measures. */
void
summariseGroundTruth (SequenceMetrics& metrics);

/** \brief Mean |x_{t+1} - 2 x_t + x_{t-1}| over vertices and triples of successive entries of \a shapes (3 x vertices,
  * frame numbers \a frames, increasing), per frame interval squared: frames a, b, c at spacings h1 = b - a, h2 = c - b
  * give 2 ((x_c - x_b) / h2 - (x_b - x_a) / h1) / (h1 + h2), which is x_c - 2 x_b + x_a for neighbours, so that one
  * skipped frame leaves a measure instead of none. Triples whose shapes are empty or differ in size are left out
  * (ground truth without one vertex order); NaN when none is left. */
double
sequenceJitter (const std::vector<int>& frames, const std::vector<Eigen::Matrix3Xd>& shapes);

/** \brief Fitted vertices tied to surface points of a ground truth whose frames share one vertex order, so that the
  * fit's motion and the truth's are measured at the same points: the truth's mesh covers another region than the
  * template (a face without ears and neck, other vertex counts), and under head rotation the acceleration of a point
  * grows with its distance from the axis, so two different vertex sets do not compare.
  *
  * Each kept vertex is anchored at its closest point on the anchor frame's truth (the corners of that triangle and
  * the barycentric coordinates); a later truth frame places the anchor with the same coordinates. */
struct TruthAnchors
{
  std::vector<Eigen::Index> vertices;  ///< columns of the fitted shapes that are anchored
  Eigen::Matrix3Xi corners;            ///< per anchored vertex: the truth's vertex indices of its triangle
  Eigen::Matrix3Xd barycentric;        ///< per anchored vertex: the coordinates of its point on that triangle
  Eigen::Index truth_vertices = 0;     ///< the anchor frame's vertex count; frames with another have no anchors
};

/** Fitted vertices farther than this from the anchor frame's truth lie beyond it and are not anchored (mm). */
constexpr double kTruthAnchorRadiusMm = 2.0;

/** \brief Anchors the columns of \a fitted (one frame's fitted vertices) within \a radius mm of the ground truth of
  * the same frame, given by its search \a truth and its vertex count \a truth_vertices (the search the frame's
  * distances are measured with serves here too). */
TruthAnchors
anchorOnTruth (const Eigen::Matrix3Xd& fitted, const TriangleMeshSearch& truth, Eigen::Index truth_vertices,
               double radius = kTruthAnchorRadiusMm);

/** \brief The anchors' points on the truth frame \a truth_vertices (3 x the anchor frame's vertex count); empty when
  * the count differs. */
Eigen::Matrix3Xd
pointsOnTruth (const TruthAnchors& anchors, const Eigen::Matrix3Xd& truth_vertices);

/** \brief The anchored columns of \a fitted (3 x as many columns as the anchor frame's fit). */
Eigen::Matrix3Xd
anchoredVertices (const TruthAnchors& anchors, const Eigen::Matrix3Xd& fitted);

/** \brief How far the identity moves over a sequence: per frame the RMS vertex distance of its identity shape to the
  * mean of all, then their RMS and maximum. */
struct IdentityDrift
{
  double rms_mm = std::numeric_limits<double>::quiet_NaN ();
  double max_mm = std::numeric_limits<double>::quiet_NaN ();
};

/** \brief The drift of \a identity_shapes (3 x vertices each; NaN for none). */
IdentityDrift
identityDrift (const std::vector<Eigen::Matrix3Xd>& identity_shapes);

} // namespace mlwave
} // namespace pcl
