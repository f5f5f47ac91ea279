#pragma once

#include <pcl/mlwave/synth/expression_recipes.h>
#include <pcl/mlwave/synth/seeded_random.h>

#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief Expressions that no training database of ours contains, for evaluation sets that cannot be overfitted.
  *
  * Training uses the recipes of launch_configs/synth/expressions.yaml: six symmetric prototypes at four
  * intensities. The kinds below are drawn fresh for every scan from ICT-FaceKit's expression shapes:
  * - "MIX": 3 to 5 random shapes of the whole kit, each side drawn apart (asymmetric), weights 0.3..1;
  * - "ASYM": one prototype on one side of the face only, at 0.6..1 of its apex;
  * - "SPEECH": a speech-like mouth shape: jaw opening with one of funnel, pucker, press, stretch, roll, shrug;
  * - "HELD": 2 or 3 shapes that no recipe uses (cheek puff, jaw sideways or forward, mouth sideways or rolled, ...).
  */
class UnseenExpressions
{
public:
  /** \brief The kinds, in the order above. */
  static const std::vector<std::string>& kinds ();
  /** \brief True for one of kinds (). */
  static bool isKind (const std::string& code);

  /** \brief \a kit_shapes: the expression shapes available (IctFaceKit::expressionNames ()). Throws
    * InvalidInputError when a kind's shapes are missing from the kit. */
  UnseenExpressions (const ExpressionRecipes& recipes, std::vector<std::string> kit_shapes);

  /** \brief One expression of \a kind, drawn from \a random (deterministic for a given stream). */
  BlendWeights draw (const std::string& kind, SeededRandom& random) const;

  /** \brief The shapes that no recipe uses (HELD draws from these). */
  const std::vector<std::string>& heldOutShapes () const { return held_out_; }

private:
  const ExpressionRecipes& recipes_;
  std::vector<std::string> shapes_;    ///< every kit shape with a visible face deformation
  std::vector<std::string> held_out_;  ///< of those, the ones no recipe uses
};

} // namespace mlwave
} // namespace pcl
