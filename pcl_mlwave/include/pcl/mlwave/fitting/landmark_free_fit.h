#pragma once
// A fit of a scan that comes without landmarks, as mlw_fit, mlw_batch and Python run it: the face found on the
// scan, then the fit's surface stage from that pose.

#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>

namespace pcl {
namespace mlwave {

/** \brief What a fit without landmarks gives: the fit, and how its pose was found. */
struct LandmarkFreeFit
{
  FitResult result;
  /** The pose search; its landmarks (every template landmark, on the mean face) name the ones to report on the
    * fitted face: fitter.modelLandmarks (result.fitted_vertices, initialisation.landmarks). */
  AutomaticInitialisation initialisation;
};

/** \brief Places the model's mean face on \a target (initialisePoseAutomatically with \a options, on the fitter's
  * thread count) and fits from that pose without the landmark stage. Throws NoFaceError when the scan holds no
  * face, and what the fitter throws. The scan must be in mm (estimateScanUnit first). */
LandmarkFreeFit
fitWithoutLandmarks (const MultilinearWaveletFitter& fitter, const FittingTarget& target,
                     AutomaticInitialisationOptions options = AutomaticInitialisationOptions ());

} // namespace mlwave
} // namespace pcl
