// Tracking: SequenceTracker fits frame after frame, each from the previous one (paper section 5.3).
#include "bindings.h"
#include "fit_config.h"
#include "fit_result.h"
#include "numpy_arrays.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/tracking/sequence_tracker.h>

#include <pybind11/stl.h>

#include <mutex>
#include <optional>

namespace mlw_python {

using namespace pcl::mlwave;
using ModelPtr = std::shared_ptr<MultilinearWaveletModel>;

namespace {

class PythonTracker
{
public:
  PythonTracker (ModelPtr model, py::object config, std::optional<int> identity_frames)
  : model_ (std::move (model))
  {
    if (!model_)
      throw InvalidInputError ("SequenceTracker: model is None");
    FittingOptions defaults;
    defaults.temporal_weight = 1.0;  // as mlw_track
    FitConfig options = loadFitConfig (config, "launch_configs/track_bu4dfe.yaml", defaults, true);
    if (identity_frames)
      options.track.identity_frames = *identity_frames;
    fitter_ = std::make_unique<MultilinearWaveletFitter> (model_);
    fitter_->setOptions (options.fit);
    tracker_ = std::make_unique<SequenceTracker> (*fitter_, options.track);
    initialisation_ = options.initialisation;
  }

  PythonFitResult
  track (py::object points, py::object landmarks, py::object normals, py::object faces)
  {
    Mesh scan = scanFromPython (points, normals, faces, "track");
    const LandmarkSet data_landmarks = landmarksFromPython (landmarks, "track: landmarks");
    if (!data_landmarks.empty ())
      warnAboutUnits (*model_, data_landmarks, "track");
    PythonFitResult out;
    out.model = model_;
    {
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock (mutex_);  // one frame at a time: each starts from the last
      const FittingTarget target = FittingTarget::fromMesh (scan);
      // A first frame without landmarks starts, as in mlw_track, from the face found on the scan (NoFaceError
      // without one); every template landmark is then reported on it.
      std::optional<FirstFrameStart> first = tracker_->firstFrameStart (target, data_landmarks, initialisation_);
      std::optional<SimilarityTransform> first_pose;
      LandmarkSet fit_landmarks = data_landmarks;
      if (first) {
        first_pose = first->initialisation.similarity;
        fit_landmarks = first->landmarks ();  // the symmetric ones where the symmetry stage redid the fit
        out.initialisation = std::move (first->initialisation);
        out.symmetry = std::move (first->symmetry);
      }
      out.result = tracker_->track (target, fit_landmarks, first_pose);
      // At the frame's landmark names; on a frame without any every template landmark, as mlw_track writes them.
      out.fitted_landmarks = fitter_->reportedLandmarks (out.result.fitted_vertices, data_landmarks);
    }
    warnAboutFit (out.result, "track");
    return out;
  }

  const TrackingState& state () const { return tracker_->state (); }
  const SequenceTracker& tracker () const { return *tracker_; }
  const MultilinearWaveletFitter& fitter () const { return *fitter_; }
  const ModelPtr& model () const { return model_; }

private:
  ModelPtr model_;
  std::unique_ptr<MultilinearWaveletFitter> fitter_;  // before tracker_, which refers to it
  std::unique_ptr<SequenceTracker> tracker_;
  AutomaticInitialisationOptions initialisation_;  ///< the config's `initialisation:` section
  std::mutex mutex_;
};

} // namespace

void
bindTracking (py::module_& m)
{
  py::class_<PythonTracker> (m, "SequenceTracker",
                             "Tracks a motion sequence frame by frame (paper section 5.3): the first frame is a full\n"
                             "static fit; every later one starts from the previous frame's weights and similarity\n"
                             "(the identity free on every frame by default, fixed after K frames with identity_frames=K; the\n"
                             "similarity refined from the surface), and the temporal term (fit.temporal_weight, rho_T) pulls it\n"
                             "towards the previous shape.\n\n"
                             "config: None (launch_configs/track_bu4dfe.yaml, mlw_track's default), a launch config\n"
                             "path (as mlw_track --config), or a dict of fit keys (or {'fit': {...}, 'track':\n"
                             "{'identity_frames': K}}) over the default. identity_frames overrides track.identity_frames:\n"
                             "the identity is fitted on the first K frames, then fixed to their mean (0: free on every frame).")
    .def (py::init<ModelPtr, py::object, std::optional<int>> (), py::arg ("model"), py::arg ("config") = py::none (),
          py::arg ("identity_frames") = py::none ())
    .def ("track", &PythonTracker::track, py::arg ("frame_points"), py::arg ("landmarks") = py::none (),
          py::arg ("normals") = py::none (), py::arg ("faces") = py::none (),
          "Fits the next frame (points (N, 3) or a Mesh, mm) and advances the state. landmarks {template name: (x, y, z)}\n"
          "re-solve the similarity; without them a later frame starts from the previous one and is refined from the\n"
          "surface (fit.similarity_refinement_last_level), and a first frame from the face found on the scan, as\n"
          "mlw_track and fit() without landmarks do (FitResult.initialisation says how, and its 'symmetry' entry what\n"
          "the symmetry stage did when the config's initialisation.symmetry_refinement is on; the default config turns\n"
          "it off; NoFaceError when the scan holds no face). FitResult.landmarks: at the frame's landmark names, on a\n"
          "frame without any every template landmark. Returns the frame's FitResult. A frame that\n"
          "raises leaves the state as it was, so the next frame starts from the last good one; so does a frame whose fit\n"
          "stays degraded after a refit from the last good frame (last_tracking 'degraded').")
    .def_property_readonly ("last_tracking", [] (const PythonTracker& self) { return toString (self.tracker ().lastOutcome ().tracking); },
                            "How the last frame was tracked: 'first', 'tracked', 'landmarks', 'reinitialised' or 'degraded'.")
    .def_property_readonly ("last_degradation", [] (const PythonTracker& self) { return self.tracker ().lastOutcome ().reason; },
                            "Why the last frame's fit was degraded ('' when it was not).")
    .def_property_readonly ("frames_tracked", [] (const PythonTracker& self) { return self.state ().frames_tracked; },
                            "Frames fitted so far (frames that raised do not count).")
    .def_property_readonly ("identity_frames", [] (const PythonTracker& self) { return self.tracker ().getOptions ().identity_frames; })
    .def_property_readonly ("temporal_weight", [] (const PythonTracker& self) { return self.fitter ().getOptions ().temporal_weight; })
    .def_property_readonly ("identity_weights", [] (const PythonTracker& self) { return matrixToNumpy (self.state ().identity_weights); },
                            "The identity the next frame starts from (a copy; empty before the first frame).")
    .def_property_readonly ("expression_weights", [] (const PythonTracker& self) { return matrixToNumpy (self.state ().expression_weights); },
                            "The last frame's expression weights (a copy).")
    .def_property_readonly ("similarity", [] (const PythonTracker& self) { return matrixToNumpy (self.state ().similarity.matrix ()); },
                            "The last frame's 4 x 4 similarity, model -> scan.")
    .def_property_readonly ("model", &PythonTracker::model);
}

} // namespace mlw_python
