#pragma once
// The fitted mesh as the tools write it: the face surface with the eye and mouth openings kept or filled
// (face_openings.h), and in PLY the per-vertex mask, confidence and distance to the scan, optionally coloured.

#include <pcl/mlwave/template/face_openings.h>
#include <pcl/mlwave/fitting/fit_quality.h>
#include <pcl/mlwave/fitting/fit_result.h>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace mlw_app {

/** What PLY vertex colours show. */
enum class VertexColour
{
  None,
  Distance,   ///< the distance to the scan, the viewer's colour map over [0, kColourRangeMm]; filled vertices grey
  Confidence  ///< 1 - confidence on the same map (blue: sure, red: a guess); filled vertices grey
};

struct FittedMeshOptions
{
  pcl::mlwave::HoleMode holes = pcl::mlwave::HoleMode::Keep;
  VertexColour colour = VertexColour::None;
  static constexpr double kColourRangeMm = 5.0;
};

/** --holes keep|fill and --vertex-colour none|distance|confidence. */
void
addFittedMeshFlags (CLI::App& app, FittedMeshOptions& options);

/** Throws InvalidInputError naming \a output when colours are asked for a format without them (not .ply). */
void
checkFittedMeshOutput (const std::string& output, const FittedMeshOptions& options);

/** Per grid vertex, in [0, 1]: how much the scan says about the vertex. 0 where the template has no data (filled)
  * or the final surface term found no scan point within tau (the model's guess: occluded, beyond the scan);
  * otherwise 1 - d / tau, d the exact distance to the scan (FitQuality::vertex_distances). */
std::vector<float>
vertexConfidence (const pcl::mlwave::FitResult& result, const pcl::mlwave::FitQuality& quality);

/** Writes outputMesh (face, vertices, options.holes) to \a path by its extension; a .ply gets the vertex properties
  * mask (1: filled), confidence and scan_distance_mm (NaN where filled), and the colours of options.colour. */
void
saveFittedMesh (const std::string& path, const pcl::mlwave::FaceTemplate& face, const Eigen::Matrix3Xd& vertices,
                const pcl::mlwave::FitResult& result, const pcl::mlwave::FitQuality& quality,
                const FittedMeshOptions& options);

} // namespace mlw_app
