// libFuzzer target: the local wavelet PCA reader (the content layer, which does not build the hierarchy)
// must reject bad input with FileError only, and what it accepts must format back to the very same bytes.
// Each input is also tried with its payload size and checksum repaired, so that mutations reach the checks
// behind the CRC.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/local_wavelet_pca_io.h>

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
  std::string formatted;
  try {
    formatted = formatLocalWaveletPcaContent (parseLocalWaveletPcaContent (bytes, "fuzz.mlwl"));
  }
  catch (const FileError&) {
    return;
  }
  if (formatted != bytes)
    std::abort ();
}
} // namespace

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  const std::string bytes (reinterpret_cast<const char*> (data), size);
  mlw_fuzz::checkWithRepairedEnvelope (bytes, "MLWLOPCA", check);
  return 0;
}
