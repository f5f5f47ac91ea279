// The model: loading, what it is, synthesis of faces from per-coefficient weights, template landmarks.
#include "bindings.h"
#include "data_files.h"
#include "numpy_arrays.h"
#include "python_mesh.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>
#include <pcl/mlwave/wavelet/wavelet_basis.h>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <optional>

namespace mlw_python {

using namespace pcl::mlwave;
using ModelPtr = std::shared_ptr<MultilinearWaveletModel>;

namespace {

/** \a object as per-coefficient weights of \a rank rows; None: the training means. */
Eigen::MatrixXd
weightsOrMean (py::handle object, const std::string& name, const Eigen::MatrixXd& mean)
{
  if (object.is_none ())
    return mean;
  return matrixFromNumpy (object, name, mean.rows (), mean.cols ());
}

py::tuple
withFaces (const MultilinearWaveletModel& model, Eigen::Matrix3Xd vertices)
{
  return py::make_tuple (pointsToNumpy (std::move (vertices)), facesToNumpy (model.getFaceTemplate ().faces ()));
}

Eigen::Matrix3Xd
gridVertices (const MultilinearWaveletModel& model, py::handle vertices, const std::string& name)
{
  Eigen::Matrix3Xd points = pointsFromNumpy (vertices, name);
  if (points.cols () != model.getFaceTemplate ().numVertices ())
    throw InvalidInputError (name + ": " + std::to_string (points.cols ()) + " vertices, the model's grid has " +
                             std::to_string (model.getFaceTemplate ().numVertices ()));
  return points;
}

} // namespace

void
bindModel (py::module_& m)
{
  py::class_<MultilinearWaveletModel, ModelPtr> model (
    m, "Model",
    "A multilinear wavelet model: one small multilinear model per wavelet coefficient, on the face template's grid.\n"
    "Vertices are (N, 3) float64 in the template's row-major grid order (N = rows * cols); weights are per\n"
    "coefficient: identity (identity_rank, num_coefficients), expression (expression_rank, num_coefficients).");
  model
    .def_property_readonly ("num_vertices", [] (const MultilinearWaveletModel& self) { return self.getFaceTemplate ().numVertices (); })
    .def_property_readonly ("num_coefficients", &MultilinearWaveletModel::numCoefficients)
    .def_property_readonly ("identity_rank", &MultilinearWaveletModel::identityRank)
    .def_property_readonly ("expression_rank", &MultilinearWaveletModel::expressionRank)
    .def_property_readonly ("num_training_identities", &MultilinearWaveletModel::numTrainingIdentities)
    .def_property_readonly ("num_training_expressions", &MultilinearWaveletModel::numTrainingExpressions)
    .def_property_readonly ("num_levels", [] (const MultilinearWaveletModel& self) { return self.getHierarchy ().numLevels (); })
    .def_property_readonly ("grid_shape",
                            [] (const MultilinearWaveletModel& self) {
                              const GridSize grid = self.getFaceTemplate ().grid ();
                              return py::make_tuple (grid.rows, grid.cols);
                            },
                            "(rows, cols) of the template grid.")
    .def_property_readonly ("basis", [] (const MultilinearWaveletModel& self) { return toString (self.getBasis ()); },
                            "'linear' or 'cubic' wavelet basis.")
    .def_property_readonly ("unit", [] (const MultilinearWaveletModel& self) { return toString (self.getUnit ()); })
    .def_property_readonly ("metadata", &MultilinearWaveletModel::getMetadata, "Training metadata, {key: value}.")
    .def_property_readonly ("landmark_names", [] (const MultilinearWaveletModel& self) { return self.getFaceTemplate ().landmarkNames (); },
                            "The template's landmark names, the names fit() matches landmarks by.")
    .def_property_readonly ("faces", [] (const MultilinearWaveletModel& self) { return facesToNumpy (self.getFaceTemplate ().faces ()); },
                            "(F, 4) int32: the grid quads whose corners all carry data (those mlw_fit writes).")
    .def_property_readonly ("mask", [] (const MultilinearWaveletModel& self) { return vectorToNumpy (self.getFaceTemplate ().mask ()); },
                            "(N,) uint8: 1 where a grid vertex carries no data (filled).")
    .def_property_readonly ("identity_mean", [] (py::object self) {
      return matrixView (self.cast<const MultilinearWaveletModel&> ().getCoefficients ().identity_mean, self);
    }, "(identity_rank, num_coefficients): the training means of the identity weights (the box centres).")
    .def_property_readonly ("expression_mean", [] (py::object self) {
      return matrixView (self.cast<const MultilinearWaveletModel&> ().getCoefficients ().expression_mean, self);
    })
    .def_property_readonly ("identity_stddev", [] (py::object self) {
      return matrixView (self.cast<const MultilinearWaveletModel&> ().getCoefficients ().identity_stddev, self);
    }, "(identity_rank, num_coefficients): the spread of the training identity weights.")
    .def_property_readonly ("expression_stddev", [] (py::object self) {
      return matrixView (self.cast<const MultilinearWaveletModel&> ().getCoefficients ().expression_stddev, self);
    })
    .def ("mean_face", [] (const MultilinearWaveletModel& self) { return withFaces (self, self.meanShape ()); },
          "The mean training face: (vertices (N, 3), faces (F, 4)).")
    .def ("synthesize",
          [] (const MultilinearWaveletModel& self, py::object identity, py::object expression) {
            const auto& coefficients = self.getCoefficients ();
            const Eigen::MatrixXd w2 = weightsOrMean (identity, "synthesize: identity", coefficients.identity_mean);
            const Eigen::MatrixXd w3 = weightsOrMean (expression, "synthesize: expression", coefficients.expression_mean);
            Eigen::Matrix3Xd vertices;
            {
              py::gil_scoped_release release;
              vertices = self.synthesise (w2, w3);
            }
            return withFaces (self, std::move (vertices));
          },
          py::arg ("identity") = py::none (), py::arg ("expression") = py::none (),
          "The face of per-coefficient weights (None: the training means): (vertices (N, 3), faces (F, 4)).\n"
          "identity is (identity_rank, num_coefficients), expression (expression_rank, num_coefficients), e.g. a\n"
          "FitResult's weights.")
    .def ("landmarks",
          [] (const MultilinearWaveletModel& self, py::object vertices) {
            return landmarksToPython (self.getFaceTemplate ().landmarkPositions (gridVertices (self, vertices, "landmarks: vertices")));
          },
          py::arg ("vertices"), "The template landmarks on a face of this grid (N, 3): {name: array (3,)}.")
    .def ("mesh",
          [] (const MultilinearWaveletModel& self, py::object vertices) {
            Mesh mesh = self.getFaceTemplate ().mesh (gridVertices (self, vertices, "mesh: vertices"));
            mesh.unit = self.getUnit ();
            return meshToPython (std::move (mesh));
          },
          py::arg ("vertices"), "A Mesh of a face of this grid with the template's faces and mask (as mlw_fit writes it).")
    .def ("__repr__", [] (const MultilinearWaveletModel& self) {
      const GridSize grid = self.getFaceTemplate ().grid ();
      return "<pcl_mlwave.Model " + std::to_string (grid.rows) + " x " + std::to_string (grid.cols) + " grid, " +
             std::to_string (self.numCoefficients ()) + " coefficients, identity rank " +
             std::to_string (self.identityRank ()) + ", expression rank " + std::to_string (self.expressionRank ()) +
             ", " + toString (self.getBasis ()) + " wavelets>";
    });

  m.def ("load_model",
         [] (std::optional<std::filesystem::path> path) {
           const std::string file = path ? path->string () : dataFile ("models/default.mlw.gz");
           py::gil_scoped_release release;
           return std::make_shared<MultilinearWaveletModel> (loadModel (file));
         },
         py::arg ("path") = py::none (),
         "Reads a model file (.mlw, .mlw.gz); None: the shipped default model (models/default.mlw.gz).\n"
         "Raises FileError naming the file and byte offset for a foreign, truncated or corrupt file.");
}

} // namespace mlw_python
