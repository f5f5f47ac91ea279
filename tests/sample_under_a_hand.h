#pragma once
// The shipped sample scan with a hand over its left eye, for the tests of fitting without landmarks under an
// occluder (mlw_fit --occluded, mlw_batch plan --occluded).

#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>

#include <Eigen/Core>

#include <cmath>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {
namespace test {

inline const std::string kSampleScan = MLW_SOURCE_DIR "/data/sample/bs000_E_HAPPY_0";

/** \brief The sample's annotated landmarks under template names. */
inline LandmarkSet
sampleLandmarks ()
{
  const LandmarkMapping mapping = loadLandmarkMapping (MLW_SOURCE_DIR "/launch_configs/landmarks/bosphorus.yaml");
  return mapping.apply (loadLandmarks (kSampleScan + ".lm3"), UnmappedLandmarks::Skip);
}

/** \brief The sample's points with those within \a radius (mm) of the left inner eye corner, across the sensor's z
  * axis, hidden, and a palm-and-forearm sheet (1.5 mm spacing, slightly curved) \a distance mm in front of the corner,
  * as mlw_synth's hands stand (their palms' fronts: 20 to 40 mm). A cloud: vertices only. */
inline Mesh
sampleUnderAHand (double radius = 35.0, double distance = 35.0)
{
  const Mesh sample = loadMesh (kSampleScan + ".bnt.gz");
  const Eigen::Vector3d corner = sampleLandmarks ().find ("eye_left_inner_corner")->position;
  std::vector<Eigen::Vector3d> kept;
  for (Eigen::Index i = 0; i < sample.vertices.cols (); ++i)
    if ((sample.vertices.col (i) - corner).head<2> ().norm () > radius)
      kept.push_back (sample.vertices.col (i));
  for (double u = -radius; u <= radius + 110.0; u += 1.5)
    for (double v = -radius; v <= radius; v += 1.5)
      if ((u < radius && u * u + v * v <= radius * radius) || (u >= radius && std::abs (v) <= 0.7 * radius))
        kept.push_back (corner + Eigen::Vector3d (u, v, distance - 0.004 * (u * u + v * v) / (1.0 + 0.004 * std::abs (u))));
  Mesh occluded;
  occluded.vertices.resize (3, static_cast<Eigen::Index> (kept.size ()));
  for (std::size_t i = 0; i < kept.size (); ++i)
    occluded.vertices.col (static_cast<Eigen::Index> (i)) = kept[i];
  return occluded;
}

} // namespace test
} // namespace mlwave
} // namespace pcl
