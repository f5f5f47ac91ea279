#include <pcl/mlwave/fitting/symmetry_plane.h>
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/similarity_estimation.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

using namespace pcl::mlwave;

namespace {

constexpr double kPi = 3.14159265358979323846;

double
degrees (double radians)
{
  return radians * 180.0 / kPi;
}

/** A face-like height field, mirror symmetric in x: a dome, a nose ridge and tip, two eye pits, a brow ridge. */
double
height (double x, double y)
{
  const auto bump = [] (double dx, double dy, double sigma2) { return std::exp (-(dx * dx + dy * dy) / sigma2); };
  return 40.0 * bump (x, y, 3000.0) + 18.0 * bump (x, y + 5.0, 60.0) + 6.0 * bump (x, y - 15.0, 200.0) -
         6.0 * bump (std::abs (x) - 32.0, y - 25.0, 120.0) + 4.0 * bump (std::abs (x) - 30.0, y - 42.0, 150.0);
}

Eigen::Vector3d
surfacePoint (double x, double y)
{
  return {x, y, height (x, y)};
}

/** The height field sampled every 1.5 mm (a structured-light scan's spacing), posed by \a pose; its normals from
  * central differences. Points inside \a hidden (x0, y0, x1, y1 in the face's frame) are replaced by a flat plate
  * at a height of 60 + \a plate_gap mm (the surface peaks below 60 mm), as a hand over one eye. */
FittingTarget
faceScan (const Eigen::Isometry3d& pose, const Eigen::Vector4d& hidden = Eigen::Vector4d::Zero (), double plate_gap = 25.0)
{
  std::vector<Eigen::Vector3d> points, normals;
  for (double y = -70.0; y <= 70.0; y += 1.5)
    for (double x = -75.0; x <= 75.0; x += 1.5) {
      const bool covered = x >= hidden[0] && x <= hidden[2] && y >= hidden[1] && y <= hidden[3] && hidden[2] > hidden[0];
      Eigen::Vector3d point = surfacePoint (x, y);
      Eigen::Vector3d normal;
      if (covered) {
        point.z () = 60.0 + plate_gap;
        normal = Eigen::Vector3d::UnitZ ();
      }
      else {
        const double h = 0.01;
        const double dx = (height (x + h, y) - height (x - h, y)) / (2.0 * h);
        const double dy = (height (x, y + h) - height (x, y - h)) / (2.0 * h);
        normal = Eigen::Vector3d (-dx, -dy, 1.0).normalized ();
      }
      points.push_back (pose * point);
      normals.push_back (pose.linear () * normal);
    }
  Eigen::Matrix3Xd p (3, static_cast<Eigen::Index> (points.size ())), n (3, p.cols ());
  for (Eigen::Index i = 0; i < p.cols (); ++i) {
    p.col (i) = points[static_cast<std::size_t> (i)];
    n.col (i) = normals[static_cast<std::size_t> (i)];
  }
  return FittingTarget (p, n);
}

/** The upper-face landmarks of the height field (exactly symmetric), posed by \a pose. */
LandmarkSet
trueLandmarks (const Eigen::Isometry3d& pose)
{
  const std::vector<std::pair<double, double>> left {{45.0, 40.0}, {30.0, 45.0}, {12.0, 40.0}, {44.0, 25.0},
                                                       {20.0, 25.0}, {8.0, 14.0}, {14.0, -8.0}};
  LandmarkSet landmarks;
  for (std::size_t k = 0; k < upperFaceLandmarkPairs ().size (); ++k) {
    const auto& [x, y] = left[k];
    landmarks.add (upperFaceLandmarkPairs ()[k].first, pose * surfacePoint (x, y));
    landmarks.add (upperFaceLandmarkPairs ()[k].second, pose * surfacePoint (-x, y));
  }
  landmarks.add ("nose_tip", pose * surfacePoint (0.0, -5.0));
  return landmarks;
}

/** \a landmarks turned by \a yaw_deg about the face's vertical axis and \a roll_deg about its viewing axis (through
  * the nose tip): a fit that slid along the face. */
LandmarkSet
turned (const LandmarkSet& landmarks, const Eigen::Isometry3d& pose, double yaw_deg, double roll_deg)
{
  const Eigen::Vector3d pivot = landmarks.find ("nose_tip")->position;
  const Eigen::Matrix3d turn = pose.linear () *
                               (Eigen::AngleAxisd (yaw_deg * kPi / 180.0, Eigen::Vector3d::UnitY ()) *
                                Eigen::AngleAxisd (roll_deg * kPi / 180.0, Eigen::Vector3d::UnitZ ()))
                                 .toRotationMatrix () *
                               pose.linear ().transpose ();
  LandmarkSet out;
  for (const Landmark& landmark : landmarks)
    out.add (landmark.name, pivot + turn * (landmark.position - pivot));
  return out;
}

/** Rotation (degrees) of the rigid motion laying \a a onto \a b (their common names). */
double
rigidRotationDeg (const LandmarkSet& a, const LandmarkSet& b)
{
  return rotationAngleDeg (SimilarityEstimation::estimateRigid (a, b).transform.rotation, Eigen::Matrix3d::Identity ());
}

Eigen::Isometry3d
scanPose ()
{
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity ();
  pose.linear () = (Eigen::AngleAxisd (0.4, Eigen::Vector3d (0.2, 1.0, 0.3).normalized ())).toRotationMatrix ();
  pose.translation () = Eigen::Vector3d (12.0, -30.0, 540.0);
  return pose;
}

} // namespace

