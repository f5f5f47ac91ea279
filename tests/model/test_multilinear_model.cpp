#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/model/multilinear_model.h>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <random>

using namespace pcl::mlwave;

namespace {
/** A random d1 x (d2 * d3) tensor in the documented layout. */
Eigen::MatrixXd
randomTensor (int d1, int d2, int d3, unsigned seed)
{
  std::mt19937 rng (seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd data (d1, d2 * d3);
  for (Eigen::Index i = 0; i < data.size (); ++i)
    data.data ()[i] = normal (rng) + 5.0;
  return data;
}

double
reconstructionError2 (const MultilinearModel& model, const Eigen::MatrixXd& data, int d2, int d3)
{
  double error = 0.0;
  for (int i = 0; i < d2; ++i)
    for (int e = 0; e < d3; ++e)
      error += (model.reconstruct (i, e) - data.col (i * d3 + e)).squaredNorm ();
  return error;
}

/** Singular values of the dense mode-2 unfolding, computed independently with a JacobiSVD. */
Eigen::VectorXd
denseIdentitySpectrum (const Eigen::MatrixXd& data, int d2, int d3)
{
  const Eigen::MatrixXd centred = data.colwise () - data.rowwise ().mean ();
  Eigen::MatrixXd unfolding (d2, data.rows () * d3);
  for (int i = 0; i < d2; ++i)
    for (int e = 0; e < d3; ++e)
      unfolding.row (i).segment (e * data.rows (), data.rows ()) = centred.col (i * d3 + e).transpose ();
  return Eigen::JacobiSVD<Eigen::MatrixXd> (unfolding).singularValues ();
}
} // namespace

TEST (MultilinearModel, FullRankReconstructsEveryTrainingShapeExactly)
{
  const int d1 = 3, d2 = 6, d3 = 4;
  const Eigen::MatrixXd data = randomTensor (d1, d2, d3, 1);
  const MultilinearModel model = MultilinearModel::train (data, d2, d3, {d2, d3});
  EXPECT_LT (std::sqrt (reconstructionError2 (model, data, d2, d3)), 1e-10 * data.norm ());
  EXPECT_TRUE ((model.getIdentityBasis ().transpose () * model.getIdentityBasis ()).isIdentity (1e-12));
  EXPECT_TRUE ((model.getExpressionBasis ().transpose () * model.getExpressionBasis ()).isIdentity (1e-12));
}

TEST (MultilinearModel, TruncatingOneModeLosesExactlyItsDiscardedSingularValues)
{
  // Per-coefficient shape: d1 = 3, many identities (the Gram of the other side is used).
  const int d1 = 3, d2 = 40, d3 = 7, m2 = 3;
  const Eigen::MatrixXd data = randomTensor (d1, d2, d3, 2);
  const MultilinearModel model = MultilinearModel::train (data, d2, d3, {m2, d3});
  const Eigen::VectorXd sigma = denseIdentitySpectrum (data, d2, d3);
  const double discarded = sigma.tail (sigma.size () - m2).squaredNorm ();
  EXPECT_NEAR (reconstructionError2 (model, data, d2, d3), discarded, 1e-9 * discarded);
  EXPECT_TRUE (computeModeSpectra (data, d2, d3).identity.head (sigma.size ()).isApprox (sigma, 1e-10));
}

TEST (MultilinearModel, TruncatingBothModesIsBoundedByTheSumOfDiscardedEnergies)
{
  const int d1 = 5, d2 = 10, d3 = 6;
  const Eigen::MatrixXd data = randomTensor (d1, d2, d3, 3);
  const MultilinearModel model = MultilinearModel::train (data, d2, d3, {3, 2});
  const ModeSpectra spectra = computeModeSpectra (data, d2, d3);
  const double bound = spectra.identity.tail (spectra.identity.size () - 3).squaredNorm () +
                       spectra.expression.tail (spectra.expression.size () - 2).squaredNorm ();
  const double error = reconstructionError2 (model, data, d2, d3);
  EXPECT_GT (error, 0.0);
  EXPECT_LE (error, bound * (1 + 1e-12));
}

TEST (MultilinearModel, JacobiansMatchFiniteDifferences)
{
  const int d2 = 8, d3 = 5;
  const MultilinearModel model = MultilinearModel::train (randomTensor (3, d2, d3, 4), d2, d3, {3, 3});
  const Eigen::Vector3d w2 (0.1, -0.3, 0.2), w3 (0.4, 0.05, -0.2);
  Eigen::VectorXd shape;
  Eigen::MatrixXd j2, j3;
  model.evaluate (w2, w3, shape, &j2, &j3);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d step = Eigen::Vector3d::Unit (k) * h;
    const Eigen::VectorXd d2_numeric = (model.evaluate (w2 + step, w3) - model.evaluate (w2 - step, w3)) / (2 * h);
    const Eigen::VectorXd d3_numeric = (model.evaluate (w2, w3 + step) - model.evaluate (w2, w3 - step)) / (2 * h);
    EXPECT_LT ((j2.col (k) - d2_numeric).norm (), 1e-8);
    EXPECT_LT ((j3.col (k) - d3_numeric).norm (), 1e-8);
  }
  EXPECT_TRUE (shape.isApprox (model.evaluate (w2, w3)));
}

