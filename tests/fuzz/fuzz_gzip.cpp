// libFuzzer target for gunzipIfCompressed, which every loadXxx runs on untrusted files: any input
// either decompresses within the limit or throws FileError (truncated, corrupt, trailing data,
// gzip bombs). Compressing the input and decompressing it again must give the input back.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>

#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int
LLVMFuzzerTestOneInput (const uint8_t* data, size_t size)
{
  using namespace pcl::mlwave;
  const std::string bytes (reinterpret_cast<const char*> (data), size);
  constexpr std::size_t kLimit = std::size_t (1) << 20;  // small, so that bombs stay quick to run into
  try {
    const std::string output = gunzipIfCompressed (bytes, "fuzz.gz", kLimit);
    if (output.size () > kLimit)
      std::abort ();
  }
  catch (const FileError&) {
  }
  if (gunzipIfCompressed (gzipCompress (bytes), "again.gz") != bytes)
    std::abort ();
  return 0;
}
