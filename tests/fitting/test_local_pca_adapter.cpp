#include "fitting/baseline_support.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/local_pca_adapter.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>

#include <gtest/gtest.h>

#include <random>

using namespace pcl::mlwave;
using namespace fitting_test;

namespace {

struct LocalPcaFixture
{
  FaceTemplate::Ptr face = landmarkedTemplate ();
  SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::regularGrid (3, 4, 2);
  LocalWaveletPca pca = LocalWaveletPcaTrainer (hierarchy, face).train (syntheticShapes (*face, 6, 4, 3), 6, 4, {},
                                                                         {"NE00", "HA02", "HA04", "SU04"});

  /** Weights of expression e at \a spread training spreads from the mean (0). */
  Eigen::Matrix3Xd
  randomWeights (int e, double spread, unsigned seed) const
  {
    std::mt19937 rng (seed);
    std::normal_distribution<double> normal;
    const Eigen::Matrix3Xd& stddev = pca.expression (e).stddev;
    Eigen::Matrix3Xd weights (3, stddev.cols ());
    for (Eigen::Index i = 0; i < weights.size (); ++i)
      weights.data ()[i] = spread * stddev.data ()[i] * normal (rng);
    return weights;
  }
};

TEST (LocalPcaAdapter, SynthesisEqualsTheLocalPcaForRandomWeights)
{
  const LocalPcaFixture f;
  for (int e = 0; e < f.pca.numExpressions (); ++e) {
    const MultilinearWaveletModel model = localPcaAsMultilinearWavelet (f.pca, e);
    EXPECT_EQ (model.identityRank (), 3);
    EXPECT_EQ (model.expressionRank (), 1);
    const Eigen::Matrix3Xd weights = f.randomWeights (e, 2.0, 7 + e);
    const Eigen::Matrix3Xd expected = f.pca.synthesise (e, weights);
    const Eigen::Matrix3Xd actual =
      model.synthesise (weights, Eigen::MatrixXd::Ones (1, model.numCoefficients ()));
    EXPECT_LT ((actual - expected).cwiseAbs ().maxCoeff (), 1e-9) << "expression " << e;
    // The adapted model's mean weights give the local PCA's mean face of that expression.
    EXPECT_LT ((model.synthesise (model.getCoefficients ().identity_mean, model.getCoefficients ().expression_mean) -
                f.pca.meanShape (e)).cwiseAbs ().maxCoeff (), 1e-9);
  }
}

TEST (LocalPcaAdapter, RejectsAnExpressionOutOfRange)
{
  const LocalPcaFixture f;
  EXPECT_THROW (localPcaAsMultilinearWavelet (f.pca, 4), InvalidInputError);
  EXPECT_THROW (localPcaAsMultilinearWavelet (f.pca, -1), InvalidInputError);
}

TEST (LocalPcaAdapter, TheMultilinearWaveletFitterRecoversAFaceOfTheLocalPca)
{
  const LocalPcaFixture f;
  const int e = 2;
  const auto model = std::make_shared<const MultilinearWaveletModel> (localPcaAsMultilinearWavelet (f.pca, e));
  const Eigen::Matrix3Xd truth = f.pca.synthesise (e, f.randomWeights (e, 0.3, 21));
  const SimilarityTransform similarity = baselineSimilarity ();
  const Eigen::Matrix3Xd scan = similarity.apply (truth);
  const FittingTarget target = FittingTarget::fromMesh (f.face->mesh (scan));

  MultilinearWaveletFitter fitter (model);
  FittingOptions options;
  options.threads = 2;
  options.vertex_sampling_levels = -1;
  options.max_solver_iterations = 30;
  fitter.setOptions (options);
  const FitResult result = fitter.fit (target, landmarksOn (*f.face, scan));

  // The expression weight is held at 1: the adapter's m3 = 1 block is constant.
  EXPECT_EQ (result.expression_weights, Eigen::MatrixXd::Ones (1, model->numCoefficients ()));
  const double mean_error = (result.fitted_vertices - scan).colwise ().norm ().mean ();
  const double mean_start = (similarity.apply (f.pca.meanShape (e)) - scan).colwise ().norm ().mean ();
  EXPECT_LT (mean_error, 0.05) << "the fit starts " << mean_start << " mm away on average";
  EXPECT_LT (mean_error, 0.1 * mean_start);
}

} // namespace
