// libFuzzer target: the OBJ reader must reject bad input with FileError only, and what it accepts
// must survive a write/read round trip unchanged.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/obj_io.h>

#include <cstdint>
#include <cstdlib>

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  using namespace pcl::mlwave;
  Mesh mesh;
  try {
    mesh = parseObj (std::string_view (reinterpret_cast<const char*> (data), size), "fuzz.obj");
  }
  catch (const FileError&) {
    return 0;
  }
  if (parseObj (formatObj (mesh), "roundtrip.obj") != mesh)
    std::abort ();
  return 0;
}
