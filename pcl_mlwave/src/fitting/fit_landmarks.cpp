#include "fit_landmarks.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/similarity_estimation.h>

#include <cmath>
#include <sstream>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

CheckedLandmarks
checkLandmarks (const FaceTemplate& face, const FittingTarget& target, const LandmarkSet& given,
                const FittingOptions& options, int min_required,
                const std::function<LandmarkSet (const LandmarkSet&)>& model_landmarks)
{
  CheckedLandmarks checked;
  for (const Landmark& landmark : given)
    if (face.findLandmark (landmark.name))
      checked.data.add (landmark.name, landmark.position);
  if (static_cast<int> (checked.data.size ()) < min_required)
    throw InvalidInputError ("fitting needs at least " + std::to_string (min_required) +
                             " landmarks the template knows; " + std::to_string (checked.data.size ()) + " of the " +
                             std::to_string (given.size ()) + " given are template landmarks");
  if (options.max_landmark_surface_distance > 0.0) {
    std::ostringstream far;
    int count = 0;
    for (const Landmark& landmark : checked.data) {
      const double distance = std::sqrt (target.nearest (landmark.position).squared_distance);
      if (distance > options.max_landmark_surface_distance)
        far << (count++ ? ", " : "") << landmark.name << " (" << std::round (distance * 10.0) / 10.0 << " mm)";
    }
    if (count > 0)
      throw InvalidInputError (std::to_string (count) + " landmark(s) lie farther than " +
                               std::to_string (options.max_landmark_surface_distance).substr (0, 5) +
                               " mm from every scan point: " + far.str () +
                               " (wrong landmark file, or landmarks and scan in different units or frames?)");
  }
  if (options.correct_mirrored_landmarks && checked.data.size () >= 4) {
    const MirroredLabellingResult mirror =
      detectMirroredLabelling (model_landmarks (checked.data), checked.data, templateLeftRightSwaps ());
    if (mirror.determined && mirror.mirrored) {
      std::ostringstream warning;
      warning << "the landmarks look mirrored (left and right swapped): the similarity fits with an RMS of "
              << mirror.as_given.rms_error << " mm as labelled and " << mirror.swapped.rms_error
              << " mm with left and right exchanged; using the exchanged labels";
      checked.warnings.push_back (warning.str ());
      checked.mirrored = true;
      checked.data = swapLabels (checked.data, templateLeftRightSwaps ());
    }
  }
  return checked;
}

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
