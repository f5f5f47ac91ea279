// libFuzzer target for parseLm2 (read only): parse or FileError, and a parsed result is consistent.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/lm2_io.h>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int
LLVMFuzzerTestOneInput (const uint8_t* data, size_t size)
{
  using namespace pcl::mlwave;
  try {
    const ImageLandmarks landmarks = parseLm2 (std::string_view (reinterpret_cast<const char*> (data), size), "fuzz.lm2");
    if (static_cast<Eigen::Index> (landmarks.names.size ()) != landmarks.positions.cols () ||
        !landmarks.positions.allFinite ())
      std::abort ();
  }
  catch (const FileError&) {
  }
  return 0;
}
