#pragma once
// One scan's fit as mlw_fit, mlw_batch and Python run it: from its landmarks when it has any, else from the pose of
// the face found on the scan.

#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>

#include <optional>

namespace pcl {
namespace mlwave {

/** \brief What fitScan gives: the fit, how its pose was found, and the landmarks to report on it. */
struct ScanFit
{
  FitResult result;
  /** The pose search, when no landmarks were given. */
  std::optional<AutomaticInitialisation> initialisation;
  /** The landmarks to report on the fitted face (fitter.modelLandmarks (result.fitted_vertices, these)): the given
    * ones, or without them every template landmark (the initialisation's). */
  LandmarkSet reported_landmarks;
};

/** \brief Fits \a target from \a landmarks when they are given (an empty set is then the fitter's error: too few
  * landmarks); with none given (nullopt), places the model's mean face on the scan first
  * (initialisePoseAutomatically with \a options, on the fitter's thread count) and fits from that pose without the
  * landmark stage. Throws NoFaceError when a scan without landmarks holds no face, and what the fitter throws. The
  * scan must be in mm (estimateScanUnit first). */
ScanFit
fitScan (const MultilinearWaveletFitter& fitter, const FittingTarget& target, const std::optional<LandmarkSet>& landmarks,
         AutomaticInitialisationOptions options = AutomaticInitialisationOptions ());

} // namespace mlwave
} // namespace pcl
