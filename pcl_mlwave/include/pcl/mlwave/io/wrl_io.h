#pragma once

#include <pcl/mlwave/common/mesh.h>

#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief Options of formatWrl / saveWrl. */
struct WrlWriteOptions
{
  /** \brief Texture image referenced by an ImageTexture (e.g. "F0001_AN01WH_F3D.bmp"); none when empty. */
  std::string texture_url;
};

/** \brief Parses VRML 2.0 text (`.wrl`, as BU-3DFE and BU-4DFE store their scans) into one mesh.
  *
  * The file must start with `#VRML V2.0 utf8`. The node tree is walked generically: grouping
  * nodes (Transform, Group, Shape, children, ...) are descended into, unknown nodes and fields are
  * skipped with balanced braces and brackets, PROTO / EXTERNPROTO declarations are skipped, and
  * `DEF name` / `USE name` resolve Coordinate, TextureCoordinate and Normal nodes. Every
  * IndexedFaceSet found anywhere contributes:
  * - positions from `coord Coordinate { point [...] }`, polygons from `coordIndex` (-1 ends a
  *   polygon, the last one may lack it; quads and n-gons are kept as they are);
  * - texture coordinates from `texCoord TextureCoordinate { point [...] }` indexed by
  *   `texCoordIndex`, or by coordIndex when texCoordIndex is absent or empty;
  * - per-vertex normals from `normal Normal { vector [...] }` when normalPerVertex is TRUE (the
  *   default), there is one normal per point, and normalIndex is absent, empty or equal to coordIndex;
  *   other normal layouts are dropped.
  * Several IndexedFaceSets are merged into one mesh with index offsets, in file order; texture
  * coordinates (normals) are kept only when every IndexedFaceSet has them. Transforms, ccw,
  * colours and appearance are ignored: coordinates are returned as stored, tagged mm (the BU unit).
  * `USE` of a whole IndexedFaceSet does not add it a second time.
  *
  * Throws FileError naming \a source and the line for: an empty file, a missing or wrong header,
  * indices out of range, polygons with fewer than 3 vertices, a texCoordIndex whose polygons do
  * not match coordIndex, NaN, Inf or non-numeric values, coordinate lists that are not whole
  * tuples, unbalanced or unclosed brackets and strings (truncated files), USE of an undefined or
  * mismatched name, nesting deeper than 100 levels, shared nodes reused so often that the mesh
  * would hold more numbers than the file has bytes, binary data, and files without IndexedFaceSet.
  */
Mesh
parseWrl (std::string_view text, const std::string& source);

/** \brief Reads a `.wrl` file (or a gzip-compressed one, as `.wrz` files are). */
Mesh
loadWrl (const std::string& path);

/** \brief The mesh as VRML 2.0 text: one Shape with one IndexedFaceSet (solid FALSE, coord,
  * coordIndex, then texCoord and texCoordIndex when the mesh has texture coordinates, then
  * normal when it has normals), and an ImageTexture when options.texture_url is set.
  * parseWrl reads the result back to an equal mesh (the mask is not stored). Throws
  * InvalidInputError when the mesh fails Mesh::validate. */
std::string
formatWrl (const Mesh& mesh, const WrlWriteOptions& options = {});

/** \brief Writes formatWrl (mesh, options) atomically; gzip-compressed when \a path ends in ".gz". */
void
saveWrl (const std::string& path, const Mesh& mesh, const WrlWriteOptions& options = {});

} // namespace mlwave
} // namespace pcl
