#include "python_mesh.h"
#include "numpy_arrays.h"

#include <pcl/mlwave/common/units.h>

namespace mlw_python {

using pcl::mlwave::Mesh;

namespace {

py::object
optionalAttribute (py::handle object, const char* name)
{
  return py::hasattr (object, name) ? py::object (object.attr (name)) : py::object (py::none ());
}

} // namespace

py::object
meshToPython (Mesh mesh)
{
  py::object cls = py::module_::import ("pcl_mlwave.mesh").attr ("Mesh");
  py::object normals = mesh.hasNormals () ? pointsToNumpy (std::move (mesh.normals)) : py::object (py::none ());
  py::object mask = mesh.hasMask () ? py::object (vectorToNumpy (mesh.mask)) : py::object (py::none ());
  py::object texcoords = py::none (), texcoord_faces = py::none ();
  if (mesh.hasTexcoords ()) {
    Eigen::MatrixXd uv = mesh.texcoords.transpose ();  // (T, 2)
    texcoords = matrixToNumpy (std::move (uv));
    texcoord_faces = facesToNumpy (mesh.texcoord_faces);
  }
  py::object faces = facesToNumpy (mesh.faces);
  const std::string unit = pcl::mlwave::toString (mesh.unit);
  return cls (pointsToNumpy (std::move (mesh.vertices)), py::arg ("faces") = faces, py::arg ("normals") = normals,
              py::arg ("mask") = mask, py::arg ("texcoords") = texcoords, py::arg ("texcoord_faces") = texcoord_faces,
              py::arg ("unit") = unit);
}

bool
isMeshLike (py::handle object)
{
  return py::hasattr (object, "vertices");
}

Mesh
meshFromPython (py::handle object, const std::string& name)
{
  Mesh mesh;
  mesh.vertices = pointsFromNumpy (object.attr ("vertices"), name + ".vertices");
  mesh.faces = facesFromNumpy (optionalAttribute (object, "faces"), name + ".faces");
  const py::object normals = optionalAttribute (object, "normals");
  if (!normals.is_none ())
    mesh.normals = pointsFromNumpy (normals, name + ".normals");
  const py::object mask = optionalAttribute (object, "mask");
  if (!mask.is_none ())
    mesh.mask = maskFromNumpy (mask, name + ".mask", mesh.vertices.cols ());
  const py::object texcoords = optionalAttribute (object, "texcoords");
  if (!texcoords.is_none ()) {
    mesh.texcoords = matrixFromNumpy (texcoords, name + ".texcoords", -1, 2).transpose ();
    mesh.texcoord_faces = facesFromNumpy (optionalAttribute (object, "texcoord_faces"), name + ".texcoord_faces");
  }
  const py::object unit = optionalAttribute (object, "unit");
  if (!unit.is_none ())
    mesh.unit = pcl::mlwave::parseLengthUnit (py::str (unit).cast<std::string> ());
  mesh.validate (name);
  return mesh;
}

} // namespace mlw_python
