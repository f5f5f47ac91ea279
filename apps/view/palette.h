#pragma once
// The viewer's colours, in plain types so that tests can look for them in rendered pixels.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace pcl {
namespace mlwave {
namespace view {

using Rgb = std::array<std::uint8_t, 3>;

/** \brief Colours of the layers. Landmarks and lines are drawn unlit, so they keep exactly these values. */
namespace palette {
constexpr Rgb kBackground {30, 32, 38};
constexpr Rgb kScan {190, 190, 190};
constexpr Rgb kPlainFit {225, 190, 150};   ///< a fit without per-vertex values
constexpr Rgb kDataLandmark {255, 0, 255};  ///< magenta: not in the colour map, not grey
constexpr Rgb kFitLandmark {255, 255, 255};
constexpr Rgb kLandmarkPair {255, 255, 255};
constexpr Rgb kText {235, 235, 235};
} // namespace palette

/** \brief The colour map of per-vertex distances: blue (range minimum) through cyan, green and yellow to red
  * (range maximum); \a fraction is clamped to [0, 1]. Linear between five control colours. */
inline Rgb
colourMap (double fraction)
{
  static constexpr double kStops[5][3] = {
      {0.05, 0.20, 1.00}, {0.00, 0.75, 1.00}, {0.15, 0.85, 0.25}, {1.00, 0.90, 0.00}, {0.90, 0.05, 0.05}};
  const double f = std::isfinite (fraction) ? std::clamp (fraction, 0.0, 1.0) * 4.0 : 0.0;
  const int k = std::min (static_cast<int> (f), 3);
  const double u = f - k;
  Rgb colour;
  for (int c = 0; c < 3; ++c)
    colour[c] = static_cast<std::uint8_t> (std::lround (255.0 * ((1.0 - u) * kStops[k][c] + u * kStops[k + 1][c])));
  return colour;
}

} // namespace view
} // namespace mlwave
} // namespace pcl