TEST (SymmetryPlane, FindsTheScansMirrorPlaneFromLandmarksTurnedBySixDegrees)
{
  const Eigen::Isometry3d pose = scanPose ();
  const FittingTarget scan = faceScan (pose);
  const LandmarkSet truth = trueLandmarks (pose);
  const SymmetryPlane plane = estimateSymmetryPlane (scan, turned (truth, pose, 6.0, 3.0));
  const Eigen::Vector3d true_normal = pose.linear () * Eigen::Vector3d::UnitX ();
  EXPECT_LT (degrees (std::acos (std::min (1.0, std::abs (plane.normal.dot (true_normal))))), 0.2);
  // The plane passes through the face's midline (x = 0 in the face's frame).
  EXPECT_NEAR (plane.normal.dot (pose * surfacePoint (0.0, 20.0)) - plane.offset, 0.0, 0.1);
  EXPECT_NEAR (plane.turn_deg, std::hypot (6.0, 3.0), 0.7);
  EXPECT_GT (plane.inlier_share, 0.95);
  EXPECT_LT (plane.rms_mm, 0.1);
  EXPECT_TRUE (plane.trusted);
}

TEST (SymmetryPlane, SymmetricLandmarksCancelYawAndRoll)
{
  const Eigen::Isometry3d pose = scanPose ();
  const FittingTarget scan = faceScan (pose);
  const LandmarkSet truth = trueLandmarks (pose);
  const LandmarkSet slid = turned (truth, pose, 6.0, 3.0);
  EXPECT_NEAR (rigidRotationDeg (slid, truth), std::hypot (6.0, 3.0), 0.1);
  const SymmetryPlane plane = estimateSymmetryPlane (scan, slid);
  const LandmarkSet symmetric = symmetricLandmarks (slid, plane);
  ASSERT_EQ (symmetric.size (), 15u);
  // Exactly mirror symmetric: every pair each other's image, the nose tip on the plane.
  for (const auto& [left, right] : upperFaceLandmarkPairs ())
    EXPECT_LT ((plane.reflect (symmetric.find (left)->position) - symmetric.find (right)->position).norm (), 1e-9);
  EXPECT_NEAR (plane.normal.dot (symmetric.find ("nose_tip")->position) - plane.offset, 0.0, 1e-9);
  // The turn about the vertical and the viewing axes is gone, from 6.7 degrees to what the two turns compose into
  // about the third axis (second order: about 6 x 3 / 2 degrees in radians, 0.16) and the plane's own error.
  EXPECT_LT (rigidRotationDeg (symmetric, truth), 0.5);
}

TEST (SymmetryPlane, IsNotTrustedWhereAHandCoversOneEye)
{
  const Eigen::Isometry3d pose = scanPose ();
  const FittingTarget scan = faceScan (pose, Eigen::Vector4d (8.0, 5.0, 70.0, 60.0));
  const SymmetryPlane plane = estimateSymmetryPlane (scan, turned (trueLandmarks (pose), pose, 3.0, 0.0));
  EXPECT_LT (plane.inlier_share, SymmetryPlaneOptions ().min_inlier_share);
  EXPECT_FALSE (plane.trusted);
}

TEST (SymmetryPlane, NamesWhatItNeeds)
{
  const Eigen::Isometry3d pose = scanPose ();
  const FittingTarget scan = faceScan (pose);
  LandmarkSet without_tip;
  for (const Landmark& landmark : trueLandmarks (pose))
    if (landmark.name != "nose_tip")
      without_tip.add (landmark);
  EXPECT_THROW (estimateSymmetryPlane (scan, without_tip), InvalidInputError);
  const FittingTarget no_normals (scan.points ());
  EXPECT_THROW (estimateSymmetryPlane (no_normals, trueLandmarks (pose)), InvalidInputError);
  LandmarkSet one_pair;
  one_pair.add ("nose_tip", trueLandmarks (pose).find ("nose_tip")->position);
  one_pair.add ("eye_left_inner_corner", trueLandmarks (pose).find ("eye_left_inner_corner")->position);
  one_pair.add ("eye_right_inner_corner", trueLandmarks (pose).find ("eye_right_inner_corner")->position);
  EXPECT_THROW (estimateSymmetryPlane (scan, one_pair), InvalidInputError);
  SymmetryPlaneOptions options;
  options.min_inlier_share = 1.5;
  EXPECT_THROW (estimateSymmetryPlane (scan, trueLandmarks (pose), options), InvalidInputError);
  // Landmarks far from any scan point: no scan points in the region.
  LandmarkSet far;
  for (const Landmark& landmark : trueLandmarks (pose))
    far.add (landmark.name, landmark.position + Eigen::Vector3d (0.0, 0.0, 1000.0));
  EXPECT_THROW (estimateSymmetryPlane (scan, far), InvalidInputError);
}
