// Readers and writers: meshes and clouds, landmarks (with the data sets' name tables), fit weights, similarities, units.
#include "bindings.h"
#include "data_files.h"
#include "numpy_arrays.h"
#include "python_mesh.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/fit_result_io.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>
#include <pcl/mlwave/common/units.h>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>

namespace mlw_python {

using namespace pcl::mlwave;

namespace {

/** The table file for \a mapping ("auto": the shipped one for .lm3 and .bnd, none otherwise). */
std::string
mappingTable (const std::string& mapping, const std::string& landmark_path)
{
  if (mapping != "auto")
    return mapping;
  const std::string extension = formatExtension (landmark_path);
  if (extension == ".lm3")
    return dataFile ("launch_configs/landmarks/bosphorus.yaml");
  if (extension == ".bnd")
    return dataFile ("launch_configs/landmarks/bu3dfe_bnd.yaml");
  return "none";
}

py::object
loadMeshPython (const std::filesystem::path& path, const std::string& unit)
{
  const LengthUnit length_unit = parseLengthUnit (unit);
  Mesh mesh;
  {
    py::gil_scoped_release release;
    mesh = loadMesh (path.string (), length_unit);
  }
  return meshToPython (std::move (mesh));
}

void
saveMeshPython (const std::filesystem::path& path, py::object mesh_or_vertices, py::object faces, py::object normals,
                const std::string& unit)
{
  Mesh mesh;
  if (isMeshLike (mesh_or_vertices)) {
    if (!faces.is_none () || !normals.is_none ())
      throw py::type_error ("save_mesh: faces and normals are given by the mesh; pass them only with a vertex array");
    mesh = meshFromPython (mesh_or_vertices, "save_mesh: mesh");
  }
  else {
    mesh.vertices = pointsFromNumpy (mesh_or_vertices, "save_mesh: vertices");
    mesh.faces = facesFromNumpy (faces, "save_mesh: faces");
    if (!normals.is_none ())
      mesh.normals = pointsFromNumpy (normals, "save_mesh: normals");
    mesh.unit = parseLengthUnit (unit);
    mesh.validate ("save_mesh: mesh");
  }
  py::gil_scoped_release release;
  saveMesh (path.string (), mesh);
}

py::dict
loadLandmarksPython (const std::filesystem::path& path, const std::string& unit, const std::string& mapping)
{
  LandmarkSet landmarks;
  {
    py::gil_scoped_release release;
    landmarks = loadLandmarks (path.string (), parseLengthUnit (unit));
    const std::string table = mappingTable (mapping, path.string ());
    if (table != "none") {
      const LandmarkSet raw = landmarks;
      landmarks = loadLandmarkMapping (table).apply (raw);
      if (landmarks.empty () && !raw.empty ())
        throw InvalidInputError (path.string () + ": none of its " + std::to_string (raw.size ()) +
                                 " landmarks maps to a template landmark through " + table);
    }
    landmarks.convertTo (LengthUnit::Millimetre);
  }
  return landmarksToPython (landmarks);
}

void
saveLandmarksPython (const std::filesystem::path& path, py::object landmarks, const std::string& unit)
{
  LandmarkSet set = landmarksFromPython (landmarks, "save_landmarks: landmarks");
  set.convertTo (parseLengthUnit (unit));
  py::gil_scoped_release release;
  saveLandmarks (path.string (), set);
}

} // namespace

void
bindIo (py::module_& m)
{
  m.def ("load_mesh", &loadMeshPython, py::arg ("path"), py::arg ("unit") = "mm",
         "Reads a mesh or point cloud by extension (.obj .ply .off .stl .pcd .wrl, Bosphorus .bnt; also gzipped).\n"
         "unit ('mm', 'cm', 'm') is the file's unit: it tags the result, coordinates are as in the file.\n"
         "Raises FileError naming the file (and line or byte) for an unknown extension or a bad file.");
  m.def ("save_mesh", &saveMeshPython, py::arg ("path"), py::arg ("mesh"), py::arg ("faces") = py::none (),
         py::arg ("normals") = py::none (), py::arg ("unit") = "mm",
         "Writes a Mesh, or a vertex array (N, 3) with optional faces (F, k) and normals, by extension: .obj .ply\n"
         "(binary) .off .wrl .pcd, a trailing .gz compresses (all but .pcd). Written atomically: an error leaves no "
         "file.");
  m.def ("load_landmarks", &loadLandmarksPython, py::arg ("path"), py::arg ("unit") = "mm",
         py::arg ("mapping") = "auto",
         "Reads landmarks (Bosphorus .lm3, BU .bnd, text 'name x y z') as {name: array (3,)} in mm (unit is the\n"
         "file's unit). mapping: 'auto' renames them to the model's template names through the shipped table of the\n"
         "format (launch_configs/landmarks/bosphorus.yaml for .lm3, bu3dfe_bnd.yaml for .bnd; text files keep their\n"
         "names), as mlw_fit does; 'none' keeps the file's names; or the path of a mapping table.");
  m.def ("save_landmarks", &saveLandmarksPython, py::arg ("path"), py::arg ("landmarks"), py::arg ("unit") = "mm",
         "Writes {name: (x, y, z)} (mm) by extension (.lm3, .bnd, or text .txt .lmk .xyz), converted into unit. Atomic.");
  m.def ("load_fit_weights",
         [] (const std::filesystem::path& path) {
           FitWeights weights = loadFitWeights (path.string ());
           return py::make_tuple (matrixToNumpy (std::move (weights.identity)), matrixToNumpy (std::move (weights.expression)));
         },
         py::arg ("path"), "Reads a weights file as mlw_fit writes it: (identity (m2, n), expression (m3, n)).");
  m.def ("save_fit_weights",
         [] (const std::filesystem::path& path, py::object identity, py::object expression) {
           FitWeights weights {matrixFromNumpy (identity, "save_fit_weights: identity", -1, -1),
                               matrixFromNumpy (expression, "save_fit_weights: expression", -1, -1)};
           saveFitWeights (path.string (), weights);
         },
         py::arg ("path"), py::arg ("identity"), py::arg ("expression"),
         "Writes identity (m2, n) and expression (m3, n) weights exactly (shortest round-trip text). Atomic.");
  m.def ("load_similarity",
         [] (const std::filesystem::path& path) { return matrixToNumpy (loadSimilarity (path.string ()).matrix ()); },
         py::arg ("path"), "Reads a similarity file (mlw_fit's .transform.txt) as its 4 x 4 matrix, model -> scan.");
  m.def ("readable_mesh_extensions", &readableMeshExtensions, "The extensions load_mesh reads.");
  m.def ("writable_mesh_extensions", &writableMeshExtensions, "The extensions save_mesh writes.");
  m.def ("unit_factor",
         [] (const std::string& from, const std::string& to) {
           return conversionFactor (parseLengthUnit (from), parseLengthUnit (to));
         },
         py::arg ("from_unit"), py::arg ("to_unit"), "The factor that converts a length in from_unit into to_unit.");
  m.def ("data_file", &dataFile, py::arg ("relative"),
         "A file shipped with pcl_mlwave ('models/default.mlw.gz', 'launch_configs/fit_static.yaml', ...): under\n"
         "$MLW_DATA_DIR, else the source tree the module was built from.");
}

} // namespace mlw_python
