// libFuzzer target for parseBnt: any input either parses or throws FileError; the format is
// lossless, so formatBnt must give back exactly the input bytes, and the mesh must be valid.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/bnt_io.h>

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int
LLVMFuzzerTestOneInput (const uint8_t* data, size_t size)
{
  using namespace pcl::mlwave;
  const std::string_view bytes (reinterpret_cast<const char*> (data), size);
  BntScan scan;
  try {
    scan = parseBnt (bytes, "fuzz.bnt");
  }
  catch (const FileError&) {
    return 0;
  }
  if (formatBnt (scan) != bytes)
    std::abort ();
  const Mesh mesh = bntToMesh (scan, true);
  mesh.validate ("BNT mesh");
  if (mesh.numVertices () != scan.numValid () || mesh.texcoords.cols () != mesh.numVertices ())
    std::abort ();
  return 0;
}
