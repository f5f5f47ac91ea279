// The global multilinear baseline: the streaming HOSVD against MultilinearModel::train, exactness at full
// rank, automatic truncation, Jacobians and the weight statistics of the box prior.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/model/global_multilinear_model.h>

#include "model/model_test_support.h"

#include <gtest/gtest.h>

using namespace pcl::mlwave;
using test::SmallDomain;

namespace {
/** Training sample (i, e) of the trainer layout as 3 x vertices. */
Eigen::Matrix3Xd
sample (const Eigen::MatrixXd& shapes, int i, int e, int expressions)
{
  return shapes.middleCols (3 * (i * expressions + e), 3).transpose ();
}
} // namespace

TEST (GlobalMultilinearModel, FullRankReproducesEveryTrainingFaceExactly)
{
  const SmallDomain domain;
  const int identities = 5, expressions = 4;
  const Eigen::MatrixXd shapes = test::syntheticShapes (*domain.face_template, identities, expressions, 1);
  GlobalMultilinearOptions options;
  options.identity_rank = identities;
  options.expression_rank = expressions;
  const GlobalMultilinearModel model = GlobalMultilinearModel::train (domain.face_template, shapes, identities, expressions, options);
  EXPECT_EQ (model.identityRank (), identities);
  EXPECT_EQ (model.expressionRank (), expressions);
  for (int i = 0; i < identities; ++i)
    for (int e = 0; e < expressions; ++e) {
      const Eigen::Matrix3Xd face = model.evaluate (model.trainingIdentityWeights (i), model.trainingExpressionWeights (e));
      EXPECT_LT ((face - sample (shapes, i, e, expressions)).cwiseAbs ().maxCoeff (), 1e-9) << i << ", " << e;
    }
  Eigen::Matrix3Xd mean = Eigen::Matrix3Xd::Zero (3, domain.vertices ());
  for (int s = 0; s < identities * expressions; ++s)
    mean += shapes.middleCols (3 * s, 3).transpose () / (identities * expressions);
  EXPECT_LT ((model.meanShape () - mean).cwiseAbs ().maxCoeff (), 1e-12);
  EXPECT_DOUBLE_EQ (model.keptIdentityVariance (), 1.0);
  EXPECT_EQ (model.getMetadata ().at ("identity_rank"), "5");
}

TEST (GlobalMultilinearModel, StreamingHosvdEqualsMultilinearModelTrainAcrossSlabsAndThreads)
{
  // 33 x 49 = 1617 vertices: four slabs of 512 vertices, so the slab seams are crossed.
  const SmallDomain domain (3, 4, 4);
  const int identities = 6, expressions = 4, m2 = 3, m3 = 2;
  const Eigen::MatrixXd shapes = test::syntheticShapes (*domain.face_template, identities, expressions, 2);
  const Eigen::MatrixXd data = test::interleaved (shapes);
  const MultilinearModel reference = MultilinearModel::train (data, identities, expressions, {m2, m3});
  const ModeSpectra spectra = computeModeSpectra (data, identities, expressions);
  for (unsigned threads : {1u, 3u}) {
    GlobalMultilinearOptions options;
    options.identity_rank = m2;
    options.expression_rank = m3;
    options.threads = threads;
    const GlobalMultilinearModel model =
      GlobalMultilinearModel::train (domain.face_template, shapes, identities, expressions, options);
    const MultilinearModel& tensor = model.getTensor ();
    EXPECT_LT ((model.getSpectra ().identity - spectra.identity).norm (), 1e-9 * spectra.identity.norm ());
    EXPECT_LT ((model.getSpectra ().expression - spectra.expression).norm (), 1e-9 * spectra.expression.norm ());
    // Bases agree up to the sign of each column; the projectors and reconstructions do not depend on it.
    const Eigen::MatrixXd p2 = tensor.getIdentityBasis () * tensor.getIdentityBasis ().transpose ();
    const Eigen::MatrixXd q2 = reference.getIdentityBasis () * reference.getIdentityBasis ().transpose ();
    EXPECT_LT ((p2 - q2).cwiseAbs ().maxCoeff (), 1e-9);
    for (int i = 0; i < identities; ++i)
      for (int e = 0; e < expressions; ++e)
        EXPECT_LT ((tensor.reconstruct (i, e) - reference.reconstruct (i, e)).cwiseAbs ().maxCoeff (), 1e-8);
  }
}

