#pragma once

#include <pcl/mlwave/common/mesh.h>

#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief Parses Wavefront OBJ text: v, vt, vn and f records (1-based or negative indices).
  *
  * Polygons keep their size. Texture coordinates are kept when every face has them; normals
  * are kept per vertex when every corner names the normal numbered like its vertex (as formatObj
  * writes them, one "vn" per vertex) or when every corner of a vertex names the same normal and
  * every vertex is used by a face. Other records (g, o, s, usemtl, mtllib, l) are ignored. A file
  * with only comments is an empty mesh (formatObj writes one for an empty mesh); a file with no
  * bytes, or only blanks, is FileError "empty file". Throws FileError naming \a source and the line.
  */
Mesh
parseObj (std::string_view text, const std::string& source);

/** \brief Reads an .obj or gzip-compressed .obj.gz file. */
Mesh
loadObj (const std::string& path);

/** \brief The mesh as OBJ text: "v x y z", "vt u v", "vn x y z", then "f a/b/c ..." per face.
  *
  * Texture coordinates are written when the mesh has texture polygons; normals one per vertex,
  * numbered like the vertices. Throws InvalidInputError when the mesh fails Mesh::validate or holds
  * NaN or Inf normals or texture coordinates (which parseObj would refuse). */
std::string
formatObj (const Mesh& mesh);

/** \brief Writes formatObj(mesh) atomically; gzip-compressed when \a path ends in ".gz". */
void
saveObj (const std::string& path, const Mesh& mesh);

} // namespace mlwave
} // namespace pcl
