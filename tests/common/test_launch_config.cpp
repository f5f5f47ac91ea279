#include <pcl/mlwave/common/launch_config.h>

#include "test_support.h"

using namespace pcl::mlwave;
using Kind = FileError::Location;

TEST (LaunchConfig, ReadsDottedKeysOfEveryTypeAndReportsUnusedOnes)
{
  const LaunchConfig config = LaunchConfig::parse ("fit:\n  rho_s: 100\n  schedule: paper\nthreads: 2\nverbose: true\n"
                                                   "sets: [noisy, occluded]\ntypo: 1\n", "c.yaml");
  EXPECT_EQ (*config.getDouble ("fit.rho_s"), 100.0);
  EXPECT_EQ (*config.getString ("fit.schedule"), "paper");
  EXPECT_EQ (*config.getInteger ("threads"), 2);
  EXPECT_TRUE (*config.getBool ("verbose"));
  EXPECT_EQ (config.getStringList ("sets")->size (), 2u);
  EXPECT_FALSE (config.getDouble ("fit.rho_l").has_value ());
  EXPECT_EQ (config.unusedKeys (), std::vector<std::string> {"typo"});
}

TEST (LaunchConfig, TypeErrorsNameTheFileLineAndKey)
{
  const LaunchConfig config = LaunchConfig::parse ("a: 1\nthreads: many\nx: .nan\n", "bad.yaml");
  MLW_EXPECT_FILE_ERROR (config.getInteger ("threads"), "bad.yaml:2: 'threads' must be an integer", Kind::Line);
  MLW_EXPECT_FILE_ERROR (config.getDouble ("x"), "bad.yaml:3: 'x' must be finite", Kind::Line);
  MLW_EXPECT_FILE_ERROR (LaunchConfig::parse ("a: [1, 2\n", "syntax.yaml"), "syntax.yaml:", Kind::Line);
  MLW_EXPECT_FILE_ERROR (LaunchConfig::parse ("- 1\n- 2\n", "list.yaml"), "must be a YAML map", Kind::None);
}

TEST (LaunchConfig, ListsOfNumbersAreReadAsTheFieldsTypeAndBadItemsNamed)
{
  const LaunchConfig config = LaunchConfig::parse (
    "passes: [6, 5, -1]\nwidths: [3, 2.5, 1e-1]\nfraction: [1, 2.5]\nhuge: [1, 4294967297]\nword: [1, x]\n", "l.yaml");
  std::vector<int> passes {9};
  EXPECT_TRUE (config.assign ("passes", passes));
  EXPECT_EQ (passes, (std::vector<int> {6, 5, -1}));  // replaced, not appended to
  std::vector<double> widths;
  EXPECT_TRUE (config.assign ("widths", widths));
  EXPECT_EQ (widths, (std::vector<double> {3.0, 2.5, 0.1}));
  std::vector<int> untouched {4, 4};
  EXPECT_FALSE (config.assign ("absent", untouched));
  EXPECT_EQ (untouched, (std::vector<int> {4, 4}));

  std::vector<int> ints {7};
  MLW_EXPECT_FILE_ERROR (config.assign ("fraction", ints), "'fraction' must be a list of whole numbers, not '2.5'", Kind::None);
  MLW_EXPECT_FILE_ERROR (config.assign ("huge", ints), "'huge' must be a list of whole numbers, not '4294967297'", Kind::None);
  EXPECT_EQ (ints, (std::vector<int> {7}));  // a list with a bad item leaves the field as it was
  std::vector<double> doubles;
  MLW_EXPECT_FILE_ERROR (config.assign ("word", doubles), "l.yaml", Kind::None);
  MLW_EXPECT_FILE_ERROR (config.assign ("word", doubles), "'word' must be a list of numbers, not 'x'", Kind::None);
}
