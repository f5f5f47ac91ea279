// libFuzzer target for parsePly: every input either parses or throws FileError. A parsed mesh
// must survive formatPly in both encodings and parse back exactly (PLY round-trips losslessly).
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/ply_io.h>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int
LLVMFuzzerTestOneInput (const uint8_t* data, size_t size)
{
  using namespace pcl::mlwave;
  Mesh mesh;
  try {
    mesh = parsePly (std::string_view (reinterpret_cast<const char*> (data), size), "fuzz.ply");
  }
  catch (const FileError&) {
    return 0;
  }
  for (PlyEncoding encoding : {PlyEncoding::Ascii, PlyEncoding::BinaryLittleEndian}) {
    try {
      if (parsePly (formatPly (mesh, encoding), "again.ply") != mesh)
        std::abort ();
    }
    catch (const FileError&) {
      std::abort ();  // our own output must always parse
    }
  }
  return 0;
}
