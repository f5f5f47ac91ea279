// libFuzzer target for parseLm3: parse or FileError; a parsed set must write and read back equal.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/lm3_io.h>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int
LLVMFuzzerTestOneInput (const uint8_t* data, size_t size)
{
  using namespace pcl::mlwave;
  LandmarkSet set;
  try {
    set = parseLm3 (std::string_view (reinterpret_cast<const char*> (data), size), "fuzz.lm3");
  }
  catch (const FileError&) {
    return 0;
  }
  if (parseLm3 (formatLm3 (set), "again.lm3") != set)
    std::abort ();
  return 0;
}
