#pragma once
// Internal: the coarse-to-fine schedule of a fit (paper section 5.2) as a list of passes, so that the fitters run
// the same order of stages, levels and pose steps.

#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/fitting_options.h>

#include <vector>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

/** \brief One pass: which stage, which level's coefficients, and what runs before the solve. */
struct ScheduledPass
{
  FittingStage stage = FittingStage::Initialisation;
  int level = 0;
  int pass = 0;
  /** Initialisation: the similarity re-solved from the landmarks. Surface: the correspondences searched, and the
    * pose refined from them when refine_pose. */
  bool refine_pose = false;
};

/** \brief The passes of a fit over \a levels wavelet levels: when \a initialisation, landmark_passes on each of levels
  * 0..landmark_last_level; then surface_passes[j] on level j, with the pose refined on levels up to
  * similarity_refinement_last_level. \a surface_passes_override >= 0 replaces the surface list by that many passes on
  * level 0 (a model of one level: the global multilinear model). */
std::vector<ScheduledPass>
buildSchedule (const FittingOptions& options, int levels, bool initialisation, int surface_passes_override = -1);

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
