#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/pcl/pcl_conversions.h>

#include <pcl/conversions.h>

#include <cmath>
#include <limits>

namespace pcl {
namespace mlwave {

namespace {
bool
hasField (const pcl::PCLPointCloud2& cloud, const std::string& name)
{
  for (const auto& field : cloud.fields)
    if (field.name == name)
      return true;
  return false;
}
} // namespace

void
toPolygonMesh (const Mesh& mesh, pcl::PolygonMesh& output)
{
  mesh.validate ("mesh to convert");
  if (mesh.hasNormals ()) {
    pcl::PointCloud<pcl::PointNormal> cloud;
    toPointCloud (mesh, cloud);
    pcl::toPCLPointCloud2 (cloud, output.cloud);
  }
  else {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    cloud.resize (static_cast<std::size_t> (mesh.numVertices ()));
    for (Eigen::Index v = 0; v < mesh.numVertices (); ++v)
      cloud[static_cast<std::size_t> (v)].getVector3fMap () = mesh.vertices.col (v).cast<float> ();
    pcl::toPCLPointCloud2 (cloud, output.cloud);
  }
  output.polygons.clear ();
  output.polygons.reserve (mesh.numFaces ());
  for (std::size_t f = 0; f < mesh.numFaces (); ++f) {
    pcl::Vertices polygon;
    for (int v : mesh.faces[f])
      polygon.vertices.push_back (static_cast<std::uint32_t> (v));
    output.polygons.push_back (std::move (polygon));
  }
}

Mesh
fromPolygonMesh (const pcl::PolygonMesh& input, LengthUnit unit)
{
  for (const char* axis : {"x", "y", "z"})
    if (!hasField (input.cloud, axis))
      throw InvalidInputError (std::string ("PolygonMesh cloud has no '") + axis + "' field");
  Mesh mesh;
  if (hasField (input.cloud, "normal_x") && hasField (input.cloud, "normal_y") && hasField (input.cloud, "normal_z")) {
    pcl::PointCloud<pcl::PointNormal> cloud;
    pcl::fromPCLPointCloud2 (input.cloud, cloud);
    mesh.vertices.resize (3, static_cast<Eigen::Index> (cloud.size ()));
    mesh.normals.resize (3, static_cast<Eigen::Index> (cloud.size ()));
    for (std::size_t i = 0; i < cloud.size (); ++i) {
      mesh.vertices.col (static_cast<Eigen::Index> (i)) = cloud[i].getVector3fMap ().cast<double> ();
      mesh.normals.col (static_cast<Eigen::Index> (i)) = cloud[i].getNormalVector3fMap ().cast<double> ();
    }
    if (!mesh.normals.allFinite ())
      mesh.normals.resize (3, 0);
  }
  else {
    pcl::PointCloud<pcl::PointXYZ> cloud;
    pcl::fromPCLPointCloud2 (input.cloud, cloud);
    mesh.vertices.resize (3, static_cast<Eigen::Index> (cloud.size ()));
    for (std::size_t i = 0; i < cloud.size (); ++i)
      mesh.vertices.col (static_cast<Eigen::Index> (i)) = cloud[i].getVector3fMap ().cast<double> ();
  }
  for (const pcl::Vertices& polygon : input.polygons)
    mesh.faces.add (polygon.vertices.begin (), polygon.vertices.end ());
  mesh.unit = unit;
  mesh.validate ("PolygonMesh");
  return mesh;
}

void
toPointCloud (const Mesh& mesh, pcl::PointCloud<pcl::PointNormal>& output)
{
  const float nan = std::numeric_limits<float>::quiet_NaN ();
  output.clear ();
  output.resize (static_cast<std::size_t> (mesh.numVertices ()));
  for (Eigen::Index v = 0; v < mesh.numVertices (); ++v) {
    pcl::PointNormal& point = output[static_cast<std::size_t> (v)];
    point.getVector3fMap () = mesh.vertices.col (v).cast<float> ();
    if (mesh.hasNormals ())
      point.getNormalVector3fMap () = mesh.normals.col (v).cast<float> ();
    else
      point.normal_x = point.normal_y = point.normal_z = nan;
    point.curvature = 0.0f;
  }
  output.width = static_cast<std::uint32_t> (output.size ());
  output.height = 1;
  output.is_dense = mesh.vertices.allFinite ();
}

Mesh
fromPointCloud (const pcl::PointCloud<pcl::PointNormal>& input, LengthUnit unit)
{
  std::vector<std::size_t> kept;
  kept.reserve (input.size ());
  bool normals_finite = true;
  for (std::size_t i = 0; i < input.size (); ++i) {
    const pcl::PointNormal& point = input[i];
    if (!std::isfinite (point.x) || !std::isfinite (point.y) || !std::isfinite (point.z))
      continue;
    kept.push_back (i);
    normals_finite = normals_finite && std::isfinite (point.normal_x) && std::isfinite (point.normal_y) &&
                     std::isfinite (point.normal_z);
  }
  Mesh mesh;
  mesh.unit = unit;
  mesh.vertices.resize (3, static_cast<Eigen::Index> (kept.size ()));
  if (normals_finite && !kept.empty ())
    mesh.normals.resize (3, static_cast<Eigen::Index> (kept.size ()));
  for (std::size_t k = 0; k < kept.size (); ++k) {
    mesh.vertices.col (static_cast<Eigen::Index> (k)) = input[kept[k]].getVector3fMap ().cast<double> ();
    if (mesh.hasNormals ())
      mesh.normals.col (static_cast<Eigen::Index> (k)) = input[kept[k]].getNormalVector3fMap ().cast<double> ();
  }
  return mesh;
}

} // namespace mlwave
} // namespace pcl
