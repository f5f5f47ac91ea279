#include "fitted_mesh.h"

#include "../view/palette.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/ply_io.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

using namespace pcl::mlwave;

namespace mlw_app {

namespace {

bool
isPlyPath (std::string path)
{
  if (path.size () > 3 && path.compare (path.size () - 3, 3, ".gz") == 0)
    path.resize (path.size () - 3);
  std::transform (path.begin (), path.end (), path.begin (), [] (unsigned char c) { return std::tolower (c); });
  return path.size () > 4 && path.compare (path.size () - 4, 4, ".ply") == 0;
}

} // namespace

void
addFittedMeshFlags (CLI::App& app, FittedMeshOptions& options)
{
  app.add_option ("--holes", options.holes,
                  "output mesh: keep (default) leaves the template's eye and mouth openings open and fills every "
                  "other masked grid vertex inside the face outline (nostrils, folds) by a harmonic membrane; fill "
                  "closes the openings too. Filled vertices are flagged (PLY property mask = 1)")
    ->transform (CLI::CheckedTransformer (std::map<std::string, HoleMode> {{"keep", HoleMode::Keep}, {"fill", HoleMode::Fill}}))
    ->default_str ("keep");
  app.add_option ("--vertex-colour,--vertex-color", options.colour,
                  "PLY output only: vertex colours of the distance to the scan (0 to 5 mm, blue to red) or of "
                  "1 - confidence; filled vertices grey. Default none")
    ->transform (CLI::CheckedTransformer (std::map<std::string, VertexColour> {
      {"none", VertexColour::None}, {"distance", VertexColour::Distance}, {"confidence", VertexColour::Confidence}}))
    ->default_str ("none");
}

void
checkFittedMeshOutput (const std::string& output, const FittedMeshOptions& options)
{
  if (options.colour != VertexColour::None && !isPlyPath (output))
    throw InvalidInputError (output + ": --vertex-colour needs a .ply output (the other mesh formats carry no colours)");
}

std::vector<float>
vertexConfidence (const FitResult& result, const FitQuality& quality)
{
  std::vector<float> confidence (static_cast<std::size_t> (quality.vertex_distances.size ()), 0.0f);
  const double tau = quality.tau_mm > 0.0 ? quality.tau_mm : 1.0;
  for (Eigen::Index g = 0; g < quality.vertex_distances.size (); ++g) {
    const double d = quality.vertex_distances[g];
    const bool used = static_cast<std::size_t> (g) < result.vertex_has_correspondence.size () &&
                      result.vertex_has_correspondence[static_cast<std::size_t> (g)];
    if (used && std::isfinite (d))
      confidence[static_cast<std::size_t> (g)] = static_cast<float> (std::clamp (1.0 - d / tau, 0.0, 1.0));
  }
  return confidence;
}

void
saveFittedMesh (const std::string& path, const FaceTemplate& face, const Eigen::Matrix3Xd& vertices,
                const FitResult& result, const FitQuality& quality, const FittedMeshOptions& options)
{
  const Mesh mesh = outputMesh (face, vertices, options.holes);
  if (!isPlyPath (path)) {
    checkFittedMeshOutput (path, options);
    saveMesh (path, mesh);
    return;
  }
  PlyVertexAttributes attributes;
  const std::vector<float> confidence = vertexConfidence (result, quality);
  std::vector<float> distance (confidence.size (), std::numeric_limits<float>::quiet_NaN ());
  for (std::size_t g = 0; g < distance.size (); ++g)
    if (std::isfinite (quality.vertex_distances[static_cast<Eigen::Index> (g)]))
      distance[g] = static_cast<float> (quality.vertex_distances[static_cast<Eigen::Index> (g)]);
  if (options.colour != VertexColour::None) {
    attributes.colours.resize (confidence.size ());
    for (std::size_t g = 0; g < confidence.size (); ++g)
      attributes.colours[g] =
        face.isMasked (static_cast<Eigen::Index> (g)) ? view::palette::kScan
        : options.colour == VertexColour::Distance ? view::colourMap (distance[g] / FittedMeshOptions::kColourRangeMm)
                                                   : view::colourMap (1.0 - confidence[g]);
  }
  attributes.scalars.push_back ({"confidence", confidence});
  attributes.scalars.push_back ({"scan_distance_mm", distance});
  savePly (path, mesh, attributes);
}

} // namespace mlw_app
