#pragma once
// One scan's fit as mlw_fit, mlw_batch, mlw_eval init and Python run it: from its landmarks when it has any, else
// from the pose of the face found on the scan, turned back by the scan's symmetry.

#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/fitting/symmetry_plane.h>

#include <optional>
#include <string>

namespace pcl {
namespace mlwave {

/** \brief The symmetry stage of a fit without landmarks: the plane measured near the fitted face and whether the fit
  * was redone from the landmarks made symmetric about it. */
struct SymmetryStage
{
  SymmetryPlane plane;
  /** The fit of ScanFit::result is the one redone from \a landmarks. */
  bool refit = false;
  /** The symmetric upper-face landmarks the fit was redone from (scan frame, mm; those near the scan only). */
  LandmarkSet landmarks;
  /** One line: what was done and why, e.g. "refit: plane turned 4.3 deg, 98 % of the mirror image matched; the refit
    * turned the pose by 3.9 deg and pairs 14562 vertices (14642 before)", or "kept: ..." with the reason. */
  std::string outcome;
};

/** \brief What fitScan gives: the fit, how its pose was found, and the landmarks to report on it. */
struct ScanFit
{
  FitResult result;
  /** The pose search, when no landmarks were given. */
  std::optional<AutomaticInitialisation> initialisation;
  /** The symmetry stage, when no landmarks were given and the options ask for it. */
  std::optional<SymmetryStage> symmetry;
  /** The landmarks to report on the fitted face (fitter.modelLandmarks (result.fitted_vertices, these)): the given
    * ones, or without them every template landmark (the initialisation's). */
  LandmarkSet reported_landmarks;
};

/** \brief Fits \a target from \a landmarks when they are given (an empty set is then the fitter's error: too few
  * landmarks); with none given (nullopt), places the model's mean face on the scan first
  * (initialisePoseAutomatically with \a options, on the fitter's thread count) and fits from that pose without the
  * landmark stage; then, with options.symmetry_refinement, measures the scan's symmetry plane near the fitted face
  * and, where it is trusted, fits again from the fitted face's upper-face landmarks made symmetric about it (those
  * within options.residual_truncation of the scan), keeping the new fit unless it turned the face by more than
  * 10 degrees or paired under 90 % as many vertices. Throws NoFaceError when a scan without landmarks holds no face,
  * and what the fitter throws. The scan must be in mm (estimateScanUnit first). */
ScanFit
fitScan (const MultilinearWaveletFitter& fitter, const FittingTarget& target, const std::optional<LandmarkSet>& landmarks,
         AutomaticInitialisationOptions options = AutomaticInitialisationOptions ());

/** \brief The symmetry stage alone, on a fit \a fit of \a target made without landmarks (fitScan's last step):
  * measures the plane near the fitted face and, where it is trusted, replaces \a fit by the fit from the symmetric
  * landmarks when that passes the checks fitScan names. */
SymmetryStage
refitBySymmetry (const MultilinearWaveletFitter& fitter, const FittingTarget& target, FitResult& fit,
                 const AutomaticInitialisationOptions& options);

} // namespace mlwave
} // namespace pcl