TEST (GlobalMultilinearModel, AutomaticRanksAreTheSmallestKeepingTheVarianceFraction)
{
  const SmallDomain domain;
  const int identities = 8, expressions = 5;
  const Eigen::MatrixXd shapes = test::syntheticShapes (*domain.face_template, identities, expressions, 3);
  GlobalMultilinearOptions options;
  options.variance_fraction = 0.9;
  const GlobalMultilinearModel model = GlobalMultilinearModel::train (domain.face_template, shapes, identities, expressions, options);
  const auto kept = [] (const Eigen::VectorXd& values, int rank) {
    return values.head (rank).squaredNorm () / values.squaredNorm ();
  };
  const ModeSpectra& spectra = model.getSpectra ();
  EXPECT_GE (kept (spectra.identity, model.identityRank ()), 0.9);
  EXPECT_GE (kept (spectra.expression, model.expressionRank ()), 0.9);
  if (model.identityRank () > 1)
    EXPECT_LT (kept (spectra.identity, model.identityRank () - 1), 0.9);
  if (model.expressionRank () > 1)
    EXPECT_LT (kept (spectra.expression, model.expressionRank () - 1), 0.9);
  EXPECT_LT (model.identityRank (), identities);  // the data is smooth: truncation does cut
  EXPECT_DOUBLE_EQ (model.keptIdentityVariance (), kept (spectra.identity, model.identityRank ()));
}

TEST (GlobalMultilinearModel, RankForVarianceFractionOnAKnownSpectrum)
{
  const Eigen::Vector4d values (3.0, 2.0, 1.0, 0.0);  // variances 9, 4, 1, 0 of 14
  EXPECT_EQ (GlobalMultilinearModel::rankForVarianceFraction (values, 0.5), 1);
  EXPECT_EQ (GlobalMultilinearModel::rankForVarianceFraction (values, 9.0 / 14.0), 1);
  EXPECT_EQ (GlobalMultilinearModel::rankForVarianceFraction (values, 0.65), 2);
  EXPECT_EQ (GlobalMultilinearModel::rankForVarianceFraction (values, 0.98), 3);
  EXPECT_EQ (GlobalMultilinearModel::rankForVarianceFraction (values, 1.0), 3);
  EXPECT_EQ (GlobalMultilinearModel::rankForVarianceFraction (Eigen::Vector2d::Zero (), 0.98), 1);
  EXPECT_THROW (GlobalMultilinearModel::rankForVarianceFraction (values, 0.0), InvalidInputError);
  EXPECT_THROW (GlobalMultilinearModel::rankForVarianceFraction (values, 1.5), InvalidInputError);
}

TEST (GlobalMultilinearModel, JacobiansMatchFiniteDifferences)
{
  const SmallDomain domain;
  GlobalMultilinearOptions options;
  options.identity_rank = 3;
  options.expression_rank = 2;
  const GlobalMultilinearModel model =
    GlobalMultilinearModel::train (domain.face_template, test::syntheticShapes (*domain.face_template, 5, 4, 4), 5, 4, options);
  const Eigen::Vector3d w2 (0.2, -0.1, 0.3);
  const Eigen::Vector2d w3 (-0.3, 0.25);
  Eigen::Matrix3Xd shape;
  Eigen::MatrixXd j2, j3;
  model.evaluate (w2, w3, shape, &j2, &j3);
  ASSERT_EQ (j2.rows (), 3 * domain.vertices ());
  ASSERT_EQ (j3.cols (), 2);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Matrix3Xd plus = model.evaluate (w2 + h * Eigen::Vector3d::Unit (k), w3);
    const Eigen::Matrix3Xd minus = model.evaluate (w2 - h * Eigen::Vector3d::Unit (k), w3);
    const Eigen::Matrix3Xd difference = (plus - minus) / (2 * h);
    EXPECT_LT ((j2.col (k) - Eigen::Map<const Eigen::VectorXd> (difference.data (), difference.size ())).norm (), 1e-6);
  }
  for (int k = 0; k < 2; ++k) {
    const Eigen::Matrix3Xd plus = model.evaluate (w2, w3 + h * Eigen::Vector2d::Unit (k));
    const Eigen::Matrix3Xd minus = model.evaluate (w2, w3 - h * Eigen::Vector2d::Unit (k));
    const Eigen::Matrix3Xd difference = (plus - minus) / (2 * h);
    EXPECT_LT ((j3.col (k) - Eigen::Map<const Eigen::VectorXd> (difference.data (), difference.size ())).norm (), 1e-6);
  }
  // Row 3 g + k of a Jacobian belongs to coordinate k of vertex g.
  const Eigen::Matrix3Xd moved = model.evaluate (w2 + Eigen::Vector3d::Unit (1), w3);
  EXPECT_NEAR (moved (2, 7) - shape (2, 7), j2 (3 * 7 + 2, 1), 1e-9);
}

