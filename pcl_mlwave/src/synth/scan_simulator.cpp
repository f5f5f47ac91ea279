#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/synth/scan_simulator.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <cmath>

namespace pcl {
namespace mlwave {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kBackground = -1.0e9;  // the .bnt "zmin" marker of missing pixels
const Eigen::Vector3d kView (0.0, 0.0, -1.0);

Eigen::Vector3d
position (const LandmarkSet& landmarks, const std::string& name)
{
  const Landmark* landmark = landmarks.find (name);
  if (!landmark)
    throw InvalidInputError ("scan simulation needs the landmark '" + name + "'");
  return landmark->position;
}

} // namespace

Eigen::Affine3d
randomScanPose (const Eigen::Vector3d& centre, const ScanSettings& settings, SeededRandom& random, double& scale)
{
  Eigen::Vector3d axis (random.normal (), random.normal (), random.normal ());
  axis = axis.norm () > 1e-12 ? axis.normalized () : Eigen::Vector3d::UnitY ();
  const double angle = random.uniform (0.0, settings.max_rotation_deg) * kPi / 180.0;
  scale = random.uniform (1.0 - settings.max_scale_change, 1.0 + settings.max_scale_change);
  const Eigen::Vector3d shift (random.uniform (-1, 1), random.uniform (-1, 1), random.uniform (-1, 1));
  Eigen::Affine3d pose = Eigen::Affine3d::Identity ();
  pose.translate (centre + settings.max_translation * shift);
  pose.rotate (Eigen::AngleAxisd (angle, axis));
  pose.scale (scale);
  pose.translate (-centre);
  return pose;
}

namespace {

/** Pixels whose face point lies in the beard and moustache region: below the nose, around the mouth. */
std::vector<std::uint8_t>
beardRegion (const RangeImage& image, const FaceFrame& frame)
{
  std::vector<std::uint8_t> region (image.valid.size (), 0);
  const Eigen::Vector3d across = frame.across (), up = frame.up ();
  const double nose_height = (frame.nose_tip - frame.mouth).dot (up);
  for (std::size_t p = 0; p < region.size (); ++p) {
    if (!image.valid[p] || image.part[p] != 0)
      continue;
    const Eigen::Vector3d d = image.points.col (static_cast<Eigen::Index> (p)) - frame.mouth;
    const double height = d.dot (up), side = d.dot (across);
    region[p] = height < 0.6 * nose_height && height > -70.0 && std::abs (side) < 60.0 &&
                !(std::abs (height) < 6.0 && std::abs (side) < 22.0);  // the lips stay bare
  }
  return region;
}
} // namespace

FaceFrame
faceFrameFromLandmarks (const LandmarkSet& landmarks, const Eigen::Vector3d& view)
{
  FaceFrame frame;
  frame.left_eye = 0.5 * (position (landmarks, "Outer left eye corner") + position (landmarks, "Inner left eye corner"));
  frame.right_eye = 0.5 * (position (landmarks, "Outer right eye corner") + position (landmarks, "Inner right eye corner"));
  frame.nose_tip = position (landmarks, "Nose tip");
  frame.mouth = 0.5 * (position (landmarks, "Left mouth corner") + position (landmarks, "Right mouth corner"));
  frame.view = view.normalized ();
  return frame;
}

SimulatedScan
simulateScan (const Mesh& face, const LandmarkSet& face_landmarks, std::optional<Occlusion> occlusion,
              const ScanSettings& settings, SeededRandom& random)
{
  double scale = 1.0;
  const Eigen::Affine3d pose = randomScanPose (face.vertices.rowwise ().mean (), settings, random, scale);
  return scanPosedFace (face, face_landmarks, pose, scale, occlusion, settings, random);
}

SimulatedScan
scanPosedFace (const Mesh& face, const LandmarkSet& face_landmarks, const Eigen::Affine3d& pose, double scale,
               std::optional<Occlusion> occlusion, const ScanSettings& settings, SeededRandom& random)
{
  face.validate ("face to scan");
  if (settings.target_valid_points < 100)
    throw InvalidInputError ("a scan needs at least 100 target points");
  SimulatedScan scan;
  const Eigen::Vector3d centre = face.vertices.rowwise ().mean ();
  scan.pose = pose;
  scan.scale = scale;
  scan.ground_truth = face;
  scan.ground_truth.vertices = scan.pose * face.vertices;
  scan.ground_truth.normals.resize (3, 0);
  LandmarkSet posed;
  for (const Landmark& landmark : face_landmarks)
    posed.add (landmark.name, scan.pose * landmark.position, landmark.vertex_index);
  const FaceFrame frame = faceFrameFromLandmarks (posed, kView);

  RangeScanner scanner;
  scanner.addSurface (scan.ground_truth, 0);
  if (occlusion) {
    SeededRandom lens_random = random;  // the lenses must sit in the rims drawn from the same state
    const TriangleMeshSearch skin (scan.ground_truth);
    scanner.addSurface (makeOccluder (*occlusion, frame, random, &skin), 1);
    if (*occlusion == Occlusion::Glasses)
      scanner.addSurface (makeGlassesLenses (frame, lens_random), 2);
  }

  // Pixel pitch: a coarse look first measures the face's projected area.
  const Eigen::Vector3d target = scan.pose * centre;
  const double coarse_pitch = 3.0;
  const RangeCamera coarse = RangeCamera::lookingAt (target, kView, Eigen::Vector3d::UnitY (), settings.camera_distance,
                                                     coarse_pitch, 160, 160);
  const RangeImage preview = scanner.scan (coarse);
  std::size_t face_pixels = 0;
  int min_row = coarse.rows, max_row = -1, min_col = coarse.cols, max_col = -1;
  for (std::size_t p = 0; p < preview.valid.size (); ++p)
    if (preview.valid[p]) {
      face_pixels += preview.part[p] == 0;
      const int r = static_cast<int> (p) / coarse.cols, c = static_cast<int> (p) % coarse.cols;
      min_row = std::min (min_row, r), max_row = std::max (max_row, r);
      min_col = std::min (min_col, c), max_col = std::max (max_col, c);
    }
  if (face_pixels == 0)
    throw InvalidInputError ("the face is not in front of the camera");
  const double area = static_cast<double> (face_pixels) * coarse_pitch * coarse_pitch;
  const double pitch = std::sqrt (area / settings.target_valid_points);
  const double margin = 4.0 * coarse_pitch;
  const double width = (max_col - min_col + 1) * coarse_pitch + 2 * margin;
  const double height = (max_row - min_row + 1) * coarse_pitch + 2 * margin;
  // Centre the fine image on the bounding box of the preview.
  const double cx = 0.5 * (min_col + max_col) - 0.5 * (coarse.cols - 1), cy = 0.5 * (min_row + max_row) - 0.5 * (coarse.rows - 1);
  const Eigen::Vector3d shifted = target + coarse.rotation.col (0) * (cx * coarse_pitch) + coarse.rotation.col (1) * (cy * coarse_pitch);
  const RangeCamera camera = RangeCamera::lookingAt (shifted, kView, Eigen::Vector3d::UnitY (), settings.camera_distance, pitch,
                                                     static_cast<int> (std::ceil (width / pitch)),
                                                     static_cast<int> (std::ceil (height / pitch)));
  RangeImage image = scanner.scan (camera);

  // Landmarks hidden by an occluder are absent, as in Bosphorus.
  for (const Landmark& landmark : posed) {
    const Eigen::Vector3d direction = landmark.position - camera.position;
    const auto hit = scanner.castRay (camera.position, direction);
    const bool hidden = hit && hit->part != 0 && hit->distance < direction.norm () - 1.0;
    if (!hidden)
      scan.landmarks.add (landmark);
  }

  // Glasses lenses return no data; everything else is measured, occluders included.
  for (std::size_t p = 0; p < image.valid.size (); ++p)
    if (image.valid[p] && image.part[p] == 2)
      image.valid[p] = 0;
  ScanNoise noise = settings.noise;
  std::vector<std::uint8_t> bumps;
  if (settings.facial_hair) {
    noise.bump_amplitude = settings.facial_hair_amplitude;
    bumps = beardRegion (image, frame);
  }
  applyScanNoise (image, camera, noise, random, bumps);
  for (std::size_t p = 0; p < image.valid.size (); ++p)
    scan.occluder_pixels += image.valid[p] && image.part[p] != 0;

  // Bosphorus layout: five planes, missing pixels marked by zmin in Z.
  BntScan& bnt = scan.bnt;
  bnt.rows = image.rows;
  bnt.cols = image.cols;
  bnt.zmin = kBackground;
  const Eigen::Index n = bnt.numPixels ();
  bnt.x = Eigen::ArrayXd::Constant (n, kBackground);
  bnt.y = Eigen::ArrayXd::Constant (n, kBackground);
  bnt.z = Eigen::ArrayXd::Constant (n, kBackground);
  bnt.u.resize (n);
  bnt.v.resize (n);
  for (Eigen::Index p = 0; p < n; ++p) {
    bnt.u[p] = (static_cast<double> (p % image.cols) + 0.5) / image.cols;
    bnt.v[p] = 1.0 - (static_cast<double> (p / image.cols) + 0.5) / image.rows;
    if (image.valid[static_cast<std::size_t> (p)]) {
      bnt.x[p] = image.points (0, p);
      bnt.y[p] = image.points (1, p);
      bnt.z[p] = image.points (2, p);
    }
  }
  return scan;
}

} // namespace mlwave
} // namespace pcl
