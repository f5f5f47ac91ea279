// The shape-space explorer on the shipped default model, without a display.
#include "shape_explorer.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/face_openings.h>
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
  // The clean output mesh (openings kept, the rest filled) of the mean face ...
  const Mesh clean = outputMesh (model_->getFaceTemplate (), mean, HoleMode::Keep);
  EXPECT_EQ (explorer.scene ().fit.vertices, clean.vertices);
  EXPECT_EQ (explorer.scene ().fit.faces, clean.faces);
  // ... all in neutral grey: no vertex is away from the mean face, so the colour map has nothing to say.
  EXPECT_EQ (explorer.scene ().fit_scalars.size (), mean.cols ());
  EXPECT_TRUE (explorer.scene ().fit_scalars.array ().isNaN ().all ());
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
  // Colours where the face moved (from the mean), grey where it did not or has no data.
  const Eigen::VectorXd moved = (expression_face - mean).colwise ().norm ().transpose ();
  const Eigen::VectorXd& scalars = explorer.scene ().fit_scalars;
  for (Eigen::Index v = 0; v < moved.size (); ++v)
    if (model_->getFaceTemplate ().isMasked (v) || moved[v] < view::ShapeExplorer::kUnchangedMm)
      ASSERT_TRUE (std::isnan (scalars[v])) << v;
    else
      ASSERT_NEAR (scalars[v], moved[v], 1e-9) << v;
  // The same weights through synthesise give the same face where it has data.
  const Eigen::Matrix3Xd synthesised = model_->synthesise (explorer.identityWeights (), explorer.expressionWeights ());
  for (Eigen::Index v = 0; v < moved.size (); ++v)
    if (!model_->getFaceTemplate ().isMasked (v))
      ASSERT_EQ (expression_face.col (v), synthesised.col (v)) << v;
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

TEST_F (ShapeExplorerTest, WithFacesEveryDirectionEndsOnAFaceAndRandomFacesAreBlendsOfThem)
{
  const auto& c = model_->getCoefficients ();
  // Two "faces": weights away from the mean along different components (as a fit's would be, in every coefficient).
  view::ExplorerFace a {"a", c.identity_mean + 1.5 * c.identity_stddev, c.expression_mean};
  a.identity.row (1) -= 2.0 * c.identity_stddev.row (1);
  view::ExplorerFace b {"b", c.identity_mean - c.identity_stddev, c.expression_mean + c.expression_stddev};
  view::ShapeExplorer explorer (model_, "m");
  explorer.setFaces ({a, b});
  ASSERT_TRUE (explorer.faceDirections ());
  EXPECT_EQ (explorer.identityWeights (), c.identity_mean) << "starts at the mean face";
  explorer.setIdentity (0, 1.0);
  EXPECT_TRUE (explorer.identityWeights ().isApprox (a.identity)) << "t = 1 is face a's identity";
  EXPECT_EQ (explorer.expressionWeights (), c.expression_mean) << "identity and expression stay apart";
  explorer.setExpression (1, 1.0);
  EXPECT_TRUE (explorer.expressionWeights ().isApprox (b.expression));
  EXPECT_TRUE (explorer.identityWeights ().isApprox (a.identity));
  explorer.setIdentity (1, 0.5);
  EXPECT_TRUE (explorer.identityWeights ().isApprox (0.5 * (c.identity_mean + b.identity)));
  explorer.setIdentity (1, 5.0);
  EXPECT_DOUBLE_EQ (explorer.identityT (), view::ShapeExplorer::kMaxFaceT);
  EXPECT_EQ (explorer.sliders ()[0].title, "identity: b");
  EXPECT_THROW (explorer.setIdentity (2, 1.0), InvalidInputError) << "two faces, two directions";

  // Keys: j cycles the faces, i steps a quarter of the way, n draws a random blend.
  explorer.handleKey ("0");
  explorer.handleKey ("j");
  EXPECT_EQ (explorer.identityComponent (), 0);
  explorer.handleKey ("i");
  EXPECT_DOUBLE_EQ (explorer.identityT (), 0.25);
  ASSERT_TRUE (explorer.handleKey ("n"));
  const Eigen::MatrixXd random = explorer.identityWeights ();
  // A convex blend: mean + s (a - mean) + (1 - s) (b - mean) for one s in [0, 1].
  const Eigen::MatrixXd da = a.identity - c.identity_mean, db = b.identity - c.identity_mean;
  const double s = (random - c.identity_mean - db).cwiseProduct (da - db).sum () / (da - db).squaredNorm ();
  EXPECT_GE (s, 0.0);
  EXPECT_LE (s, 1.0);
  EXPECT_TRUE (random.isApprox (c.identity_mean + s * da + (1.0 - s) * db, 1e-9));
  const Eigen::MatrixXd expression = explorer.expressionWeights ();
  EXPECT_TRUE (expression.isApprox (a.expression) || expression.isApprox (b.expression)) << "one face's expression";
  EXPECT_NE (explorer.scene ().caption[1].find (" a"), std::string::npos) << explorer.scene ().caption[1];
  // The same seed gives the same face; another seed another.
  view::ShapeExplorer again (model_, "m");
  again.setFaces ({a, b});
  again.randomFace (0);
  EXPECT_EQ (again.identityWeights (), random);
  again.randomFace (1);
  EXPECT_NE (again.identityWeights (), random);
  // Weights of another model are refused with the face's name.
  view::ExplorerFace wrong {"other.weights.txt", Eigen::MatrixXd::Zero (3, 10), Eigen::MatrixXd::Zero (3, 10)};
  try {
    explorer.setFaces ({wrong});
    ADD_FAILURE () << "no error";
  }
  catch (const InvalidInputError& error) {
    EXPECT_NE (std::string (error.what ()).find ("other.weights.txt"), std::string::npos) << error.what ();
  }
}
