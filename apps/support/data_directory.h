#pragma once
// Where a tool finds the data shipped with pcl_mlwave (models/, launch_configs/, data/sample): one rule for
// every tool, so that an installed or relocated prefix works without the source tree.

#include <filesystem>
#include <string>

namespace mlw_app {

/** The folder holding models/, launch_configs/ and data/sample, and which rule chose it. */
struct DataDirectory
{
  std::filesystem::path path;
  std::string origin;  ///< "$MLW_DATA_DIR", "install prefix" or "source tree"
};

/** The rule with every input given: a non-empty \a environment ($MLW_DATA_DIR) wins; else the folder
  * \a installed_relative (bin/ -> share/pcl_mlwave) next to \a executable's folder, when it exists, so that a
  * moved prefix still works; else \a source_tree (a build that was never installed). */
DataDirectory
resolveDataDirectory (const char* environment, const std::filesystem::path& executable,
                      const std::filesystem::path& installed_relative, const std::filesystem::path& source_tree);

/** The running executable (/proc/self/exe), or an empty path where the system does not say. */
std::filesystem::path
currentExecutable ();

/** This process's data folder: $MLW_DATA_DIR, else the install prefix of this executable, else the source tree
  * this tool was built from. Explicit flags (--model, --config, ...) are checked by the tools before this. */
DataDirectory
dataDirectory ();

/** A shipped file, \a relative to the data folder (e.g. "models/default.mlw.gz"). */
std::string
dataFile (const std::string& relative);

/** One line for --help: the data folder in use and why, and how to override it. */
std::string
dataDirectoryHelp ();

} // namespace mlw_app
