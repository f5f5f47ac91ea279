// libFuzzer target for frames.csv (pcl/mlwave/io/sequence_io.h): parse or FileError; whatever parses must write,
// and the written text must read back to the same text (the writer's form is canonical).
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/sequence_io.h>

#include <cstdint>
#include <cstdlib>
#include <set>
#include <string_view>

extern "C" int
LLVMFuzzerTestOneInput (const uint8_t* data, size_t size)
{
  using namespace pcl::mlwave;
  const std::string_view text (reinterpret_cast<const char*> (data), size);
  FramesCsv csv;
  try {
    csv = parseFramesCsv (text, "fuzz.csv");
  }
  catch (const FileError&) {
    return 0;
  }
  std::set<int> frames;
  for (const TrackedFrame& frame : csv.frames)
    if (frame.frame < 0 || !frames.insert (frame.frame).second)
      std::abort ();
  const std::string written = formatFramesCsv (csv.frames);  // InvalidInputError here would be a bug: not caught
  const FramesCsv again = parseFramesCsv (written, "again.csv");
  if (again.frames.size () != csv.frames.size () || formatFramesCsv (again.frames) != written)
    std::abort ();
  return 0;
}
