// libFuzzer target for parseOff: every input either parses or throws FileError. A parsed mesh
// must survive formatOff and parse back exactly.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/off_io.h>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int
LLVMFuzzerTestOneInput (const uint8_t* data, size_t size)
{
  using namespace pcl::mlwave;
  Mesh mesh;
  try {
    mesh = parseOff (std::string_view (reinterpret_cast<const char*> (data), size), "fuzz.off");
  }
  catch (const FileError&) {
    return 0;
  }
  try {
    if (parseOff (formatOff (mesh), "again.off") != mesh)
      std::abort ();
  }
  catch (const FileError&) {
    std::abort ();  // our own output must always parse
  }
  return 0;
}
