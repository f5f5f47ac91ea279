// The shipped default model (models/default.mlw.gz), made by
//   build/apps/mlw_train --config launch_configs/train_default.yaml --output models/default.mlw.gz
#include <pcl/mlwave/template/ict_face_template.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>
#include <pcl/mlwave/common/launch_config.h>
#include <pcl/mlwave/synth/face_generator.h>
#include <pcl/mlwave/synth/training_database.h>

#include "test_support.h"

#include <iostream>

using namespace pcl::mlwave;

namespace {
const std::string kModel = std::string (MLW_SOURCE_DIR) + "/models/default.mlw.gz";
}

TEST (DefaultModel, LoadsWithThePaperConfiguration)
{
  const MultilinearWaveletModel model = loadModel (kModel);
  EXPECT_EQ (model.numCoefficients (), 24897);
  EXPECT_EQ (model.identityRank (), 3);
  EXPECT_EQ (model.expressionRank (), 3);
  EXPECT_EQ (model.numTrainingExpressions (), 25);
  EXPECT_EQ (model.getBasis (), WaveletBasis::Linear);
  EXPECT_EQ (model.getFaceTemplate ().landmarks ().size (), 90u);
  EXPECT_NE (model.getFaceTemplate ().findRegion (FaceTemplate::kCharacteristicDetailRegion), nullptr);
  // A face: about 150-250 mm across, in mm.
  const Eigen::Matrix3Xd mean = model.meanShape ();
  const Eigen::Vector3d extent = mean.rowwise ().maxCoeff () - mean.rowwise ().minCoeff ();
  EXPECT_GT (extent.x (), 100.0);
  EXPECT_LT (extent.x (), 300.0);
}

TEST (DefaultModel, ReconstructsItsTrainingMean)
{
  if (!test::haveIct ())
    GTEST_SKIP () << "ICT-FaceKit not found: cannot regenerate the training data";
  const MultilinearWaveletModel model = loadModel (kModel);
  const LaunchConfig config = LaunchConfig::load (std::string (MLW_SOURCE_DIR) + "/launch_configs/train_default.yaml");
  const IctTemplate ict = buildIctTemplate (MLW_ICT_DIR);
  const auto kit = std::make_shared<IctFaceKit> (IctFaceKit::load (MLW_ICT_DIR));
  const FaceGenerator generator (kit, ExpressionCoupling::IdentityDependent);
  const ExpressionRecipes recipes = ExpressionRecipes::load (std::string (MLW_SOURCE_DIR) + "/launch_configs/synth/expressions.yaml");
  const int identities = static_cast<int> (*config.getInteger ("identities"));
  const TrainingDatabase data = makeTrainingDatabase (generator, recipes, *ict.resampler, identities,
                                                      static_cast<std::uint64_t> (*config.getInteger ("seed")));
  ASSERT_EQ (model.numTrainingIdentities (), identities);
  Eigen::Matrix3Xd mean = Eigen::Matrix3Xd::Zero (3, data.grid_shapes.rows ());
  const Eigen::Index shapes = data.grid_shapes.cols () / 3;
  for (Eigen::Index s = 0; s < shapes; ++s)
    mean += data.grid_shapes.middleCols (3 * s, 3).transpose ();
  mean /= static_cast<double> (shapes);
  // float32 storage: about 1e-5 relative on 100 mm coordinates.
  const double stored_error = (model.meanShape () - mean).cwiseAbs ().maxCoeff ();
  std::cout << "mean shape: max coordinate error " << stored_error << " mm\n";
  EXPECT_LT (stored_error, 1e-4);
  // Evaluating every coefficient at its mean weights lands near the mean too (exactly only at full rank).
  const auto& k = model.getCoefficients ();
  const Eigen::Matrix3Xd at_mean_weights = model.synthesise (k.identity_mean, k.expression_mean);
  const double weights_error = (at_mean_weights - mean).colwise ().norm ().mean ();
  std::cout << "mean weights: mean vertex error " << weights_error << " mm\n";
  EXPECT_LT (weights_error, 0.5);
}

TEST (DefaultModel, ShippedSampleScanLoadsWithAllBosphorusLandmarksOnTheModelsTemplate)
{
  const std::string sample = std::string (MLW_SOURCE_DIR) + "/data/sample/bs000_E_HAPPY_0";
  const Mesh scan = loadMesh (sample + ".bnt.gz");
  EXPECT_GT (scan.numVertices (), 30000);
  EXPECT_LT (scan.numVertices (), 45000);
  EXPECT_GT (scan.numFaces (), 50000u);
  const LandmarkSet landmarks = loadLandmarks (sample + ".lm3");
  EXPECT_EQ (landmarks.size (), 22u);
  // Every label maps to a landmark of the shipped model's template.
  const MultilinearWaveletModel model = loadModel (kModel);
  const LandmarkMapping mapping = loadLandmarkMapping (std::string (MLW_SOURCE_DIR) + "/launch_configs/landmarks/bosphorus.yaml");
  for (const Landmark& landmark : mapping.apply (landmarks))
    EXPECT_NE (model.getFaceTemplate ().findLandmark (landmark.name), nullptr) << landmark.name;
  // The landmarks lie on the scanned surface (within the 0.3 mm depth noise and the pixel pitch).
  const Mesh truth = loadMesh (sample + "_gt.obj.gz");
  const TriangleMeshSearch surface (truth);
  for (const Landmark& landmark : landmarks)
    EXPECT_LT (surface.closestPoint (landmark.position).distance, 0.01) << landmark.name;
}
