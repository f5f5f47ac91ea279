// Fitting: Fitter (one model, one set of options, many scans), the module-level fit(), and FitResult.
#include "bindings.h"
#include "fit_config.h"
#include "fit_result.h"
#include "numpy_arrays.h"
#include "python_mesh.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/face_openings.h>
#include <pcl/mlwave/fitting/scan_fit.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/fitting/unit_check.h>

#include <pybind11/stl.h>

#include <sstream>

namespace mlw_python {

using namespace pcl::mlwave;
using ModelPtr = std::shared_ptr<MultilinearWaveletModel>;

Mesh
scanFromPython (py::handle points, py::handle normals, py::handle faces, const std::string& name)
{
  Mesh scan;
  if (isMeshLike (points)) {
    if (!normals.is_none () || !faces.is_none ())
      throw py::type_error (name + ": normals and faces come with the mesh; pass them only with a point array");
    scan = meshFromPython (points, name + ": scan");
  }
  else {
    scan.vertices = pointsFromNumpy (points, name + ": points");
    if (!normals.is_none ()) {
      scan.normals = pointsFromNumpy (normals, name + ": normals");
      if (scan.normals.cols () != scan.vertices.cols ())
        throw InvalidInputError (name + ": " + std::to_string (scan.normals.cols ()) + " normals for " +
                                 std::to_string (scan.vertices.cols ()) + " points");
    }
    scan.faces = facesFromNumpy (faces, name + ": faces");
    scan.validate (name + ": scan");
  }
  if (scan.vertices.cols () == 0)
    throw InvalidInputError (name + ": the scan has no points");
  scan.convertTo (LengthUnit::Millimetre);
  return scan;
}

void
warnAboutUnits (const MultilinearWaveletModel& model, const LandmarkSet& landmarks, const std::string& name)
{
  const UnitCheck check = checkLandmarkUnits (model.getFaceTemplate ().landmarkPositions (model.meanShape ()), landmarks);
  if (!check.likely_unit)
    return;
  std::ostringstream message;
  message.precision (3);
  message << name << ": the landmarks spread " << check.spread_ratio
          << " times as far as the model's: the data look like " << toString (*check.likely_unit)
          << ", not mm (load them with unit='" << toString (*check.likely_unit) << "')";
  if (PyErr_WarnEx (PyExc_UserWarning, message.str ().c_str (), 2) != 0)
    throw py::error_already_set ();  // warnings turned into errors
}

void
warnAboutFit (const FitResult& result, const std::string& name)
{
  for (const std::string& warning : result.report.warnings)
    if (PyErr_WarnEx (PyExc_UserWarning, (name + ": " + warning).c_str (), 2) != 0)
      throw py::error_already_set ();  // warnings turned into errors
}

namespace {

class PythonFitter
{
public:
  PythonFitter (ModelPtr model, py::object config)
  : model_ (std::move (model))
  {
    if (!model_)
      throw InvalidInputError ("Fitter: model is None");
    const FitConfig options = loadFitConfig (config, "launch_configs/fit_static.yaml", FittingOptions (), false);
    fitter_ = std::make_unique<MultilinearWaveletFitter> (model_);
    fitter_->setOptions (options.fit);
    initialisation_ = options.initialisation;
  }

  PythonFitResult
  fit (py::object points, py::object normals, py::object faces, py::object landmarks, bool occluded) const
  {
    Mesh scan = scanFromPython (points, normals, faces, "fit");
    const LandmarkSet data_landmarks = landmarksFromPython (landmarks, "fit: landmarks");
    warnAboutUnits (*model_, data_landmarks, "fit");
    PythonFitResult out;
    out.model = model_;
    {
      py::gil_scoped_release release;
      const FittingTarget target = FittingTarget::fromMesh (scan);
      // No landmarks: as mlw_fit, the mean face's pose is found on the scan (NoFaceError without a face), the fit
      // runs its surface stage from it, and every template landmark is reported on the fitted face.
      AutomaticInitialisationOptions search = initialisation_;
      search.occlusion_retry = search.occlusion_retry || occluded;  // as mlw_fit --occluded
      ScanFit fit = fitScan (*fitter_, target, data_landmarks.empty () ? std::nullopt : std::optional<LandmarkSet> (data_landmarks),
                             search);
      out.result = std::move (fit.result);
      out.initialisation = std::move (fit.initialisation);
      out.symmetry = std::move (fit.symmetry);
      out.fitted_landmarks = fitter_->modelLandmarks (out.result.fitted_vertices, fit.reported_landmarks);
    }
    warnAboutFit (out.result, "fit");
    return out;
  }

