#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/ict_face_template.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/obj_io.h>
#include <pcl/mlwave/synth/ict_face_kit.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <regex>

namespace pcl {
namespace mlwave {

namespace {
/** Finds <name>.obj or .obj.gz in the ICT shape folder of \a root (see ictShapeDirectory). */
std::string
findShapeFile (const std::string& root, const std::string& name)
{
  const std::filesystem::path base = std::filesystem::path (ictShapeDirectory (root)) / name;
  for (const char* extension : {".obj", ".obj.gz"}) {
    const std::string candidate = base.string () + extension;
    if (std::filesystem::exists (candidate))
      return candidate;
  }
  throw FileError (base.string () + ".obj[.gz]", "ICT-FaceKit shape file not found");
}

/** The expression names listed in FaceXModel/vertex_indices.json ("expressions": [ ... ]). */
std::vector<std::string>
listedExpressions (const std::string& root)
{
  const std::string path = (std::filesystem::path (ictShapeDirectory (root)) / "vertex_indices.json").string ();
  const std::string json = readFileBytes (path);
  const std::size_t key = json.find ("\"expressions\"");
  const std::size_t open = json.find ('[', key);
  const std::size_t close = json.find (']', open);
  if (key == std::string::npos || open == std::string::npos || close == std::string::npos)
    throw FileError (path, "no \"expressions\" list");
  std::vector<std::string> names;
  const std::string list = json.substr (open + 1, close - open - 1);
  const std::regex quoted ("\"([^\"]+)\"");
  for (auto it = std::sregex_iterator (list.begin (), list.end (), quoted); it != std::sregex_iterator (); ++it)
    names.push_back ((*it)[1]);
  return names;
}
} // namespace

IctFaceKit
IctFaceKit::load (const std::string& root, const Options& options)
{
  if (options.identity_modes < 0 || options.identity_modes > 100)
    throw InvalidInputError ("ICT-FaceKit has 100 identity modes; asked for " + std::to_string (options.identity_modes));
  const double to_mm = conversionFactor (LengthUnit::Centimetre, LengthUnit::Millimetre);
  const std::string neutral_path = findShapeFile (root, "generic_neutral_mesh");
  const Mesh full = loadObj (neutral_path);
  if (full.numVertices () < options.region_vertices || static_cast<int> (full.numFaces ()) < options.region_polygons)
    throw FileError (neutral_path, "has " + std::to_string (full.numVertices ()) + " vertices and " +
                                     std::to_string (full.numFaces ()) + " polygons, fewer than the face region");
  IctFaceKit kit;
  kit.neutral_.unit = LengthUnit::Millimetre;
  kit.neutral_.vertices = full.vertices.leftCols (options.region_vertices) * to_mm;
  for (int f = 0; f < options.region_polygons; ++f) {
    const PolygonView polygon = full.faces[static_cast<std::size_t> (f)];
    for (int v : polygon)
      if (v >= options.region_vertices)
        throw FileError (neutral_path, "region polygon " + std::to_string (f) + " uses vertex " + std::to_string (v) +
                                         " outside the region");
    kit.neutral_.faces.add (polygon.begin (), polygon.end ());
  }

  const auto loadDelta = [&] (const std::string& name) {
    const std::string path = findShapeFile (root, name);
    const Mesh shape = loadObj (path);
    if (shape.numVertices () != full.numVertices ())
      throw FileError (path, "has " + std::to_string (shape.numVertices ()) + " vertices, the neutral has " +
                               std::to_string (full.numVertices ()));
    return Eigen::Matrix3Xd ((shape.vertices.leftCols (options.region_vertices) -
                              full.vertices.leftCols (options.region_vertices)) * to_mm);
  };
  for (int k = 0; k < options.identity_modes; ++k) {
    char name[32];
    std::snprintf (name, sizeof (name), "identity%03d", k);
    kit.identity_modes_.push_back (loadDelta (name));
  }
  std::vector<std::string> expressions = options.expressions;
  if (expressions.empty ()) {
    expressions = listedExpressions (root);
    for (const char* extra : {"cheekRaiser_L", "cheekRaiser_R", "PupilDilate_L", "PupilDilate_R"})
      if (std::find (expressions.begin (), expressions.end (), extra) == expressions.end () &&
          (std::filesystem::exists (std::filesystem::path (ictShapeDirectory (root)) / (std::string (extra) + ".obj")) ||
           std::filesystem::exists (std::filesystem::path (ictShapeDirectory (root)) / (std::string (extra) + ".obj.gz"))))
        expressions.push_back (extra);
  }
  for (const std::string& name : expressions)
    kit.expression_deltas_.emplace (name, loadDelta (name));
  return kit;
}

Eigen::Matrix3Xd
IctFaceKit::identityShape (const Eigen::Ref<const Eigen::VectorXd>& coefficients) const
{
  if (coefficients.size () > numIdentityModes ())
    throw InvalidInputError (std::to_string (coefficients.size ()) + " identity coefficients for " +
                             std::to_string (numIdentityModes ()) + " loaded modes");
  Eigen::Matrix3Xd shape = neutral_.vertices;
  for (Eigen::Index k = 0; k < coefficients.size (); ++k)
    shape += coefficients[k] * identity_modes_[static_cast<std::size_t> (k)];
  return shape;
}

std::vector<std::string>
IctFaceKit::expressionNames () const
{
  std::vector<std::string> names;
  for (const auto& entry : expression_deltas_)
    names.push_back (entry.first);
  return names;
}

const Eigen::Matrix3Xd&
IctFaceKit::getExpressionDelta (const std::string& name) const
{
  const auto it = expression_deltas_.find (name);
  if (it == expression_deltas_.end ())
    throw InvalidInputError ("unknown ICT expression shape '" + name + "'");
  return it->second;
}

} // namespace mlwave
} // namespace pcl
