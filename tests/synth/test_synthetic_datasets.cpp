#include <pcl/mlwave/template/ict_face_template.h>
#include <pcl/mlwave/io/bnd_io.h>
#include <pcl/mlwave/io/bnt_io.h>
#include <pcl/mlwave/io/lm3_io.h>
#include <pcl/mlwave/io/obj_io.h>
#include <pcl/mlwave/io/wrl_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>
#include <pcl/mlwave/synth/synthetic_dataset_config.h>
#include <pcl/mlwave/synth/synthetic_datasets.h>
#include <pcl/mlwave/synth/training_database.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include "test_support.h"

#include <algorithm>
#include <filesystem>
#include <map>
#include <sstream>

using namespace pcl::mlwave;
namespace fs = std::filesystem;

namespace {
std::string
launchConfigs ()
{
  return std::string (MLW_SOURCE_DIR) + "/launch_configs";
}

/** Every file under \a root, relative path -> bytes. */
std::map<std::string, std::string>
readTree (const fs::path& root)
{
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator (root))
    if (entry.is_regular_file ())
      files[fs::relative (entry.path (), root).generic_string ()] = test::readAll (entry.path ().string ());
  return files;
}

/** The relative paths of two trees that differ (missing on one side or with other bytes). */
std::vector<std::string>
differences (const std::map<std::string, std::string>& a, const std::map<std::string, std::string>& b)
{
  std::vector<std::string> paths;
  for (const auto& [path, bytes] : a)
    if (!b.count (path) || b.at (path) != bytes)
      paths.push_back (path);
  for (const auto& [path, bytes] : b)
    if (!a.count (path))
      paths.push_back (path);
  return paths;
}

std::size_t
countWithSuffix (const std::map<std::string, std::string>& files, const std::string& suffix)
{
  return static_cast<std::size_t> (std::count_if (files.begin (), files.end (), [&] (const auto& file) {
    return file.first.size () >= suffix.size () && file.first.compare (file.first.size () - suffix.size (), suffix.size (), suffix) == 0;
  }));
}

std::vector<std::string>
csvLines (const std::string& text)
{
  std::vector<std::string> lines;
  std::istringstream stream (text);
  for (std::string line; std::getline (stream, line);)
    lines.push_back (line);
  return lines;
}

std::vector<std::string>
csvFields (const std::string& line)
{
  std::vector<std::string> fields;
  std::istringstream stream (line);
  for (std::string field; std::getline (stream, field, ',');)
    fields.push_back (field);
  return fields;
}

int
templateVertex (const std::string& name)
{
  for (const IctLandmark& landmark : ictLandmarks ())
    if (landmark.name == name)
      return landmark.vertex;
  return -1;
}

/** The sorted distances of the valid .bnt points to \a truth. */
Eigen::VectorXd
sortedDistances (const BntScan& scan, const Mesh& truth)
{
  const Mesh cloud = bntToMesh (scan, false);
  Eigen::VectorXd distances = TriangleMeshSearch (truth).distances (cloud.vertices);
  std::sort (distances.data (), distances.data () + distances.size ());
  return distances;
}

double
quantile (const Eigen::VectorXd& sorted, double q)
{
  return sorted[static_cast<Eigen::Index> (q * static_cast<double> (sorted.size () - 1))];
}

constexpr int kModes = 10;

class SyntheticDatasets : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite ()
  {
    if (!test::haveIct ())
      return;
    SyntheticConfig config = defaultSyntheticConfig ("database", launchConfigs ());
    config.paths.ict_dir = MLW_ICT_DIR;
    // 10 of the 100 identity modes: the generators work the same, and loading takes a fifth of the time.
    source_ = new SyntheticFaceSource (SyntheticFaceSource::load (config.paths, ExpressionCoupling::IdentityDependent, kModes));
  }

  static void
  TearDownTestSuite ()
  {
    delete source_;
    source_ = nullptr;
  }

  void
  SetUp () override
  {
    if (!source_)
      GTEST_SKIP () << "ICT-FaceKit not found";
  }

  static SyntheticFaceSource* source_;
};

SyntheticFaceSource* SyntheticDatasets::source_ = nullptr;
} // namespace

