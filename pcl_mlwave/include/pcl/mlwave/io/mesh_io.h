#pragma once

#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/common/mesh.h>

#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief Reads a mesh or point cloud, choosing the reader by extension (a trailing ".gz" is allowed):
  * .obj .ply .off .stl .pcd .wrl, and Bosphorus .bnt (its valid pixels, triangulated between neighbours);
  * .pcd only uncompressed.
  * The file carries no unit; \a unit tags the result. Throws FileError for an unknown extension or bad file. */
Mesh
loadMesh (const std::string& path, LengthUnit unit = LengthUnit::Millimetre);

/** \brief Writes \a mesh by extension: .obj .ply (binary) .off .wrl .pcd. Atomic. A trailing ".gz"
  * (all but .pcd) writes the file gzip-compressed, which loadMesh reads back. */
void
saveMesh (const std::string& path, const Mesh& mesh);

/** \brief Reads landmarks by extension: Bosphorus .lm3, BU .bnd, or plain text (.txt, .lmk, .xyz). */
LandmarkSet
loadLandmarks (const std::string& path, LengthUnit unit = LengthUnit::Millimetre);

/** \brief Writes landmarks by extension: .lm3, .bnd or plain text (.txt, .lmk, .xyz). Atomic. */
void
saveLandmarks (const std::string& path, const LandmarkSet& landmarks);

/** \brief The extensions loadMesh and saveMesh accept, for help texts. */
std::vector<std::string> readableMeshExtensions ();
std::vector<std::string> writableMeshExtensions ();

} // namespace mlwave
} // namespace pcl
