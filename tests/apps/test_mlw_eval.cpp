// mlw_eval from any working folder: its defaults (launch configs, expression recipes) are found in the source tree or
// $MLW_DATA_DIR, not relative to where it runs; and a wrong --set fails before anything is trained.
#include "test_support.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>

namespace {

using pcl::mlwave::test::readAll;
using pcl::mlwave::test::ScratchDir;

/** Runs mlw_eval with \a arguments inside \a dir (the working folder); returns the exit code, stderr in err.txt. */
int
runEval (const ScratchDir& dir, const std::string& arguments)
{
  const std::string command = "cd " + dir.path ().string () + " && " + MLW_APPS_DIR + "/mlw_eval " + arguments +
                              " > out.txt 2> err.txt < /dev/null";
  const int status = std::system (command.c_str ());
  return WIFEXITED (status) ? WEXITSTATUS (status) : -1;
}

TEST (MlwEval, QualityFindsItsExpressionRecipesFromAnyFolder)
{
  ScratchDir dir;
  // Without ICT-FaceKit the run stops at loading it: after the recipes, which are read from the source tree.
  EXPECT_EQ (runEval (dir, "quality -o quality --ict " + dir.file ("no_ict")), 2);
  const std::string err = readAll (dir.file ("err.txt"));
  EXPECT_NE (err.find (dir.file ("no_ict")), std::string::npos) << err;
  EXPECT_EQ (err.find ("expressions.yaml"), std::string::npos) << err;
}

TEST (MlwEval, FitChecksEverySetFirstAndFindsTheTrainingConfigFromAnyFolder)
{
  ScratchDir dir;
  // A missing set: refused before the model, the baselines' database or ICT-FaceKit is touched.
  EXPECT_EQ (runEval (dir, "fit --set " + dir.file ("no_set") + " -o out --ict " + dir.file ("no_ict")), 2);
  std::string err = readAll (dir.file ("err.txt"));
  EXPECT_NE (err.find (dir.file ("no_set") + ": no such test set folder"), std::string::npos) << err;
  EXPECT_FALSE (std::filesystem::exists (dir.file ("out")));
  // A set without a manifest.
  std::filesystem::create_directories (dir.file ("empty_set"));
  EXPECT_EQ (runEval (dir, "fit --set " + dir.file ("empty_set") + " -o out --ict " + dir.file ("no_ict")), 2);
  err = readAll (dir.file ("err.txt"));
  EXPECT_NE (err.find ("manifest.csv"), std::string::npos) << err;

  // A valid (empty) set: training the global baseline reads launch_configs/train_default.yaml from the source tree,
  // and then stops at the missing ICT-FaceKit.
  std::filesystem::create_directories (dir.file ("set"));
  dir.write ("set/manifest.csv", "scan,landmarks,ground_truth,expression,fraction,occlusion,scale\n");
  EXPECT_EQ (runEval (dir, "fit --set set -o out --methods global --ict " + dir.file ("no_ict")), 2);
  err = readAll (dir.file ("err.txt"));
  EXPECT_NE (err.find (dir.file ("no_ict")), std::string::npos) << err;
  EXPECT_EQ (err.find ("train_default.yaml"), std::string::npos) << err;
}

} // namespace
