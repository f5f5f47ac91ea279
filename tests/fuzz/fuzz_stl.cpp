// libFuzzer target for parseStl: every input either parses or throws FileError. A parsed mesh
// must be valid, made of triangles over distinct positions; and when the input was binary,
// writing its triangles back as binary STL must parse to the same mesh (merging is stable).
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/stl_io.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <set>
#include <string>
#include <string_view>
#include <tuple>

namespace {

template <typename T> void
put (std::string& out, T value)
{
  char bytes[sizeof (T)];
  std::memcpy (bytes, &value, sizeof (T));  // fuzzing runs on little-endian hosts
  out.append (bytes, sizeof (T));
}

std::string
binaryStl (const pcl::mlwave::Mesh& mesh)
{
  std::string out (80, ' ');
  put (out, static_cast<std::uint32_t> (mesh.numFaces ()));
  for (std::size_t f = 0; f < mesh.numFaces (); ++f) {
    for (int k = 0; k < 3; ++k)
      put (out, 0.0f);
    for (int corner : mesh.faces[f])
      for (int axis = 0; axis < 3; ++axis)
        put (out, static_cast<float> (mesh.vertices (axis, corner)));
    put (out, std::uint16_t (0));
  }
  return out;
}

} // namespace

extern "C" int
LLVMFuzzerTestOneInput (const uint8_t* data, size_t size)
{
  using namespace pcl::mlwave;
  const std::string_view bytes (reinterpret_cast<const char*> (data), size);
  Mesh mesh;
  try {
    mesh = parseStl (bytes, "fuzz.stl");
  }
  catch (const FileError&) {
    return 0;
  }
  try {
    mesh.validate ("parsed STL");
  }
  catch (const InvalidInputError&) {
    std::abort ();
  }
  if (mesh.hasNormals () || mesh.faces.indices ().size () != 3 * mesh.numFaces ())
    std::abort ();
  std::set<std::tuple<double, double, double>> seen;
  for (Eigen::Index v = 0; v < mesh.numVertices (); ++v) {
    const auto key = std::make_tuple (mesh.vertices (0, v), mesh.vertices (1, v), mesh.vertices (2, v));
    // Distinct bits may still compare equal (0 and -0), so only count exact-value duplicates
    // that are also bit-identical.
    if (!seen.insert (key).second) {
      bool bit_identical_twin = false;
      for (Eigen::Index u = 0; u < v && !bit_identical_twin; ++u)
        bit_identical_twin = std::memcmp (mesh.vertices.col (u).data (), mesh.vertices.col (v).data (), 3 * sizeof (double)) == 0;
      if (bit_identical_twin)
        std::abort ();
    }
  }
  std::uint32_t count = 0;
  if (size >= 84)
    std::memcpy (&count, data + 80, 4);
  if (size >= 84 && size == 84 + 50 * static_cast<std::size_t> (count)) {
    try {
      if (parseStl (binaryStl (mesh), "again.stl") != mesh)
        std::abort ();
    }
    catch (const FileError&) {
      std::abort ();
    }
  }
  return 0;
}
