#pragma once

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/fitting/symmetry_plane.h>
#include <pcl/mlwave/common/similarity_transform.h>
#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>
#include <pcl/mlwave/common/units.h>

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The scan holds no face that the model's mean face can be placed on (a plane, a sphere, random points),
  * or the pose hypotheses disagree: an error of its own, never a silent bad fit. mlw_fit exits with code 5. */
class NoFaceError : public InvalidInputError
{
public:
  using InvalidInputError::InvalidInputError;
};

/** \brief How the automatic initialisation searches and when it accepts a pose. The defaults were chosen on the
  * validation scans (docs/fitting/automatic_initialisation.md). */
struct AutomaticInitialisationOptions
{
  /** The mean face is placed by its core: the unmasked vertices within this distance (mm) of the template's nose tip
    * (0: all), the part a frontal scan measures; the ears, neck and sides would pull it towards whatever else the scan
    * holds. */
  double core_radius = 80.0;
  /** Besides the scan's centroid, starts shifted by this (mm) both ways along the scan's two largest principal axes:
    * an occluding hand or hair moves the centroid off the face (0: the centroid only). */
  double centre_shift = 0.0;
  /** In-plane rotations tried about each candidate viewing axis (every 360 / n degrees). */
  int roll_steps = 12;
  /** Tilt of the candidate viewing axes away from the scan's thinnest principal axis (degrees; 0: that axis only).
    * Four tilted axes (+/- about both other principal axes) are tried beside it, both ways round. */
  double tilt_deg = 25.0;
  /** Model points (unmasked mean-face vertices, evenly thinned) of the coarse search and of the refinement. */
  int coarse_points = 300;
  int fine_points = 1500;
  /** ICP rounds of every coarse hypothesis and of each refined one. */
  int coarse_rounds = 6;
  int fine_rounds = 25;
  /** Hypotheses kept from the coarse search for refinement (distinct by more than distinct_rotation_deg). */
  int refined_hypotheses = 8;
  double distinct_rotation_deg = 15.0;
  /** Trimmed ICP: each round keeps only the best share of its correspondences, between this and 1, chosen as in
    * Chetverikov's TrICP (1: every pair within the gate). An occluder's pairs are the worst and are left out. */
  double trim_min_fraction = 1.0;
  /** Robust residual: each model point's distance to the scan truncated at this (mm), squared, averaged. */
  double residual_truncation = 10.0;
  /** The close residual: the posed core's squared distances to the scan truncated at this (mm), averaged, one way
    * only. A face under a hand fits its uncovered part closely, and the hand costs each of its points no more than
    * this; a wrong pose fits nowhere closely. */
  double close_truncation = 3.0;
  /** Occlusion-aware search, for scans taken from one side (range scans): a posed model point that the scan passes
    * in front of by more than occluder_gap (mm, along the scan's viewing axis, fitting_detail::viewingAxis) is hidden
    * behind something (a hand). It pairs with nothing in the ICP and costs hidden_cost (mm^2) in the residuals
    * instead of its distance; a scan point more than occluder_gap in front of the posed mean face is an occluder's and
    * costs the same. Off for the first search: on clean faces it trades a few accepted scans for others. */
  bool occlusion_aware = false;
  /** When the search refuses the scan, search again occlusion-aware (a scan the plain search accepts keeps its pose;
    * a scan both refuse gets both reasons). Off by default (mlw_fit --occluded turns it on): it finds faces under a
    * hand, but on 1 of the 14 unoccluded unseen scans it accepted a pose 38 degrees off that the plain search refused,
    * and a silent bad fit is worse than a refusal. */
  bool occlusion_retry = false;
  /** Chosen on the seen occluded set and the validation sets (docs/fitting/automatic_initialisation.md): a hand's
    * front lies 20 to 40 mm before the face, a face's own depth differs from the mean face's by under 10 mm; a gap
    * of 5 mm let expression differences hide and took poses 20 to 35 degrees off on clean validation scans. A hidden
    * point costs a quarter of a far one (residual_truncation^2 = 100); at 4 upside-down poses won. */
  double occluder_gap = 10.0;
  double hidden_cost = 25.0;
  /** Hypotheses ranked (and the ambiguity measured) by the close residual instead of the robust one. */
  bool rank_by_close_residual = false;
  /** A model point within this of the scan (mm) counts as covered. */
  double inlier_distance = 3.0;
  /** Acceptance: covered share of the mean-face core at the best pose, and share of the scan near it. Faces of the
    * validation set: 0.6 to 0.9 both; a plane or random points: a quarter; a half sphere: a half. */
  double min_coverage = 0.45;
  double min_scan_coverage = 0.4;
  /** Acceptance: the best robust residual (mm^2). Faces of the validation set: 5 to 14; a half sphere 35, a head-sized
    * half ellipsoid 25, and a hand over the mouth or an eye (where the pose found is wrong) 21 to 26. Identities beyond
    * 2 sigma with strong expressions come to 18 to 19.5 and are refused: a limit of 22 would take them, but also a pose
    * 19 degrees off under a hand over the eyes (21.3). */
  double max_residual = 18.0;
  /** Acceptance, for a best pose over max_residual: its close residual (mm^2, truncation close_truncation) at most
    * this. Faces of the validation and seen occluded sets at the right pose: 2.4 to 4.9 (glasses 3.4 to 3.8, under a
    * hand 4.9 to 5.3); a hand over an eye or the mouth at the wrong pose found: 5.2 to 6.5; a half sphere 6.1, a
    * plane or random points 7.7 to 7.8. */
  double max_close_residual = 4.0;
  /** Acceptance: the similarity scale (scan in mm) must lie in this range; faces differ by far less. */
  double min_scale = 0.75;
  double max_scale = 1.35;
  /** Acceptance: a hypothesis more than ambiguity_rotation_deg from the best whose robust residual is within this
    * factor of the best's makes the pose ambiguous (a sphere, a cylinder). */
  double ambiguity_ratio = 1.25;
  double ambiguity_rotation_deg = 30.0;
  /** sigma of ln s in the refinement's scale prior (0: scale fixed at 1). */
  double scale_prior_sigma = 0.1;
  /** The symmetry stage of a fit without landmarks (fitScan): after the fit from the pose found, the scan's symmetry
    * plane is measured near the fitted face, and the fit is redone from the fitted face's upper-face landmarks made
    * symmetric about it (symmetry_plane.h) when the plane is trusted (docs/fitting/automatic_initialisation.md, "The
    * symmetry stage"). */
  bool symmetry_refinement = true;
  SymmetryPlaneOptions symmetry;
  /** Start poses (model -> scan, mm) refined beside the searched ones, e.g. a previous frame's pose. */
  std::vector<SimilarityTransform> additional_starts;
  /** Worker threads for the nearest-neighbour searches (0: all cores). */
  unsigned threads = 0;

