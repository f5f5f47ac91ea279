// The one median and percentile (statistics.h) that fit evaluation, the fit and tracking distances, mlw_batch and
// the viewer share: the middle of an even count is the mean of the two middle values, not the upper one.
#include <pcl/mlwave/common/statistics.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

using namespace pcl::mlwave;

TEST (Statistics, MedianOfAnEvenCountIsTheMeanOfTheTwoMiddleValues)
{
  EXPECT_EQ (median ({4.0, 1.0, 3.0, 2.0}), 2.5);  // the upper median would say 3
  EXPECT_EQ (median ({0.5, 1.0, 2.0, 12.0}), 1.5);
  EXPECT_EQ (median ({0.1, 0.2}), 0.5 * (0.1 + 0.2));  // bit for bit the rounded mean
}

TEST (Statistics, MedianOfAnOddCountIsTheMiddleValue)
{
  EXPECT_EQ (median ({3.0}), 3.0);
  EXPECT_EQ (median ({5.0, 1.0, 3.0}), 3.0);
  EXPECT_EQ (median ({2.0, 9.0, 2.0, 7.0, 2.0}), 2.0);
}

TEST (Statistics, NanEntriesAreSkippedAndAnEmptySampleHasNoMedian)
{
  const double nan = std::numeric_limits<double>::quiet_NaN ();
  EXPECT_EQ (median ({nan, 1.0, 2.0, nan}), 1.5);
  EXPECT_TRUE (std::isnan (median ({})));
  EXPECT_TRUE (std::isnan (median ({nan})));
  EXPECT_TRUE (std::isnan (percentile ({}, 0.9)));
}

TEST (Statistics, PercentileIsLinearBetweenRanksAsNumpysDefault)
{
  const std::vector<double> values {0.5, 1.0, 2.0, 12.0};
  EXPECT_EQ (percentile (values, 0.0), 0.5);
  EXPECT_EQ (percentile (values, 1.0), 12.0);
  EXPECT_DOUBLE_EQ (percentile (values, 0.95), 10.5);  // numpy.percentile ([0.5, 1, 2, 12], 95)
  EXPECT_DOUBLE_EQ (percentile (values, 1.0 / 3.0), 1.0);
  EXPECT_EQ (percentile (values, 0.5), median (values));
  // Out-of-range fractions are clamped.
  EXPECT_EQ (percentile (values, -1.0), 0.5);
  EXPECT_EQ (percentile (values, 2.0), 12.0);
  // Ties and order do not matter.
  EXPECT_EQ (percentile ({7.0, 7.0, 7.0}, 0.25), 7.0);
  EXPECT_DOUBLE_EQ (percentile ({10.0, 0.0}, 0.25), 2.5);
}
