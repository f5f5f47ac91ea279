#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/synth/unseen_expressions.h>

#include <algorithm>

namespace pcl {
namespace mlwave {

namespace {

std::size_t
pick (SeededRandom& random, std::size_t count)
{
  return std::min (count - 1, static_cast<std::size_t> (random.uniform () * static_cast<double> (count)));
}

bool
endsWith (const std::string& text, const std::string& suffix)
{
  return text.size () >= suffix.size () && text.compare (text.size () - suffix.size (), suffix.size (), suffix) == 0;
}

/** The name of the other side's shape ("_L" <-> "_R"), or empty for a midline shape. */
std::string
mirrorOf (const std::string& name)
{
  if (endsWith (name, "_L"))
    return name.substr (0, name.size () - 2) + "_R";
  if (endsWith (name, "_R"))
    return name.substr (0, name.size () - 2) + "_L";
  return {};
}

} // namespace

const std::vector<std::string>&
UnseenExpressions::kinds ()
{
  static const std::vector<std::string> names = {"MIX", "ASYM", "SPEECH", "HELD"};
  return names;
}

bool
UnseenExpressions::isKind (const std::string& code)
{
  const std::vector<std::string>& all = kinds ();
  return std::find (all.begin (), all.end (), code) != all.end ();
}

UnseenExpressions::UnseenExpressions (const ExpressionRecipes& recipes, std::vector<std::string> kit_shapes)
: recipes_ (recipes)
{
  std::sort (kit_shapes.begin (), kit_shapes.end ());
  const std::vector<std::string> used = recipes.shapesUsed ();
  for (const std::string& name : kit_shapes) {
    // Pupils and gaze move only the eyeballs, which the face region does not hold.
    if (name.rfind ("PupilDilate", 0) == 0 || name.rfind ("eyeLook", 0) == 0)
      continue;
    shapes_.push_back (name);
    if (std::find (used.begin (), used.end (), name) == used.end ())
      held_out_.push_back (name);
  }
  const auto require = [&] (const std::string& name) {
    if (!std::binary_search (kit_shapes.begin (), kit_shapes.end (), name))
      throw InvalidInputError ("unseen expressions: the kit has no expression shape '" + name + "'");
  };
  for (const char* name : {"jawOpen", "mouthFunnel", "mouthPucker", "mouthPress_L", "mouthPress_R", "mouthStretch_L",
                           "mouthStretch_R", "mouthRollLower", "mouthRollUpper", "mouthShrugUpper"})
    require (name);
  if (held_out_.size () < 3)
    throw InvalidInputError ("unseen expressions: fewer than 3 kit shapes are outside the training recipes");
}

BlendWeights
UnseenExpressions::draw (const std::string& kind, SeededRandom& random) const
{
  BlendWeights weights;
  if (kind == "MIX") {
    const int count = 3 + static_cast<int> (pick (random, 3));
    for (int i = 0; i < count; ++i)
      weights[shapes_[pick (random, shapes_.size ())]] = random.uniform (0.3, 1.0);
  }
  else if (kind == "ASYM") {
    const std::vector<ExpressionRecipes::Expression>& prototypes = recipes_.expressions ();
    const ExpressionRecipes::Expression& prototype = prototypes[pick (random, prototypes.size ())];
    const std::string side = random.uniform () < 0.5 ? "_L" : "_R";
    for (const auto& [shape, weight] : recipes_.blendWeights (prototype.code, random.uniform (0.6, 1.0)))
      if (mirrorOf (shape).empty () || endsWith (shape, side))
        weights[shape] = weight;
  }
  else if (kind == "SPEECH") {
    static const std::vector<std::vector<std::string>> visemes = {
      {"mouthFunnel"}, {"mouthPucker"}, {"mouthPress_L", "mouthPress_R"}, {"mouthStretch_L", "mouthStretch_R"},
      {"mouthRollLower", "mouthRollUpper"}, {"mouthShrugUpper"}};
    weights["jawOpen"] = random.uniform (0.05, 0.45);
    const double strength = random.uniform (0.4, 1.0);
    for (const std::string& shape : visemes[pick (random, visemes.size ())])
      weights[shape] = strength;
  }
  else if (kind == "HELD") {
    const int count = 2 + static_cast<int> (pick (random, 2));
    for (int i = 0; i < count; ++i)
      weights[held_out_[pick (random, held_out_.size ())]] = random.uniform (0.4, 1.0);
  }
  else
    throw InvalidInputError ("unknown unseen expression kind '" + kind + "' (MIX, ASYM, SPEECH or HELD)");
  return weights;
}

} // namespace mlwave
} // namespace pcl