  /** \brief Throws InvalidInputError naming the first field out of its range. */
  void validate () const;
};

class LaunchConfig;

/** \brief \a defaults with every key of the `initialisation:` section of \a config applied: `occluded` (bool, sets
  * occlusion_retry, as mlw_fit --occluded) and every other field of AutomaticInitialisationOptions by its name, but
  * threads (the caller's) and additional_starts (poses, not settings). Throws FileError naming the file and key for a
  * value of the wrong type or range, for any unknown key under `initialisation:`, and for a section spelt
  * `initialization:`.
  * The tools that fit without landmarks (mlw_fit, mlw_batch, mlw_track's first frame, mlw_eval init, Python) read it
  * from their launch config; their --occluded flag turns the retry on over what the config says. */
AutomaticInitialisationOptions
loadAutomaticInitialisationOptions (const LaunchConfig& config,
                                    AutomaticInitialisationOptions defaults = AutomaticInitialisationOptions ());

/** \brief One refined pose hypothesis. */
struct PoseHypothesis
{
  SimilarityTransform transform;  ///< model -> scan (mm)
  double robust_residual = 0.0;   ///< mean truncated squared distance of the mean face to the scan (mm^2)
  double coverage = 0.0;          ///< share of mean-face points within inlier_distance of the scan
  double scan_coverage = 0.0;     ///< share of scan points within inlier_distance of the posed mean face
  double median_distance = 0.0;   ///< over the covered points (mm)
  std::string start;              ///< where its search started, e.g. "axis +0 roll 90"
  double close_residual = 0.0;    ///< posed core to the scan, truncated at close_truncation (mm^2)
};

