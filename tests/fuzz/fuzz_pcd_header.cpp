// libFuzzer target: the PCD header validator, which guards PCL's reader, must only throw FileError
// and must never accept a header whose data would not fit in the input: binary data must be there
// in full, compressed data must fit its size field and decompress to exactly POINTS records.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/pcd_header.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  using namespace pcl::mlwave;
  try {
    const PcdHeader header = parsePcdHeader (std::string_view (reinterpret_cast<const char*> (data), size), "fuzz.pcd");
    if (header.data_offset > size || header.fields.empty () || header.pointSize () == 0 ||
        header.width * header.height != header.points)
      std::abort ();
    const std::size_t available = size - header.data_offset;
    // Divisions, not products, so that the check itself cannot overflow.
    if (header.encoding == PcdHeader::Encoding::Binary && header.points > available / header.pointSize ())
      std::abort ();
    if (header.encoding == PcdHeader::Encoding::BinaryCompressed) {
      std::uint32_t sizes[2];
      if (available < 8)
        std::abort ();
      std::memcpy (sizes, data + header.data_offset, 8);  // fuzzing runs on little-endian hosts
      if (sizes[0] > available - 8 || header.points > sizes[1] / header.pointSize () ||
          header.points * header.pointSize () != sizes[1])
        std::abort ();
    }
  }
  catch (const FileError&) {
  }
  return 0;
}
