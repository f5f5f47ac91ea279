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
