// The shape-space explorer on the shipped default model, without a display.
#include "shape_explorer.h"

#include <pcl/mlwave/exceptions.h>
#include <pcl/mlwave/io/model_io.h>

#include <gtest/gtest.h>

using namespace pcl::mlwave;

namespace {

class ShapeExplorerTest : public ::testing::Test
{
protected:
  static void SetUpTestSuite ()
  {
    model_ = std::make_shared<const MultilinearWaveletModel> (loadModel (MLW_SOURCE_DIR "/models/default.mlw.gz"));
  }
  static void TearDownTestSuite () { model_.reset (); }

  static std::shared_ptr<const MultilinearWaveletModel> model_;
};

std::shared_ptr<const MultilinearWaveletModel> ShapeExplorerTest::model_;

} // namespace

TEST_F (ShapeExplorerTest, StartsAtTheMeanWeightsAndTheirFace)
{
  view::ShapeExplorer explorer (model_, "default.mlw.gz");
  const auto& c = model_->getCoefficients ();
  EXPECT_EQ (explorer.identityWeights (), c.identity_mean);
  EXPECT_EQ (explorer.expressionWeights (), c.expression_mean);
  const Eigen::Matrix3Xd mean = model_->synthesise (c.identity_mean, c.expression_mean);
  EXPECT_EQ (explorer.scene ().fit.vertices, mean);
  EXPECT_EQ (explorer.scene ().fit.numFaces (), model_->getFaceTemplate ().faces ().size ());
  EXPECT_EQ (explorer.scene ().fit_scalars.size (), mean.cols ());
  EXPECT_EQ (explorer.scene ().fit_scalars.maxCoeff (), 0.0);
  EXPECT_EQ (explorer.scene ().fit_landmarks.size (), model_->getFaceTemplate ().landmarks ().size ());
}

TEST_F (ShapeExplorerTest, IdentityAndExpressionMoveTheirOwnWeightsOnly)
{
  view::ShapeExplorer explorer (model_, "m");
  const auto& c = model_->getCoefficients ();
  explorer.setIdentity (1, 2.0);
  Eigen::MatrixXd expected = c.identity_mean;
  expected.row (1) += 2.0 * c.identity_stddev.row (1);
  EXPECT_TRUE (explorer.identityWeights ().isApprox (expected));
  EXPECT_EQ (explorer.expressionWeights (), c.expression_mean) << "the identity slider moved expression weights";
  const Eigen::Matrix3Xd identity_face = explorer.scene ().fit.vertices;

  explorer.setIdentity (1, 0.0);
  explorer.setExpression (2, -1.5);
  EXPECT_EQ (explorer.identityWeights (), c.identity_mean) << "the expression slider moved identity weights";
  expected = c.expression_mean;
  expected.row (2) -= 1.5 * c.expression_stddev.row (2);
  EXPECT_TRUE (explorer.expressionWeights ().isApprox (expected));
  const Eigen::Matrix3Xd expression_face = explorer.scene ().fit.vertices;

  // Both move the face, differently, and the colours show how far from the mean.
  const Eigen::Matrix3Xd mean = model_->synthesise (c.identity_mean, c.expression_mean);
  EXPECT_GT ((identity_face - mean).colwise ().norm ().maxCoeff (), 5.0);
  EXPECT_GT ((expression_face - mean).colwise ().norm ().maxCoeff (), 1.0);
  EXPECT_GT ((identity_face - expression_face).colwise ().norm ().maxCoeff (), 5.0);
  EXPECT_TRUE (explorer.scene ().fit_scalars.isApprox ((expression_face - mean).colwise ().norm ().transpose ()));
  // The same weights through synthesise give the same face.
  EXPECT_EQ (expression_face, model_->synthesise (explorer.identityWeights (), explorer.expressionWeights ()));
}

TEST_F (ShapeExplorerTest, KeysAndSlidersStepClampAndChooseComponents)
{
  view::ShapeExplorer explorer (model_, "m");
  EXPECT_TRUE (explorer.handleKey ("i"));
  EXPECT_DOUBLE_EQ (explorer.identityT (), 0.5);
  EXPECT_DOUBLE_EQ (explorer.expressionT (), 0.0);
  for (int k = 0; k < 10; ++k)
    explorer.handleKey ("e");
  EXPECT_DOUBLE_EQ (explorer.expressionT (), view::ShapeExplorer::kMaxT);
  explorer.handleKey ("E");
  EXPECT_DOUBLE_EQ (explorer.expressionT (), 2.5);
  explorer.handleKey ("j");
  EXPECT_EQ (explorer.identityComponent (), 1);
  explorer.handleKey ("J");
  explorer.handleKey ("J");
  EXPECT_EQ (explorer.identityComponent (), 2) << "wraps around the rank";
  explorer.handleKey ("k");
  EXPECT_EQ (explorer.expressionComponent (), 1);
  EXPECT_DOUBLE_EQ (explorer.identityT (), 0.5) << "choosing a component keeps the offset";
  explorer.handleKey ("0");
  EXPECT_DOUBLE_EQ (explorer.identityT (), 0.0);
  EXPECT_DOUBLE_EQ (explorer.expressionT (), 0.0);
  EXPECT_FALSE (explorer.handleKey ("z"));

  const auto sliders = explorer.sliders ();
  ASSERT_EQ (sliders.size (), 2u);
  EXPECT_EQ (sliders[0].title, "identity 3 (sd)");
  EXPECT_EQ (sliders[1].title, "expression 2 (sd)");
  EXPECT_DOUBLE_EQ (sliders[0].minimum, -3.0);
  EXPECT_DOUBLE_EQ (sliders[0].maximum, 3.0);
  EXPECT_TRUE (explorer.setSlider (1, -2.25));
  EXPECT_DOUBLE_EQ (explorer.expressionT (), -2.25);
  EXPECT_DOUBLE_EQ (explorer.identityT (), 0.0);
  EXPECT_FALSE (explorer.setSlider (1, -2.25)) << "no change, no new face";
  EXPECT_DOUBLE_EQ (explorer.sliders ()[1].value, -2.25);

  EXPECT_THROW (explorer.setIdentity (3, 1.0), InvalidInputError);
  EXPECT_THROW (explorer.setExpression (-1, 1.0), InvalidInputError);
  EXPECT_THROW (explorer.setExpression (0, std::nan ("")), InvalidInputError);
}
