#pragma once

#include <string>
#include <string_view>

namespace pcl {
namespace mlwave {

/** \brief Which lifting wavelet LiftingWavelet builds (stored with a model).
  *
  * - Linear: the reference default; prediction is bilinear interpolation of the coarse quads
  *   (face centre = average of the corners, edge point = midpoint, even vertices unchanged).
  * - Cubic: prediction is Catmull-Clark refinement (Bertram et al. 2004 style lifting).
  * Both have a mean-preserving update step. See docs/ARCHITECTURE.md (section "Hierarchy and wavelet").
  */
enum class WaveletBasis { Linear, Cubic };

/** \brief "linear" or "cubic". */
std::string
toString (WaveletBasis basis);

/** \brief Parses "linear" or "cubic" (any case; "bilinear" and "catmull-clark" as synonyms);
  * throws InvalidInputError otherwise. */
WaveletBasis
parseWaveletBasis (std::string_view text);

} // namespace mlwave
} // namespace pcl
