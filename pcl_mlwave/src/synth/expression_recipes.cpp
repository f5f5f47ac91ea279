#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/synth/expression_recipes.h>

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <set>

namespace pcl {
namespace mlwave {

namespace {
double
finiteNumber (const YAML::Node& node, const std::string& source, const std::string& what)
{
  double value = 0.0;
  try {
    value = node.as<double> ();
  }
  catch (const YAML::Exception&) {
    throw FileError::atLine (source, static_cast<std::size_t> (node.Mark ().line + 1), what + " is not a number");
  }
  if (!std::isfinite (value))
    throw FileError::atLine (source, static_cast<std::size_t> (node.Mark ().line + 1), what + " is not finite");
  return value;
}

YAML::Node
requireMap (const YAML::Node& parent, const char* key, const std::string& source)
{
  const YAML::Node node = parent[key];
  if (!node || !node.IsMap ())
    throw FileError (source, std::string ("missing or malformed '") + key + "' table");
  return node;
}
} // namespace

ExpressionRecipes
ExpressionRecipes::load (const std::string& path)
{
  return parse (readFileBytes (path), path);
}

ExpressionRecipes
ExpressionRecipes::parse (const std::string& yaml, const std::string& source)
{
  YAML::Node root;
  try {
    root = YAML::Load (yaml);
  }
  catch (const YAML::Exception& error) {
    throw FileError::atLine (source, static_cast<std::size_t> (error.mark.line + 1), error.msg);
  }
  if (!root.IsMap ())
    throw FileError (source, "not a YAML map of facs, expressions and intensities");
  ExpressionRecipes recipes;
  for (const auto& unit : requireMap (root, "facs", source)) {
    BlendWeights shapes;
    if (!unit.second.IsMap ())
      throw FileError::atLine (source, static_cast<std::size_t> (unit.second.Mark ().line + 1),
                               "action unit " + unit.first.as<std::string> () + " must map shapes to weights");
    for (const auto& shape : unit.second)
      shapes[shape.first.as<std::string> ()] = finiteNumber (shape.second, source, "shape weight");
    recipes.facs_[unit.first.as<std::string> ()] = shapes;
  }
  for (const auto& entry : requireMap (root, "expressions", source)) {
    Expression expression;
    expression.code = entry.first.as<std::string> ();
    const std::size_t line = static_cast<std::size_t> (entry.second.Mark ().line + 1);
    if (expression.code.size () != 2 || expression.code == "NE")
      throw FileError::atLine (source, line, "expression code '" + expression.code + "' must be two letters other than NE");
    if (!entry.second.IsMap () || !entry.second["name"] || !entry.second["units"] || !entry.second["units"].IsMap ())
      throw FileError::atLine (source, line, "expression " + expression.code + " needs a name and a units map");
    expression.name = entry.second["name"].as<std::string> ();
    for (const auto& unit : entry.second["units"]) {
      const std::string au = unit.first.as<std::string> ();
      if (!recipes.facs_.count (au))
        throw FileError::atLine (source, line, "expression " + expression.code + " uses unknown action unit " + au);
      expression.units[au] = finiteNumber (unit.second, source, "action unit strength");
    }
    recipes.expressions_.push_back (expression);
  }
  for (const auto& level : requireMap (root, "intensities", source)) {
    const std::string key = level.first.as<std::string> ();
    if (key.size () != 2 || !std::isdigit (static_cast<unsigned char> (key[0])) || !std::isdigit (static_cast<unsigned char> (key[1])))
      throw FileError::atLine (source, static_cast<std::size_t> (level.second.Mark ().line + 1),
                               "intensity level '" + key + "' must be two digits");
    recipes.intensities_[key] = finiteNumber (level.second, source, "intensity");
  }
  if (recipes.expressions_.empty () || recipes.intensities_.empty ())
    throw FileError (source, "needs at least one expression and one intensity level");
  return recipes;
}

const ExpressionRecipes::Expression&
ExpressionRecipes::expression (const std::string& code) const
{
  for (const Expression& expression : expressions_)
    if (expression.code == code || expression.name == code)
      return expression;
  throw InvalidInputError ("unknown expression '" + code + "'");
}

BlendWeights
ExpressionRecipes::blendWeights (const std::string& code, double fraction) const
{
  BlendWeights weights;
  if (code == "NE")
    return weights;
  for (const auto& unit : expression (code).units)
    for (const auto& shape : facs_.at (unit.first))
      weights[shape.first] += fraction * unit.second * shape.second;
  return weights;
}

std::vector<std::string>
ExpressionRecipes::bu3dfeLabels () const
{
  std::vector<std::string> labels {"NE00"};
  for (const Expression& expression : expressions_)
    for (const auto& level : intensities_)
      labels.push_back (expression.code + level.first);
  return labels;
}

std::pair<std::string, double>
ExpressionRecipes::parseLabel (const std::string& label) const
{
  if (label == "NE00")
    return {"NE", 0.0};
  if (label.size () != 4)
    throw InvalidInputError ("expression label '" + label + "' is not of the form HA03");
  const auto level = intensities_.find (label.substr (2));
  if (level == intensities_.end ())
    throw InvalidInputError ("expression label '" + label + "' has an unknown intensity level");
  return {expression (label.substr (0, 2)).code, level->second};
}

std::vector<std::string>
ExpressionRecipes::shapesUsed () const
{
  std::set<std::string> shapes;
  for (const Expression& expression : expressions_)
    for (const auto& unit : expression.units)
      for (const auto& shape : facs_.at (unit.first))
        shapes.insert (shape.first);
  return {shapes.begin (), shapes.end ()};
}

} // namespace mlwave
} // namespace pcl
