#pragma once
// Files shipped with pcl_mlwave (launch configs, landmark tables, the default model): under $MLW_DATA_DIR, else the
// source tree the module was built from, as for the command-line tools.

#include <cstdlib>
#include <filesystem>
#include <string>

namespace mlw_python {

inline std::string
dataDirectory ()
{
  const char* env = std::getenv ("MLW_DATA_DIR");
  return env && *env ? env : MLW_DEFAULT_DATA_DIR;
}

inline std::string
dataFile (const std::string& relative)
{
  return (std::filesystem::path (dataDirectory ()) / relative).string ();
}

} // namespace mlw_python
