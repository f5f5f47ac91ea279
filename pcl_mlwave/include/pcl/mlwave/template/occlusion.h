#pragma once

#include <string>

namespace pcl {
namespace mlwave {

/** \brief The Bosphorus occlusion types (paper section 6.3, Fig. 6): a hand over the eyes, glasses, a hand
  * over the mouth, hair over the forehead. The template stores one evaluation mask per type; the synthetic
  * scanner places one occluder per type. */
enum class Occlusion { Eye, Glasses, Mouth, Hair };

/** \brief "eye", "glasses", "mouth" or "hair". */
std::string toString (Occlusion occlusion);

/** \brief Parses toString's names; throws InvalidInputError otherwise. */
Occlusion parseOcclusion (const std::string& text);

/** \brief All four, in the order above. */
inline constexpr Occlusion kAllOcclusions[] = {Occlusion::Eye, Occlusion::Glasses, Occlusion::Mouth, Occlusion::Hair};

} // namespace mlwave
} // namespace pcl
