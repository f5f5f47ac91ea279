// libFuzzer target: the face template reader must reject bad input with FileError only, and what it
// accepts must format back to the very same bytes (the format is canonical). Each input is also tried
// with its header size and checksum repaired, so that mutations reach the payload checks behind the CRC.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/face_template_io.h>

#include "envelope_fuzzing.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

namespace {
void
check (const std::string& bytes)
{
  using namespace pcl::mlwave;
  FaceTemplate parsed;
  try {
    parsed = parseFaceTemplate (bytes, "fuzz.mlwt");
  }
  catch (const FileError&) {
    return;
  }
  if (formatFaceTemplate (parsed) != bytes)
    std::abort ();
  if (parseFaceTemplate (formatFaceTemplate (parsed), "roundtrip.mlwt") != parsed)
    std::abort ();
}
} // namespace

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  const std::string bytes (reinterpret_cast<const char*> (data), size);
  mlw_fuzz::checkWithRepairedEnvelope (bytes, "MLWFTMPL", check);
  return 0;
}
