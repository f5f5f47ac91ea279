#pragma once

#include <pcl/mlwave/io/bnt_io.h>
#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/common/mesh.h>
#include <pcl/mlwave/synth/occluders.h>
#include <pcl/mlwave/synth/range_scanner.h>
#include <pcl/mlwave/synth/seeded_random.h>

#include <Eigen/Geometry>

#include <optional>

namespace pcl {
namespace mlwave {

/** \brief How a Bosphorus-like scan of a synthetic face is taken. */
struct ScanSettings
{
  double max_rotation_deg = 20.0;      ///< random pose: rotation angle about a random axis, up to this
  double max_translation = 30.0;       ///< mm per axis
  double max_scale_change = 0.03;      ///< similarity scale in [1 - s, 1 + s]
  double camera_distance = 700.0;      ///< mm, camera on +z looking along -z
  int target_valid_points = 35000;     ///< the pixel pitch is chosen to give about this many face points
  ScanNoise noise;
  bool facial_hair = false;            ///< rough bumps over the beard and moustache region
  double facial_hair_amplitude = 1.5;  ///< mm
};

/** \brief A simulated scan with its ground truth. */
struct SimulatedScan
{
  BntScan bnt;                          ///< the range image as Bosphorus stores it (mm, missing = zmin)
  LandmarkSet landmarks;                ///< the landmarks visible in the scan (occluded ones are absent)
  Mesh ground_truth;                    ///< the posed face surface the scan measures
  Eigen::Affine3d pose = Eigen::Affine3d::Identity ();  ///< face model -> scan coordinates (a similarity)
  double scale = 1.0;                   ///< the similarity's scale
  std::size_t occluder_pixels = 0;      ///< valid pixels that measured an occluder, not the face
};

/** \brief Scans \a face (mm) with landmarks \a face_landmarks (Bosphorus labels, on the unposed face): random
  * similarity pose, frontal range camera, scanner noise, and optionally an occluder in front of the face.
  *
  * The occluder is placed from the eye corners, nose tip and mouth corners ("Outer left eye corner", ...,
  * "Nose tip", "Left mouth corner", "Right mouth corner"). A landmark is dropped when an occluder hides it
  * from the camera, as in Bosphorus occlusion scans. Glasses lenses yield no data. Deterministic in \a random.
  */
SimulatedScan
simulateScan (const Mesh& face, const LandmarkSet& face_landmarks, std::optional<Occlusion> occlusion,
              const ScanSettings& settings, SeededRandom& random);

/** \brief A random similarity about \a centre within the limits of \a settings; \a scale receives its scale. */
Eigen::Affine3d
randomScanPose (const Eigen::Vector3d& centre, const ScanSettings& settings, SeededRandom& random, double& scale);

/** \brief As simulateScan, with the pose given (e.g. smooth head motion over a sequence). */
SimulatedScan
scanPosedFace (const Mesh& face, const LandmarkSet& face_landmarks, const Eigen::Affine3d& pose, double scale,
               std::optional<Occlusion> occlusion, const ScanSettings& settings, SeededRandom& random);

/** \brief The face frame (eye centres, nose tip, mouth centre) from Bosphorus-labelled landmarks. */
FaceFrame
faceFrameFromLandmarks (const LandmarkSet& landmarks, const Eigen::Vector3d& view);

} // namespace mlwave
} // namespace pcl
