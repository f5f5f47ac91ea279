#pragma once
// What every pcl_mlwave tool shares: default locations and one way of turning errors into exit codes.

#include "common_flags.h"
#include "data_directory.h"

#include <pcl/mlwave/common/exceptions.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

namespace mlw_app {

/** The ICT-FaceKit checkout: the flag, else $MLW_ICT_DIR, else the compile-time default. */
inline std::string
ictDirectory (const std::string& flag)
{
  if (!flag.empty ())
    return flag;
  if (const char* env = std::getenv ("MLW_ICT_DIR"))
    return env;
  return MLW_DEFAULT_ICT_DIR;
}

/** Runs \a body, mapping errors to exit codes with one clear line on stderr. */
template <typename Body> int
run (const char* tool, Body&& body)
{
  try {
    return body ();
  }
  catch (const pcl::mlwave::FileError& error) {
    std::cerr << tool << ": error: " << error.what () << "\n";
    return kBadFile;
  }
  catch (const pcl::mlwave::InvalidInputError& error) {
    std::cerr << tool << ": error: " << error.what () << "\n";
    return kBadInput;
  }
  catch (const std::bad_alloc&) {
    std::cerr << tool << ": error: out of memory\n";
    return kFailure;
  }
  catch (const std::exception& error) {
    std::cerr << tool << ": error: " << error.what () << "\n";
    return kFailure;
  }
}

/** The end of every tool's --help: where its shipped data are found, then the exit codes. */
inline std::string
standardFooter ()
{
  return dataDirectoryHelp () + "\n" + kExitCodeHelp;
}

} // namespace mlw_app
