#include "fitting/baseline_support.h"

#include <pcl/mlwave/exceptions.h>
#include <pcl/mlwave/fitting/global_multilinear_fitter.h>

#include <gtest/gtest.h>

using namespace pcl::mlwave;
using namespace fitting_test;

namespace {

struct GlobalFixture
{
  FaceTemplate::Ptr face = landmarkedTemplate ();
  GlobalMultilinearModel::ConstPtr model;

  GlobalFixture ()
  {
    GlobalMultilinearModel::Options options;
    options.identity_rank = 3;
    options.expression_rank = 2;
    model = std::make_shared<const GlobalMultilinearModel> (
      GlobalMultilinearModel::train (face, syntheticShapes (*face, 6, 4, 3), 6, 4, options));
  }

  /** Weights at mean + offsets * stddev, per mode. */
  static Eigen::VectorXd
  weightsAt (const GlobalMultilinearModel::WeightStatistics& stats, const Eigen::VectorXd& offsets)
  {
    return stats.mean + offsets.cwiseProduct (stats.stddev);
  }
};

FittingOptions
testOptions ()
{
  FittingOptions options;
  options.threads = 2;
  options.landmark_passes = 50;  // the similarity and the landmark solve alternate to convergence
  options.max_solver_iterations = 50;
  return options;
}

TEST (GlobalMultilinearFitter, RecoversKnownWeightsAndSimilarityFromACleanTarget)
{
  const GlobalFixture f;
  const Eigen::VectorXd identity =
    GlobalFixture::weightsAt (f.model->getIdentityStatistics (), Eigen::Vector3d (0.3, -0.4, 0.2));
  const Eigen::VectorXd expression =
    GlobalFixture::weightsAt (f.model->getExpressionStatistics (), Eigen::Vector2d (-0.3, 0.25));
  const SimilarityTransform similarity = knownSimilarity ();
  const Eigen::Matrix3Xd scan = similarity.apply (f.model->evaluate (identity, expression));
  const FittingTarget target = FittingTarget::fromMesh (f.face->mesh (scan));

  GlobalMultilinearFitter fitter (f.model);
  fitter.setOptions (testOptions ());
  const FitResult result = fitter.fit (target, landmarksOn (*f.face, scan));

  ASSERT_EQ (result.identity_weights.rows (), 3);
  ASSERT_EQ (result.identity_weights.cols (), 1);
  ASSERT_EQ (result.expression_weights.rows (), 2);
  ASSERT_EQ (result.expression_weights.cols (), 1);
  const double start_error = (similarity.apply (f.model->meanShape ()) - scan).colwise ().norm ().maxCoeff ();
  const double max_error = (result.fitted_vertices - scan).colwise ().norm ().maxCoeff ();
  EXPECT_LT (max_error, 0.01) << "mm; the mean face is " << start_error << " mm away at worst";
  // The weights themselves, relative to the training spread (the shape is bilinear in them).
  EXPECT_LT (((result.identity_weights.col (0) - identity).cwiseQuotient (f.model->getIdentityStatistics ().stddev))
               .cwiseAbs ().maxCoeff (), 0.01);
  EXPECT_LT (((result.expression_weights.col (0) - expression).cwiseQuotient (f.model->getExpressionStatistics ().stddev))
               .cwiseAbs ().maxCoeff (), 0.01);
  EXPECT_NEAR (result.similarity.scale, similarity.scale, 1e-4);
  EXPECT_LT ((result.similarity.rotation - similarity.rotation).cwiseAbs ().maxCoeff (), 1e-4);
  EXPECT_LT ((result.similarity.translation - similarity.translation).norm (), 0.01);  // mm
  // Every vertex found its own position on the clean target.
  for (Eigen::Index g = 0; g < result.vertex_distances.size (); ++g)
    EXPECT_LT (result.vertex_distances[g], 0.01) << "vertex " << g;
  EXPECT_EQ (result.report.passes.size (), 50u + GlobalMultilinearFitter::kDefaultSurfacePasses);
  EXPECT_EQ (result.report.landmarks_used, 12);
}

TEST (GlobalMultilinearFitter, KeepsTheWeightsInsideTheBox)
{
  const GlobalFixture f;
  // A face far outside the surface box (3 spreads in every mode): the fit must stop at the bounds.
  const GlobalMultilinearModel::WeightStatistics& is = f.model->getIdentityStatistics ();
  const GlobalMultilinearModel::WeightStatistics& es = f.model->getExpressionStatistics ();
  const Eigen::Matrix3Xd scan = f.model->evaluate (GlobalFixture::weightsAt (is, Eigen::Vector3d::Constant (3.0)),
                                                   GlobalFixture::weightsAt (es, Eigen::Vector2d::Constant (-3.0)));
  GlobalMultilinearFitter fitter (f.model);
  FittingOptions options = testOptions ();
  options.landmark_box_half_width = 1.0;
  options.surface_box_half_width = 0.5;
  fitter.setOptions (options);
  const FitResult result = fitter.fit (FittingTarget::fromMesh (f.face->mesh (scan)), landmarksOn (*f.face, scan));
  // The initialisation's box is 1 spread wide; the surface box widens to hold the initialisation's result.
  const Eigen::ArrayXd identity_offset = (result.identity_weights.col (0) - is.mean).cwiseQuotient (is.stddev).array ();
  const Eigen::ArrayXd expression_offset = (result.expression_weights.col (0) - es.mean).cwiseQuotient (es.stddev).array ();
  EXPECT_LE (identity_offset.abs ().maxCoeff (), 1.0 + 1e-9);
  EXPECT_LE (expression_offset.abs ().maxCoeff (), 1.0 + 1e-9);
  // ... and the data pulls at least one weight onto its bound.
  EXPECT_GT (std::max (identity_offset.abs ().maxCoeff (), expression_offset.abs ().maxCoeff ()), 1.0 - 1e-6);
}

TEST (GlobalMultilinearFitter, RejectsTooFewLandmarksAndNegativePasses)
{
  const GlobalFixture f;
  GlobalMultilinearFitter fitter (f.model);
  fitter.setOptions (testOptions ());
  const Eigen::Matrix3Xd scan = f.model->meanShape ();
  LandmarkSet few;
  for (const Landmark& landmark : landmarksOn (*f.face, scan))
    if (few.size () < 3)
      few.add (landmark.name, landmark.position);
  EXPECT_THROW (fitter.fit (FittingTarget::fromMesh (f.face->mesh (scan)), few), InvalidInputError);
  EXPECT_THROW (fitter.setSurfacePasses (-1), InvalidInputError);
  EXPECT_THROW (GlobalMultilinearFitter (nullptr), InvalidInputError);
}

} // namespace