TEST_F (SyntheticDatasets, DatabaseIsByteIdenticalForASeedWhateverTheThreadsAndDiffersForAnother)
{
  test::ScratchDir a, b, c;
  DatabaseOptions options;
  options.count = 2;
  options.seed = 7;
  options.out_dir = a.path ().string ();
  options.threads = 1;
  const SyntheticRunSummary summary = generateDatabase (*source_, options);
  options.out_dir = b.path ().string ();
  options.threads = 2;
  generateDatabase (*source_, options);
  const auto first = readTree (a.path ()), second = readTree (b.path ());
  EXPECT_EQ (summary.items, 50u);
  EXPECT_EQ (summary.files, first.size ());
  EXPECT_EQ (first.size (), 2u * 25u * 2u + 3u);  // .wrl + .bnd per face, identities.csv, generation.yaml, manifest.csv
  EXPECT_TRUE (differences (first, second).empty ()) << differences (first, second).front ();

  options.out_dir = c.path ().string ();
  options.seed = 8;
  options.count = 1;
  generateDatabase (*source_, options);
  const auto other = readTree (c.path ());
  EXPECT_NE (other.at ("F0001/F0001_HA03WH_F3D.wrl"), first.at ("F0001/F0001_HA03WH_F3D.wrl"));
  EXPECT_NE (other.at ("F0001/F0001_NE00WH_F3D.bnd"), first.at ("F0001/F0001_NE00WH_F3D.bnd"));
}

TEST_F (SyntheticDatasets, DatabaseReadsBackInTheBu3dfeLayoutWithTemplateLandmarksThroughTheBndTable)
{
  test::ScratchDir out;
  DatabaseOptions options;
  options.count = 2;
  options.seed = 11;
  options.out_dir = out.path ().string ();
  generateDatabase (*source_, options);
  const auto files = readTree (out.path ());
  for (const char* subject : {"F0001/", "F0002/"}) {
    EXPECT_EQ (std::count_if (files.begin (), files.end (), [&] (const auto& f) { return f.first.rfind (subject, 0) == 0 && f.first.size () > 4 && f.first.substr (f.first.size () - 4) == ".wrl"; }), 25);
  }
  const LandmarkMapping bnd_table = loadLandmarkMapping (launchConfigs () + "/landmarks/bu3dfe_bnd.yaml");
  const Mesh& neutral = source_->kit->getNeutral ();
  for (const std::string& label : source_->recipes.bu3dfeLabels ()) {
    const std::string stem = out.file ("F0002/F0002_" + label + "WH_F3D");
    const Mesh mesh = loadWrl (stem + ".wrl");
    ASSERT_EQ (mesh.numVertices (), neutral.numVertices ()) << label;
    ASSERT_EQ (mesh.faces, neutral.faces) << label;
    const LandmarkSet rows = loadBnd (stem + ".bnd");
    ASSERT_EQ (rows.size (), 83u) << label;
    for (const Landmark& row : rows) {
      ASSERT_GE (row.vertex_index, 0);
      EXPECT_EQ (row.position, mesh.vertices.col (row.vertex_index)) << label << " row " << row.name;
    }
    // Through the BU table, the rows are the template landmarks of this face.
    const LandmarkSet named = bnd_table.apply (rows);
    ASSERT_EQ (named.size (), 12u);
    for (const Landmark& landmark : named)
      EXPECT_EQ (landmark.position, mesh.vertices.col (templateVertex (landmark.name))) << landmark.name;
  }
  // The neutral is identity 1 of the seed (N(0,1) coefficients), to the written precision; HA04 is not the neutral.
  const Eigen::Matrix3Xd expected = source_->kit->identityShape (syntheticIdentityCoefficients (11, 1, kModes));
  const Mesh written = loadWrl (out.file ("F0002/F0002_NE00WH_F3D.wrl"));
  EXPECT_LT ((written.vertices - expected).cwiseAbs ().maxCoeff (), 0.51e-4);
  EXPECT_GT ((loadWrl (out.file ("F0002/F0002_HA04WH_F3D.wrl")).vertices - expected).colwise ().norm ().maxCoeff (), 3.0);

  const std::vector<std::string> manifest = csvLines (files.at ("manifest.csv"));
  ASSERT_EQ (manifest.size (), 51u);
  EXPECT_EQ (manifest[0], "mesh,landmarks,subject,identity_index,expression,code,level,fraction");
  EXPECT_EQ (manifest[1], "F0001/F0001_NE00WH_F3D.wrl,F0001/F0001_NE00WH_F3D.bnd,F0001,0,Neutral,NE,00,0");
  EXPECT_EQ (manifest[50], "F0002/F0002_SU04WH_F3D.wrl,F0002/F0002_SU04WH_F3D.bnd,F0002,1,Surprise,SU,04,1");
  const std::vector<std::string> identities = csvLines (files.at ("identities.csv"));
  ASSERT_EQ (identities.size (), 3u);
  EXPECT_EQ (csvFields (identities[2]).size (), 2u + kModes);
  EXPECT_DOUBLE_EQ (std::stod (csvFields (identities[2])[2]), syntheticIdentityCoefficients (11, 1, kModes)[0]);
}

