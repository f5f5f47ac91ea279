// mlw_fit end to end on the shipped sample scan, and its exit codes for bad input.
#include "mesh_holes.h"
#include "test_support.h"

#include <pcl/mlwave/template/face_openings.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/fit_result_io.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using namespace pcl::mlwave;
using pcl::mlwave::test::ScratchDir;
using pcl::mlwave::test::readAll;

const std::string kSample = MLW_SOURCE_DIR "/data/sample/bs000_E_HAPPY_0";

/** Runs a shell command; returns its exit status, with stderr captured in \a err_path. */
int
runTool (const std::string& command, const std::string& err_path)
{
  const int status = std::system ((command + " > /dev/null 2> " + err_path).c_str ());
  return WIFEXITED (status) ? WEXITSTATUS (status) : -1;
}

std::string
fitCommand (const std::string& scan, const std::string& landmarks, const std::string& output)
{
  return std::string (MLW_APPS_DIR) + "/mlw_fit --scan " + scan + " --landmarks " + landmarks + " --output " + output;
}

TEST (MlwFit, FitsTheShippedSampleCloseToItsGroundTruthAndWritesEveryOutput)
{
  ScratchDir dir;
  const std::string output = dir.file ("fit.ply");
  ASSERT_EQ (runTool (fitCommand (kSample + ".bnt.gz", kSample + ".lm3", output) + " --vertex-colour distance",
                      dir.file ("err.txt")),
             0)
    << readAll (dir.file ("err.txt"));
  const Mesh fit = loadMesh (output);
  EXPECT_EQ (fit.vertices.cols (), 129 * 193);
  EXPECT_GT (fit.faces.size (), 15000u);

  // A clean surface (--holes keep, the default): no hole but the template's eye and mouth openings, and every
  // vertex without data behind it (filled) flagged in the PLY's mask.
  const MultilinearWaveletModel model = loadModel (MLW_SOURCE_DIR "/models/default.mlw.gz");
  const FaceTemplate& face = model.getFaceTemplate ();
  const MaskRegions regions = maskRegions (face);
  ASSERT_EQ (fit.mask, face.mask ());
  const test::MeshHoles holes = test::meshHoles (face.grid (), fit);
  EXPECT_EQ (holes.holes.size (), 3u) << "two eyes and the mouth";
  for (const std::vector<Eigen::Index>& hole : holes.holes)
    for (Eigen::Index g : hole)
      ASSERT_TRUE (regions.openings[g]) << "a hole at grid vertex " << g << ", outside the eye and mouth openings";
  std::vector<std::uint8_t> in_faces (static_cast<std::size_t> (fit.vertices.cols ()), 0);
  for (int index : fit.faces.indices ())
    in_faces[static_cast<std::size_t> (index)] = 1;
  int filled_used = 0;
  for (Eigen::Index g = 0; g < fit.vertices.cols (); ++g)
    filled_used += in_faces[g] && fit.mask[g] ? 1 : 0;
  EXPECT_EQ (filled_used, regions.interior_filled) << "the nostrils, folds and rims are filled and flagged";
  const std::string header = readAll (output).substr (0, 600);
  for (const char* property : {"property uchar mask\n", "property float confidence\n", "property float scan_distance_mm\n",
                               "property uchar red\n"})
    EXPECT_NE (header.find (property), std::string::npos) << property << " in\n" << header;

  // Distance from the fitted face (vertices used by faces) to the ground-truth surface, in mm.
  std::vector<char> used (static_cast<std::size_t> (fit.vertices.cols ()), 0);
  for (int index : fit.faces.indices ())
    used[static_cast<std::size_t> (index)] = 1;
  Eigen::Matrix3Xd queries (3, std::count (used.begin (), used.end (), 1));
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < fit.vertices.cols (); ++i)
    if (used[static_cast<std::size_t> (i)])
      queries.col (k++) = fit.vertices.col (i);
  const Eigen::VectorXd errors = TriangleMeshSearch (loadMesh (kSample + "_gt.obj.gz")).distances (queries);
  std::vector<double> sorted (errors.data (), errors.data () + errors.size ());
  std::sort (sorted.begin (), sorted.end ());
  EXPECT_LT (sorted[sorted.size () / 2], 1.2) << "median error to the ground truth, mm";
  EXPECT_LT (sorted[sorted.size () * 9 / 10], 5.0) << "90th percentile, mm";

  const FitWeights weights = loadFitWeights (dir.file ("fit.weights.txt"));
  EXPECT_EQ (weights.identity.cols (), 129 * 193);
  const SimilarityTransform similarity = loadSimilarity (dir.file ("fit.transform.txt"));
  EXPECT_NEAR (similarity.scale, 1.0, 0.15);
  const std::string distances = readAll (dir.file ("fit.distances.csv"));
  EXPECT_EQ (distances.rfind ("vertex,row,col,distance_mm,correspondence\n0,0,0,", 0), 0u);
  EXPECT_EQ (std::count (distances.begin (), distances.end (), '\n'), 129 * 193 + 1);
  EXPECT_EQ (loadLandmarks (dir.file ("fit.landmarks.txt")).size (), 22u);
  const std::string report = readAll (dir.file ("fit.report.yaml"));
  EXPECT_NE (report.find ("landmarks_used: 22"), std::string::npos);
  EXPECT_NE (report.find ("passes:\n  - {stage: initialisation, level: 0"), std::string::npos);
  // One distance definition: exact, to the scan surface, every unmasked fitted vertex (19,506 on the default grid),
  // the count beyond tau and the coverage beside it; the pose was refined from the surface.
  EXPECT_NE (report.find ("scan_distance:\n  exact_surface: true\n  vertices: 19506\n"), std::string::npos) << report;
  EXPECT_NE (report.find ("  beyond_tau: "), std::string::npos);
  EXPECT_NE (report.find ("coverage:\n  face_with_correspondence: "), std::string::npos);
  EXPECT_NE (report.find ("similarity_refinements: 23\n"), std::string::npos);  // one per surface pass: 6 + 5 + 4 + 5 + 2 + 1
  // Nothing half-written is left behind.
  for (const auto& entry : std::filesystem::directory_iterator (dir.path ()))
    EXPECT_EQ (entry.path ().filename ().string ().find (".tmp"), std::string::npos) << entry.path ();
}

