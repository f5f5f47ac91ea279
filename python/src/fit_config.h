#pragma once
// Fitting and tracking parameters from Python, always through the loader the tools use (loadFittingOptions), so
// that every key of a launch config's `fit:` section works here too, including keys added later:
//   None        the tool's default launch config (launch_configs/fit_static.yaml, track_bu4dfe.yaml for tracking);
//   path        that launch config over the library defaults, as `mlw_fit --config PATH`;
//   dict        keys of the `fit:` section ({"threads": 1, "smoothing_weight": 100}) or a whole config
//               ({"fit": {...}, "track": {...}, "initialisation": {...}}), applied over the default launch config. The dict goes to the
//               loader as YAML (JSON text, which YAML reads), so its errors are the loader's (raised as
//               InvalidInputError: the loader's FileError names a file, and a dict is none).

#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/fitting_options.h>
#include <pcl/mlwave/tracking/sequence_tracker.h>

#include <pybind11/pybind11.h>

#include <string>

namespace mlw_python {

struct FitConfig
{
  pcl::mlwave::FittingOptions fit;
  pcl::mlwave::TrackingOptions track;
  /** The pose search of a scan (or first frame) without landmarks: the `initialisation:` section. */
  pcl::mlwave::AutomaticInitialisationOptions initialisation;
};

/** \a config (None, path or dict) over \a default_file (relative to the data directory) and \a defaults; reads the
  * `track:` section only when \a tracking. Unknown keys are errors. */
FitConfig
loadFitConfig (pybind11::handle config, const std::string& default_file, const pcl::mlwave::FittingOptions& defaults,
               bool tracking);

} // namespace mlw_python
