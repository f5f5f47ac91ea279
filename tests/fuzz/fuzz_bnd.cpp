// libFuzzer target for parseBnd: parse or FileError; a parsed set must write and read back equal.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/bnd_io.h>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int
LLVMFuzzerTestOneInput (const uint8_t* data, size_t size)
{
  using namespace pcl::mlwave;
  LandmarkSet set;
  try {
    set = parseBnd (std::string_view (reinterpret_cast<const char*> (data), size), "fuzz.bnd");
  }
  catch (const FileError&) {
    return 0;
  }
  if (parseBnd (formatBnd (set), "again.bnd") != set)
    std::abort ();
  return 0;
}
