#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/pcd_header.h>
#include <pcl/mlwave/io/pcd_io.h>
#include <pcl/mlwave/pcl/pcl_conversions.h>

#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>

#include <filesystem>
#include <fstream>
#include <random>

namespace pcl {
namespace mlwave {

namespace {
/** Whether field \a name is one float32 per point, the only layout PCL converts into PointXYZ or
  * PointNormal (other layouts it skips with a warning, leaving zeros). */
bool
isFloatField (const PcdHeader& header, const std::string& name)
{
  for (std::size_t i = 0; i < header.fields.size (); ++i)
    if (header.fields[i] == name)
      return header.types[i] == 'F' && header.sizes[i] == 4 && header.counts[i] == 1;
  return false;
}

/** Whether the file at \a path starts with the gzip magic (readFileBytes hides that). */
bool
isGzipFile (const std::string& path)
{
  std::ifstream in (path, std::ios::binary);
  char magic[2] = {0, 0};
  in.read (magic, 2);
  return in.gcount () == 2 && static_cast<unsigned char> (magic[0]) == 0x1f && static_cast<unsigned char> (magic[1]) == 0x8b;
}
} // namespace

Mesh
loadPcd (const std::string& path)
{
  // PCL reads the file itself, without decompressing it.
  if (isGzipFile (path))
    throw FileError (path, "gzip-compressed PCD files are not supported (PCL reads the file itself)");
  // PCL's reader trusts the header (and can crash on a bad one), so it sees only validated files.
  const PcdHeader header = parsePcdHeader (readFileBytes (path), path);
  for (const char* axis : {"x", "y", "z"}) {
    if (!header.hasField (axis))
      throw FileError (path, std::string ("PCD file has no '") + axis + "' field");
    if (!isFloatField (header, axis))
      throw FileError (path, std::string ("PCD field '") + axis + "' is not one float (TYPE F, SIZE 4, COUNT 1)");
  }
  pcl::PCLPointCloud2 cloud;
  pcl::PCDReader reader;
  if (reader.read (path, cloud) < 0)
    throw FileError (path, "not a readable PCD file (bad header, truncated or corrupt data)");
  if (isFloatField (header, "normal_x") && isFloatField (header, "normal_y") && isFloatField (header, "normal_z")) {
    pcl::PointCloud<pcl::PointNormal> points;
    pcl::fromPCLPointCloud2 (cloud, points);
    return fromPointCloud (points);
  }
  pcl::PointCloud<pcl::PointXYZ> xyz;
  pcl::fromPCLPointCloud2 (cloud, xyz);
  pcl::PointCloud<pcl::PointNormal> points;
  points.resize (xyz.size ());
  for (std::size_t i = 0; i < xyz.size (); ++i)
    points[i].getVector3fMap () = xyz[i].getVector3fMap ();
  Mesh mesh = fromPointCloud (points);
  mesh.normals.resize (3, 0);  // zero-initialised normals are not data
  return mesh;
}

void
savePcd (const std::string& path, const Mesh& mesh)
{
  mesh.validate ("PCD output");
  const std::filesystem::path target (path);
  std::random_device device;
  const std::filesystem::path temporary =
    (target.has_parent_path () ? target.parent_path () : std::filesystem::path (".")) /
    ("." + target.filename ().string () + ".tmp" + std::to_string (device ()) + ".pcd");
  pcl::PolygonMesh converted;
  toPolygonMesh (mesh, converted);  // PCD keeps the cloud part only
  std::error_code error;
  int status = -1;
  std::string reason = "PCL could not write the PCD file";
  try {
    status = pcl::PCDWriter ().writeBinary (temporary.string (), converted.cloud);
  }
  catch (const std::exception& pcl_error) {  // PCL throws pcl::IOException for some failures
    reason += std::string (": ") + pcl_error.what ();
  }
  if (status != 0) {
    std::filesystem::remove (temporary, error);
    throw FileError (path, reason);
  }
  std::filesystem::rename (temporary, target, error);
  if (error) {
    const std::string reason = error.message ();
    std::filesystem::remove (temporary, error);
    throw FileError (path, "cannot replace: " + reason);
  }
}

} // namespace mlwave
} // namespace pcl
