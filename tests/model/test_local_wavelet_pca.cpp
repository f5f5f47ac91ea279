// The localized wavelet PCA baseline: per expression and coefficient a 3-component PCA over the identities.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/model/local_wavelet_pca.h>

#include "model/model_test_support.h"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

using namespace pcl::mlwave;
using test::SmallDomain;

namespace {
LocalWaveletPca
trainSmall (const SmallDomain& domain, const Eigen::MatrixXd& shapes, int identities, int expressions,
            WaveletBasis basis = WaveletBasis::Linear)
{
  LocalWaveletPcaTrainer::Options options;
  options.basis = basis;
  return LocalWaveletPcaTrainer (domain.hierarchy, domain.face_template)
    .train (shapes, identities, expressions, options, {"NE00", "HA01", "SU04"});
}

/** Coefficient c of every identity in expression e, analysed independently of the model (3 x identities). */
Eigen::Matrix3Xd
coefficientSample (const LocalWaveletPca& model, const Eigen::MatrixXd& shapes, int c, int e, int identities,
                   int expressions)
{
  Eigen::Matrix3Xd sample (3, identities);
  for (int i = 0; i < identities; ++i) {
    const Eigen::Matrix3Xd face = shapes.middleCols (3 * (i * expressions + e), 3).transpose ();
    sample.col (i) = model.analyse (face).row (c).transpose ();
  }
  return sample;
}
} // namespace

TEST (LocalWaveletPca, ComponentsAreOrthonormalSortedAndCarryTheSampleSpreads)
{
  const SmallDomain domain;
  const int identities = 7, expressions = 3;
  const Eigen::MatrixXd shapes = test::syntheticShapes (*domain.face_template, identities, expressions, 1);
  const LocalWaveletPca model = trainSmall (domain, shapes, identities, expressions);
  ASSERT_EQ (model.numExpressions (), 3);
  EXPECT_EQ (model.expressionIndex ("SU04"), 2);
  for (int e = 0; e < expressions; ++e) {
    const CoefficientPca& pca = model.expression (e);
    for (int c : {0, 17, 60, 116}) {
      const Eigen::Map<const Eigen::Matrix3d> components (pca.components.col (c).data ());
      EXPECT_TRUE ((components.transpose () * components).isIdentity (1e-12));
      EXPECT_GE (pca.stddev (0, c), pca.stddev (1, c));
      EXPECT_GE (pca.stddev (1, c), pca.stddev (2, c));
      // Independently: the sample mean and the covariance eigenvalues (population normalisation).
      const Eigen::Matrix3Xd sample = coefficientSample (model, shapes, c, e, identities, expressions);
      const Eigen::Vector3d mean = sample.rowwise ().mean ();
      EXPECT_LT ((pca.mean.col (c) - mean).norm (), 1e-9);
      const Eigen::Matrix3Xd centred = sample.colwise () - mean;
      const Eigen::Vector3d eigenvalues =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> (centred * centred.transpose () / identities).eigenvalues ().reverse ();
      EXPECT_LT ((pca.stddev.col (c).array ().square ().matrix () - eigenvalues).norm (), 1e-9 * (1 + eigenvalues.norm ()));
      // The training weights are uncorrelated with exactly these spreads.
      const Eigen::Matrix3Xd weights = components.transpose () * centred;
      const Eigen::Matrix3d weight_covariance = weights * weights.transpose () / identities;
      EXPECT_LT ((weight_covariance - Eigen::Matrix3d (eigenvalues.asDiagonal ())).cwiseAbs ().maxCoeff (),
                 1e-9 * (1 + eigenvalues[0]));
    }
  }
}

TEST (LocalWaveletPca, EveryFaceInTheCoefficientSpanIsReproducedExactlyFromItsProjection)
{
  // Three orthonormal components span R^3, so any face (here an unseen one) projects onto itself.
  const SmallDomain domain;
  const int identities = 6, expressions = 3;
  const Eigen::MatrixXd shapes = test::syntheticShapes (*domain.face_template, identities, expressions, 2);
  for (WaveletBasis basis : {WaveletBasis::Linear, WaveletBasis::Cubic}) {
    const LocalWaveletPca model = trainSmall (domain, shapes, identities, expressions, basis);
    const Eigen::MatrixXd unseen = test::syntheticShapes (*domain.face_template, 1, expressions, 3);
    for (int e = 0; e < expressions; ++e) {
      const Eigen::Matrix3Xd face = unseen.middleCols (3 * e, 3).transpose ();
      const Eigen::Matrix3Xd weights = model.project (e, model.analyse (face));
      EXPECT_LT ((model.synthesise (e, weights) - face).cwiseAbs ().maxCoeff (), 1e-9);
    }
  }
}