  const ModelPtr& model () const { return model_; }
  const MultilinearWaveletFitter& fitter () const { return *fitter_; }

private:
  ModelPtr model_;
  std::unique_ptr<MultilinearWaveletFitter> fitter_;
  AutomaticInitialisationOptions initialisation_;  ///< the config's `initialisation:` section
};

py::dict
passToPython (const FitPassReport& pass)
{
  py::dict out;
  out["stage"] = pass.stage == FittingStage::Initialisation ? "initialisation" : "surface";
  out["level"] = pass.level;
  out["pass"] = pass.pass;
  out["free_coefficients"] = pass.free_coefficients;
  out["surface_terms"] = pass.surface_terms;
  out["landmark_terms"] = pass.landmark_terms;
  out["initial_cost"] = pass.initial_cost;
  out["final_cost"] = pass.final_cost;
  out["iterations"] = pass.iterations;
  out["unsuccessful_steps"] = pass.unsuccessful_steps;
  out["converged"] = pass.converged;
  out["landmark_rms"] = pass.landmark_rms;
  out["similarity_scale"] = pass.similarity_scale;
  out["last_relative_decrease"] = pass.last_relative_decrease;
  out["seconds"] = pass.seconds;
  return out;
}

py::dict
reportToPython (const FitReport& report)
{
  py::dict out;
  py::list passes;
  for (const FitPassReport& pass : report.passes)
    passes.append (passToPython (pass));
  out["passes"] = passes;
  out["warnings"] = report.warnings;
  out["landmarks_used"] = report.landmarks_used;
  out["mirrored_landmarks_corrected"] = report.mirrored_landmarks_corrected;
  out["similarity_landmark_rms"] = report.similarity_landmark_rms;
  out["correspondence_seconds"] = report.correspondence_seconds;
  out["solve_seconds"] = report.solve_seconds;
  out["total_seconds"] = report.total_seconds;
  out["converged"] = report.converged ();
  out["settled"] = report.settled ();
  out["similarity_refinements"] = report.similarity_refinements;
  return out;
}

const FitResult&
resultOf (py::handle self)
{
  return self.cast<const PythonFitResult&> ().result;
}

} // namespace

void
bindFitResult (py::module_& m)
{
  py::class_<PythonFitResult> (m, "FitResult",
                               "A fitted face. Arrays are read-only views into the result (copy() to edit); vertex\n"
                               "order is the template's row-major grid.")
    .def_property_readonly ("vertices", [] (py::object self) { return pointsView (resultOf (self).fitted_vertices, self); },
                            "(N, 3) fitted vertices in the scan frame, mm (mlw_fit's output mesh).")
    .def_property_readonly ("model_vertices", [] (py::object self) { return pointsView (resultOf (self).model_shape, self); },
                            "(N, 3) the fitted face in the model frame (before the similarity).")
    .def_property_readonly ("faces", [] (const PythonFitResult& self) { return facesToNumpy (self.model->getFaceTemplate ().faces ()); },
                            "(F, 4) int32: the template quads whose corners carry data.")
    .def_property_readonly ("similarity", [] (const PythonFitResult& self) { return matrixToNumpy (self.result.similarity.matrix ()); },
                            "4 x 4 similarity (scale * rotation, translation) mapping the model frame to the scan frame.")
    .def_property_readonly ("scale", [] (const PythonFitResult& self) { return self.result.similarity.scale; })
    .def_property_readonly ("rotation", [] (const PythonFitResult& self) { return matrixToNumpy (self.result.similarity.rotation); })
    .def_property_readonly ("translation", [] (const PythonFitResult& self) {
      return matrixToNumpy (Eigen::MatrixXd (self.result.similarity.translation)).attr ("reshape") (3);
    })
    .def_property_readonly ("identity_weights", [] (py::object self) { return matrixView (resultOf (self).identity_weights, self); },
                            "(identity_rank, num_coefficients) per-coefficient identity weights.")
    .def_property_readonly ("expression_weights", [] (py::object self) { return matrixView (resultOf (self).expression_weights, self); },
                            "(expression_rank, num_coefficients) per-coefficient expression weights.")
    .def_property_readonly ("distances", [] (py::object self) { return vectorView (resultOf (self).vertex_distances, self); },
                            "(N,) distance (mm) of each fitted vertex to its nearest scan point; NaN where masked.")
    .def_property_readonly ("has_correspondence", [] (const PythonFitResult& self) {
      py::array_t<bool> flags (static_cast<py::ssize_t> (self.result.vertex_has_correspondence.size ()));
      std::copy (self.result.vertex_has_correspondence.begin (), self.result.vertex_has_correspondence.end (), flags.mutable_data ());
      return flags;
    }, "(N,) bool: the vertices the final surface term used (unmasked, within the correspondence distance).")
    .def_property_readonly ("landmarks", [] (const PythonFitResult& self) { return landmarksToPython (self.fitted_landmarks); },
                            "The template landmarks on the fitted face (scan frame), named as the data landmarks.")
    .def_property_readonly ("report", [] (const PythonFitResult& self) { return reportToPython (self.result.report); },
                            "The fit's report: passes (a list of dicts), warnings, landmarks_used, timings, converged.")
    .def_property_readonly ("converged", [] (const PythonFitResult& self) { return self.result.report.converged (); })
    .def_property_readonly ("initialisation", [] (const PythonFitResult& self) -> py::object {
      if (!self.initialisation)
        return py::none ();
      const AutomaticInitialisation& found = *self.initialisation;
      py::dict out;
      out["method"] = found.method;
      out["coverage"] = found.coverage;
      out["scan_coverage"] = found.scan_coverage;
      out["median_distance"] = found.median_distance;
      out["robust_residual"] = found.robust_residual;
      out["runner_up_ratio"] = found.runner_up_ratio;
      out["occlusion_aware"] = found.occlusion_aware;
      out["scale"] = found.similarity.scale;
      if (self.symmetry) {
        py::dict symmetry;
        symmetry["refit"] = self.symmetry->refit;
        symmetry["plane_turn_deg"] = self.symmetry->plane.turn_deg;
        symmetry["mirror_inlier_share"] = self.symmetry->plane.inlier_share;
        symmetry["outcome"] = self.symmetry->outcome;
        out["symmetry"] = symmetry;
      }
      return out;
    }, "How the pose was found for a fit without landmarks (a dict: method, coverage and scan_coverage (shares within "
       "3 mm), median_distance and robust_residual (mm, mm^2), runner_up_ratio, occlusion_aware (the plain search refused "
       "the scan and the occlusion-aware one found it), scale, and symmetry (a dict: refit, whether the fit was redone "
       "from landmarks made symmetric about the scan's symmetry plane; plane_turn_deg; mirror_inlier_share; outcome)), as "
       "mlw_fit's report 'pose:'; None for a fit with landmarks.")
    .def ("mesh",
          [] (const PythonFitResult& self, const std::string& frame, const std::string& holes) {
            if (frame != "scan" && frame != "model")
              throw InvalidInputError ("FitResult.mesh: frame must be 'scan' or 'model', not '" + frame + "'");
            if (holes != "keep" && holes != "fill" && holes != "none")
              throw InvalidInputError ("FitResult.mesh: holes must be 'keep', 'fill' or 'none', not '" + holes + "'");
            const FaceTemplate& face = self.model->getFaceTemplate ();
            const Eigen::Matrix3Xd& geometry = frame == "model" ? self.result.model_shape : self.result.fitted_vertices;
            Mesh mesh = holes == "none" ? face.mesh (geometry)
                                        : outputMesh (face, geometry, holes == "fill" ? HoleMode::Fill : HoleMode::Keep);
            mesh.unit = LengthUnit::Millimetre;
            return meshToPython (std::move (mesh));
          },
          py::arg ("frame") = "scan", py::arg ("holes") = "keep",
          "The fitted face as a Mesh. holes='keep' (default) is exactly what mlw_fit writes: the eye and mouth "
          "openings left open, every other masked grid vertex filled by a harmonic membrane (mlw_fit --holes); "
          "'fill' closes the openings too; 'none' gives the raw fitted vertices with the template's faces and mask.")
    .def ("__repr__", [] (const PythonFitResult& self) {
      std::ostringstream out;
      out.precision (4);
      out << "<pcl_mlwave.FitResult " << self.result.fitted_vertices.cols () << " vertices, scale "
          << self.result.similarity.scale << ", " << self.result.report.landmarks_used << " landmarks, "
          << (self.result.report.converged () ? "converged" : "not converged") << ", " << self.result.report.total_seconds << " s>";
      return out.str ();
    });
}

void
bindFitting (py::module_& m)
{
  bindFitResult (m);
  py::class_<PythonFitter> (m, "Fitter",
                            "Fits one model to scans with one set of options (build once, fit many; fit() may run\n"
                            "in several threads at once, it releases the GIL).\n\n"
                            "config: None (launch_configs/fit_static.yaml, mlw_fit's default), the path of a launch\n"
                            "config (as mlw_fit --config), or a dict of `fit:` keys applied over the default config,\n"
                            "e.g. {'threads': 1, 'smoothing_weight': 100} (or a whole config {'fit': {...}}). Every\n"
                            "key of the launch config's fit section is accepted; unknown keys raise InvalidInputError.")
    .def (py::init<ModelPtr, py::object> (), py::arg ("model"), py::arg ("config") = py::none ())
    .def ("fit", &PythonFitter::fit, py::arg ("points"), py::arg ("normals") = py::none (), py::arg ("faces") = py::none (),
          py::arg ("landmarks") = py::none (), py::arg ("occluded") = false,
          "Fits the model to a scan: points (N, 3) in mm with optional normals (N, 3) and faces (F, k), or a Mesh\n"
          "(converted to mm by its unit); landmarks {template name: (x, y, z)} in the scan frame (names the template\n"
          "lacks are ignored). Without landmarks (None or {}) the face and its pose are found on the scan, as mlw_fit\n"
          "without --landmarks does (FitResult.initialisation says how; NoFaceError when the scan holds no face);\n"
          "occluded=True searches again occlusion-aware when that search refuses the scan, as mlw_fit --occluded.\n"
          "Returns a FitResult. Raises InvalidInputError for too few landmarks, landmarks off the surface, an empty\n"
          "scan or arrays of the wrong shape; TypeError for arrays of the wrong dtype.")
    .def_property_readonly ("model", &PythonFitter::model)
    .def_property_readonly ("threads", [] (const PythonFitter& self) { return self.fitter ().getOptions ().threads; },
                            "Worker threads of a fit (0: all cores); results depend on the count.");

  m.def ("fit",
         [] (ModelPtr model, py::object points, py::object normals, py::object faces, py::object landmarks, py::object config,
             bool occluded) { return PythonFitter (std::move (model), config).fit (points, normals, faces, landmarks, occluded); },
         py::arg ("model"), py::arg ("points"), py::arg ("normals") = py::none (), py::arg ("faces") = py::none (),
         py::arg ("landmarks") = py::none (), py::arg ("config") = py::none (), py::arg ("occluded") = false,
         "fit(model, points, normals=None, faces=None, landmarks=None, config=None, occluded=False):\n"
         "Fitter(model, config).fit(...).");
}

} // namespace mlw_python
