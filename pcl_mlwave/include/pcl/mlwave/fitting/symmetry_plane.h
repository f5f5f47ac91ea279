#pragma once
// The face's plane of bilateral symmetry, measured on the scan, and landmarks made symmetric about it: what turns a
// landmark-free fit back by anatomy. A fit without landmarks lays its surface onto the scan closely, but the face
// can slide along it, turned a few degrees about the vertical and the viewing axes (yaw and roll), which a rigid mean
// face cannot tell from the identity's own shape (docs/fitting/automatic_initialisation.md). The upper face is close
// to mirror symmetric, so the scan itself says where its midline lies.

#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/fitting/fitting_target.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief How the symmetry plane is measured and when it is trusted. Chosen on the validation and seen occluded sets
  * (docs/fitting/automatic_initialisation.md, "The symmetry stage"). */
struct SymmetryPlaneOptions
{
  /** Scan points within this distance (mm) of the face's nose tip are mirrored ... */
  double radius = 80.0;
  /** ... from this far below the nose tip (mm, along the face's up axis) upwards: the mouth and chin move
    * asymmetrically with many expressions, the brows, eyes and nose far less. */
  double below_nose_tip = 10.0;
  /** Mirrored points (evenly thinned from those selected). */
  int sample_points = 3000;
  /** Gauss-Newton rounds of the mirror alignment, at most; it stops earlier when, after the fourth round, the plane
    * turns by under 1e-3 deg, or when fewer than 6 mirrored points match. */
  int max_iterations = 30;
  /** Robust point-to-plane alignment: a mirrored point farther than gate (mm) from the scan pairs with nothing, one
    * farther than huber_scale (mm) from its pair's tangent plane counts linearly (Huber). */
  double gate = 10.0;
  double huber_scale = 1.0;
  /** A mirrored point within this distance (mm) of the scan counts as matched. */
  double inlier_distance = 3.0;
  /** The plane is trusted when at least this share of the mirrored points is matched. Chosen on the validation and
    * seen occluded sets: faces 0.83 to 1.00; a hand over one eye, which leaves the other eye's image unmatched: 0.59
    * and 0.78 (where the fit redone from the plane turned the face by a further 6.2 and 2.6 degrees). Unseen sets:
    * faces 0.86 to 0.99, a hand over an eye 0.65. */
  double min_inlier_share = 0.8;
  /** Worker threads for the nearest-neighbour searches (0: all cores). */
  unsigned threads = 0;

  /** \brief Throws InvalidInputError naming the first field out of its range. */
  void validate () const;
};

/** \brief A plane of mirror symmetry, normal . x = offset (scan frame, mm), and how well the scan matched its mirror
  * image. */
struct SymmetryPlane
{
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX ();
  double offset = 0.0;
  /** Share of the mirrored points within inlier_distance of the scan. */
  double inlier_share = 0.0;
  /** RMS point-to-plane residual of the matched mirrored points (mm). */
  double rms_mm = 0.0;
  /** Angle between this plane and the one the given landmarks had (degrees): how far the face was turned. */
  double turn_deg = 0.0;
  int iterations = 0;
  /** \brief The plane was measured well enough to act on (inlier_share >= the options' min_inlier_share). */
  bool trusted = false;

  Eigen::Vector3d reflect (const Eigen::Vector3d& point) const
  {
    return point - 2.0 * (normal.dot (point) - offset) * normal;
  }
};

/** \brief The landmark pairs and midline landmarks of the upper face that symmetricLandmarks uses: the template's
  * left/right pairs of brows, eye corners and nose (templateLeftRightSwaps without the mouth corners), and the nose
  * tip. */
const std::vector<std::pair<std::string, std::string>>&
upperFaceLandmarkPairs ();
const std::vector<std::string>&
upperFaceMidlineLandmarks ();

/** \brief Measures the scan's symmetry plane near the face that \a face_landmarks (template names, scan frame, mm:
  * the landmarks of a fitted face) mark: starting from the plane their left/right pairs give, the scan's upper face
  * is mirrored about the plane and the plane moved until the mirror image lies on the scan (robust point-to-plane
  * Gauss-Newton over the plane's reflection). Needs the target's normals. Throws InvalidInputError when
  * \a face_landmarks lack the nose tip or hold fewer than 2 of the pairs (or pairs and nose tip that give no up
  * direction), when the target has no normals, or when fewer than 30 scan points lie in the mirrored region. */
SymmetryPlane
estimateSymmetryPlane (const FittingTarget& target, const LandmarkSet& face_landmarks,
                       const SymmetryPlaneOptions& options = SymmetryPlaneOptions ());

/** \brief The upper-face landmarks of \a face_landmarks made mirror symmetric about \a plane: each pair becomes the
  * mean of the one and the other's mirror image (and that mean's mirror image), each midline landmark its projection
  * onto the plane. A face turned by yaw or roll against its true midline moves its pairs in opposite directions along
  * the plane's normal, which this cancels. Landmarks without their partner are left out. */
LandmarkSet
symmetricLandmarks (const LandmarkSet& face_landmarks, const SymmetryPlane& plane);

} // namespace mlwave
} // namespace pcl
