// The frame-name rule of pcl/mlwave/io/sequence_io.h: here, beside the mesh format table it uses.
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/sequence_io.h>

#include <algorithm>
#include <cctype>

namespace pcl {
namespace mlwave {

int
frameNumber (const std::string& file_name, std::string* stem)
{
  const std::size_t dot = file_name.find ('.');
  if (dot == 0 || dot == std::string::npos || dot > 9 ||
      !std::all_of (file_name.begin (), file_name.begin () + static_cast<long> (dot),
                    [] (unsigned char c) { return std::isdigit (c); }))
    return -1;
  const std::string extension = formatExtension (file_name);
  std::string rest = file_name.substr (dot);
  std::transform (rest.begin (), rest.end (), rest.begin (), [] (unsigned char c) { return std::tolower (c); });
  const std::vector<std::string> readable = readableMeshExtensions ();
  if (std::find (readable.begin (), readable.end (), extension) == readable.end () ||
      (rest != extension && rest != extension + ".gz"))
    return -1;
  if (stem)
    *stem = file_name.substr (0, dot);
  return std::stoi (file_name.substr (0, dot));
}

} // namespace mlwave
} // namespace pcl
