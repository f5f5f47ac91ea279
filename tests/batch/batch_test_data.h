#pragma once
// A cheap data set for the mlw_batch tests: the small fitting-test model (9 x 13 grid, 8 landmarks) saved as a
// model file, and scans of it in the native layouts (BU-3DFE .wrl + .bnd + _gt.obj; BU-4DFE sequences with a
// landmark and a ground-truth tree), so that a fit costs milliseconds and the tests exercise the batch machinery,
// not the fitter.

#include "fitting/small_model.h"

#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/model_io.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

namespace batch_test {

using namespace pcl::mlwave;

/** A fit schedule for the small model's three levels: a few passes, one thread (results reproducible). */
inline const char* kFitConfig = R"(fit:
  landmark_last_level: 1
  landmark_passes: 2
  landmark_smoothing_weight: 0
  surface_passes: [2, 1, 1]
  vertex_sampling_levels: -1
  max_correspondence_distance: 15
  threads: 1
)";

inline const char* kTrackConfig = R"(fit:
  landmark_last_level: 1
  landmark_passes: 2
  landmark_smoothing_weight: 0
  surface_passes: [2, 1, 1]
  vertex_sampling_levels: -1
  max_correspondence_distance: 15
  temporal_weight: 1
  threads: 1
track:
  identity_frames: 1
)";

inline void
writeText (const std::filesystem::path& path, const std::string& text)
{
  std::filesystem::create_directories (path.parent_path ());
  std::ofstream (path, std::ios::binary) << text;
}

/** The BU .bnd rows the shipped table maps to the small model's landmarks (launch_configs/landmarks/
  * bu3dfe_bnd.yaml); the other rows up to 75 are filler that the table ignores. */
inline LandmarkSet
bndRows (const LandmarkSet& named)
{
  const std::vector<std::pair<int, std::string>> rows = {
    {0, "eye_right_inner_corner"}, {4, "eye_right_outer_corner"}, {8, "eye_left_inner_corner"},
    {12, "eye_left_outer_corner"}, {48, "mouth_right_corner"}, {54, "mouth_left_corner"}, {75, "chin_middle"}};
  LandmarkSet bnd;
  for (int r = 0; r <= 75; ++r) {
    std::string name = "nose_tip";
    for (const auto& [row, label] : rows)
      if (row == r)
        name = label;
    bnd.add (std::to_string (r), named.find (name)->position);
  }
  return bnd;
}

/** Scan \a index: a shape near the training distribution under a pose that varies with the index, with a
  * little noise on the scan (the ground truth is the noiseless posed surface). */
inline void
posedShape (const MultilinearWaveletModel& model, unsigned seed, Eigen::Matrix3Xd& truth, Eigen::Matrix3Xd& scan,
            SimilarityTransform& pose)
{
  Eigen::MatrixXd identity, expression;
  fitting_test::randomWeights (model, 0.6, seed, identity, expression);
  pose.scale = 1.0 + 0.02 * (seed % 5);
  pose.rotation = Eigen::AngleAxisd (0.05 * (seed % 7), Eigen::Vector3d (0.2, 1.0, 0.1).normalized ()).toRotationMatrix ();
  pose.translation = Eigen::Vector3d (3.0 * (seed % 3), -2.0, 20.0);
  truth = pose.apply (model.synthesise (identity, expression));
  std::mt19937 rng (seed);
  std::normal_distribution<double> noise (0.0, 0.05);
  scan = truth;
  for (Eigen::Index i = 0; i < scan.size (); ++i)
    scan.data ()[i] += noise (rng);
}

/** BU-3DFE layout: ROOT/F0001/F0001_<EXPR>WH_F3D.wrl + .bnd + _gt.obj for \a subjects x \a expressions. */
inline int
writeBu3dfe (const std::filesystem::path& root, const MultilinearWaveletModel& model, int subjects,
             const std::vector<std::string>& expressions)
{
  const FaceTemplate& face = model.getFaceTemplate ();
  int count = 0;
  for (int s = 1; s <= subjects; ++s)
    for (const std::string& expression : expressions) {
      char subject[8];
      std::snprintf (subject, sizeof subject, "F%04d", s);
      const std::filesystem::path folder = root / subject;
      std::filesystem::create_directories (folder);
      const std::string stem = std::string (subject) + "_" + expression + "WH_F3D";
      Eigen::Matrix3Xd truth, scan;
      SimilarityTransform pose;
      posedShape (model, static_cast<unsigned> (1000 * s + count), truth, scan, pose);
      saveMesh ((folder / (stem + ".wrl")).string (), face.mesh (scan));
      saveMesh ((folder / (stem + "_gt.obj")).string (), face.mesh (truth));
      saveLandmarks ((folder / (stem + ".bnd")).string (), bndRows (face.landmarkPositions (truth)));
      ++count;
    }
  return count;
}

/** BU-4DFE layout: ROOT/F00s/<Expression>/NNN.obj, ROOT/landmarks/.../NNN.txt (template names, frame 0 only)
  * and ROOT/ground_truth/.../NNN.obj; identity fixed per subject, expression and pose drifting over frames. */
inline void
writeBu4dfe (const std::filesystem::path& root, const MultilinearWaveletModel& model, int subjects,
             const std::vector<std::string>& expressions, int frames)
{
  const FaceTemplate& face = model.getFaceTemplate ();
  for (int s = 1; s <= subjects; ++s)
    for (std::size_t e = 0; e < expressions.size (); ++e) {
      char subject[8];
      std::snprintf (subject, sizeof subject, "F%03d", s);
      const std::filesystem::path relative = std::filesystem::path (subject) / expressions[e];
      Eigen::MatrixXd identity, start, apex, unused;
      fitting_test::randomWeights (model, 0.5, 100u * s, identity, unused);
      fitting_test::randomWeights (model, 0.3, 100u * s + 7 + e, unused, start);
      fitting_test::randomWeights (model, 0.8, 100u * s + 50 + e, unused, apex);
      for (int f = 0; f < frames; ++f) {
        const double t = frames > 1 ? static_cast<double> (f) / (frames - 1) : 0.0;
        SimilarityTransform pose;
        pose.rotation = Eigen::AngleAxisd (0.03 * f, Eigen::Vector3d::UnitY ()).toRotationMatrix ();
        pose.translation = Eigen::Vector3d (0.5 * f, 0.0, 10.0);
        const Eigen::Matrix3Xd truth = pose.apply (model.synthesise (identity, (1.0 - t) * start + t * apex));
        char stem[8];
        std::snprintf (stem, sizeof stem, "%03d", f);
        std::filesystem::create_directories (root / relative);
        std::filesystem::create_directories (root / "ground_truth" / relative);
        saveMesh ((root / relative / (std::string (stem) + ".obj")).string (), face.mesh (truth));
        saveMesh ((root / "ground_truth" / relative / (std::string (stem) + ".obj")).string (), face.mesh (truth));
        if (f == 0) {
          std::filesystem::create_directories (root / "landmarks" / relative);
          saveLandmarks ((root / "landmarks" / relative / (std::string (stem) + ".txt")).string (),
                         face.landmarkPositions (truth));
        }
      }
    }
}

/** The small model with landmarks, saved to \a path. */
inline MultilinearWaveletModel::ConstPtr
writeModel (const std::string& path)
{
  const MultilinearWaveletModel::ConstPtr model = fitting_test::landmarkedModel ();
  saveModel (path, *model);
  return model;
}

} // namespace batch_test
