#include <pcl/mlwave/synth/ict_face_kit.h>
#include <pcl/mlwave/synth/scan_simulator.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include "test_support.h"

#include <algorithm>

using namespace pcl::mlwave;

namespace {
/** The ICT neutral face with the seven Bosphorus labels the simulator places occluders from
  * (ICT Multi-PIE vertices; the subject's left is +x in ICT). */
struct IctFace
{
  Mesh mesh;
  LandmarkSet landmarks;
};

IctFace
ictFace ()
{
  IctFaceKit::Options options;
  options.identity_modes = 0;
  options.expressions = {"jawOpen"};
  const IctFaceKit kit = IctFaceKit::load (MLW_ICT_DIR, options);
  IctFace face {kit.getNeutral (), {}};
  const int multipie[68] = {1225, 1888, 1052, 367,  1719, 1722, 2199, 1447, 966,  3661, 4390, 3927, 3924, 2608,
                            3272, 4088, 3443, 268,  493,  1914, 2044, 1401, 3615, 4240, 4114, 2734, 2509, 978,
                            4527, 4942, 4857, 1140, 2075, 1147, 4269, 3360, 1507, 1542, 1537, 1528, 1518, 1511,
                            3742, 3751, 3756, 3721, 3725, 3732, 5708, 5695, 2081, 0,    4275, 6200, 6213, 6346,
                            6461, 5518, 5957, 5841, 5702, 5711, 5533, 6216, 6207, 6470, 5517, 5966};
  const std::pair<const char*, int> bosphorus[] = {
    {"Outer left eye corner", 45}, {"Inner left eye corner", 42}, {"Inner right eye corner", 39},
    {"Outer right eye corner", 36}, {"Nose tip", 30}, {"Left mouth corner", 54}, {"Right mouth corner", 48}};
  for (const auto& [name, point] : bosphorus)
    face.landmarks.add (name, face.mesh.vertices.col (multipie[point]), multipie[point]);
  return face;
}
} // namespace

TEST (ScanSimulator, NoisyScanHasAboutTargetPointsNearTheGroundTruth)
{
  if (!test::haveIct ())
    GTEST_SKIP () << "ICT-FaceKit not found";
  const IctFace face = ictFace ();
  ScanSettings settings;
  settings.noise.outlier_fraction = 0.0;
  SeededRandom random (21);
  const SimulatedScan scan = simulateScan (face.mesh, face.landmarks, std::nullopt, settings, random);
  const Mesh cloud = bntToMesh (scan.bnt, false);
  EXPECT_NEAR (static_cast<double> (cloud.numVertices ()), 35000.0, 0.2 * 35000.0);
  EXPECT_EQ (scan.landmarks.size (), 7u);
  EXPECT_GT (scan.scale, 0.96);
  EXPECT_LT (scan.scale, 1.04);
  // Every measured point lies on the posed face up to the depth noise (sigma 0.3 mm).
  const TriangleMeshSearch truth (scan.ground_truth);
  Eigen::VectorXd distances = truth.distances (cloud.vertices);
  std::sort (distances.data (), distances.data () + distances.size ());
  EXPECT_LT (distances[distances.size () / 2], 0.35);
  EXPECT_LT (distances[static_cast<Eigen::Index> (0.99 * distances.size ())], 1.5);
  // The posed landmarks sit on the posed surface.
  for (const Landmark& landmark : scan.landmarks)
    EXPECT_LT (truth.closestPoint (landmark.position).distance, 1e-6) << landmark.name;
}

TEST (ScanSimulator, HandOverTheEyesHidesTheEyeLandmarksAndMeasuresTheHand)
{
  if (!test::haveIct ())
    GTEST_SKIP () << "ICT-FaceKit not found";
  const IctFace face = ictFace ();
  SeededRandom random (22);
  const SimulatedScan scan = simulateScan (face.mesh, face.landmarks, Occlusion::Eye, ScanSettings (), random);
  EXPECT_FALSE (scan.landmarks.contains ("Outer left eye corner"));
  EXPECT_FALSE (scan.landmarks.contains ("Inner right eye corner"));
  EXPECT_TRUE (scan.landmarks.contains ("Left mouth corner"));
  EXPECT_GT (scan.occluder_pixels, 2000u);
}

TEST (ScanSimulator, SameSeedGivesByteIdenticalBnt)
{
  if (!test::haveIct ())
    GTEST_SKIP () << "ICT-FaceKit not found";
  const IctFace face = ictFace ();
  SeededRandom a (5), b (5), c (6);
  ScanSettings settings;
  settings.target_valid_points = 8000;
  const std::string first = formatBnt (simulateScan (face.mesh, face.landmarks, Occlusion::Glasses, settings, a).bnt);
  EXPECT_EQ (first, formatBnt (simulateScan (face.mesh, face.landmarks, Occlusion::Glasses, settings, b).bnt));
  EXPECT_NE (first, formatBnt (simulateScan (face.mesh, face.landmarks, Occlusion::Glasses, settings, c).bnt));
  EXPECT_EQ (formatBnt (parseBnt (first, "scan.bnt")), first);
}