TEST (MlwFit, BadInputGivesAClearErrorAndExitCodeAndNoOutput)
{
  ScratchDir dir;
  const std::string output = dir.file ("fit.obj");
  const std::string err = dir.file ("err.txt");
  // A missing scan: exit 2, naming the file.
  EXPECT_EQ (runTool (fitCommand (dir.file ("missing.bnt"), kSample + ".lm3", output), err), 2);
  EXPECT_NE (readAll (err).find ("missing.bnt"), std::string::npos) << readAll (err);
  // An empty scan file: exit 2.
  const std::string empty = dir.write ("empty.ply", "");
  EXPECT_EQ (runTool (fitCommand (empty, kSample + ".lm3", output), err), 2);
  EXPECT_NE (readAll (err).find ("empty.ply"), std::string::npos) << readAll (err);
  // Too few landmarks: exit 3, saying how many are needed.
  const std::string few = dir.write ("few.txt", "nose_tip 0 0 0\nchin_middle 0 -60 0\n");
  EXPECT_EQ (runTool (fitCommand (kSample + ".bnt.gz", few, output), err), 3);
  EXPECT_NE (readAll (err).find ("at least 4 landmarks"), std::string::npos) << readAll (err);
  // Landmarks of another scan, far from this surface: exit 3, naming them.
  const std::string far = dir.write ("far.txt", "nose_tip 500 0 0\nchin_middle 500 -60 0\neye_left_outer_corner 545 40 -20\n"
                                                "eye_right_outer_corner 455 40 -20\nmouth_left_corner 525 -35 -10\n");
  EXPECT_EQ (runTool (fitCommand (kSample + ".bnt.gz", far, output), err), 3);
  EXPECT_NE (readAll (err).find ("nose_tip"), std::string::npos) << readAll (err);
  EXPECT_NE (readAll (err).find ("from every scan point"), std::string::npos) << readAll (err);
  // A config with an unknown key: exit 2, naming the key.
  const std::string config = dir.write ("bad.yaml", "fit:\n  rho_s: 100\n");
  EXPECT_EQ (runTool (fitCommand (kSample + ".bnt.gz", kSample + ".lm3", output) + " --config " + config, err), 2);
  EXPECT_NE (readAll (err).find ("fit.rho_s"), std::string::npos) << readAll (err);
  // An unknown hole mode: a usage error; colours for a format without them: exit 3 before the fit.
  EXPECT_EQ (runTool (fitCommand (kSample + ".bnt.gz", kSample + ".lm3", output) + " --holes open", err), 1);
  EXPECT_NE (readAll (err).find ("--holes"), std::string::npos) << readAll (err);
  EXPECT_EQ (runTool (fitCommand (kSample + ".bnt.gz", kSample + ".lm3", output) + " --vertex-colour distance", err), 3);
  EXPECT_NE (readAll (err).find ("needs a .ply output"), std::string::npos) << readAll (err);
  EXPECT_FALSE (std::filesystem::exists (output));
}

