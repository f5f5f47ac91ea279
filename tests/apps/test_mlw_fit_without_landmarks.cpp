// mlw_fit without --landmarks: the shipped sample turned and in cm is fitted with its pose, unit and landmarks found
// from the geometry; scans without a face exit with code 5 and write nothing.
#include "sample_under_a_hand.h"
#include "test_support.h"

#include <pcl/mlwave/io/fit_result_io.h>
#include <pcl/mlwave/fitting/similarity_estimation.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>

#include <Eigen/Geometry>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <sys/wait.h>

namespace {

using namespace pcl::mlwave;
using pcl::mlwave::test::ScratchDir;
using pcl::mlwave::test::readAll;

const std::string kSample = MLW_SOURCE_DIR "/data/sample/bs000_E_HAPPY_0";

int
runTool (const std::string& command, const std::string& err_path)
{
  const int status = std::system ((command + " > /dev/null 2> " + err_path).c_str ());
  return WIFEXITED (status) ? WEXITSTATUS (status) : -1;
}

std::string
fitCommand (const std::string& scan, const std::string& output)
{
  return std::string (MLW_APPS_DIR) + "/mlw_fit --scan " + scan + " --output " + output;
}

TEST (MlwFitWithoutLandmarks, FitsATurnedCentimetreScanAndWritesTheDetectedLandmarks)
{
  ScratchDir dir;
  // The sample in a frame of its own (yaw 40, pitch -25 degrees) and in cm, as another scanner might store it.
  const Eigen::Matrix3d turn = (Eigen::AngleAxisd (40.0 * M_PI / 180.0, Eigen::Vector3d::UnitY ()) *
                                Eigen::AngleAxisd (-25.0 * M_PI / 180.0, Eigen::Vector3d::UnitX ()))
                                 .toRotationMatrix ();
  Mesh scan = loadMesh (kSample + ".bnt.gz");
  scan.vertices = 0.1 * (turn * scan.vertices);
  scan.normals.resize (3, 0);
  saveMesh (dir.file ("turned_cm.ply"), scan);
  const std::string quick = dir.write ("quick.yaml", "fit:\n  surface_passes: [1, 1, 1, 1, 1, 1]\n");
  const std::string err = dir.file ("err.txt");
  ASSERT_EQ (runTool (fitCommand (dir.file ("turned_cm.ply"), dir.file ("fit.ply")) + " --unit auto --config " + quick +
                        " --landmarks-out " + dir.file ("detected.lm3"),
                      err),
             0)
    << readAll (err);
  EXPECT_NE (readAll (err).find ("spreads like a face in cm"), std::string::npos) << readAll (err);

  // The detected landmarks (mm, the turned frame) lie near the sample's annotated ones, turned the same way.
  const LandmarkSet detected = loadLandmarks (dir.file ("detected.lm3"));
  const LandmarkSet annotated = loadLandmarks (kSample + ".lm3");
  ASSERT_EQ (detected.size (), 22u);
  double sum = 0.0;
  for (const Landmark& landmark : annotated) {
    const Landmark* found = detected.find (landmark.name);
    ASSERT_NE (found, nullptr) << landmark.name;
    const double error = (found->position - turn * landmark.position).norm ();
    EXPECT_LT (error, 15.0) << landmark.name;
    sum += error;
  }
  EXPECT_LT (sum / 22.0, 5.0) << "mean detected landmark error, mm";
  // BASE.landmarks.txt holds every template landmark of the fitted face under template names.
  const LandmarkSet written = loadLandmarks (dir.file ("fit.landmarks.txt"));
  EXPECT_GE (written.size (), 22u);
  EXPECT_NE (written.find ("nose_tip"), nullptr);
  const SimilarityTransform similarity = loadSimilarity (dir.file ("fit.transform.txt"));
  EXPECT_NEAR (similarity.scale, 1.0, 0.05);
  const std::string report = readAll (dir.file ("fit.report.yaml"));
  EXPECT_NE (report.find ("pose:\n  found_by: automatic\n  method: \"automatic: "), std::string::npos) << report;
  EXPECT_NE (report.find ("  mean_face_coverage: "), std::string::npos);
  EXPECT_NE (report.find ("  hypotheses:\n    - {start: "), std::string::npos);
  // The close residual (what accepts an occluded face) is reported beside the robust one; the unoccluded sample's
  // is far under the 4 mm^2 acceptance.
  const std::size_t close = report.find ("\n  close_residual_mm2: ");
  ASSERT_NE (close, std::string::npos) << report;
  const double close_residual = std::stod (report.substr (close + 22));
  EXPECT_GT (close_residual, 0.0);
  EXPECT_LT (close_residual, 4.0);
  EXPECT_NE (report.find (", close_residual_mm2: ", close), std::string::npos) << "per hypothesis too";
  // The plain search takes the unoccluded sample: no occlusion-aware search ran.
  EXPECT_NE (report.find ("\n  occlusion_aware: false\n"), std::string::npos) << report;
}

/** \a n points drawn by \a draw, as a cloud file. */
std::string
cloudFile (ScratchDir& dir, const std::string& name, const std::function<Eigen::Vector3d (std::mt19937&)>& draw)
{
  std::mt19937 rng (11);
  Mesh mesh;
  mesh.vertices.resize (3, 6000);
  for (Eigen::Index i = 0; i < mesh.vertices.cols (); ++i)
    mesh.vertices.col (i) = draw (rng);
  saveMesh (dir.file (name), mesh);
  return dir.file (name);
}

TEST (MlwFitWithoutLandmarks, AScanWithoutAFaceExitsWithCodeFiveAndWritesNothing)
{
  ScratchDir dir;
  std::uniform_real_distribution<double> unit (-1.0, 1.0);
  std::normal_distribution<double> normal;
  const std::vector<std::string> scans = {
    cloudFile (dir, "plane.ply", [&] (std::mt19937& rng) { return Eigen::Vector3d (90 * unit (rng), 110 * unit (rng), 0.0); }),
    cloudFile (dir, "sphere.ply",
               [&] (std::mt19937& rng) {
                 return Eigen::Vector3d (100.0 * Eigen::Vector3d (normal (rng), normal (rng), std::abs (normal (rng))).normalized ());
               }),
    cloudFile (dir, "random.ply",
               [&] (std::mt19937& rng) { return Eigen::Vector3d (80 * unit (rng), 100 * unit (rng), 50 * unit (rng)); })};
  const std::string err = dir.file ("err.txt");
  for (const std::string& scan : scans) {
    EXPECT_EQ (runTool (fitCommand (scan, dir.file ("fit.obj")), err), 5) << scan << ": " << readAll (err);
    EXPECT_NE (readAll (err).find (scan + ": no face found"), std::string::npos) << readAll (err);
    EXPECT_FALSE (std::filesystem::exists (dir.file ("fit.obj")));
    EXPECT_FALSE (std::filesystem::exists (dir.file ("fit.report.yaml")));
  }
  // Detected landmarks cannot be written as BU .bnd: refused before any work, naming the file.
  EXPECT_EQ (runTool (fitCommand (kSample + ".bnt.gz", dir.file ("fit.obj")) + " --landmarks-out " + dir.file ("x.bnd"), err), 3);
  EXPECT_NE (readAll (err).find ("x.bnd: detected landmarks cannot be written as BU .bnd"), std::string::npos) << readAll (err);
  // The exit code is documented.
  const std::string help = dir.file ("help.txt");
  std::system ((std::string (MLW_APPS_DIR) + "/mlw_fit --help > " + help + " 2>&1").c_str ());
  EXPECT_NE (readAll (help).find ("no face exits with code 5"), std::string::npos) << readAll (help);
}

TEST (MlwFitWithoutLandmarks, TheConfigsInitialisationSectionSetsWhatTheSearchAccepts)
{
  // The shipped sample is found with 88.7 % of the mean face within 3 mm; a config demanding 99 % refuses it (exit 5,
  // the limit named, nothing written), so the section reaches mlw_fit's search.
  ScratchDir dir;
  const std::string strict = dir.write ("strict.yaml", "initialisation:\n  min_coverage: 0.99\n");
  const std::string err = dir.file ("err.txt");
  EXPECT_EQ (runTool (fitCommand (kSample + ".bnt.gz", dir.file ("fit.obj")) + " --config " + strict, err), 5) << readAll (err);
  EXPECT_NE (readAll (err).find ("no face found: mean face at its best pose: 88.7 % within 3.0 mm"), std::string::npos)
    << readAll (err);
  EXPECT_NE (readAll (err).find ("(a face: at least 99 %"), std::string::npos) << readAll (err);
  EXPECT_FALSE (std::filesystem::exists (dir.file ("fit.obj")));
}

TEST (MlwFitWithoutLandmarks, UnderAHandTheFaceIsFoundWithOccludedAndRefusedWithout)
{
  // The sample with a hand over its left eye (tests/sample_under_a_hand.h).
  ScratchDir dir;
  const LandmarkSet annotated = pcl::mlwave::test::sampleLandmarks ();
  const Mesh occluded = pcl::mlwave::test::sampleUnderAHand ();
  saveMesh (dir.file ("hand.ply"), occluded);
  const std::string quick = dir.write ("quick.yaml", "fit:\n  surface_passes: [1, 1, 1, 1, 1, 1]\n");
  const std::string err = dir.file ("err.txt");
  const std::string command = fitCommand (dir.file ("hand.ply"), dir.file ("fit.obj")) + " --config " + quick;
  // The plain search is pulled onto the hand and refuses the scan (exit 5, nothing written) ...
  EXPECT_EQ (runTool (command, err), 5) << readAll (err);
  EXPECT_NE (readAll (err).find ("no face found"), std::string::npos) << readAll (err);
  EXPECT_FALSE (std::filesystem::exists (dir.file ("fit.obj")));
  // ... --occluded searches again with the face allowed to hide behind the hand, and finds it.
  ASSERT_EQ (runTool (command + " --occluded", err), 0) << readAll (err);
  const std::string report = readAll (dir.file ("fit.report.yaml"));
  EXPECT_NE (report.find ("\n  occlusion_aware: true\n"), std::string::npos) << report;
  EXPECT_NE (report.find ("(occlusion-aware, after no face found"), std::string::npos) << report;
  // The pose is the unoccluded face's: the fit's similarity within 4 degrees of the one the annotated landmarks give
  // the mean face (measured: 3.1; the unoccluded sample's own is a few degrees off it too), its scale within 3 % (0.98).
  const MultilinearWaveletModel model = loadModel (MLW_SOURCE_DIR "/models/default.mlw.gz");
  const SimilarityTransform truth =
    SimilarityEstimation::estimate (model.getFaceTemplate ().landmarkPositions (model.meanShape ()), annotated).transform;
  const SimilarityTransform found = loadSimilarity (dir.file ("fit.transform.txt"));
  const Eigen::AngleAxisd apart (truth.rotation.transpose () * found.rotation);
  EXPECT_LT (apart.angle () * 180.0 / M_PI, 4.0);
  EXPECT_NEAR (found.scale / truth.scale, 1.0, 0.03);
}

} // namespace