TEST (LocalWaveletPca, MeanShapeOfAnExpressionIsTheMeanOverIdentities)
{
  const SmallDomain domain;
  const int identities = 5, expressions = 3;
  const Eigen::MatrixXd shapes = test::syntheticShapes (*domain.face_template, identities, expressions, 4);
  const LocalWaveletPca model = trainSmall (domain, shapes, identities, expressions);
  for (int e = 0; e < expressions; ++e) {
    Eigen::Matrix3Xd mean = Eigen::Matrix3Xd::Zero (3, domain.vertices ());
    for (int i = 0; i < identities; ++i)
      mean += shapes.middleCols (3 * (i * expressions + e), 3).transpose () / identities;
    EXPECT_LT ((model.meanShape (e) - mean).cwiseAbs ().maxCoeff (), 1e-10);
    EXPECT_LT ((model.synthesise (e, Eigen::Matrix3Xd::Zero (3, model.numCoefficients ())) - mean).cwiseAbs ().maxCoeff (),
               1e-10);
  }
}

TEST (LocalWaveletPca, CoefficientJacobianIsTheComponentMatrix)
{
  const SmallDomain domain;
  const LocalWaveletPca model = trainSmall (domain, test::syntheticShapes (*domain.face_template, 5, 3, 5), 5, 3);
  const Eigen::Vector3d w (0.5, -1.0, 2.0);
  Eigen::Vector3d value, shifted;
  Eigen::Matrix3d jacobian;
  model.evaluateCoefficient (1, 40, w, value, &jacobian);
  model.evaluateCoefficient (1, 40, w + Eigen::Vector3d::UnitY (), shifted);
  EXPECT_LT ((shifted - value - jacobian.col (1)).norm (), 1e-12);
  EXPECT_LT ((value - model.expression (1).mean.col (40) - jacobian * w).norm (), 1e-12);
  Eigen::Matrix3Xd weights = Eigen::Matrix3Xd::Zero (3, model.numCoefficients ());
  weights.col (40) = w;
  EXPECT_LT ((model.coefficientsFor (1, weights).row (40).transpose () - value).norm (), 1e-12);
}

TEST (LocalWaveletPca, ComponentSignsAreDeterministic)
{
  const SmallDomain domain;
  const LocalWaveletPca model = trainSmall (domain, test::syntheticShapes (*domain.face_template, 5, 3, 6), 5, 3);
  for (int c = 0; c < model.numCoefficients (); ++c) {
    const Eigen::Map<const Eigen::Matrix3d> components (model.expression (0).components.col (c).data ());
    for (int j = 0; j < 3; ++j) {
      Eigen::Index largest;
      components.col (j).cwiseAbs ().maxCoeff (&largest);
      EXPECT_GT (components (largest, j), 0.0);
    }
  }
}

TEST (LocalWaveletPca, RejectsBadInput)
{
  const SmallDomain domain;
  const LocalWaveletPcaTrainer trainer (domain.hierarchy, domain.face_template);
  const Eigen::MatrixXd shapes = test::syntheticShapes (*domain.face_template, 3, 2, 7);
  EXPECT_THROW (trainer.train (shapes, 3, 3, {}), InvalidInputError);
  EXPECT_THROW (trainer.train (shapes, 3, 2, {}, {"only one"}), InvalidInputError);
  EXPECT_THROW (trainer.train (shapes.leftCols (6), 1, 2, {}), InvalidInputError);
  Eigen::MatrixXd with_nan = shapes;
  with_nan (2, 3) = std::numeric_limits<double>::infinity ();
  EXPECT_THROW (trainer.train (with_nan, 3, 2, {}), InvalidInputError);
  EXPECT_THROW (LocalWaveletPcaTrainer (SubdivisionHierarchyFactory::regularGrid (3, 3, 2), domain.face_template),
                InvalidInputError);

  const LocalWaveletPca model = trainer.train (shapes, 3, 2, {}, {"a", "b"});
  std::vector<CoefficientPca> expressions {model.expression (0), model.expression (1)};
  EXPECT_THROW (LocalWaveletPca (domain.hierarchy, WaveletBasis::Linear, 2, domain.face_template, 3, {"a", "a"}, expressions),
                InvalidInputError);
  expressions[1].components (0, 5) += 0.1;  // no longer orthonormal
  EXPECT_THROW (LocalWaveletPca (domain.hierarchy, WaveletBasis::Linear, 2, domain.face_template, 3, {"a", "b"}, expressions),
                InvalidInputError);
  expressions[1] = model.expression (1);
  expressions[1].stddev (2, 9) = -1e-3;
  EXPECT_THROW (LocalWaveletPca (domain.hierarchy, WaveletBasis::Linear, 2, domain.face_template, 3, {"a", "b"}, expressions),
                InvalidInputError);
  EXPECT_THROW (model.expressionIndex ("c"), InvalidInputError);
  EXPECT_THROW (model.expression (2), InvalidInputError);
}
