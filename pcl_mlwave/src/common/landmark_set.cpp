#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/common/landmark_set.h>

namespace pcl {
namespace mlwave {

void
LandmarkSet::add (const std::string& name, const Eigen::Vector3d& position, int vertex_index)
{
  if (name.empty ())
    throw InvalidInputError ("landmark names must not be empty");
  if (!position.allFinite ())
    throw InvalidInputError ("landmark '" + name + "' has a NaN or Inf coordinate");
  if (!index_by_name_.emplace (name, landmarks_.size ()).second)
    throw InvalidInputError ("duplicate landmark name '" + name + "'");
  landmarks_.push_back ({name, position, vertex_index});
}

const Landmark*
LandmarkSet::find (const std::string& name) const
{
  const auto it = index_by_name_.find (name);
  return it == index_by_name_.end () ? nullptr : &landmarks_[it->second];
}

std::vector<std::string>
LandmarkSet::names () const
{
  std::vector<std::string> result;
  result.reserve (landmarks_.size ());
  for (const Landmark& landmark : landmarks_)
    result.push_back (landmark.name);
  return result;
}

void
LandmarkSet::convertTo (LengthUnit target)
{
  const double factor = conversionFactor (unit_, target);
  for (Landmark& landmark : landmarks_)
    landmark.position *= factor;
  unit_ = target;
}

} // namespace mlwave
} // namespace pcl
