#pragma once
// The library's Mesh as the Python class pcl_mlwave.Mesh (numpy attributes, defined in pcl_mlwave/mesh.py).

#include <pcl/mlwave/common/mesh.h>

#include <pybind11/pybind11.h>

#include <string>

namespace mlw_python {

/** A pcl_mlwave.Mesh holding \a mesh's arrays (positions and normals moved, not copied). */
pybind11::object meshToPython (pcl::mlwave::Mesh mesh);

/** A Mesh from any object with the attributes of pcl_mlwave.Mesh (vertices; faces, normals, mask, texcoords,
  * texcoord_faces and unit optional), validated; \a name is used in error messages. */
pcl::mlwave::Mesh meshFromPython (pybind11::handle object, const std::string& name);

/** Whether \a object looks like a mesh (has a "vertices" attribute) rather than an array of points. */
bool isMeshLike (pybind11::handle object);

} // namespace mlw_python