TEST_F (SyntheticDatasets, AdditiveCouplingAddsTheGenericDeltaAndKeepsTheNeutral)
{
  test::ScratchDir dependent, additive;
  DatabaseOptions options;
  options.count = 1;
  options.seed = 4;
  options.out_dir = dependent.path ().string ();
  generateDatabase (*source_, options);
  SyntheticFaceSource plain = *source_;
  plain.generator = std::make_shared<const FaceGenerator> (source_->kit, ExpressionCoupling::Additive);
  options.out_dir = additive.path ().string ();
  generateDatabase (plain, options);
  EXPECT_EQ (test::readAll (dependent.file ("F0001/F0001_NE00WH_F3D.wrl")), test::readAll (additive.file ("F0001/F0001_NE00WH_F3D.wrl")));
  const Mesh transferred = loadWrl (dependent.file ("F0001/F0001_HA04WH_F3D.wrl"));
  const Mesh added = loadWrl (additive.file ("F0001/F0001_HA04WH_F3D.wrl"));
  const Eigen::Matrix3Xd expected = source_->kit->identityShape (syntheticIdentityCoefficients (4, 0, kModes)) +
                                    source_->generator->expressionDelta (source_->recipes.blendWeights ("HA", 1.0));
  EXPECT_LT ((added.vertices - expected).cwiseAbs ().maxCoeff (), 0.51e-4);
  EXPECT_GT ((transferred.vertices - expected).colwise ().norm ().maxCoeff (), 0.05);
  EXPECT_NE (test::readAll (additive.file ("generation.yaml")).find ("coupling: additive"), std::string::npos);
}

TEST_F (SyntheticDatasets, NoisyScansHaveAbout35kPointsOnTheirGroundTruthAndAllLabels)
{
  test::ScratchDir a, b;
  ScanSetOptions options;
  options.count = 1;
  options.seed = 3;
  options.out_dir = a.path ().string ();
  options.facial_hair_fraction = 0.0;  // beard bumps stand off the skin by design
  generateScans (*source_, options);
  const auto files = readTree (a.path ());
  EXPECT_EQ (countWithSuffix (files, ".bnt"), 7u);
  EXPECT_EQ (countWithSuffix (files, ".lm3"), 7u);
  EXPECT_EQ (countWithSuffix (files, "_gt.obj"), 7u);
  const std::vector<std::string> manifest = csvLines (files.at ("manifest.csv"));
  ASSERT_EQ (manifest.size (), 8u);
  const LandmarkMapping bosphorus = loadLandmarkMapping (launchConfigs () + "/landmarks/bosphorus.yaml");
  for (const char* name : {"bs000_N_N_0", "bs000_E_ANGER_0", "bs000_E_DISGUST_0", "bs000_E_FEAR_0", "bs000_E_HAPPY_0",
                           "bs000_E_SADNESS_0", "bs000_E_SURPRISE_0"}) {
    const std::string stem = a.file (std::string ("bs000/") + name);
    const BntScan scan = loadBnt (stem + ".bnt");
    EXPECT_NEAR (static_cast<double> (scan.numValid ()), 35000.0, 3500.0) << name;
    EXPECT_EQ (scan.image_file, std::string (name) + ".png");
    const Mesh truth = loadObj (stem + "_gt.obj");
    ASSERT_EQ (truth.numVertices (), source_->kit->getNeutral ().numVertices ());
    // The points lie on the ground truth up to the depth noise (sigma 0.3 mm; median |N(0, 0.3)| = 0.2 mm).
    const Eigen::VectorXd distances = sortedDistances (scan, truth);
    EXPECT_LT (quantile (distances, 0.5), 0.3) << name;
    EXPECT_GT (quantile (distances, 0.5), 0.1) << name;
    EXPECT_LT (quantile (distances, 0.99), 1.5) << name;
    // All 22 labels, in the table's order, each exactly the posed vertex of its template landmark.
    const LandmarkSet labels = loadLm3 (stem + ".lm3");
    ASSERT_EQ (labels.size (), 22u) << name;
    for (std::size_t k = 0; k < labels.size (); ++k) {
      EXPECT_EQ (labels[k].name, bosphorus.entries ()[k].first);
      EXPECT_EQ (labels[k].position, truth.vertices.col (templateVertex (bosphorus.entries ()[k].second))) << labels[k].name;
    }
  }
  // The same seed again, on another thread count: the same bytes.
  options.out_dir = b.path ().string ();
  options.threads = 1;
  generateScans (*source_, options);
  const auto again = readTree (b.path ());
  EXPECT_TRUE (differences (files, again).empty ()) << differences (files, again).front ();
}