TEST (MultilinearModel, MeanWeightsGiveTheDataMean)
{
  // Centred data: the mean of the weight rows reconstructs the mean shape (bilinear in both).
  const int d2 = 9, d3 = 4;
  const Eigen::MatrixXd data = randomTensor (3, d2, d3, 5);
  const MultilinearModel model = MultilinearModel::train (data, d2, d3, {d2, d3});
  const Eigen::VectorXd at_mean = model.evaluate (model.identityWeightMean (), model.expressionWeightMean ());
  EXPECT_TRUE (at_mean.isApprox (data.rowwise ().mean (), 1e-10));
}

TEST (MultilinearModel, RanksBeyondTheDataAreCompletedOrthonormally)
{
  // Every identity is the same shape: the identity mode has rank 0 after centring.
  Eigen::MatrixXd data (3, 4 * 3);
  for (int i = 0; i < 4; ++i)
    data.middleCols (i * 3, 3) = randomTensor (3, 1, 3, 6);
  const MultilinearModel model = MultilinearModel::train (data, 4, 3, {3, 3});
  EXPECT_TRUE ((model.getIdentityBasis ().transpose () * model.getIdentityBasis ()).isIdentity (1e-12));
  EXPECT_LT (std::sqrt (reconstructionError2 (model, data, 4, 3)), 1e-10 * data.norm ());
}

TEST (MultilinearModel, RejectsBadLayoutsRanksAndWeights)
{
  const Eigen::MatrixXd data = randomTensor (3, 4, 3, 7);
  EXPECT_THROW (MultilinearModel::train (data, 5, 3, {}), InvalidInputError);
  EXPECT_THROW (MultilinearModel::train (data, 4, 3, {5, 3}), InvalidInputError);
  EXPECT_THROW (MultilinearModel::train (data, 4, 3, {0, 3}), InvalidInputError);
  Eigen::MatrixXd with_nan = data;
  with_nan (1, 2) = std::nan ("");
  EXPECT_THROW (MultilinearModel::train (with_nan, 4, 3, {}), InvalidInputError);
  const MultilinearModel model = MultilinearModel::train (data, 4, 3, {});
  EXPECT_THROW (model.evaluate (Eigen::VectorXd::Zero (2), Eigen::VectorXd::Zero (3)), InvalidInputError);
  EXPECT_THROW (MultilinearModel (Eigen::VectorXd::Zero (3), Eigen::MatrixXd::Zero (3, 8), Eigen::MatrixXd::Zero (4, 3),
                                  Eigen::MatrixXd::Zero (3, 3)),
                InvalidInputError);
}
