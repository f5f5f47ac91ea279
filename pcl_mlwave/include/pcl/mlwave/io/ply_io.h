#pragma once

#include <pcl/mlwave/common/mesh.h>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The encodings that savePly and formatPly can write. */
enum class PlyEncoding { Ascii, BinaryLittleEndian };

/** \brief Parses a PLY file (format ascii, binary_little_endian or binary_big_endian 1.0).
  *
  * Element "vertex" must have scalar properties x, y and z; nx ny nz become normals, a pair of
  * texture coordinates (s t, u v or texture_u texture_v, first complete pair wins) becomes
  * per-vertex texcoords with texcoord_faces equal to faces, and an integer property "mask"
  * becomes Mesh::mask. Element "face" needs the list property vertex_indices (or vertex_index).
  * Every other property and element is skipped, list properties included. Colours and other
  * attributes are dropped.
  *
  * ASCII data is read as a stream of whitespace-separated values, so a record may span lines.
  * After the last element only whitespace may follow (in both encodings); anything else means the
  * header counts are wrong and is reported.
  *
  * Throws FileError naming \a source: header and ASCII problems with their line, binary problems
  * with their byte offset.
  */
Mesh
parsePly (std::string_view bytes, const std::string& source);

/** \brief Reads a .ply file (gzip-compressed files are decompressed transparently). */
Mesh
loadPly (const std::string& path);

/** \brief The mesh as a PLY file.
  *
  * Positions, normals and texture coordinates are written as double so that parsePly gives back
  * exactly the same numbers; the mask as uchar; faces as "list uchar int vertex_indices" (the
  * count type becomes uint when a polygon has more than 255 corners). PLY has only per-vertex
  * texture coordinates: texcoords are written when every vertex has one texture coordinate
  * (texcoord_faces equal to faces, or each vertex's corners naming one value); per-corner texture
  * coordinates that differ at a vertex (seams) cannot be represented and are dropped. The length
  * unit is not stored. A mesh without faces is written without a face element.
  */
std::string
formatPly (const Mesh& mesh, PlyEncoding encoding);

/** \brief Writes formatPly(mesh, encoding) atomically; gzip-compressed when \a path ends in ".gz". */
void
savePly (const std::string& path, const Mesh& mesh, PlyEncoding encoding = PlyEncoding::BinaryLittleEndian);

/** \brief Per-vertex attributes that a Mesh has no place for, for formatPly to add after the mask: named float
  * scalars (a fit's confidence, its distance to the scan) and colours. parsePly skips them as it skips every
  * property it does not know. */
struct PlyVertexAttributes
{
  struct Scalar
  {
    std::string name;           ///< the property name: letters, digits and '_', not one the mesh writes
    std::vector<float> values;  ///< one per vertex; NaN is written as it is
  };
  std::vector<Scalar> scalars;  ///< "property float NAME", in this order
  /** Empty or one per vertex: "property uchar red/green/blue", after the scalars. */
  std::vector<std::array<std::uint8_t, 3>> colours;
};

/** \brief formatPly with \a attributes added to every vertex; throws InvalidInputError for an attribute whose size
  * is not the vertex count or whose name is empty, not a plain identifier, or taken. */
std::string
formatPly (const Mesh& mesh, PlyEncoding encoding, const PlyVertexAttributes& attributes);

/** \brief Writes formatPly(mesh, encoding, attributes) atomically; gzip-compressed when \a path ends in ".gz". */
void
savePly (const std::string& path, const Mesh& mesh, const PlyVertexAttributes& attributes,
         PlyEncoding encoding = PlyEncoding::BinaryLittleEndian);

} // namespace mlwave
} // namespace pcl
