#pragma once
// How a long library run (training, database generation, synthetic data sets) tells its caller how far it is.
// The library only calls back, as Ceres' IterationCallback does; drawing (a terminal bar, a log line, a
// window) is the caller's: ProgressBar's progressBars () is what the tools pass.

#include <cstddef>
#include <functional>
#include <string>

namespace pcl {
namespace mlwave {

/** \brief \a done of \a total items (named \a unit: "coefficients", "faces") of the run named \a label. */
struct ProgressEvent
{
  std::string label;
  std::string unit;
  std::size_t done = 0;
  std::size_t total = 0;
};

/** \brief Called once with done = 0 when a run starts and once per finished item, one call at a time and with done
  * increasing (the run serialises its worker threads' calls). An empty callback: nothing is reported. */
using ProgressCallback = std::function<void (const ProgressEvent&)>;

} // namespace mlwave
} // namespace pcl
