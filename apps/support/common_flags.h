#pragma once
// The table of flags that several pcl_mlwave tools take, spelled, typed and explained once, and the one place
// where command-line errors become exit code 1 (CLI11 throws its own codes, 104 to 109, otherwise).
// tests/apps/test_tool_help.cpp checks every tool's --help against this table.

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace mlw_app {

/** One common flag: its names as CLI11 takes them and its meaning in --help (a tool may add to the meaning). */
struct CommonFlag
{
  const char* names;
  const char* help;
};

/** The table. Every tool that has one of these takes it under exactly these names. */
namespace flag {
inline constexpr CommonFlag kOutput {"-o,--output", "output"};
inline constexpr CommonFlag kModel {"-m,--model", "model file (.mlw or .mlw.gz)"};
inline constexpr CommonFlag kConfig {"-c,--config", "YAML launch config (flags override it)"};
inline constexpr CommonFlag kQuiet {"-q,--quiet", "no progress bars; print warnings and errors only"};
inline constexpr CommonFlag kThreads {"--threads", "worker threads (0: all cores)"};
inline constexpr CommonFlag kCoupling {"--coupling", "expressions of synthetic faces: identity_dependent (deformation "
                                                     "transfer) or additive"};
inline constexpr CommonFlag kLandmarkMapping {"--landmark-mapping",
                                              "landmark name table (YAML; default: launch_configs/landmarks/bosphorus.yaml "
                                              "for .lm3, bu3dfe_bnd.yaml for .bnd; 'none': the file uses template names)"};
inline constexpr CommonFlag kIct {"--ict", "ICT-FaceKit checkout (default: $MLW_ICT_DIR, else the one beside the "
                                           "source tree)"};
inline constexpr CommonFlag kSeed {"--seed", "random seed: the same seed gives the same result"};
} // namespace flag

/** Exit codes, documented in each tool's --help. */
enum ExitCode { kOk = 0, kUsage = 1, kBadFile = 2, kBadInput = 3, kFailure = 4 };

inline const char* kExitCodeHelp = "Exit codes: 0 success, 1 usage error, 2 unreadable or malformed file, "
                                   "3 invalid input or parameters, 4 other failure.";

/** -o,--output: \a what says what is written there. Required. An \a alias (an old spelling such as "--out") is
  * accepted too but not shown in --help. */
inline CLI::Option*
addOutputOption (CLI::App& app, std::string& path, const std::string& what, const std::string& alias = "")
{
  CLI::Option* option = app.add_option (flag::kOutput.names, path, what);
  if (alias.empty ())
    return option->required ();
  CLI::Option* old = app.add_option (alias, path, what)->group ("");
  // Required as either spelling (the last one given wins): checked once the command line is parsed.
  app.callback ([option, old] {
    if (option->count () == 0 && old->count () == 0)
      throw CLI::RequiredError (std::string ("--output"));
  });
  return option;
}

inline CLI::Option*
addModelOption (CLI::App& app, std::string& path, const std::string& help = flag::kModel.help)
{
  return app.add_option (flag::kModel.names, path, help);
}

inline CLI::Option*
addConfigOption (CLI::App& app, std::string& path, const std::string& help = flag::kConfig.help)
{
  return app.add_option (flag::kConfig.names, path, help);
}

inline CLI::Option*
addQuietFlag (CLI::App& app, bool& quiet)
{
  return app.add_flag (flag::kQuiet.names, quiet, flag::kQuiet.help);
}

/** --threads UINT (\a Unsigned: unsigned or std::optional<unsigned>): a count of threads is never negative, and -1
  * is a usage error. */
template <typename Unsigned> CLI::Option*
addThreadsOption (CLI::App& app, Unsigned& threads, const std::string& help = flag::kThreads.help)
{
  return app.add_option (flag::kThreads.names, threads, help)
    ->type_name ("UINT")
    ->check (CLI::Range (0, 4096).description (""));
}

/** --coupling identity_dependent|additive (\a Text: std::string or std::optional<std::string>); the older spellings
  * "identity-dependent" and "transfer" still read. */
template <typename Text> CLI::Option*
addCouplingOption (CLI::App& app, Text& coupling)
{
  return app.add_option (flag::kCoupling.names, coupling, flag::kCoupling.help)
    ->transform (CLI::Transformer ({{"identity-dependent", "identity_dependent"}, {"transfer", "identity_dependent"}})
                   .description (""))
    ->check (CLI::IsMember ({"identity_dependent", "additive"}).description (""))
    ->type_name ("identity_dependent|additive");
}

/** The coupling names of configs written before the table ("transfer", "identity-dependent") in today's spelling. */
inline std::string
canonicalCoupling (const std::string& name)
{
  return name == "transfer" || name == "identity-dependent" ? "identity_dependent" : name;
}

inline CLI::Option*
addLandmarkMappingOption (CLI::App& app, std::string& table, const std::string& help = flag::kLandmarkMapping.help)
{
  return app.add_option (flag::kLandmarkMapping.names, table, help);
}

inline CLI::Option*
addIctOption (CLI::App& app, std::string& directory)
{
  return app.add_option (flag::kIct.names, directory, flag::kIct.help);
}

/** A whole number no smaller than \a minimum, said in those words (CLI::PositiveNumber prints the bounds of a
  * double, 309 digits). */
inline CLI::Validator
atLeast (long long minimum)
{
  return CLI::Validator (
    [minimum] (std::string& text) -> std::string {
      try {
        std::size_t used = 0;
        const long long value = std::stoll (text, &used);
        if (used == text.size () && value >= minimum)
          return {};
      }
      catch (const std::exception&) {
      }
      return "'" + text + "' is not a whole number of at least " + std::to_string (minimum);
    },
    ">= " + std::to_string (minimum));
}

/** Parses the command line. Returns the exit code when the tool is done (0 after --help, kUsage after a usage
  * error, with CLI11's message on stderr), nothing when it should run. Use as
  *   if (const auto done = mlw_app::parse (app, argc, argv)) return *done; */
inline std::optional<int>
parse (CLI::App& app, int argc, char** argv)
{
  try {
    app.parse (argc, argv);
    return std::nullopt;
  }
  catch (const CLI::ParseError& error) {
    const int code = app.exit (error);  // prints help (code 0) or the error and a hint (CLI11's own code)
    return code == 0 ? kOk : kUsage;
  }
}

} // namespace mlw_app
