#include <pcl/mlwave/fitting/symmetry_plane.h>
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/similarity_estimation.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace pcl {
namespace mlwave {

namespace {

constexpr double kPi = 3.14159265358979323846;

void
require (bool condition, const std::string& field, const std::string& range)
{
  if (!condition)
    throw InvalidInputError ("symmetry plane: " + field + " must be " + range);
}

double
angleDeg (const Eigen::Vector3d& a, const Eigen::Vector3d& b)
{
  return std::acos (std::clamp (std::abs (a.dot (b)), 0.0, 1.0)) * 180.0 / kPi;
}

/** The mirrored points' pairs with the scan under \a plane, and how well they match. */
struct MirrorMatch
{
  Eigen::Matrix<double, 6, 6> normal_matrix = Eigen::Matrix<double, 6, 6>::Zero ();
  Eigen::Matrix<double, 6, 1> gradient = Eigen::Matrix<double, 6, 1>::Zero ();
  int matched = 0;
  double squared_residuals = 0.0;
};

MirrorMatch
matchMirror (const FittingTarget& target, const Eigen::Matrix3Xd& points, const SymmetryPlane& plane,
             const SymmetryPlaneOptions& options)
{
  Eigen::Matrix3Xd mirrored (3, points.cols ());
  for (Eigen::Index i = 0; i < points.cols (); ++i)
    mirrored.col (i) = plane.reflect (points.col (i));
  const std::vector<NearestTargetPoint> nearest = target.nearest (mirrored, options.threads);
  MirrorMatch match;
  const double gate2 = options.gate * options.gate;
  const double inlier2 = options.inlier_distance * options.inlier_distance;
  for (Eigen::Index i = 0; i < mirrored.cols (); ++i) {
    const NearestTargetPoint& pair = nearest[static_cast<std::size_t> (i)];
    if (pair.index < 0 || pair.squared_distance > gate2 || !target.hasNormal (pair.index))
      continue;
    if (pair.squared_distance <= inlier2)
      ++match.matched;
    const Eigen::Vector3d q = mirrored.col (i);
    const Eigen::Vector3d n = target.normals ().col (pair.index);
    const double residual = (q - target.points ().col (pair.index)).dot (n);
    // Linearised rigid motion of the mirror image: d residual / d (rotation, translation) = (q x n, n).
    Eigen::Matrix<double, 6, 1> jacobian;
    jacobian << q.cross (n), n;
    const double weight = std::abs (residual) <= options.huber_scale ? 1.0 : options.huber_scale / std::abs (residual);
    match.normal_matrix.noalias () += weight * jacobian * jacobian.transpose ();
    match.gradient.noalias () += weight * residual * jacobian;
    if (pair.squared_distance <= inlier2)
      match.squared_residuals += residual * residual;
  }
  return match;
}

} // namespace

void
SymmetryPlaneOptions::validate () const
{
  require (radius > 0.0, "radius", "> 0");
  require (below_nose_tip >= 0.0, "below_nose_tip", ">= 0");
  require (sample_points >= 30, "sample_points", ">= 30");
  require (max_iterations >= 1, "max_iterations", ">= 1");
  require (gate > 0.0 && huber_scale > 0.0 && inlier_distance > 0.0, "gate, huber_scale and inlier_distance", "> 0");
  require (min_inlier_share >= 0.0 && min_inlier_share <= 1.0, "min_inlier_share", "in [0, 1]");
}

const std::vector<std::pair<std::string, std::string>>&
upperFaceLandmarkPairs ()
{
  // The template's left/right pairs without the mouth's, which moves asymmetrically with many expressions.
  static const std::vector<std::pair<std::string, std::string>> pairs = [] {
    std::vector<std::pair<std::string, std::string>> upper;
    for (const auto& pair : templateLeftRightSwaps ())
      if (pair.first.rfind ("mouth_", 0) != 0)
        upper.push_back (pair);
    return upper;
  }();
  return pairs;
}

const std::vector<std::string>&
upperFaceMidlineLandmarks ()
{
  static const std::vector<std::string> midline {"nose_tip"};
  return midline;
}

SymmetryPlane
estimateSymmetryPlane (const FittingTarget& target, const LandmarkSet& face_landmarks,
                       const SymmetryPlaneOptions& options)
{
  options.validate ();
  const Landmark* tip = face_landmarks.find ("nose_tip");
  if (!tip)
    throw InvalidInputError ("symmetry plane: the face's landmarks have no nose_tip");
  if (target.normals ().cols () == 0)
    throw InvalidInputError ("symmetry plane: the scan has no normals");
  // The starting plane: normal along the pairs' left - right differences, through their midpoints.
  Eigen::Vector3d across = Eigen::Vector3d::Zero ();
  Eigen::Vector3d centre = tip->position;
  int pairs = 0;
  for (const auto& [left, right] : upperFaceLandmarkPairs ()) {
    const Landmark* a = face_landmarks.find (left);
    const Landmark* b = face_landmarks.find (right);
    if (!a || !b)
      continue;
    across += a->position - b->position;
    centre += 0.5 * (a->position + b->position);
    ++pairs;
  }
  if (pairs < 2 || across.norm () == 0.0)
    throw InvalidInputError ("symmetry plane: the face's landmarks hold fewer than 2 left/right pairs of the upper face");
  centre /= pairs + 1;
  SymmetryPlane plane;
  plane.normal = across.normalized ();
  plane.offset = plane.normal.dot (centre);
  const Eigen::Vector3d start_normal = plane.normal;
  // Up: from the nose tip towards the pairs' midpoints (brows and eyes lie above it), in the plane.
  Eigen::Vector3d up = centre - tip->position;
  up -= up.dot (plane.normal) * plane.normal;
  if (up.norm () == 0.0)
    throw InvalidInputError ("symmetry plane: the face's landmarks give no up direction");
  up.normalize ();

  std::vector<Eigen::Index> region;
  for (Eigen::Index i = 0; i < target.size (); ++i) {
    const Eigen::Vector3d offset = target.points ().col (i) - tip->position;
    if (offset.norm () < options.radius && offset.dot (up) > -options.below_nose_tip)
      region.push_back (i);
  }
  if (region.size () < 30)
    throw InvalidInputError ("symmetry plane: only " + std::to_string (region.size ()) +
                             " scan points near the face's upper half (at least 30)");
  const std::size_t stride = (region.size () + options.sample_points - 1) / static_cast<std::size_t> (options.sample_points);
  Eigen::Matrix3Xd points (3, static_cast<Eigen::Index> ((region.size () + stride - 1) / stride));
  for (std::size_t k = 0, column = 0; k < region.size (); k += stride, ++column)
    points.col (static_cast<Eigen::Index> (column)) = target.points ().col (region[k]);

  for (plane.iterations = 1; plane.iterations <= options.max_iterations; ++plane.iterations) {
    const MirrorMatch match = matchMirror (target, points, plane, options);
    if (match.matched < 6)
      break;
    const Eigen::Matrix<double, 6, 1> step =
      -(match.normal_matrix + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity ()).ldlt ().solve (match.gradient);
    // The rigid step that lays the mirror image onto the scan, composed with the reflection, is a reflection about
    // the moved plane when the image fits; the nearest reflection (symmetric part's -1 eigenvector) is that plane.
    const double angle = step.head<3> ().norm ();
    const Eigen::Matrix3d rotation =
      angle > 0.0 ? Eigen::AngleAxisd (angle, step.head<3> () / angle).toRotationMatrix () : Eigen::Matrix3d::Identity ();
    const Eigen::Matrix3d reflection = Eigen::Matrix3d::Identity () - 2.0 * plane.normal * plane.normal.transpose ();
    const Eigen::Matrix3d linear = rotation * reflection;
    const Eigen::Vector3d translation = rotation * (2.0 * plane.offset * plane.normal) + step.tail<3> ();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver (0.5 * (linear + linear.transpose ()));
    Eigen::Vector3d normal = solver.eigenvectors ().col (0);
    if (normal.dot (plane.normal) < 0.0)
      normal = -normal;
    const double turned = angleDeg (normal, plane.normal);
    plane.normal = normal;
    plane.offset = 0.5 * normal.dot (translation);
    if (turned < 1e-3 && plane.iterations > 3)
      break;
  }
  plane.iterations = std::min (plane.iterations, options.max_iterations);
  const MirrorMatch final_match = matchMirror (target, points, plane, options);
  plane.inlier_share = static_cast<double> (final_match.matched) / static_cast<double> (points.cols ());
  plane.rms_mm = final_match.matched > 0 ? std::sqrt (final_match.squared_residuals / final_match.matched) : 0.0;
  plane.turn_deg = angleDeg (plane.normal, start_normal);
  plane.trusted = plane.inlier_share >= options.min_inlier_share;
  return plane;
}

LandmarkSet
symmetricLandmarks (const LandmarkSet& face_landmarks, const SymmetryPlane& plane)
{
  LandmarkSet symmetric;
  symmetric.setUnit (face_landmarks.getUnit ());
  for (const auto& [left, right] : upperFaceLandmarkPairs ()) {
    const Landmark* a = face_landmarks.find (left);
    const Landmark* b = face_landmarks.find (right);
    if (!a || !b)
      continue;
    const Eigen::Vector3d mean = 0.5 * (a->position + plane.reflect (b->position));
    symmetric.add (left, mean);
    symmetric.add (right, plane.reflect (mean));
  }
  for (const std::string& name : upperFaceMidlineLandmarks ())
    if (const Landmark* landmark = face_landmarks.find (name))
      symmetric.add (name, 0.5 * (landmark->position + plane.reflect (landmark->position)));
  return symmetric;
}

} // namespace mlwave
} // namespace pcl
