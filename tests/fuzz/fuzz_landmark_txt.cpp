// libFuzzer target for parseLandmarkTxt: parse or FileError; a parsed set must write and read back equal.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/landmark_txt_io.h>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int
LLVMFuzzerTestOneInput (const uint8_t* data, size_t size)
{
  using namespace pcl::mlwave;
  LandmarkSet set;
  try {
    set = parseLandmarkTxt (std::string_view (reinterpret_cast<const char*> (data), size), "fuzz.txt");
  }
  catch (const FileError&) {
    return 0;
  }
  if (parseLandmarkTxt (formatLandmarkTxt (set), "again.txt") != set)
    std::abort ();
  return 0;
}