TEST_F (SyntheticDatasets, OccludedScansDropTheLabelsTheirOccluderHides)
{
  test::ScratchDir a, b;
  ScanSetOptions options;
  options.set = ScanSet::Occluded;
  options.count = 1;
  options.seed = 5;
  options.out_dir = a.path ().string ();
  generateScans (*source_, options);
  const auto files = readTree (a.path ());
  EXPECT_EQ (countWithSuffix (files, ".bnt"), 4u);
  const LandmarkSet eye = loadLm3 (a.file ("bs000/bs000_O_EYE_0.lm3"));
  for (const char* label : {"Outer left eye corner", "Inner left eye corner", "Inner right eye corner", "Outer right eye corner"})
    EXPECT_FALSE (eye.contains (label)) << label;
  EXPECT_TRUE (eye.contains ("Chin middle"));
  const LandmarkSet mouth = loadLm3 (a.file ("bs000/bs000_O_MOUTH_0.lm3"));
  for (const char* label : {"Left mouth corner", "Right mouth corner", "Upper lip outer middle", "Lower lip outer middle"})
    EXPECT_FALSE (mouth.contains (label)) << label;
  EXPECT_TRUE (mouth.contains ("Inner left eye corner") && mouth.contains ("Inner right eye corner"));
  // The hand is measured: more valid pixels than the face alone gives, some far off the ground truth.
  const BntScan hand = loadBnt (a.file ("bs000/bs000_O_EYE_0.bnt"));
  const Eigen::VectorXd distances = sortedDistances (hand, loadObj (a.file ("bs000/bs000_O_EYE_0_gt.obj")));
  EXPECT_GT (quantile (distances, 0.95), 5.0);
  const std::vector<std::string> manifest = csvLines (files.at ("manifest.csv"));
  ASSERT_EQ (manifest.size (), 5u);
  EXPECT_EQ (csvFields (manifest[1])[7], "eye");
  EXPECT_EQ (csvFields (manifest[4])[7], "hair");

  options.out_dir = b.path ().string ();
  options.seed = 6;
  generateScans (*source_, options);
  EXPECT_NE (test::readAll (a.file ("bs000/bs000_O_GLASSES_0.bnt")), test::readAll (b.file ("bs000/bs000_O_GLASSES_0.bnt")));
}

