#pragma once
// A fit's outcome as Python sees it: the library's FitResult with what is needed to present it (the template's faces,
// the fitted landmarks), exposed as read-only numpy views that keep the result alive.

#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/scan_fit.h>
#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/common/mesh.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <pybind11/pybind11.h>

#include <memory>
#include <optional>
#include <string>

namespace mlw_python {

struct PythonFitResult
{
  std::shared_ptr<const pcl::mlwave::MultilinearWaveletModel> model;
  pcl::mlwave::FitResult result;
  /** The template landmarks on the fitted face (scan frame), in the order and names of the data landmarks. */
  pcl::mlwave::LandmarkSet fitted_landmarks;
  /** How the pose was found when the fit had no landmarks (mlw_fit's report "pose:"); empty otherwise. */
  std::optional<pcl::mlwave::AutomaticInitialisation> initialisation;
  /** The symmetry stage of a fit without landmarks (mlw_fit's report "pose: symmetry:"); empty otherwise. */
  std::optional<pcl::mlwave::SymmetryStage> symmetry;
};

/** The scan of fit (points, normals, faces) or fit (mesh): in mm, validated; \a name prefixes error messages. */
pcl::mlwave::Mesh
scanFromPython (pybind11::handle points, pybind11::handle normals, pybind11::handle faces, const std::string& name);

/** Python warnings for a scan whose landmarks look like another unit (as mlw_fit warns) ... */
void
warnAboutUnits (const pcl::mlwave::MultilinearWaveletModel& model, const pcl::mlwave::LandmarkSet& landmarks,
                const std::string& name);

/** ... and for the fit's own warnings (a corrected mirrored labelling, ...). */
void
warnAboutFit (const pcl::mlwave::FitResult& result, const std::string& name);

void bindFitResult (pybind11::module_& module);

} // namespace mlw_python
