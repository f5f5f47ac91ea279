#include <pcl/mlwave/common/statistics.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace pcl {
namespace mlwave {

double
percentile (std::vector<double> values, double fraction)
{
  values.erase (std::remove_if (values.begin (), values.end (), [] (double v) { return std::isnan (v); }), values.end ());
  if (values.empty ())
    return std::numeric_limits<double>::quiet_NaN ();
  const double position = std::clamp (fraction, 0.0, 1.0) * static_cast<double> (values.size () - 1);
  const std::size_t below = static_cast<std::size_t> (std::floor (position));
  const double t = position - static_cast<double> (below);
  std::nth_element (values.begin (), values.begin () + static_cast<std::ptrdiff_t> (below), values.end ());
  const double low = values[below];
  if (t == 0.0)
    return low;
  // The next rank is the smallest of the values above the nth element.
  const double high = *std::min_element (values.begin () + static_cast<std::ptrdiff_t> (below + 1), values.end ());
  // (1 - t) low + t high: for t = 0.5 exactly the rounded mean of the two, 0.5 (low + high).
  return (1.0 - t) * low + t * high;
}

double
median (std::vector<double> values)
{
  return percentile (std::move (values), 0.5);
}

} // namespace mlwave
} // namespace pcl
