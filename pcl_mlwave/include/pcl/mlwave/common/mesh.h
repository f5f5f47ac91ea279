#pragma once

#include <pcl/mlwave/common/polygon_list.h>
#include <pcl/mlwave/common/units.h>

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief A polygon mesh or point cloud as the face data sets store it.
  *
  * Every optional attribute is either empty or complete:
  * - normals: one per vertex;
  * - texcoords with texcoord_faces: texture coordinates indexed per polygon corner, since OBJ
  *   and VRML index them separately from positions (texcoord_faces parallel to faces);
  * - mask: one flag per vertex, nonzero where the vertex carries no data (holes, fill).
  * A mesh without faces is a point cloud.
  */
struct Mesh
{
  using Ptr = std::shared_ptr<Mesh>;
  using ConstPtr = std::shared_ptr<const Mesh>;

  Eigen::Matrix3Xd vertices;
  PolygonList faces;
  Eigen::Matrix3Xd normals;
  Eigen::Matrix2Xd texcoords;
  PolygonList texcoord_faces;
  std::vector<std::uint8_t> mask;
  LengthUnit unit = LengthUnit::Millimetre;

  Eigen::Index numVertices () const { return vertices.cols (); }
  std::size_t numFaces () const { return faces.size (); }
  bool hasNormals () const { return normals.cols () > 0; }
  bool hasTexcoords () const { return texcoords.cols () > 0; }
  bool hasMask () const { return !mask.empty (); }

  /** \brief Checks the invariants above; throws InvalidInputError naming \a what on violation. */
  void validate (const std::string& what = "mesh") const;

  /** \brief Rescales positions into \a target and retags the mesh (normals are unit and stay). */
  void convertTo (LengthUnit target);

  /** \brief The same mesh with every polygon fanned into triangles (texcoords dropped). */
  Mesh triangulated () const;

  /** \brief Exact equality of every attribute, the unit included. */
  bool operator== (const Mesh& other) const;
  bool operator!= (const Mesh& other) const { return !(*this == other); }
};

} // namespace mlwave
} // namespace pcl
