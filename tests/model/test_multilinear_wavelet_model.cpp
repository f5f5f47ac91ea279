#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/model/multilinear_wavelet_trainer.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>

#include "fitting/small_model.h"

#include <gtest/gtest.h>

#include <random>

using namespace pcl::mlwave;

namespace {
using fitting_test::syntheticShapes;

/** A 3 x 4 base grid refined twice: 9 x 13 = 117 vertices, and a template on it with nothing masked. */
struct SmallDomain
{
  SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::regularGrid (3, 4, 2);
  FaceTemplate::ConstPtr face_template = fitting_test::smallTemplate ();
};
} // namespace

TEST (MultilinearWaveletTrainer, MeanShapeIsTheTrainingMeanExactly)
{
  const SmallDomain domain;
  const Eigen::MatrixXd shapes = syntheticShapes (*domain.face_template, 5, 4, 1);
  const MultilinearWaveletModel model =
    MultilinearWaveletTrainer (domain.hierarchy, domain.face_template).train (shapes, 5, 4, {3, 3});
  Eigen::Matrix3Xd expected = Eigen::Matrix3Xd::Zero (3, 117);
  for (int s = 0; s < 20; ++s)
    expected += shapes.middleCols (3 * s, 3).transpose () / 20.0;
  EXPECT_LT ((model.meanShape () - expected).cwiseAbs ().maxCoeff (), 1e-9);
  EXPECT_EQ (model.numCoefficients (), 117);
  EXPECT_EQ (model.getMetadata ().at ("identities"), "5");
}

TEST (MultilinearWaveletTrainer, FullRankModelReproducesEveryTrainingFaceFromItsPerCoefficientWeights)
{
  const SmallDomain domain;
  const int identities = 4, expressions = 3;
  const Eigen::MatrixXd shapes = syntheticShapes (*domain.face_template, identities, expressions, 2);
  const MultilinearWaveletModel model = MultilinearWaveletTrainer (domain.hierarchy, domain.face_template)
                                          .train (shapes, identities, expressions, {identities, expressions});
  // The training weights of a coefficient are the rows of its HOSVD bases: recompute them independently.
  const std::vector<int>& order = model.gridToHierarchy ();
  Eigen::MatrixXd hierarchical (117, shapes.cols ());
  for (int g = 0; g < 117; ++g)
    hierarchical.row (order[g]) = shapes.row (g);
  model.getWavelet ().analyseInPlace (hierarchical);
  const int i = 2, e = 1;
  Eigen::MatrixXd w2 (identities, 117), w3 (expressions, 117);
  for (int c = 0; c < 117; ++c) {
    Eigen::MatrixXd tensor (3, identities * expressions);
    for (int s = 0; s < identities * expressions; ++s)
      tensor.col (s) = hierarchical.block<1, 3> (c, 3 * s).transpose ();
    const MultilinearModel local = MultilinearModel::train (tensor, identities, expressions, {identities, expressions});
    w2.col (c) = local.getIdentityBasis ().row (i).transpose ();
    w3.col (c) = local.getExpressionBasis ().row (e).transpose ();
  }
  const Eigen::Matrix3Xd face = model.synthesise (w2, w3);
  const Eigen::Matrix3Xd expected = shapes.middleCols (3 * (i * expressions + e), 3).transpose ();
  EXPECT_LT ((face - expected).cwiseAbs ().maxCoeff (), 1e-8);
}

TEST (MultilinearWaveletModel, CoefficientJacobiansMatchFiniteDifferences)
{
  const SmallDomain domain;
  const MultilinearWaveletModel model = MultilinearWaveletTrainer (domain.hierarchy, domain.face_template)
                                          .train (syntheticShapes (*domain.face_template, 5, 4, 3), 5, 4, {3, 3});
  const Eigen::Vector3d w2 (0.2, -0.1, 0.3), w3 (-0.3, 0.25, 0.1);
  Eigen::Vector3d value;
  Eigen::Matrix3Xd j2, j3;
  model.evaluateCoefficient (40, w2, w3, value, &j2, &j3);
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d plus, minus;
    model.evaluateCoefficient (40, w2 + h * Eigen::Vector3d::Unit (k), w3, plus);
    model.evaluateCoefficient (40, w2 - h * Eigen::Vector3d::Unit (k), w3, minus);
    EXPECT_LT ((j2.col (k) - (plus - minus) / (2 * h)).norm (), 1e-7);
    model.evaluateCoefficient (40, w2, w3 + h * Eigen::Vector3d::Unit (k), plus);
    model.evaluateCoefficient (40, w2, w3 - h * Eigen::Vector3d::Unit (k), minus);
    EXPECT_LT ((j3.col (k) - (plus - minus) / (2 * h)).norm (), 1e-7);
  }
}

TEST (MultilinearWaveletTrainer, WeightStatisticsMatchTheOrthonormalBasisScale)
{
  // Columns of an orthonormal basis with N rows have RMS 1 / sqrt (N): the reference's box half-width.
  const SmallDomain domain;
  const MultilinearWaveletModel model = MultilinearWaveletTrainer (domain.hierarchy, domain.face_template)
                                          .train (syntheticShapes (*domain.face_template, 6, 4, 4), 6, 4, {3, 3});
  const auto& k = model.getCoefficients ();
  const Eigen::ArrayXXd rms = (k.identity_mean.array ().square () + k.identity_stddev.array ().square ()).sqrt ();
  EXPECT_LT ((rms - 1.0 / std::sqrt (6.0)).abs ().maxCoeff (), 1e-9);
}

