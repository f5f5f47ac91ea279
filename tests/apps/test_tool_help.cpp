// Every tool's --help against the table of common flags (apps/support/common_flags.h), and usage errors: exit code
// 1 for all of them, whatever CLI11's own code for the error is.
#include "common_flags.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <sys/wait.h>

namespace {

using pcl::mlwave::test::readAll;
using pcl::mlwave::test::ScratchDir;

struct ToolRun
{
  int code = -1;
  std::string out, err;
};

ToolRun
runTool (const ScratchDir& dir, const std::string& arguments)
{
  const std::string command = std::string (MLW_APPS_DIR) + "/" + arguments + " > " + dir.file ("out.txt") + " 2> " +
                              dir.file ("err.txt") + " < /dev/null";
  const int status = std::system (command.c_str ());
  return {WIFEXITED (status) ? WEXITSTATUS (status) : -1, readAll (dir.file ("out.txt")), readAll (dir.file ("err.txt"))};
}

/** The names column of each option line of a CLI11 help text: "-o,--output" of "  -o,--output TEXT REQUIRED ...". */
std::vector<std::string>
optionNames (const std::string& help)
{
  std::vector<std::string> names;
  std::istringstream in (help);
  for (std::string line; std::getline (in, line);) {
    const std::size_t start = line.find_first_not_of (' ');
    if (start == std::string::npos || start == 0 || line[start] != '-')
      continue;
    names.push_back (line.substr (start, line.find (' ', start) - start));
  }
  return names;
}

/** The option line of \a names in \a help (empty when there is none). */
std::string
optionLine (const std::string& help, const std::string& names)
{
  std::istringstream in (help);
  for (std::string line; std::getline (in, line);) {
    const std::size_t start = line.find_first_not_of (' ');
    if (start != std::string::npos && start > 0 && line.compare (start, names.size () + 1, names + " ") == 0)
      return line;
  }
  return "";
}

struct Tool
{
  std::string command;             ///< executable and subcommand
  std::vector<const char*> flags;  ///< the common flags it must take (table names)
};

const mlw_app::CommonFlag kTable[] = {mlw_app::flag::kOutput,  mlw_app::flag::kModel,    mlw_app::flag::kConfig,
                                      mlw_app::flag::kQuiet,   mlw_app::flag::kThreads,  mlw_app::flag::kCoupling,
                                      mlw_app::flag::kLandmarkMapping, mlw_app::flag::kIct, mlw_app::flag::kSeed};

const std::vector<Tool>&
tools ()
{
  using namespace mlw_app::flag;
  static const std::vector<Tool> all = {
    {"mlw_fit", {kOutput.names, kModel.names, kConfig.names, kQuiet.names, kThreads.names, kLandmarkMapping.names}},
    {"mlw_pcl_pipeline", {kOutput.names, kModel.names, kConfig.names, kThreads.names, kLandmarkMapping.names}},
    {"mlw_track", {kOutput.names, kModel.names, kConfig.names, kQuiet.names, kThreads.names}},
    {"mlw_train", {kOutput.names, kConfig.names, kQuiet.names, kThreads.names, kCoupling.names, kIct.names, kSeed.names}},
    {"mlw_synth database", {kOutput.names, kConfig.names, kQuiet.names, kThreads.names, kCoupling.names, kIct.names, kSeed.names}},
    {"mlw_synth scans", {kOutput.names, kConfig.names, kQuiet.names, kThreads.names, kCoupling.names, kIct.names, kSeed.names}},
    {"mlw_synth sequences", {kOutput.names, kConfig.names, kQuiet.names, kThreads.names, kCoupling.names, kIct.names, kSeed.names}},
    {"mlw_eval quality", {kOutput.names, kThreads.names, kCoupling.names, kIct.names, kSeed.names}},
    {"mlw_eval fit", {kOutput.names, kModel.names, kThreads.names, kIct.names}},
    {"mlw_info", {kModel.names}},
    {"mlw_view", {kModel.names, kLandmarkMapping.names, kThreads.names}},
    {"mlw_batch plan", {kModel.names, kConfig.names, kThreads.names, kLandmarkMapping.names}},
    {"mlw_batch run", {kQuiet.names, kThreads.names}},
    {"mlw_batch collect", {kOutput.names}},
  };
  return all;
}

TEST (ToolHelp, EveryToolSpellsTheCommonFlagsAsTheTableAndListsTheExitCodes)
{
  ScratchDir dir;
  for (const Tool& tool : tools ()) {
    SCOPED_TRACE (tool.command);
    const ToolRun help = runTool (dir, tool.command + " --help");
    ASSERT_EQ (help.code, 0) << help.err;
    // The shared codes (mlw_track adds what 0 and 3 mean for sequences to the same list).
    EXPECT_NE (help.out.find ("Exit codes: 0 "), std::string::npos) << help.out;
    for (const char* code : {", 1 usage error, 2 unreadable or malformed file", " 3 ", " 4 other failure."})
      EXPECT_NE (help.out.find (code), std::string::npos) << code << " in\n" << help.out;
    const std::vector<std::string> names = optionNames (help.out);
    ASSERT_GT (names.size (), 1u) << help.out;
    for (const char* flag : tool.flags)
      EXPECT_NE (std::find (names.begin (), names.end (), flag), names.end ()) << "no " << flag << " in\n" << help.out;
    // No other spelling of a common flag: an option sharing any name with a table entry has exactly its names.
    for (const std::string& option : names)
      for (const mlw_app::CommonFlag& common : kTable) {
        std::istringstream parts (common.names);
        for (std::string name; std::getline (parts, name, ',');) {
          std::istringstream given (option);
          for (std::string other; std::getline (given, other, ',');)
            if (other == name)
              EXPECT_EQ (option, common.names) << help.out;
        }
      }
    for (const std::string& option : names) {
      EXPECT_NE (option, "--out") << help.out;
      EXPECT_NE (option, "--landmark-map") << help.out;
    }
    const std::string threads = optionLine (help.out, "--threads");
    if (!threads.empty ()) {
      const std::size_t type = threads.find ("--threads UINT");
      ASSERT_NE (type, std::string::npos) << threads;
      EXPECT_TRUE (threads[type + 14] == ' ' || threads[type + 14] == '=') << threads;  // a default may follow
    }
    const std::string coupling = optionLine (help.out, "--coupling");
    if (!coupling.empty ())
      EXPECT_NE (coupling.find ("identity_dependent|additive"), std::string::npos) << coupling;
  }
  // mlw_fit lists every mesh format it writes for -o.
  const ToolRun fit = runTool (dir, "mlw_fit --help");
  const std::string output = optionLine (fit.out, "-o,--output");
  for (const char* extension : {".obj", ".ply", ".off", ".wrl", ".pcd"})
    EXPECT_NE (output.find (extension), std::string::npos) << output;
}

TEST (ToolHelp, UsageErrorsExitWithOneAndSayWhat)
{
  ScratchDir dir;
  const std::string fit = "mlw_fit -s a.bnt -l a.lm3 -o out.obj";
  const std::vector<std::pair<std::string, std::string>> cases = {
    {"mlw_fit", "--scan is required"},                     // CLI11: 106
    {"mlw_fit --unit foo -s a -l b -o c", "--unit"},       // 105
    {fit + " --bogus", "--bogus"},                        // 109
    {fit + " --threads -1", "--threads"},                 // 104
    {"mlw_track -i in -o out --identity-frames -1", "'-1' is not a whole number of at least 0"},
    {"mlw_synth", "subcommand"},
    {"mlw_synth scans --set noisy", "--output is required"},
    {"mlw_synth database -o x --coupling transferred", "--coupling"},
    {"mlw_eval", "subcommand"},
    {"mlw_eval fit --set a", "--output is required"},
    {"mlw_info", "--model is required"},
    {"mlw_info -m a.mlw b.mlw", "excludes"},
    {"mlw_train -o m.mlw --bogus", "--bogus"},
    {"mlw_pcl_pipeline --threads x -s a -l b -o c", "--threads"},
    {"mlw_view --frame -2", "--frame"},
    {"mlw_batch", "subcommand"},
    {"mlw_batch run -b batch --shards 0", "'0' is not a whole number of at least 1"},
    {"mlw_batch plan -i in -b batch --threads -1", "--threads"},
  };
  for (const auto& [arguments, message] : cases) {
    const ToolRun run = runTool (dir, arguments);
    EXPECT_EQ (run.code, 1) << arguments << "\n" << run.err;
    EXPECT_NE (run.err.find (message), std::string::npos) << arguments << "\n" << run.err;
    EXPECT_EQ (run.err.find ("e+308"), std::string::npos) << arguments << "\n" << run.err;
  }
}

} // namespace