TEST_F (SyntheticDatasets, SequencesAreByteIdenticalPerSeedAndReadBackFramesLandmarksAndGroundTruth)
{
  test::ScratchDir a, b, c;
  SequenceOptions options;
  options.count = 1;
  options.seed = 9;
  options.frames = 8;
  options.expressions = {"HA"};
  options.out_dir = a.path ().string ();
  generateSequences (*source_, options);
  options.out_dir = b.path ().string ();
  options.threads = 1;
  generateSequences (*source_, options);
  const auto first = readTree (a.path ()), second = readTree (b.path ());
  EXPECT_TRUE (differences (first, second).empty ()) << differences (first, second).front ();
  EXPECT_EQ (countWithSuffix (first, ".wrl"), 8u);
  EXPECT_EQ (countWithSuffix (first, ".bnd"), 8u);
  EXPECT_EQ (countWithSuffix (first, ".obj"), 8u);
  ASSERT_TRUE (first.count ("F001/Happy/000.wrl") && first.count ("landmarks/F001/Happy/007.bnd") &&
               first.count ("ground_truth/F001/Happy/003.obj") && first.count ("ground_truth/F001/Happy/sequence.yaml"));

  const BndLayout& layout = source_->bnd_layout;
  for (int f = 0; f < 8; ++f) {
    const std::string name = "00" + std::to_string (f);
    const Mesh frame = loadWrl (a.file ("F001/Happy/" + name + ".wrl"));
    const Mesh truth = loadObj (a.file ("ground_truth/F001/Happy/" + name + ".obj"));
    const LandmarkSet rows = loadBnd (a.file ("landmarks/F001/Happy/" + name + ".bnd"));
    EXPECT_NEAR (static_cast<double> (frame.numVertices ()), 35000.0, 3500.0) << name;
    EXPECT_GT (frame.numFaces (), static_cast<std::size_t> (frame.numVertices ()));  // a triangulated range image
    ASSERT_EQ (truth.numVertices (), source_->kit->getNeutral ().numVertices ());
    ASSERT_EQ (rows.size (), 83u);
    int on_vertices = 0;
    for (std::size_t r = 0; r < rows.size (); ++r) {
      EXPECT_EQ (rows[r].position, truth.vertices.col (layout.rows ()[r].vertex)) << name << " row " << r;
      if (rows[r].vertex_index >= 0) {
        ++on_vertices;
        EXPECT_LE ((frame.vertices.col (rows[r].vertex_index) - rows[r].position).norm (), 2.0);
      }
    }
    EXPECT_GT (on_vertices, 60);  // inner lips and lids may fall in holes
    const Eigen::VectorXd distances = TriangleMeshSearch (truth).distances (frame.vertices);
    EXPECT_GT ((distances.array () < 1.0).cast<double> ().mean (), 0.97) << name;
  }
  // Frame 0 starts neutral; the per-frame noise differs between frames.
  EXPECT_NE (first.at ("F001/Happy/000.wrl"), first.at ("F001/Happy/001.wrl"));
  EXPECT_NE (first.at ("ground_truth/F001/Happy/sequence.yaml").find ("frame: 0, intensity: 0,"), std::string::npos);

  options.out_dir = c.path ().string ();
  options.seed = 10;
  options.frames = 8;
  generateSequences (*source_, options);
  EXPECT_NE (test::readAll (c.file ("F001/Happy/004.wrl")), first.at ("F001/Happy/004.wrl"));
}

