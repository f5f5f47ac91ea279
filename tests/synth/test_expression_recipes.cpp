#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/synth/expression_recipes.h>
#include <pcl/mlwave/synth/ict_face_kit.h>

#include "test_support.h"

using namespace pcl::mlwave;
using Kind = FileError::Location;

namespace {
const std::string kShipped = std::string (MLW_SOURCE_DIR) + "/launch_configs/synth/expressions.yaml";
}

TEST (ExpressionRecipes, ShippedRecipesGiveTheTwentyFiveBu3dfeLabels)
{
  const ExpressionRecipes recipes = ExpressionRecipes::load (kShipped);
  const std::vector<std::string> labels = recipes.bu3dfeLabels ();
  ASSERT_EQ (labels.size (), 25u);
  EXPECT_EQ (labels.front (), "NE00");
  EXPECT_EQ (labels[1], "AN01");
  EXPECT_EQ (labels.back (), "SU04");
  EXPECT_EQ (recipes.expression ("HA").name, "Happy");
  EXPECT_EQ (recipes.expression ("Surprise").code, "SU");
}

TEST (ExpressionRecipes, HappyIsCheekRaiserPlusLipCornerPullerScaledByIntensity)
{
  const ExpressionRecipes recipes = ExpressionRecipes::load (kShipped);
  const BlendWeights apex = recipes.blendWeights ("HA", 1.0);
  EXPECT_DOUBLE_EQ (apex.at ("mouthSmile_L"), 1.0);
  EXPECT_DOUBLE_EQ (apex.at ("cheekSquint_R"), 0.9);
  const auto [code, fraction] = recipes.parseLabel ("HA02");
  EXPECT_EQ (code, "HA");
  EXPECT_DOUBLE_EQ (fraction, 0.5);
  EXPECT_DOUBLE_EQ (recipes.blendWeights (code, fraction).at ("mouthSmile_R"), 0.5);
  EXPECT_TRUE (recipes.blendWeights ("NE", 0.0).empty ());
  EXPECT_THROW (recipes.parseLabel ("HA07"), InvalidInputError);
}

TEST (ExpressionRecipes, EveryShapeUsedExistsInIctFaceKit)
{
  if (!test::haveIct ())
    GTEST_SKIP () << "ICT-FaceKit not found";
  IctFaceKit::Options options;
  options.identity_modes = 0;
  const IctFaceKit kit = IctFaceKit::load (MLW_ICT_DIR, options);
  for (const std::string& shape : ExpressionRecipes::load (kShipped).shapesUsed ())
    EXPECT_TRUE (kit.hasExpression (shape)) << shape;
}

TEST (ExpressionRecipes, RejectsUnknownUnitsAndBadNumbersWithTheLine)
{
  MLW_EXPECT_FILE_ERROR (ExpressionRecipes::parse ("facs:\n  AU1: {a: 1}\nexpressions:\n  HA: {name: Happy, units: {AU9: 1}}\n"
                                                   "intensities: {\"01\": 1}\n", "r.yaml"),
                         "r.yaml:4: expression HA uses unknown action unit AU9", Kind::Line);
  MLW_EXPECT_FILE_ERROR (ExpressionRecipes::parse ("facs:\n  AU1: {a: .nan}\nexpressions: {}\nintensities: {}\n", "n.yaml"),
                         "n.yaml:2: shape weight is not finite", Kind::Line);
  MLW_EXPECT_FILE_ERROR (ExpressionRecipes::parse ("facs: [1, 2\n", "bad.yaml"), "bad.yaml:", Kind::Line);
  MLW_EXPECT_FILE_ERROR (ExpressionRecipes::parse ("facs: {}\n", "e.yaml"), "missing or malformed 'expressions'", Kind::None);
}