TEST (MultilinearWaveletTrainer, RejectsBadShapesAndRanks)
{
  const SmallDomain domain;
  const MultilinearWaveletTrainer trainer (domain.hierarchy, domain.face_template);
  const Eigen::MatrixXd shapes = syntheticShapes (*domain.face_template, 3, 2, 5);
  EXPECT_THROW (trainer.train (shapes, 3, 3, {}), InvalidInputError);
  EXPECT_THROW (trainer.train (shapes, 3, 2, {4, 2}), InvalidInputError);
  Eigen::MatrixXd with_nan = shapes;
  with_nan (5, 5) = std::nan ("");
  EXPECT_THROW (trainer.train (with_nan, 3, 2, {2, 2}), InvalidInputError);
  EXPECT_THROW (MultilinearWaveletTrainer (SubdivisionHierarchyFactory::regularGrid (3, 3, 2), domain.face_template),
                InvalidInputError);
}

TEST (MultilinearWaveletTrainer, DetailsAreEachCoefficientsTrainingWeightsAndSpectra)
{
  const SmallDomain domain;
  const int identities = 5, expressions = 4;
  const Eigen::MatrixXd shapes = syntheticShapes (*domain.face_template, identities, expressions, 6);
  const MultilinearWaveletTrainer trainer (domain.hierarchy, domain.face_template);
  MultilinearWaveletTrainingDetails details;
  details.want_spectra = true;
  const MultilinearWaveletModel model = trainer.train (shapes, identities, expressions, {3, 2}, &details);
  ASSERT_EQ (details.identity_weights.rows (), identities * 3);
  ASSERT_EQ (details.expression_weights.rows (), expressions * 2);
  ASSERT_EQ (details.identity_variances.rows (), identities);    // min (5, 3 * 4)
  ASSERT_EQ (details.expression_variances.rows (), expressions);  // min (4, 3 * 5)
  const std::vector<int>& order = model.gridToHierarchy ();
  Eigen::MatrixXd hierarchical (117, shapes.cols ());
  for (int g = 0; g < 117; ++g)
    hierarchical.row (order[g]) = shapes.row (g);
  model.getWavelet ().analyseInPlace (hierarchical);
  for (int c : {0, 50, 116}) {
    Eigen::MatrixXd tensor (3, identities * expressions);
    for (int s = 0; s < identities * expressions; ++s)
      tensor.col (s) = hierarchical.block<1, 3> (c, 3 * s).transpose ();
    const MultilinearModel local = MultilinearModel::train (tensor, identities, expressions, {3, 2});
    const Eigen::Map<const Eigen::MatrixXd> u3 (details.expression_weights.col (c).data (), expressions, 2);
    EXPECT_LT ((u3 - local.getExpressionBasis ()).cwiseAbs ().maxCoeff (), 1e-12);
    const Eigen::Map<const Eigen::MatrixXd> u2 (details.identity_weights.col (c).data (), identities, 3);
    EXPECT_LT ((u2 - local.getIdentityBasis ()).cwiseAbs ().maxCoeff (), 1e-12);
    const ModeSpectra spectra = computeModeSpectra (tensor, identities, expressions);
    EXPECT_LT ((details.identity_variances.col (c) - spectra.identity.array ().square ().matrix ()).norm (),
               1e-12 * (1 + spectra.identity.squaredNorm ()));
  }
  // Without the request no spectra are computed.
  MultilinearWaveletTrainingDetails weights_only;
  trainer.train (shapes, identities, expressions, {3, 2}, &weights_only);
  EXPECT_EQ (weights_only.identity_variances.size (), 0);
  EXPECT_EQ (weights_only.expression_weights.cols (), 117);
}

TEST (MultilinearWaveletTrainer, ReportsProgressThroughItsCallbackAndGivesOneModelForAnyThreadCount)
{
  const SmallDomain domain;
  const Eigen::MatrixXd shapes = syntheticShapes (*domain.face_template, 5, 4, 2);
  MultilinearWaveletTrainer trainer (domain.hierarchy, domain.face_template);
  MultilinearWaveletTrainer::Options options;
  std::vector<ProgressEvent> events;
  options.progress = [&] (const ProgressEvent& event) { events.push_back (event); };  // serial calls: no lock
  options.threads = 3;
  const MultilinearWaveletModel threaded = trainer.train (shapes, 5, 4, options);
  ASSERT_EQ (events.size (), 118u) << "0 of 117, then one per coefficient";
  for (std::size_t k = 0; k < events.size (); ++k) {
    EXPECT_EQ (events[k].done, k);
    EXPECT_EQ (events[k].total, 117u);
    EXPECT_EQ (events[k].label, "training");
    EXPECT_EQ (events[k].unit, "coefficients");
  }
  // Each coefficient is trained alone: the thread count changes nothing, bit for bit.
  options.progress = nullptr;
  options.threads = 1;
  const MultilinearWaveletModel single = trainer.train (shapes, 5, 4, options);
  EXPECT_EQ (threaded.getCoefficients ().core, single.getCoefficients ().core);
  EXPECT_EQ (threaded.getCoefficients ().mean, single.getCoefficients ().mean);
  EXPECT_EQ (threaded.getCoefficients ().identity_stddev, single.getCoefficients ().identity_stddev);
}
