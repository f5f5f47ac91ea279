// Where the tools find their shipped data (apps/support/data_directory.h): $MLW_DATA_DIR, then the install prefix
// next to the executable (also after the prefix is moved), then the source tree; and --help says which.
#include "test_support.h"

#include "data_directory.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>

namespace {

namespace fs = std::filesystem;
using mlw_app::DataDirectory;
using mlw_app::resolveDataDirectory;
using pcl::mlwave::test::ScratchDir;
using pcl::mlwave::test::readAll;

/** A prefix with bin/ (the executable's folder) and, when \a with_data, share/pcl_mlwave. */
fs::path
makePrefix (const fs::path& prefix, bool with_data)
{
  fs::create_directories (prefix / "bin");
  if (with_data)
    fs::create_directories (prefix / "share" / "pcl_mlwave" / "models");
  return prefix / "bin" / "mlw_fit";
}

TEST (DataDirectory, TheEnvironmentVariableWinsOverAnInstalledPrefix)
{
  ScratchDir dir;
  const fs::path executable = makePrefix (dir.path () / "usr", true);
  const DataDirectory data = resolveDataDirectory ("/elsewhere/data", executable, "../share/pcl_mlwave", "/src");
  EXPECT_EQ (data.path, fs::path ("/elsewhere/data"));
  EXPECT_EQ (data.origin, "$MLW_DATA_DIR");
}

TEST (DataDirectory, AnInstalledPrefixIsFoundRelativeToTheExecutableAlsoAfterItMoved)
{
  ScratchDir dir;
  const fs::path executable = makePrefix (dir.path () / "staged", true);
  DataDirectory data = resolveDataDirectory ("", executable, "../share/pcl_mlwave", "/src");  // empty: unset
  EXPECT_EQ (data.path, dir.path () / "staged" / "share" / "pcl_mlwave");
  EXPECT_EQ (data.origin, "install prefix");

  fs::rename (dir.path () / "staged", dir.path () / "moved");
  data = resolveDataDirectory (nullptr, dir.path () / "moved" / "bin" / "mlw_fit", "../share/pcl_mlwave", "/src");
  EXPECT_EQ (data.path, dir.path () / "moved" / "share" / "pcl_mlwave");
  EXPECT_EQ (data.origin, "install prefix");
}

TEST (DataDirectory, ABuildThatWasNeverInstalledUsesTheSourceTree)
{
  ScratchDir dir;
  const fs::path executable = makePrefix (dir.path () / "build", false);
  DataDirectory data = resolveDataDirectory (nullptr, executable, "../share/pcl_mlwave", "/src/pcl_mlwave");
  EXPECT_EQ (data.path, fs::path ("/src/pcl_mlwave"));
  EXPECT_EQ (data.origin, "source tree");
  // No executable path (no /proc): the source tree, not a folder relative to the working directory.
  data = resolveDataDirectory (nullptr, fs::path (), "../share/pcl_mlwave", "/src/pcl_mlwave");
  EXPECT_EQ (data.path, fs::path ("/src/pcl_mlwave"));
}

TEST (DataDirectory, TheRunningExecutableIsThisTest)
{
  const fs::path executable = mlw_app::currentExecutable ();
  ASSERT_TRUE (executable.is_absolute ()) << executable;
  EXPECT_EQ (executable.filename ().string ().rfind ("test_apps_data_directory", 0), 0u) << executable;
  EXPECT_TRUE (fs::exists (executable));
}

/** `mlw_fit --help` under \a environment (an `env` argument list), as text. */
std::string
fitHelp (const ScratchDir& dir, const std::string& environment)
{
  const std::string out = dir.file ("help.txt");
  const int status = std::system (("env " + environment + " " MLW_APPS_DIR "/mlw_fit --help > " + out + " 2>&1").c_str ());
  EXPECT_TRUE (WIFEXITED (status) && WEXITSTATUS (status) == 0) << readAll (out);
  return readAll (out);
}

TEST (DataDirectory, HelpShowsThePathsThatWillBeUsed)
{
  ScratchDir dir;
  // The build tree's mlw_fit has no share/pcl_mlwave beside it: the source tree it was built from.
  std::string help = fitHelp (dir, "-u MLW_DATA_DIR");
  EXPECT_NE (help.find (MLW_SOURCE_DIR "/models/default.mlw.gz"), std::string::npos) << help;
  EXPECT_NE (help.find (MLW_SOURCE_DIR "/launch_configs/fit_static.yaml"), std::string::npos) << help;
  EXPECT_NE (help.find (MLW_SOURCE_DIR "/launch_configs/landmarks/bosphorus.yaml"), std::string::npos) << help;
  EXPECT_NE (help.find ("(source tree;"), std::string::npos) << help;

  help = fitHelp (dir, "MLW_DATA_DIR=" + dir.path ().string ());
  EXPECT_NE (help.find (dir.file ("models/default.mlw.gz")), std::string::npos) << help;
  EXPECT_NE (help.find (dir.file ("launch_configs/fit_static.yaml")), std::string::npos) << help;
  EXPECT_NE (help.find ("($MLW_DATA_DIR;"), std::string::npos) << help;
  EXPECT_EQ (help.find (MLW_SOURCE_DIR "/models"), std::string::npos) << help;
}

} // namespace