/** \brief What the automatic initialisation found: the pose of the mean face on the scan, the model's landmarks placed
  * by it, and how sure it is. */
struct AutomaticInitialisation
{
  SimilarityTransform similarity;       ///< model -> scan (mm)
  /** The template landmarks on the mean face under the found similarity, each moved onto its nearest scan point when
    * that lies within residual_truncation (scan frame, mm, template names). */
  LandmarkSet landmarks;
  double coverage = 0.0;                ///< share of the mean face within inlier_distance of the scan
  double scan_coverage = 0.0;           ///< share of the scan within inlier_distance of the posed mean face
  double median_distance = 0.0;         ///< of the covered points (mm)
  double robust_residual = 0.0;         ///< of the best hypothesis (mm^2)
  double close_residual = 0.0;          ///< of the best hypothesis (mm^2, truncated at close_truncation)
  /** Residual of the best hypothesis over that of the best one that disagrees (more than ambiguity_rotation_deg
    * apart); 0 when every hypothesis agreed. Near 1: the pose is ambiguous. */
  double runner_up_ratio = 0.0;
  /** One line: how the pose was found, e.g. "automatic: 120 starts, 5 refined, best from axis -0 roll 30". */
  std::string method;
  /** The pose came from the occlusion-aware search (the plain one refused the scan). */
  bool occlusion_aware = false;
  std::vector<PoseHypothesis> hypotheses;  ///< the refined ones, best first
};

/** \brief The unit a scan's coordinates are probably in, from its spread against the mean face's (scans in mm hold
  * a face about as wide as the model's; cm a tenth of it, m a thousandth). Empty: the spread matches no unit (within
  * a factor 2.5), e.g. a scene far larger than a face. */
std::optional<LengthUnit>
estimateScanUnit (const MultilinearWaveletModel& model, const Eigen::Matrix3Xd& scan_points);

/** \brief Places the model's mean face on a scan without landmarks: the pose that landmarks would otherwise give.
  *
  * Candidate orientations align the mean face's thinnest principal axis (its viewing direction) with the scan's, both
  * ways round and tilted, at roll_steps in-plane rotations, the centroids matched. Every candidate gets a few rounds of
  * robust rigid ICP (refineSimilarity, Cauchy, point-to-plane) on a thinned mean face; the best distinct ones are
  * refined with more points, tighter correspondence gates and the scale free under a prior. The best by robust
  * residual wins. The scan must be in mm (convert with estimateScanUnit first).
  *
  * Throws NoFaceError, naming the reason, when the best pose covers less than min_coverage of the face core (or
  * min_scan_coverage of the scan), fits worse than max_residual and, by the close residual, than max_close_residual
  * (an occluded face passes by the latter), has a scale outside [min_scale, max_scale], or a disagreeing hypothesis
  * fits almost as well (ambiguity_ratio): never a silent bad pose.
  */
AutomaticInitialisation
initialisePoseAutomatically (const MultilinearWaveletModel& model, const FittingTarget& target,
                             const AutomaticInitialisationOptions& options = AutomaticInitialisationOptions ());

/** \brief The angle (degrees) of the rotation a^T b. */
double
rotationAngleDeg (const Eigen::Matrix3d& a, const Eigen::Matrix3d& b);

} // namespace mlwave
} // namespace pcl
