#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/ict_face_template.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/synth/bnd_layout.h>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <map>

namespace pcl {
namespace mlwave {

namespace {
constexpr const char* kFormat = "pcl_mlwave_bnd_layout";

std::size_t
lineOf (const YAML::Node& node)
{
  return node.Mark ().line >= 0 ? static_cast<std::size_t> (node.Mark ().line) + 1 : 0;
}

[[noreturn]] void
failAt (const std::string& source, const YAML::Node& node, const std::string& message)
{
  const std::size_t line = lineOf (node);
  if (line == 0)
    throw FileError (source, message);
  throw FileError::atLine (source, line, message);
}

template <typename T> T
valueOf (const YAML::Node& node, const std::string& source, const std::string& what)
{
  if (!node.IsScalar ())
    failAt (source, node, what + " must be a plain value");
  try {
    return node.as<T> ();
  }
  catch (const YAML::Exception&) {
    failAt (source, node, what + " '" + node.Scalar () + "' is not valid");
  }
}

int
templateVertex (const std::string& name)
{
  for (const IctLandmark& landmark : ictLandmarks ())
    if (landmark.name == name)
      return landmark.vertex;
  throw InvalidInputError ("'" + name + "' is not an ICT template landmark");
}

BndRowRule
parseRule (int row, const YAML::Node& node, const std::string& source)
{
  const std::string what = "row " + std::to_string (row);
  if (!node.IsMap ())
    failAt (source, node, what + " must be a map {vertex: N, at: NAME} or {vertex: N, along: [...], fraction: F}");
  BndRowRule rule;
  rule.row = row;
  for (const auto& entry : node) {
    const std::string key = valueOf<std::string> (entry.first, source, what + " key");
    if (key == "vertex")
      rule.vertex = valueOf<int> (entry.second, source, what + " vertex");
    else if (key == "at")
      rule.at = valueOf<std::string> (entry.second, source, what + " landmark");
    else if (key == "down_mm")
      rule.down_mm = valueOf<double> (entry.second, source, what + " down_mm");
    else if (key == "fraction")
      rule.fraction = valueOf<double> (entry.second, source, what + " fraction");
    else if (key == "along") {
      if (!entry.second.IsSequence () || entry.second.size () < 2)
        failAt (source, entry.second, what + " 'along' must list at least two landmarks");
      for (const YAML::Node& name : entry.second)
        rule.along.push_back (valueOf<std::string> (name, source, what + " polyline landmark"));
    }
    else
      failAt (source, entry.first, what + ": unknown key '" + key + "'");
  }
  if (rule.vertex < 0)
    failAt (source, node, what + " needs a vertex >= 0");
  if (rule.at.empty () == rule.along.empty ())
    failAt (source, node, what + " needs exactly one of 'at' and 'along'");
  if (!std::isfinite (rule.down_mm) || !std::isfinite (rule.fraction) || rule.fraction < 0.0 || rule.fraction > 1.0)
    failAt (source, node, what + ": down_mm must be finite and fraction in [0, 1]");
  try {
    for (const std::string& name : rule.along)
      templateVertex (name);
    if (!rule.at.empty ())
      templateVertex (rule.at);
  }
  catch (const InvalidInputError& error) {
    failAt (source, node, what + ": " + error.what ());
  }
  return rule;
}
} // namespace

BndLayout
BndLayout::parse (std::string_view text, const std::string& source)
{
  YAML::Node root;
  try {
    root = YAML::Load (std::string (text));
  }
  catch (const YAML::Exception& error) {
    throw FileError::atLine (source, static_cast<std::size_t> (error.mark.line + 1), error.msg);
  }
  if (!root.IsMap ())
    throw FileError (source, "a .bnd layout must be a YAML map with format, version, nearest_among_vertices and rows");
  const auto require = [&] (const char* key) {
    const YAML::Node node = root[key];
    if (!node)
      failAt (source, root, std::string ("missing key '") + key + "'");
    return node;
  };
  if (valueOf<std::string> (require ("format"), source, "format") != kFormat)
    failAt (source, root["format"], std::string ("format must be '") + kFormat + "'");
  if (valueOf<int> (require ("version"), source, "version") != 1)
    failAt (source, root["version"], "unsupported .bnd layout version (this build reads 1)");
  BndLayout layout;
  layout.nearest_among_ = valueOf<int> (require ("nearest_among_vertices"), source, "nearest_among_vertices");
  if (layout.nearest_among_ < 1)
    failAt (source, root["nearest_among_vertices"], "nearest_among_vertices must be positive");
  const YAML::Node rows = require ("rows");
  if (!rows.IsMap () || rows.size () == 0)
    failAt (source, rows, "rows must be a non-empty map from row number to rule");
  std::map<int, BndRowRule> by_row;
  for (const auto& entry : rows) {
    const int row = valueOf<int> (entry.first, source, "row number");
    if (row < 0 || !by_row.emplace (row, parseRule (row, entry.second, source)).second)
      failAt (source, entry.first, "row " + std::to_string (row) + " is negative or listed twice");
  }
  if (by_row.rbegin ()->first != static_cast<int> (by_row.size ()) - 1)
    failAt (source, rows, "rows must be numbered 0.." + std::to_string (by_row.size () - 1) + " without gaps");
  for (auto& [row, rule] : by_row)
    layout.rows_.push_back (std::move (rule));
  return layout;
}

BndLayout
BndLayout::load (const std::string& path)
{
  return parse (readFileBytes (path), path);
}

std::vector<int>
BndLayout::vertices () const
{
  std::vector<int> result;
  for (const BndRowRule& rule : rows_)
    result.push_back (rule.vertex);
  return result;
}

LandmarkSet
BndLayout::landmarksOn (const Eigen::Matrix3Xd& vertices) const
{
  LandmarkSet landmarks;
  for (const BndRowRule& rule : rows_) {
    if (rule.vertex >= vertices.cols ())
      throw InvalidInputError (".bnd row " + std::to_string (rule.row) + " uses vertex " + std::to_string (rule.vertex) +
                               " of a mesh with " + std::to_string (vertices.cols ()) + " vertices");
    landmarks.add (std::to_string (rule.row), vertices.col (rule.vertex), rule.vertex);
  }
  return landmarks;
}

Eigen::Vector3d
bndRowPoint (const BndRowRule& rule, const Eigen::Matrix3Xd& neutral)
{
  const auto point = [&] (const std::string& name) -> Eigen::Vector3d {
    const int vertex = templateVertex (name);
    if (vertex >= neutral.cols ())
      throw InvalidInputError ("landmark '" + name + "' is outside the given face");
    return neutral.col (vertex);
  };
  if (!rule.at.empty ())
    return point (rule.at) - rule.down_mm * Eigen::Vector3d::UnitY ();
  if (rule.along.size () < 2 || !(rule.fraction >= 0.0 && rule.fraction <= 1.0))
    throw InvalidInputError (".bnd row " + std::to_string (rule.row) + " needs a polyline and a fraction in [0, 1]");
  std::vector<Eigen::Vector3d> corners;
  double length = 0.0;
  for (const std::string& name : rule.along) {
    corners.push_back (point (name));
    if (corners.size () > 1)
      length += (corners.back () - corners[corners.size () - 2]).norm ();
  }
  double left = rule.fraction * length;
  for (std::size_t k = 1; k < corners.size (); ++k) {
    const double segment = (corners[k] - corners[k - 1]).norm ();
    if (left <= segment && segment > 0.0)
      return corners[k - 1] + (left / segment) * (corners[k] - corners[k - 1]);
    left -= segment;
  }
  return corners.back ();
}

int
resolveBndRow (const BndRowRule& rule, const Eigen::Matrix3Xd& neutral, int searchable)
{
  if (!rule.at.empty () && rule.down_mm == 0.0)
    return templateVertex (rule.at);
  const Eigen::Vector3d target = bndRowPoint (rule, neutral);
  const Eigen::Index count = std::min<Eigen::Index> (searchable, neutral.cols ());
  Eigen::Index best = -1;
  double best_distance = std::numeric_limits<double>::infinity ();
  for (Eigen::Index v = 0; v < count; ++v) {
    const double distance = (neutral.col (v) - target).squaredNorm ();
    if (distance < best_distance)
      best_distance = distance, best = v;
  }
  if (best < 0)
    throw InvalidInputError ("no vertex to search for .bnd row " + std::to_string (rule.row));
  return static_cast<int> (best);
}

} // namespace mlwave
} // namespace pcl
