#pragma once
// Internal: the landmark checks both fitters run before fitting (template names only, enough of them, on the
// scan, a mirrored labelling corrected).

#include <pcl/mlwave/template/face_template.h>
#include <pcl/mlwave/fitting/fitting_options.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/common/landmark_set.h>

#include <functional>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

/** \brief The landmarks a fit uses, in the data frame, and what the checks said. */
struct CheckedLandmarks
{
  LandmarkSet data;                   ///< the given landmarks the template knows (labels swapped when mirrored)
  std::vector<std::string> warnings;
  bool mirrored = false;
};

/** \brief Keeps the landmarks of \a given that \a face knows and checks them: at least \a min_required (0: no
  * minimum), each within options.max_landmark_surface_distance of \a target, and, when
  * options.correct_mirrored_landmarks, a left/right mirrored labelling detected with \a model_landmarks (the model's
  * landmarks of the same names) and corrected with a warning. Throws InvalidInputError naming the failed check. */
CheckedLandmarks
checkLandmarks (const FaceTemplate& face, const FittingTarget& target, const LandmarkSet& given,
                const FittingOptions& options, int min_required,
                const std::function<LandmarkSet (const LandmarkSet&)>& model_landmarks);

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
