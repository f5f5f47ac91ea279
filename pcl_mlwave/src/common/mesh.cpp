#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/common/mesh.h>

#include <algorithm>

namespace pcl {
namespace mlwave {

std::size_t
PolygonList::maxPolygonSize () const
{
  std::size_t largest = 0;
  for (std::size_t i = 0; i + 1 < offsets_.size (); ++i)
    largest = std::max (largest, offsets_[i + 1] - offsets_[i]);
  return largest;
}

void
Mesh::validate (const std::string& what) const
{
  const Eigen::Index n = numVertices ();
  if (!vertices.allFinite ())
    throw InvalidInputError (what + ": vertex positions contain NaN or Inf");
  for (std::size_t f = 0; f < faces.size (); ++f) {
    const PolygonView polygon = faces[f];
    if (polygon.size () < 3)
      throw InvalidInputError (what + ": face " + std::to_string (f) + " has fewer than 3 vertices");
    for (int v : polygon)
      if (v < 0 || v >= n)
        throw InvalidInputError (what + ": face " + std::to_string (f) + " references vertex " +
                                 std::to_string (v) + " of " + std::to_string (n));
  }
  if (hasNormals () && normals.cols () != n)
    throw InvalidInputError (what + ": " + std::to_string (normals.cols ()) + " normals for " +
                             std::to_string (n) + " vertices");
  if (hasMask () && static_cast<Eigen::Index> (mask.size ()) != n)
    throw InvalidInputError (what + ": mask has " + std::to_string (mask.size ()) + " entries for " +
                             std::to_string (n) + " vertices");
  if (!texcoord_faces.empty ()) {
    if (texcoord_faces.size () != faces.size ())
      throw InvalidInputError (what + ": texture faces do not parallel the faces");
    for (std::size_t f = 0; f < faces.size (); ++f) {
      if (texcoord_faces[f].size () != faces[f].size ())
        throw InvalidInputError (what + ": face " + std::to_string (f) + " has a texture polygon of another size");
      for (int t : texcoord_faces[f])
        if (t < 0 || t >= texcoords.cols ())
          throw InvalidInputError (what + ": face " + std::to_string (f) + " references texture coordinate " +
                                   std::to_string (t) + " of " + std::to_string (texcoords.cols ()));
    }
  }
}

void
Mesh::convertTo (LengthUnit target)
{
  vertices *= conversionFactor (unit, target);
  unit = target;
}

Mesh
Mesh::triangulated () const
{
  Mesh result;
  result.vertices = vertices;
  result.normals = normals;
  result.mask = mask;
  result.unit = unit;
  result.faces.reserve (faces.size () * 2, faces.indices ().size () * 2);
  for (std::size_t f = 0; f < faces.size (); ++f) {
    const PolygonView polygon = faces[f];
    for (std::size_t k = 1; k + 1 < polygon.size (); ++k)
      result.faces.add ({polygon[0], polygon[k], polygon[k + 1]});
  }
  return result;
}

bool
Mesh::operator== (const Mesh& other) const
{
  auto same = [] (const auto& a, const auto& b) { return a.cols () == b.cols () && a == b; };
  return unit == other.unit && same (vertices, other.vertices) && faces == other.faces &&
         same (normals, other.normals) && same (texcoords, other.texcoords) &&
         texcoord_faces == other.texcoord_faces && mask == other.mask;
}

} // namespace mlwave
} // namespace pcl