TEST (SyntheticDatasetConfig, ShippedLaunchConfigsSpellOutTheLibraryDefaults)
{
  const std::string dir = launchConfigs () + "/synth/";
  const SyntheticConfig database = loadSyntheticConfig (dir + "database.yaml", launchConfigs ());
  const DatabaseOptions database_defaults;
  EXPECT_EQ (database.set, "database");
  EXPECT_EQ (database.database.seed, database_defaults.seed);
  EXPECT_EQ (database.database.count, 100);
  EXPECT_EQ (database.database.count, database_defaults.count);
  EXPECT_EQ (database.database.first_identity, database_defaults.first_identity);
  EXPECT_EQ (database.database.decimals, database_defaults.decimals);
  EXPECT_EQ (database.database.subject_prefix, database_defaults.subject_prefix);
  EXPECT_EQ (database.coupling, ExpressionCoupling::IdentityDependent);
  EXPECT_EQ (database.identity_modes, 100);
  EXPECT_EQ (database.paths.bnd_layout, fs::path (dir + "bu3dfe_83_on_ict.yaml").lexically_normal ().string ());

  const ScanSetOptions scan_defaults;
  for (const char* file : {"scans_noisy.yaml", "scans_occluded.yaml"}) {
    const SyntheticConfig config = loadSyntheticConfig (dir + file, launchConfigs ());
    const ScanSetOptions& scans = config.scans;
    EXPECT_EQ (config.set, "scans");
    EXPECT_EQ (scans.count, 20);
    EXPECT_EQ (scans.first_identity, 100000);
    EXPECT_EQ (scans.seed, scan_defaults.seed);
    EXPECT_EQ (scans.expressions, scan_defaults.expressions);
    EXPECT_EQ (scans.occlusions, scan_defaults.occlusions);
    EXPECT_EQ (scans.intensity_min, scan_defaults.intensity_min);
    EXPECT_EQ (scans.intensity_max, scan_defaults.intensity_max);
    EXPECT_EQ (scans.facial_hair_fraction, scan_defaults.facial_hair_fraction);
    EXPECT_EQ (scans.mild_intensity_max, scan_defaults.mild_intensity_max);
    EXPECT_EQ (scans.scan.max_rotation_deg, 20.0);
    EXPECT_EQ (scans.scan.target_valid_points, scan_defaults.scan.target_valid_points);
    EXPECT_EQ (scans.scan.noise.depth_sigma, 0.3);
    EXPECT_EQ (scans.scan.noise.holes, scan_defaults.scan.noise.holes);
    EXPECT_EQ (scans.scan.noise.grazing_dropout_cos, scan_defaults.scan.noise.grazing_dropout_cos);
    EXPECT_EQ (scans.scan.facial_hair_amplitude, scan_defaults.scan.facial_hair_amplitude);
  }
  EXPECT_EQ (loadSyntheticConfig (dir + "scans_noisy.yaml", launchConfigs ()).scans.set, ScanSet::Noisy);
  EXPECT_EQ (loadSyntheticConfig (dir + "scans_occluded.yaml", launchConfigs ()).scans.set, ScanSet::Occluded);

  const SyntheticConfig sequences = loadSyntheticConfig (dir + "sequences.yaml", launchConfigs ());
  const SequenceOptions sequence_defaults;
  EXPECT_EQ (sequences.sequences.count, sequence_defaults.count);
  EXPECT_EQ (sequences.sequences.first_identity, 200000);
  EXPECT_EQ (sequences.sequences.frames, 100);
  EXPECT_EQ (sequences.sequences.fps, 25.0);
  EXPECT_EQ (sequences.sequences.expressions, sequence_defaults.expressions);
  EXPECT_EQ (sequences.sequences.head_motion.yaw_deg, sequence_defaults.head_motion.yaw_deg);
  EXPECT_EQ (sequences.sequences.head_motion.translation, sequence_defaults.head_motion.translation);
  EXPECT_EQ (sequences.sequences.scan.max_rotation_deg, sequence_defaults.scan.max_rotation_deg);
  EXPECT_EQ (sequences.sequences.scan.target_valid_points, sequence_defaults.scan.target_valid_points);
}

TEST (SyntheticDatasetConfig, KeysOverrideDefaultsAndMistakesAreFileErrorsWithTheLine)
{
  using Kind = FileError::Location;
  const std::string head = "format: pcl_mlwave_synth_config\nversion: 1\n";
  const SyntheticConfig config = parseSyntheticConfig (
    head + "set: scans\nscan_set: occluded\nseed: 99\ncount: 3\nocclusions: [hair, eye]\nnoise: {depth_sigma: 0.5}\n"
           "coupling: additive\nrecipes: mine.yaml\n",
    "c.yaml", "/configs", "/launch");
  EXPECT_EQ (config.scans.set, ScanSet::Occluded);
  EXPECT_EQ (config.scans.seed, 99u);
  EXPECT_EQ (config.scans.count, 3);
  EXPECT_EQ (config.scans.occlusions, (std::vector<Occlusion> {Occlusion::Hair, Occlusion::Eye}));
  EXPECT_EQ (config.scans.scan.noise.depth_sigma, 0.5);
  EXPECT_EQ (config.scans.scan.noise.holes, ScanNoise ().holes);
  EXPECT_EQ (config.coupling, ExpressionCoupling::Additive);
  EXPECT_EQ (config.paths.recipes, "/configs/mine.yaml");
  EXPECT_EQ (config.paths.bnd_layout, "/launch/synth/bu3dfe_83_on_ict.yaml");

  MLW_EXPECT_FILE_ERROR (parseSyntheticConfig (head + "set: database\ncout: 3\n", "c.yaml", ".", "."),
                         "unknown key 'cout'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseSyntheticConfig (head + "set: scans\nnoise: {sigma: 1}\n", "c.yaml", ".", "."),
                         "unknown key 'sigma' in noise", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseSyntheticConfig (head + "set: database\nscan_set: noisy\n", "c.yaml", ".", "."),
                         "unknown key 'scan_set'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseSyntheticConfig (head + "set: scans\ncount: 0\n", "c.yaml", ".", "."), "'count' must be",
                         Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseSyntheticConfig (head + "set: scans\nocclusions: [scarf]\n", "c.yaml", ".", "."),
                         "scarf", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseSyntheticConfig (head + "set: scans\nintensity: [0.9, 0.2]\n", "c.yaml", ".", "."),
                         "min is larger than max", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseSyntheticConfig (head + "set: films\n", "c.yaml", ".", "."), "set must be", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseSyntheticConfig ("set: scans\n", "c.yaml", ".", "."), "missing key 'format'", Kind::Line);
  MLW_EXPECT_FILE_ERROR (parseSyntheticConfig (head + "set: sequences\nframes: lots\n", "c.yaml", ".", "."),
                         "not a valid value", Kind::Line);
}