TEST (MlwFit, ACentimetreScanIsRecognisedAndConvertedWithUnitAuto)
{
  ScratchDir dir;
  Mesh scan = loadMesh (kSample + ".bnt.gz");
  scan.vertices /= 10.0;
  saveMesh (dir.file ("cm.ply"), scan);
  LandmarkSet landmarks;
  for (const Landmark& landmark : loadLandmarks (kSample + ".lm3"))
    landmarks.add (landmark.name, landmark.position / 10.0);
  saveLandmarks (dir.file ("cm.lm3"), landmarks);
  const std::string quick = dir.write ("quick.yaml", "fit:\n  landmark_passes: 1\n  surface_passes: [1, 1, 1, 1, 1, 1]\n");
  const std::string err = dir.file ("err.txt");
  ASSERT_EQ (runTool (fitCommand (dir.file ("cm.ply"), dir.file ("cm.lm3"), dir.file ("fit.ply")) + " --unit auto --config " + quick,
                      err), 0) << readAll (err);
  EXPECT_NE (readAll (err).find ("look like cm"), std::string::npos) << readAll (err);
  EXPECT_NE (readAll (err).find ("converted"), std::string::npos) << readAll (err);
  // The output is in mm, over the scan converted to mm: a face about 10 cm wide and more.
  const Mesh fit = loadMesh (dir.file ("fit.ply"));
  const double width = fit.vertices.row (0).maxCoeff () - fit.vertices.row (0).minCoeff ();
  EXPECT_GT (width, 100.0);
  EXPECT_LT (width, 400.0);
  EXPECT_NEAR (loadSimilarity (dir.file ("fit.transform.txt")).scale, 1.0, 0.15);
}

const char* kQuickConfig = "fit:\n  landmark_passes: 1\n  surface_passes: [1, 1, 1, 1, 1, 1]\n";

/** The names in \a folder, sorted. */
std::vector<std::string>
entries (const std::filesystem::path& folder)
{
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator (folder))
    names.push_back (entry.path ().filename ().string ());
  std::sort (names.begin (), names.end ());
  return names;
}

