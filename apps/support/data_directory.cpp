#include "data_directory.h"

#include <cstdlib>
#include <system_error>

namespace fs = std::filesystem;

namespace mlw_app {

DataDirectory
resolveDataDirectory (const char* environment, const fs::path& executable, const fs::path& installed_relative,
                      const fs::path& source_tree)
{
  if (environment && *environment)
    return {fs::path (environment), "$MLW_DATA_DIR"};
  if (!executable.empty ()) {
    const fs::path installed = (executable.parent_path () / installed_relative).lexically_normal ();
    std::error_code error;
    if (fs::is_directory (installed, error))
      return {installed, "install prefix"};
  }
  return {source_tree, "source tree"};
}

fs::path
currentExecutable ()
{
  std::error_code error;
  const fs::path executable = fs::read_symlink ("/proc/self/exe", error);
  return error ? fs::path () : executable;
}

DataDirectory
dataDirectory ()
{
  return resolveDataDirectory (std::getenv ("MLW_DATA_DIR"), currentExecutable (), MLW_INSTALL_DATA_RELATIVE,
                               MLW_DEFAULT_DATA_DIR);
}

std::string
dataFile (const std::string& relative)
{
  return (dataDirectory ().path / relative).string ();
}

std::string
dataDirectoryHelp ()
{
  const DataDirectory data = dataDirectory ();
  return "Shipped data (models/, launch_configs/, data/sample): " + data.path.string () + " (" + data.origin +
         "; set $MLW_DATA_DIR to use another folder).";
}

} // namespace mlw_app
