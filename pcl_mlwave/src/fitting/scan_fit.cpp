#include <pcl/mlwave/fitting/scan_fit.h>

namespace pcl {
namespace mlwave {

ScanFit
fitScan (const MultilinearWaveletFitter& fitter, const FittingTarget& target, const std::optional<LandmarkSet>& landmarks,
         AutomaticInitialisationOptions options)
{
  ScanFit out;
  if (landmarks) {
    out.result = fitter.fit (target, *landmarks);
    out.reported_landmarks = *landmarks;
    return out;
  }
  options.threads = fitter.getOptions ().threads;
  out.initialisation = initialisePoseAutomatically (fitter.getModel (), target, options);
  FittingStart start;
  start.similarity = out.initialisation->similarity;
  start.run_initialisation = false;  // the landmark stage has nothing to fit
  out.result = fitter.fit (target, LandmarkSet (), start);
  out.reported_landmarks = out.initialisation->landmarks;
  return out;
}

} // namespace mlwave
} // namespace pcl