TEST (MlwFit, EveryOutputPathIsCheckedBeforeTheFit)
{
  ScratchDir dir;
  const std::string err = dir.file ("err.txt");
  const auto fitTo = [&] (const std::string& output) {
    return runTool (fitCommand (kSample + ".bnt.gz", kSample + ".lm3", output), err);
  };
  // An unknown mesh format: refused at once, listing the formats, and nothing written.
  EXPECT_EQ (fitTo (dir.file ("out/fit.xyz")), 3);
  EXPECT_NE (readAll (err).find ("fit.xyz: unknown mesh format '.xyz'; write one of .obj, .ply, .off, .wrl, .pcd"),
             std::string::npos) << readAll (err);
  EXPECT_FALSE (std::filesystem::exists (dir.file ("out")));
  // The mesh path is a folder, or a sidecar's path is.
  std::filesystem::create_directories (dir.file ("folder.obj"));
  EXPECT_EQ (fitTo (dir.file ("folder.obj")), 3);
  EXPECT_NE (readAll (err).find ("folder.obj: is a folder"), std::string::npos) << readAll (err);
  std::filesystem::create_directories (dir.file ("fit.report.yaml"));
  EXPECT_EQ (fitTo (dir.file ("fit.obj")), 3);
  EXPECT_NE (readAll (err).find ("fit.report.yaml: is a folder"), std::string::npos) << readAll (err);
  // The folder is a file.
  dir.write ("file.txt", "x");
  EXPECT_EQ (fitTo (dir.file ("file.txt/fit.obj")), 3);
  EXPECT_NE (readAll (err).find ("is not a folder"), std::string::npos) << readAll (err);
  // A folder without write permission (root may write anywhere, so only checked for other users).
  if (::geteuid () != 0) {
    std::filesystem::create_directories (dir.file ("locked"));
    std::filesystem::permissions (dir.file ("locked"), std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
    EXPECT_EQ (fitTo (dir.file ("locked/fit.obj")), 3);
    EXPECT_NE (readAll (err).find ("cannot be written"), std::string::npos) << readAll (err);
    std::filesystem::permissions (dir.file ("locked"), std::filesystem::perms::owner_all);
  }
  EXPECT_EQ (entries (dir.path ()), (std::vector<std::string> {"err.txt", "file.txt", "fit.report.yaml", "folder.obj"}));
}

TEST (MlwFit, AnInterruptedRunNeverLeavesAMeshBesideAnotherRunsSidecars)
{
  ScratchDir dir;
  const std::string err = dir.file ("err.txt");
  const std::string config = dir.write ("quick.yaml", kQuickConfig);
  const std::string fit = fitCommand (kSample + ".bnt.gz", kSample + ".lm3", dir.file ("out/fit.obj")) + " -q --config " + config;
  ASSERT_EQ (runTool (fit, err), 0) << readAll (err);
  EXPECT_EQ (readAll (err).find ("misspelled"), std::string::npos) << "the sample's labels are all known\n" << readAll (err);
  const std::string first_report = readAll (dir.file ("out/fit.report.yaml"));
  EXPECT_EQ (first_report.find ("max_correspondence_distance: 8\n"), std::string::npos) << first_report;

  // A rerun with other settings, killed after two of its six files are in place: the old mesh went first.
  runTool (fit + " --max-distance 8 --stop-after-files 2", err);
  EXPECT_FALSE (std::filesystem::exists (dir.file ("out/fit.obj")));
  EXPECT_EQ (readAll (dir.file ("out/fit.report.yaml")), first_report) << "the report is the fifth file, not yet replaced";
  // What the killed run left (its staging folder), and a temporary of a writer killed earlier still.
  const std::vector<std::string> killed = entries (dir.file ("out"));
  EXPECT_EQ (std::count_if (killed.begin (), killed.end (),
                            [] (const std::string& name) { return name.rfind (".fit.obj.set.tmp", 0) == 0; }),
             1);
  dir.write ("out/.fit.weights.txt.tmp12345", "half a file");

  // The next run completes the set and removes both.
  ASSERT_EQ (runTool (fit + " --max-distance 8", err), 0) << readAll (err);
  EXPECT_EQ (entries (dir.file ("out")), (std::vector<std::string> {"fit.distances.csv", "fit.landmarks.txt", "fit.obj", "fit.report.yaml",
                                                "fit.transform.txt", "fit.weights.txt"}));
  EXPECT_NE (readAll (dir.file ("out/fit.report.yaml")).find ("max_correspondence_distance: 8\n"), std::string::npos);
}

TEST (MlwFit, AMisspelledLandmarkLabelIsReportedWithTheLabelAndTheFile)
{
  ScratchDir dir;
  const std::string err = dir.file ("err.txt");
  std::string lm3 = pcl::mlwave::readFileBytes (kSample + ".lm3");
  const std::size_t chin = lm3.find ("Chin middle");
  ASSERT_NE (chin, std::string::npos);
  lm3.replace (chin, 11, "Chin midle");
  const std::string landmarks = dir.write ("typo.lm3", lm3);
  const std::string config = dir.write ("quick.yaml", kQuickConfig);
  ASSERT_EQ (runTool (fitCommand (kSample + ".bnt.gz", landmarks, dir.file ("fit.obj")) + " --config " + config, err), 0)
    << readAll (err);
  EXPECT_NE (readAll (err).find ("typo.lm3: landmark 'Chin midle' is not a bosphorus label of"), std::string::npos)
    << readAll (err);
  EXPECT_NE (readAll (dir.file ("fit.report.yaml")).find ("landmarks_used: 21"), std::string::npos);
  // (The shipped sample, with 22 known labels, gives no such warning: checked by the interrupted-run test.)
}

TEST (MlwFit, AScanWithTooFewPointsIsRefused)
{
  ScratchDir dir;
  const std::string err = dir.file ("err.txt");
  const std::string scan = dir.write ("three.off", "OFF\n3 1 0\n0 0 0\n50 0 0\n0 50 0\n3 0 1 2\n");
  EXPECT_EQ (runTool (fitCommand (scan, kSample + ".lm3", dir.file ("fit.obj")), err), 3);
  EXPECT_NE (readAll (err).find ("three.off: 3 points; a face scan to fit needs at least 100"), std::string::npos)
    << readAll (err);
  EXPECT_FALSE (std::filesystem::exists (dir.file ("fit.obj")));
}

} // namespace
