#include "fitting/baseline_support.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/global_multilinear_fitter.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace pcl::mlwave;
using namespace fitting_test;

namespace {

/** Shapes on a curved cap (not a plane, so that no shape mode mimics a rotation) whose identities and expressions
  * are Gaussian bumps with an identity x expression interaction; the MultilinearWaveletTrainer layout. */
Eigen::MatrixXd
curvedShapes (const FaceTemplate& face, int identities, int expressions, unsigned seed)
{
  std::mt19937 rng (seed);
  std::normal_distribution<double> normal;
  const auto bump = [] (const Eigen::Vector3d& p, double cx, double cy) {
    return std::exp (-((p.x () - cx) * (p.x () - cx) + (p.y () - cy) * (p.y () - cy)) / (2.0 * 25.0 * 25.0));
  };
  const Eigen::Index n = face.numVertices ();
  Eigen::MatrixXd shapes (n, 3 * identities * expressions);
  std::vector<Eigen::Vector3d> id (identities), ex (expressions);
  for (auto& v : id) v = Eigen::Vector3d (normal (rng), normal (rng), normal (rng));
  for (auto& v : ex) v = Eigen::Vector3d (normal (rng), normal (rng), normal (rng));
  for (int i = 0; i < identities; ++i)
    for (int e = 0; e < expressions; ++e)
      for (Eigen::Index g = 0; g < n; ++g) {
        Eigen::Vector3d p = face.neutral ().col (g);
        p.z () = 40.0 - ((p.x () - 60.0) * (p.x () - 60.0) + (p.y () + 40.0) * (p.y () + 40.0)) / 120.0;
        p.z () += 4.0 * id[i].x () * bump (p, 30, -20) + 3.0 * id[i].y () * bump (p, 90, -60) +
                  2.0 * id[i].z () * bump (p, 60, -70) + 3.0 * ex[e].x () * bump (p, 60, -40) * (1.0 + 0.3 * id[i].x ()) +
                  2.0 * ex[e].y () * bump (p, 100, -20) + 1.5 * ex[e].z () * bump (p, 20, -60) * (1.0 + 0.3 * id[i].y ());
        shapes.block<1, 3> (g, 3 * (i * expressions + e)) = p.transpose ();
      }
  return shapes;
}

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
      GlobalMultilinearModel::train (face, curvedShapes (*face, 8, 5, 3), 8, 5, options));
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
  options.landmark_passes = 10;  // the similarity and the landmark solve alternate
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
  const SimilarityTransform similarity = baselineSimilarity ();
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
  EXPECT_LT (max_error, 0.02) << "mm; the mean face is " << start_error << " mm away at worst";
  // The weights are judged by the face they give in the model frame (the face is bilinear in them, so
  // (a w2, w3 / a) is the same face): within 0.02 mm of the true weights' face at every vertex.
  EXPECT_LT ((result.model_shape - f.model->evaluate (identity, expression)).colwise ().norm ().maxCoeff (), 0.02);
  EXPECT_LT ((f.model->evaluate (result.identity_weights.col (0), result.expression_weights.col (0)) - result.model_shape)
               .cwiseAbs ().maxCoeff (), 1e-9);
  EXPECT_NEAR (result.similarity.scale, similarity.scale, 1e-4);
  EXPECT_LT ((result.similarity.rotation - similarity.rotation).cwiseAbs ().maxCoeff (), 1e-3);
  EXPECT_LT ((result.similarity.translation - similarity.translation).norm (), 0.05);  // mm
  // Every vertex found the target within 0.02 mm.
  for (Eigen::Index g = 0; g < result.vertex_distances.size (); ++g)
    EXPECT_LT (result.vertex_distances[g], 0.02) << "vertex " << g;
  EXPECT_EQ (result.report.passes.size (), 10u + GlobalMultilinearFitter::kDefaultSurfacePasses);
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
