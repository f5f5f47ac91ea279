#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/occlusion.h>

namespace pcl {
namespace mlwave {

std::string
toString (Occlusion occlusion)
{
  switch (occlusion) {
    case Occlusion::Eye: return "eye";
    case Occlusion::Glasses: return "glasses";
    case Occlusion::Mouth: return "mouth";
    case Occlusion::Hair: return "hair";
  }
  throw InvalidInputError ("unknown occlusion");
}

Occlusion
parseOcclusion (const std::string& text)
{
  for (Occlusion occlusion : kAllOcclusions)
    if (text == toString (occlusion))
      return occlusion;
  throw InvalidInputError ("unknown occlusion type '" + text + "' (expected eye, glasses, mouth or hair)");
}

} // namespace mlwave
} // namespace pcl
