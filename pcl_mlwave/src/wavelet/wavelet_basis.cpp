#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/wavelet/wavelet_basis.h>

#include <algorithm>
#include <cctype>

namespace pcl {
namespace mlwave {

std::string
toString (WaveletBasis basis)
{
  return basis == WaveletBasis::Cubic ? "cubic" : "linear";
}

WaveletBasis
parseWaveletBasis (std::string_view text)
{
  std::string lower (text);
  std::transform (lower.begin (), lower.end (), lower.begin (),
                  [] (unsigned char c) { return static_cast<char> (std::tolower (c)); });
  if (lower == "linear" || lower == "bilinear")
    return WaveletBasis::Linear;
  if (lower == "cubic" || lower == "catmull-clark")
    return WaveletBasis::Cubic;
  throw InvalidInputError ("unknown wavelet basis '" + std::string (text) + "' (expected linear or cubic)");
}

} // namespace mlwave
} // namespace pcl