TEST (GlobalMultilinearModel, WeightStatisticsAreThoseOfTheTrainingWeights)
{
  const SmallDomain domain;
  const int identities = 6, expressions = 4;
  GlobalMultilinearOptions options;
  options.identity_rank = 3;
  options.expression_rank = 2;
  const GlobalMultilinearModel model = GlobalMultilinearModel::train (
    domain.face_template, test::syntheticShapes (*domain.face_template, identities, expressions, 5), identities, expressions,
    options);
  const Eigen::MatrixXd& u2 = model.getTensor ().getIdentityBasis ();
  const auto& id = model.getIdentityStatistics ();
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR (id.mean[j], u2.col (j).mean (), 1e-15);
    EXPECT_NEAR (id.stddev[j], std::sqrt ((u2.col (j).array () - u2.col (j).mean ()).square ().mean ()), 1e-15);
    // Orthonormal columns over N rows have RMS 1 / sqrt (N): the reference's box half-width.
    EXPECT_NEAR (id.mean[j] * id.mean[j] + id.stddev[j] * id.stddev[j], 1.0 / identities, 1e-12);
  }
  EXPECT_EQ (model.getExpressionStatistics ().mean.size (), 2);
}

TEST (GlobalMultilinearModel, RejectsBadShapesRanksAndParts)
{
  const SmallDomain domain;
  const Eigen::MatrixXd shapes = test::syntheticShapes (*domain.face_template, 3, 2, 6);
  EXPECT_THROW (GlobalMultilinearModel::train (domain.face_template, shapes, 3, 3), InvalidInputError);
  EXPECT_THROW (GlobalMultilinearModel::train (nullptr, shapes, 3, 2), InvalidInputError);
  GlobalMultilinearOptions options;
  options.identity_rank = 4;
  EXPECT_THROW (GlobalMultilinearModel::train (domain.face_template, shapes, 3, 2, options), InvalidInputError);
  options.identity_rank = 0;
  options.variance_fraction = 0.0;
  EXPECT_THROW (GlobalMultilinearModel::train (domain.face_template, shapes, 3, 2, options), InvalidInputError);
  Eigen::MatrixXd with_nan = shapes;
  with_nan (4, 4) = std::nan ("");
  EXPECT_THROW (GlobalMultilinearModel::train (domain.face_template, with_nan, 3, 2), InvalidInputError);

  const GlobalMultilinearModel model = GlobalMultilinearModel::train (domain.face_template, shapes, 3, 2);
  const MultilinearModel& tensor = model.getTensor ();
  ModeSpectra rising = model.getSpectra ();
  rising.identity[2] = rising.identity[0] + 1.0;
  EXPECT_THROW (GlobalMultilinearModel (domain.face_template, tensor, rising, model.getIdentityStatistics (),
                                        model.getExpressionStatistics ()),
                InvalidInputError);
  GlobalMultilinearModel::WeightStatistics negative = model.getIdentityStatistics ();
  negative.stddev[0] = -1.0;
  EXPECT_THROW (
    GlobalMultilinearModel (domain.face_template, tensor, model.getSpectra (), negative, model.getExpressionStatistics ()),
    InvalidInputError);
  const SmallDomain other (3, 3, 2);
  EXPECT_THROW (GlobalMultilinearModel (other.face_template, tensor, model.getSpectra (), model.getIdentityStatistics (),
                                        model.getExpressionStatistics ()),
                InvalidInputError);
}
