#pragma once

#include <pcl/mlwave/common/mesh.h>

#include <pcl/PolygonMesh.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace pcl {
namespace mlwave {

/** \brief Converts to a pcl::PolygonMesh: x y z (and normal_x/y/z/curvature when the mesh has normals)
  * in the cloud, every polygon as a pcl::Vertices. Positions become float, as PCL stores them. */
void
toPolygonMesh (const Mesh& mesh, pcl::PolygonMesh& output);

/** \brief Converts from a pcl::PolygonMesh; normals are taken when the cloud has normal_x/y/z fields.
  * Throws InvalidInputError when the cloud lacks x, y or z, has non-finite positions, or a polygon index
  * is out of range. \a unit tags the result (PCL meshes carry no unit). */
Mesh
fromPolygonMesh (const pcl::PolygonMesh& input, LengthUnit unit = LengthUnit::Millimetre);

/** \brief The mesh vertices as a cloud with normals; vertices without normals get NaN normals, the PCL
  * convention for "unknown", so that a later NormalEstimation can fill them. */
void
toPointCloud (const Mesh& mesh, pcl::PointCloud<pcl::PointNormal>& output);

/** \brief A point cloud (no faces) from \a input. Non-finite points are dropped; normals are kept when
  * every kept point has a finite normal. */
Mesh
fromPointCloud (const pcl::PointCloud<pcl::PointNormal>& input, LengthUnit unit = LengthUnit::Millimetre);

} // namespace mlwave
} // namespace pcl
