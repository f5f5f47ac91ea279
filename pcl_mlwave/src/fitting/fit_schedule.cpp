#include "fit_schedule.h"

#include <algorithm>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

std::vector<ScheduledPass>
buildSchedule (const FittingOptions& options, int levels, bool initialisation, int surface_passes_override)
{
  std::vector<ScheduledPass> schedule;
  if (initialisation) {
    const int last = std::min (options.landmark_last_level, levels - 1);
    for (int level = 0; level <= last; ++level)
      for (int pass = 0; pass < options.landmark_passes; ++pass)
        schedule.push_back ({FittingStage::Initialisation, level, pass, true});
  }
  const auto surface = [&] (int level, int passes) {
    for (int pass = 0; pass < passes; ++pass)
      schedule.push_back ({FittingStage::Surface, level, pass, level <= options.similarity_refinement_last_level});
  };
  if (surface_passes_override >= 0)
    surface (0, surface_passes_override);
  else
    for (int level = 0; level < levels && level < static_cast<int> (options.surface_passes.size ()); ++level)
      surface (level, options.surface_passes[static_cast<std::size_t> (level)]);
  return schedule;
}

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
