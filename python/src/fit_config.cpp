#include "fit_config.h"
#include "data_files.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/common/launch_config.h>

namespace mlw_python {

namespace py = pybind11;
using namespace pcl::mlwave;

namespace {

/** Applies the `track:` keys of \a config to \a track. */
void
applyTrackSection (const LaunchConfig& config, TrackingOptions& track)
{
  track = loadTrackingOptions (config, track);
  // Landmarks reach the tracker under template names (load_landmarks maps them), so the table is not needed here.
  config.getString ("track.landmark_mapping");
}

void
rejectUnusedKeys (const LaunchConfig& config)
{
  const std::vector<std::string> unused = config.unusedKeys ();
  if (!unused.empty ())
    throw InvalidInputError (config.source () + ": unknown key '" + unused.front () + "'");
}

/** The dict as YAML text: JSON is YAML, and json.dumps prints floats exactly; numpy scalars and arrays go in as
  * their Python values. */
std::string
dictToYaml (py::handle dict)
{
  const py::dict given = py::reinterpret_borrow<py::dict> (dict);
  py::dict document;
  if (given.contains ("fit") || given.contains ("track") || given.contains ("initialisation"))
    document = given;
  else
    document["fit"] = given;
  const py::cpp_function plain ([] (py::handle value) -> py::object {
    if (py::hasattr (value, "tolist"))
      return value.attr ("tolist") ();
    throw py::type_error ("config: a value of type " + std::string (py::str (py::type::handle_of (value).attr ("__name__"))) +
                          " is not a number, string, bool or list");
  });
  return py::module_::import ("json").attr ("dumps") (document, py::arg ("default") = plain).cast<std::string> ();
}

} // namespace

FitConfig
loadFitConfig (py::handle config, const std::string& default_file, const FittingOptions& defaults, bool tracking)
{
  FitConfig result;
  const bool is_path = py::isinstance<py::str> (config) || py::hasattr (config, "__fspath__");
  if (!config.is_none () && !is_path && !py::isinstance<py::dict> (config))
    throw py::type_error ("config: expected None, a launch config path or a dict, got " +
                          std::string (py::str (py::type::handle_of (config).attr ("__name__"))));
  const std::string file =
    is_path ? py::str (py::module_::import ("os").attr ("fspath") (config)).cast<std::string> () : dataFile (default_file);
  std::string yaml;
  if (py::isinstance<py::dict> (config))
    yaml = dictToYaml (config);

  py::gil_scoped_release release;
  const LaunchConfig base = LaunchConfig::load (file);
  result.fit = loadFittingOptions (base, defaults);
  result.initialisation = loadAutomaticInitialisationOptions (base);
  if (tracking) {
    applyTrackSection (base, result.track);
    rejectUnusedKeys (base);  // as mlw_track does for its config
  }
  if (!yaml.empty ()) {
    // The loader reports a bad key or value as a FileError of its config; a dict is an argument, not a file, so
    // its problems are InvalidInputError (a ValueError in Python), with the same message.
    try {
      const LaunchConfig overrides = LaunchConfig::parse (yaml, "config dict");
      result.fit = loadFittingOptions (overrides, result.fit);
      result.initialisation = loadAutomaticInitialisationOptions (overrides, result.initialisation);
      if (tracking)
        applyTrackSection (overrides, result.track);
      rejectUnusedKeys (overrides);
    }
    catch (const FileError& error) {
      throw InvalidInputError (error.what ());
    }
  }
  result.fit.validate ();
  result.track.validate ();
  return result;
}

} // namespace mlw_python
