#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/bnd_io.h>
#include <pcl/mlwave/io/bnt_io.h>
#include <pcl/mlwave/io/file_bytes.h>
#include <pcl/mlwave/io/landmark_txt_io.h>
#include <pcl/mlwave/io/lm3_io.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/obj_io.h>
#include <pcl/mlwave/io/off_io.h>
#include <pcl/mlwave/io/pcd_io.h>
#include <pcl/mlwave/io/ply_io.h>
#include <pcl/mlwave/io/stl_io.h>
#include <pcl/mlwave/io/wrl_io.h>

namespace pcl {
namespace mlwave {

namespace {
std::string
joined (const std::vector<std::string>& items)
{
  std::string text;
  for (const std::string& item : items)
    text += (text.empty () ? "" : " ") + item;
  return text;
}

const std::vector<std::string> kLandmarkExtensions {".lm3", ".bnd", ".txt", ".lmk", ".xyz"};
} // namespace

std::vector<std::string>
readableMeshExtensions ()
{
  return {".obj", ".ply", ".off", ".stl", ".pcd", ".wrl", ".bnt"};
}

std::vector<std::string>
writableMeshExtensions ()
{
  return {".obj", ".ply", ".off", ".wrl", ".pcd"};
}

Mesh
loadMesh (const std::string& path, LengthUnit unit)
{
  const std::string extension = formatExtension (path);
  Mesh mesh;
  if (extension == ".obj")
    mesh = loadObj (path);
  else if (extension == ".ply")
    mesh = loadPly (path);
  else if (extension == ".off")
    mesh = loadOff (path);
  else if (extension == ".stl")
    mesh = loadStl (path);
  else if (extension == ".pcd")
    mesh = loadPcd (path);
  else if (extension == ".wrl")
    mesh = loadWrl (path);
  else if (extension == ".bnt")
    mesh = bntToMesh (loadBnt (path), true);
  else
    throw FileError (path, "unknown mesh format '" + extension + "' (readable: " + joined (readableMeshExtensions ()) + ")");
  mesh.unit = unit;
  return mesh;
}

void
saveMesh (const std::string& path, const Mesh& mesh)
{
  const std::string extension = formatExtension (path);
  if (isGzipPath (path) && extension == ".pcd")
    throw FileError (path, "PCD cannot be written gzip-compressed (PCL writes the file itself)");
  if (extension == ".obj")
    saveObj (path, mesh);
  else if (extension == ".ply")
    savePly (path, mesh);
  else if (extension == ".off")
    saveOff (path, mesh);
  else if (extension == ".wrl")
    saveWrl (path, mesh);
  else if (extension == ".pcd")
    savePcd (path, mesh);
  else
    throw FileError (path, "cannot write mesh format '" + extension + "' (writable: " + joined (writableMeshExtensions ()) + ")");
}

LandmarkSet
loadLandmarks (const std::string& path, LengthUnit unit)
{
  const std::string extension = formatExtension (path);
  LandmarkSet landmarks;
  if (extension == ".lm3")
    landmarks = loadLm3 (path);
  else if (extension == ".bnd")
    landmarks = loadBnd (path);
  else if (extension == ".txt" || extension == ".lmk" || extension == ".xyz")
    landmarks = loadLandmarkTxt (path);
  else
    throw FileError (path, "unknown landmark format '" + extension + "' (readable: " + joined (kLandmarkExtensions) + ")");
  landmarks.setUnit (unit);
  return landmarks;
}

void
saveLandmarks (const std::string& path, const LandmarkSet& landmarks)
{
  const std::string extension = formatExtension (path);
  if (extension == ".lm3")
    saveLm3 (path, landmarks);
  else if (extension == ".bnd")
    saveBnd (path, landmarks);
  else if (extension == ".txt" || extension == ".lmk" || extension == ".xyz")
    saveLandmarkTxt (path, landmarks);
  else
    throw FileError (path, "cannot write landmark format '" + extension + "' (writable: " + joined (kLandmarkExtensions) + ")");
}

} // namespace mlwave
} // namespace pcl