TEST (SyntheticDatasetConfig, HeadMotionSequencesHaveBlinksSpeechUnseenExpressionsAndLandmarksOnFrameZero)
{
  const SyntheticConfig config =
    loadSyntheticConfig (launchConfigs () + "/synth/sequences_head_motion.yaml", launchConfigs ());
  const SequenceOptions& sequences = config.sequences;
  EXPECT_EQ (config.set, "sequences");
  EXPECT_EQ (sequences.expressions, (std::vector<std::string> {"MIX", "SPEECH"}));
  EXPECT_EQ (sequences.head_motion.yaw_deg, 15.0);
  EXPECT_EQ (sequences.head_motion.pitch_deg, 8.0);
  EXPECT_EQ (sequences.head_motion.translation, 10.0);
  EXPECT_EQ (sequences.blinks_per_minute, 15.0);
  EXPECT_TRUE (sequences.speech);
  EXPECT_EQ (sequences.landmark_frames, SequenceOptions::LandmarkFrames::First);
  EXPECT_EQ (sequences.fps, 6.0);
  // The library defaults leave the BU-4DFE-style sequences as they were.
  const SequenceOptions defaults;
  EXPECT_EQ (defaults.blinks_per_minute, 0.0);
  EXPECT_FALSE (defaults.speech);
  EXPECT_EQ (defaults.landmark_frames, SequenceOptions::LandmarkFrames::All);

  const std::string head = "format: pcl_mlwave_synth_config\nversion: 1\nset: sequences\n";
  EXPECT_EQ (parseSyntheticConfig (head + "landmark_frames: none\n", "c.yaml", ".", ".").sequences.landmark_frames,
             SequenceOptions::LandmarkFrames::None);
  MLW_EXPECT_FILE_ERROR (parseSyntheticConfig (head + "landmark_frames: some\n", "c.yaml", ".", "."),
                         "landmark_frames must be all, first or none, not 'some'", FileError::Location::Line);
  MLW_EXPECT_FILE_ERROR (parseSyntheticConfig (head + "blinks_per_minute: -1\n", "c.yaml", ".", "."),
                         "'blinks_per_minute' must be a number", FileError::Location::Line);
  MLW_EXPECT_FILE_ERROR (parseSyntheticConfig (head + "speech: loud\n", "c.yaml", ".", "."), "not a valid value",
                         FileError::Location::Line);
}

TEST (SyntheticDatasetNames, BosphorusNamesFollowTheDataSet)
{
  const Occlusion glasses = Occlusion::Glasses;
  EXPECT_EQ (bosphorusScanName (3, "HA", nullptr), "bs003_E_HAPPY_0");
  EXPECT_EQ (bosphorusScanName (0, "NE", nullptr), "bs000_N_N_0");
  EXPECT_EQ (bosphorusScanName (12, "SA", nullptr), "bs012_E_SADNESS_0");
  EXPECT_EQ (bosphorusScanName (104, "NE", &glasses), "bs104_O_GLASSES_0");
  EXPECT_THROW (bosphorusScanName (1, "XX", nullptr), InvalidInputError);
}

TEST (SyntheticDatasetSource, MissingIctFaceKitIsAClearFileError)
{
  test::ScratchDir empty;
  SyntheticConfig config = defaultSyntheticConfig ("database", launchConfigs ());
  config.paths.ict_dir = empty.path ().string ();
  MLW_EXPECT_FILE_ERROR (SyntheticFaceSource::load (config.paths), "ICT-FaceKit not found", FileError::Location::None);
}
