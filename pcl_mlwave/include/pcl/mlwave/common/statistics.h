#pragma once
// The one median and percentile of the library and the tools: fit evaluation, the fit and tracking distances,
// mlw_batch's statistics and the viewer's captions all summarise samples with these, so that one figure means the
// same everywhere.

#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The value at \a fraction (clamped to [0, 1]) of the sorted sample, linear between neighbouring ranks:
  * position fraction * (n - 1), as numpy's default percentile. NaN entries are skipped; NaN for an empty sample. */
double
percentile (std::vector<double> values, double fraction);

/** \brief percentile (values, 0.5): the middle value, or the mean of the two middle values of an even count. */
double
median (std::vector<double> values);

} // namespace mlwave
} // namespace pcl
