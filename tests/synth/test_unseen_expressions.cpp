#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/synth/expression_recipes.h>
#include <pcl/mlwave/synth/unseen_expressions.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

using namespace pcl::mlwave;

namespace {

const std::string kShipped = std::string (MLW_SOURCE_DIR) + "/launch_configs/synth/expressions.yaml";

/** ICT-FaceKit's 53 ARKit shapes and its four extra ones (FACTS.md section 3). */
std::vector<std::string>
kitShapes ()
{
  return {"browDown_L", "browDown_R", "browInnerUp_L", "browInnerUp_R", "browOuterUp_L", "browOuterUp_R", "cheekPuff_L",
          "cheekPuff_R", "cheekSquint_L", "cheekSquint_R", "eyeBlink_L", "eyeBlink_R", "eyeLookDown_L", "eyeLookDown_R",
          "eyeLookIn_L", "eyeLookIn_R", "eyeLookOut_L", "eyeLookOut_R", "eyeLookUp_L", "eyeLookUp_R", "eyeSquint_L",
          "eyeSquint_R", "eyeWide_L", "eyeWide_R", "jawForward", "jawLeft", "jawOpen", "jawRight", "mouthClose",
          "mouthDimple_L", "mouthDimple_R", "mouthFrown_L", "mouthFrown_R", "mouthFunnel", "mouthLeft", "mouthLowerDown_L",
          "mouthLowerDown_R", "mouthPress_L", "mouthPress_R", "mouthPucker", "mouthRight", "mouthRollLower", "mouthRollUpper",
          "mouthShrugLower", "mouthShrugUpper", "mouthSmile_L", "mouthSmile_R", "mouthStretch_L", "mouthStretch_R",
          "mouthUpperUp_L", "mouthUpperUp_R", "noseSneer_L", "noseSneer_R", "cheekRaiser_L", "cheekRaiser_R",
          "PupilDilate_L", "PupilDilate_R"};
}

/** True when \a weights equals the blend of some training label (a recipe at one of its intensities). */
bool
isTrainingExpression (const ExpressionRecipes& recipes, const BlendWeights& weights)
{
  for (const std::string& label : recipes.bu3dfeLabels ()) {
    const auto [code, fraction] = recipes.parseLabel (label);
    if (recipes.blendWeights (code, fraction) == weights)
      return true;
  }
  return false;
}

TEST (UnseenExpressions, EveryKindDrawsExpressionsThatNoTrainingLabelHolds)
{
  const ExpressionRecipes recipes = ExpressionRecipes::load (kShipped);
  const UnseenExpressions unseen (recipes, kitShapes ());
  const std::vector<std::string> used = recipes.shapesUsed ();
  for (const std::string& held : unseen.heldOutShapes ()) {
    EXPECT_EQ (std::find (used.begin (), used.end (), held), used.end ()) << held;
    EXPECT_NE (held.rfind ("eyeLook", 0), 0u) << held;  // no eyeball-only shapes
  }
  EXPECT_GE (unseen.heldOutShapes ().size (), 8u);  // cheek puff, jaw sideways and forward, mouth sideways, rolls, ...
  SeededRandom random = SeededRandom::stream (7, 1);
  for (const std::string& kind : UnseenExpressions::kinds ())
    for (int draw = 0; draw < 40; ++draw) {
      const BlendWeights weights = unseen.draw (kind, random);
      ASSERT_FALSE (weights.empty ()) << kind;
      EXPECT_FALSE (isTrainingExpression (recipes, weights)) << kind;
      for (const auto& [shape, weight] : weights) {
        EXPECT_GT (weight, 0.0) << kind << " " << shape;
        EXPECT_LE (weight, 1.0) << kind << " " << shape;
      }
      if (kind == "HELD")
        for (const auto& entry : weights)
          EXPECT_NE (std::find (unseen.heldOutShapes ().begin (), unseen.heldOutShapes ().end (), entry.first),
                     unseen.heldOutShapes ().end ());
      if (kind == "ASYM") {
        // One side only: no shape appears with its mirror partner.
        for (const auto& entry : weights) {
          const std::string& name = entry.first;
          if (name.size () > 2 && (name.substr (name.size () - 2) == "_L" || name.substr (name.size () - 2) == "_R")) {
            const std::string mirror = name.substr (0, name.size () - 1) + (name.back () == 'L' ? "R" : "L");
            EXPECT_EQ (weights.count (mirror), 0u) << name;
          }
        }
      }
      if (kind == "SPEECH") {
        ASSERT_EQ (weights.count ("jawOpen"), 1u);
        EXPECT_LT (weights.at ("jawOpen"), 0.5);
      }
    }
}

TEST (UnseenExpressions, DrawsAreDeterministicPerStreamAndUnknownKindsFail)
{
  const ExpressionRecipes recipes = ExpressionRecipes::load (kShipped);
  const UnseenExpressions unseen (recipes, kitShapes ());
  SeededRandom a = SeededRandom::stream (11, 3), b = SeededRandom::stream (11, 3), c = SeededRandom::stream (11, 4);
  EXPECT_EQ (unseen.draw ("MIX", a), unseen.draw ("MIX", b));
  SeededRandom a2 = SeededRandom::stream (11, 3);
  EXPECT_NE (unseen.draw ("MIX", a2), unseen.draw ("MIX", c));
  EXPECT_THROW (unseen.draw ("YAWN", a), InvalidInputError);
  EXPECT_TRUE (UnseenExpressions::isKind ("SPEECH"));
  EXPECT_FALSE (UnseenExpressions::isKind ("HA"));
  std::vector<std::string> without_jaw = kitShapes ();
  without_jaw.erase (std::find (without_jaw.begin (), without_jaw.end (), "jawOpen"));
  EXPECT_THROW (UnseenExpressions (recipes, without_jaw), InvalidInputError);
}

} // namespace
