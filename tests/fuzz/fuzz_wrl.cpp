// libFuzzer target for parseWrl: any input either parses or throws FileError, and a parsed mesh
// written with formatWrl must read back equal.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/wrl_io.h>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int
LLVMFuzzerTestOneInput (const uint8_t* data, size_t size)
{
  using namespace pcl::mlwave;
  Mesh mesh;
  try {
    mesh = parseWrl (std::string_view (reinterpret_cast<const char*> (data), size), "fuzz.wrl");
  }
  catch (const FileError&) {
    return 0;
  }
  mesh.validate ("parsed VRML");  // throws (and so crashes the fuzzer) on a broken invariant
  if (parseWrl (formatWrl (mesh, {"t.png"}), "again.wrl") != mesh)
    std::abort ();
  return 0;
}
