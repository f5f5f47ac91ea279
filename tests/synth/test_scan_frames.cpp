// mlw_synth scans stored in frames of their own and in cm (ScanSetOptions::frame_max_yaw_deg, frame_max_pitch_deg,
// unit, true_landmarks): the same scans as without, every written coordinate moved by the one similarity that the
// manifest's poses imply.
#include <pcl/mlwave/io/bnt_io.h>
#include <pcl/mlwave/io/csv.h>
#include <pcl/mlwave/io/lm3_io.h>
#include <pcl/mlwave/io/obj_io.h>
#include <pcl/mlwave/synth/synthetic_dataset_config.h>
#include <pcl/mlwave/synth/synthetic_datasets.h>

#include "test_support.h"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>
#include <filesystem>
#include <sstream>

using namespace pcl::mlwave;

namespace {

/** The 3 x 4 pose of every manifest row (model mm -> scan unit) and its scale column. */
struct Row
{
  std::string scan;
  Eigen::Affine3d pose = Eigen::Affine3d::Identity ();
  double scale = 0.0;
};

std::vector<Row>
manifest (const std::string& path)
{
  std::istringstream in (test::readAll (path));
  std::string line;
  std::getline (in, line);
  const std::vector<std::string> header = splitCsvRow (line, path, 1);
  const auto column = [&] (const std::string& name) {
    return static_cast<std::size_t> (std::find (header.begin (), header.end (), name) - header.begin ());
  };
  std::vector<Row> rows;
  while (std::getline (in, line)) {
    const std::vector<std::string> fields = splitCsvRow (line, path, 2);
    Row row;
    row.scan = fields[column ("scan")];
    row.scale = std::stod (fields[column ("scale")]);
    for (int k = 0; k < 12; ++k)
      row.pose.matrix () (k / 4, k % 4) = std::stod (fields[column ("m00") + static_cast<std::size_t> (k)]);
    rows.push_back (row);
  }
  return rows;
}

TEST (SyntheticScanFrames, TurnedCentimetreScansAreTheSameScansInAnotherFrame)
{
  if (!test::haveIct ())
    GTEST_SKIP () << "ICT-FaceKit not found";
  const std::string launch_configs = std::string (MLW_SOURCE_DIR) + "/launch_configs";
  SyntheticConfig config = defaultSyntheticConfig ("database", launch_configs);
  config.paths.ict_dir = MLW_ICT_DIR;
  const SyntheticFaceSource source = SyntheticFaceSource::load (config.paths, ExpressionCoupling::IdentityDependent, 10);

  test::ScratchDir plain_dir, framed_dir;
  ScanSetOptions options;
  options.count = 1;
  options.seed = 3;
  options.expressions = {"NE", "HA"};
  options.out_dir = plain_dir.path ().string ();
  generateScans (source, options);
  options.out_dir = framed_dir.path ().string ();
  options.frame_max_yaw_deg = 45.0;
  options.frame_max_pitch_deg = 30.0;
  options.unit = LengthUnit::Centimetre;
  options.true_landmarks = true;
  generateScans (source, options);

  const std::vector<Row> plain = manifest (plain_dir.file ("manifest.csv"));
  const std::vector<Row> framed = manifest (framed_dir.file ("manifest.csv"));
  ASSERT_EQ (plain.size (), 2u);
  ASSERT_EQ (framed.size (), 2u);
  for (std::size_t i = 0; i < plain.size (); ++i) {
    ASSERT_EQ (plain[i].scan, framed[i].scan);
    EXPECT_NEAR (framed[i].scale, 0.1 * plain[i].scale, 1e-12);
    // The frame: framed pose = frame * plain pose, a rotation of at most the two angles, scaled to cm.
    const Eigen::Affine3d frame = framed[i].pose * plain[i].pose.inverse ();
    const Eigen::Matrix3d linear = frame.linear ();
    EXPECT_NEAR (std::cbrt (linear.determinant ()), 0.1, 1e-9);
    const double angle = Eigen::AngleAxisd (Eigen::Matrix3d (linear / 0.1)).angle () * 180.0 / M_PI;
    EXPECT_GT (angle, 1.0) << plain[i].scan;
    EXPECT_LT (angle, 54.2) << plain[i].scan;
    // Every valid pixel and every landmark is the plain one moved by the frame.
    const std::string stem = plain[i].scan.substr (0, plain[i].scan.size () - 4);
    const BntScan a = loadBnt (plain_dir.file (plain[i].scan)), b = loadBnt (framed_dir.file (framed[i].scan));
    ASSERT_EQ (a.numPixels (), b.numPixels ());
    EXPECT_EQ (a.numValid (), b.numValid ());
    double worst = 0.0;
    for (Eigen::Index p = 0; p < a.numPixels (); ++p)
      if (a.isValid (p)) {
        const Eigen::Vector3d moved = frame * Eigen::Vector3d (a.x[p], a.y[p], a.z[p]);
        worst = std::max (worst, (moved - Eigen::Vector3d (b.x[p], b.y[p], b.z[p])).norm ());
      }
    EXPECT_LT (worst, 1e-9) << stem;
    const LandmarkSet exact = loadLm3 (framed_dir.file (stem + "_gt.lm3"));
    const LandmarkSet original = loadLm3 (plain_dir.file (stem + ".lm3"));  // no annotation noise by default
    ASSERT_EQ (exact.size (), 22u);
    for (const Landmark& landmark : original)
      EXPECT_LT ((frame * landmark.position - exact.find (landmark.name)->position).norm (), 1e-4) << landmark.name;
    EXPECT_FALSE (std::filesystem::exists (plain_dir.file (stem + "_gt.lm3")));
    const Mesh truth_a = loadObj (plain_dir.file (stem + "_gt.obj")), truth_b = loadObj (framed_dir.file (stem + "_gt.obj"));
    EXPECT_LT (((frame * truth_a.vertices) - truth_b.vertices).cwiseAbs ().maxCoeff (), 1e-4);
  }
  EXPECT_NE (test::readAll (framed_dir.file ("generation.yaml")).find ("unit: cm\n"), std::string::npos);
}

} // namespace
