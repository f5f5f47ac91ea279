#include <pcl/mlwave/fitting/landmark_free_fit.h>

namespace pcl {
namespace mlwave {

LandmarkFreeFit
fitWithoutLandmarks (const MultilinearWaveletFitter& fitter, const FittingTarget& target,
                     AutomaticInitialisationOptions options)
{
  options.threads = fitter.getOptions ().threads;
  LandmarkFreeFit out;
  out.initialisation = initialisePoseAutomatically (fitter.getModel (), target, options);
  FittingStart start;
  start.similarity = out.initialisation.similarity;
  start.run_initialisation = false;  // the landmark stage has nothing to fit
  out.result = fitter.fit (target, LandmarkSet (), start);
  return out;
}

} // namespace mlwave
} // namespace pcl
