#include "scene.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>
#include <pcl/mlwave/common/statistics.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <nanoflann.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

namespace pcl {
namespace mlwave {
namespace view {

namespace {

/** The unmasked vertices of a point cloud, as nanoflann wants them. */
struct CloudAdaptor
{
  const Eigen::Matrix3Xd& points;
  const std::vector<int>& indices;

  std::size_t kdtree_get_point_count () const { return indices.size (); }
  double kdtree_get_pt (std::size_t i, std::size_t dim) const { return points (dim, indices[i]); }
  template <class Box> bool kdtree_get_bbox (Box&) const { return false; }
};

using CloudTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, CloudAdaptor>, CloudAdaptor, 3>;

Eigen::VectorXd
nearestVertexDistances (const Eigen::Matrix3Xd& points, const Mesh& cloud)
{
  const std::vector<int> indices = drawnVertices (cloud);
  if (indices.empty ())
    throw InvalidInputError ("the data has no unmasked vertex to measure distances to");
  const CloudAdaptor adaptor {cloud.vertices, indices};
  CloudTree tree (3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams (16));
  tree.buildIndex ();
  Eigen::VectorXd distances (points.cols ());
  for (Eigen::Index i = 0; i < points.cols (); ++i) {
    const Eigen::Vector3d query = points.col (i);
    unsigned int nearest = 0;
    double squared = 0.0;
    tree.knnSearch (query.data (), 1, &nearest, &squared);
    distances[i] = std::sqrt (squared);
  }
  return distances;
}

std::string
fileName (const std::string& path)
{
  return std::filesystem::path (path).filename ().string ();
}

} // namespace

void
Bounds::add (const Eigen::Vector3d& point)
{
  if (empty ()) {
    min = max = point;
    return;
  }
  min = min.cwiseMin (point);
  max = max.cwiseMax (point);
}

std::vector<int>
drawnVertices (const Mesh& mesh)
{
  std::vector<std::uint8_t> used (static_cast<std::size_t> (mesh.numVertices ()), mesh.faces.empty () ? 1 : 0);
  for (int index : mesh.faces.indices ())
    used[static_cast<std::size_t> (index)] = 1;
  std::vector<int> drawn;
  drawn.reserve (used.size ());
  for (std::size_t v = 0; v < used.size (); ++v)
    if (used[v] && !(mesh.faces.empty () && mesh.hasMask () && mesh.mask[v]))
      drawn.push_back (static_cast<int> (v));
  return drawn;
}

Eigen::VectorXd
distancesToData (const Eigen::Matrix3Xd& points, const Mesh& data, unsigned threads)
{
  if (data.faces.empty ())
    return nearestVertexDistances (points, data);
  return TriangleMeshSearch (data).distances (points, threads);
}

std::string
summariseDistances (const Eigen::VectorXd& distances, const std::vector<int>& drawn)
{
  std::vector<double> values;
  values.reserve (drawn.size ());
  for (int v : drawn)
    if (v < distances.size () && !std::isnan (distances[v]))
      values.push_back (distances[v]);
  if (values.empty ())
    return "no vertices";
  char text[96];
  std::snprintf (text, sizeof (text), "median %.2f mm, 95th percentile %.2f mm", median (values),
                 percentile (values, 0.95));
  return text;
}

std::vector<int>
measuredVertices (const Mesh& mesh)
{
  std::vector<int> drawn = drawnVertices (mesh);
  if (mesh.hasMask ())
    drawn.erase (std::remove_if (drawn.begin (), drawn.end (), [&mesh] (int v) { return mesh.mask[v] != 0; }), drawn.end ());
  return drawn;
}

std::vector<std::string>
regionSummary (const Eigen::VectorXd& distances, const std::vector<int>& vertices, const std::vector<int>& detail_region,
               double tau_mm)
{
  const auto line = [&] (const char* name, const std::vector<int>& subset) {
    std::vector<double> values;
    for (int v : subset)
      if (v >= 0 && v < distances.size () && !std::isnan (distances[v]))
        values.push_back (distances[v]);
    char text[160];
    if (values.empty ()) {
      std::snprintf (text, sizeof (text), "%s: no vertices", name);
      return std::string (text);
    }
    const double beyond =
      std::count_if (values.begin (), values.end (), [tau_mm] (double d) { return d > tau_mm; }) / double (values.size ());
    std::snprintf (text, sizeof (text), "%s (%zu vertices): median %.2f mm, 95th percentile %.2f mm, %.1f %% beyond %g mm",
                   name, values.size (), median (values), percentile (values, 0.95), 100.0 * beyond, tau_mm);
    return std::string (text);
  };
  std::vector<std::string> lines {line ("face", vertices)};
  if (!detail_region.empty ())
    lines.push_back (line ("detail region", detail_region));
  return lines;
}

std::vector<double>
distanceHistogram (const Eigen::VectorXd& distances, const std::vector<int>& vertices, double low, double high, int bins)
{
  std::vector<double> shares (static_cast<std::size_t> (std::max (bins, 1)), 0.0);
  double total = 0.0;
  const double width = (high - low) / static_cast<double> (shares.size ());
  for (int v : vertices) {
    if (v < 0 || v >= distances.size () || std::isnan (distances[v]))
      continue;
    const double position = width > 0.0 ? (distances[v] - low) / width : 0.0;
    const long bin = std::clamp (static_cast<long> (std::floor (position)), 0L, static_cast<long> (shares.size ()) - 1);
    shares[static_cast<std::size_t> (bin)] += 1.0;
    total += 1.0;
  }
  if (total > 0.0)
    for (double& share : shares)
      share /= total;
  return shares;
}

std::vector<std::pair<std::size_t, std::size_t>>
landmarkPairs (const LandmarkSet& data, const LandmarkSet& fit, const LandmarkMapping* data_names_to_fit)
{
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  const auto indexIn = [&fit] (const std::string& name) -> std::ptrdiff_t {
    const Landmark* found = fit.find (name);
    return found ? found - &fit[0] : -1;
  };
  for (std::size_t i = 0; i < data.size (); ++i)
    if (const std::ptrdiff_t j = indexIn (data[i].name); j >= 0)
      pairs.emplace_back (i, static_cast<std::size_t> (j));
  if (!pairs.empty () || !data_names_to_fit)
    return pairs;
  for (std::size_t i = 0; i < data.size (); ++i)
    if (const std::string* name = data_names_to_fit->templateName (data[i].name))
      if (const std::ptrdiff_t j = indexIn (*name); j >= 0)
        pairs.emplace_back (i, static_cast<std::size_t> (j));
  return pairs;
}

Bounds
viewBounds (const Scene& scene)
{
  Bounds bounds;
  if (scene.hasFit ()) {
    for (int v : drawnVertices (scene.fit))
      bounds.add (scene.fit.vertices.col (v));
    return bounds;
  }
  if (!scene.hasScan ())
    return bounds;
  const std::vector<int> drawn = drawnVertices (scene.scan);
  if (drawn.empty ())
    return bounds;
  Eigen::Vector3d low, high;
  for (int axis = 0; axis < 3; ++axis) {
    std::vector<double> values;
    values.reserve (drawn.size ());
    for (int v : drawn)
      values.push_back (scene.scan.vertices (axis, v));
    low[axis] = percentile (values, 0.01);
    high[axis] = percentile (values, 0.99);
  }
  const Eigen::Vector3d margin = 0.02 * (high - low);
  bounds.add (low - margin);
  bounds.add (high + margin);
  return bounds;
}

Scene
loadScene (const SceneFiles& files, const MultilinearWaveletModel* model)
{
  if (!files.ground_truth.empty () && files.fit.empty ())
    throw InvalidInputError ("--ground-truth " + files.ground_truth + " needs a --fit to measure");
  if (files.scan.empty () && files.fit.empty ())
    throw InvalidInputError ("nothing to show: give a --scan, a --fit, a --sequence or a --model");
  if (!files.fit_landmarks.empty () && files.fit.empty ())
    throw InvalidInputError ("--fit-landmarks " + files.fit_landmarks + " needs a --fit");

  Scene scene;
  if (!files.scan.empty ()) {
    scene.scan = loadMesh (files.scan);
    if (scene.scan.numVertices () == 0)
      throw FileError (files.scan, "the scan has no vertices");
    scene.caption.push_back ("scan: " + fileName (files.scan) +
                             (scene.scan.faces.empty () ? " (points)" : ""));
  }
  Mesh ground_truth;
  if (!files.ground_truth.empty ()) {
    ground_truth = loadMesh (files.ground_truth);
    if (ground_truth.numVertices () == 0)
      throw FileError (files.ground_truth, "the ground truth has no vertices");
  }
  if (!files.fit.empty ()) {
    scene.fit = loadMesh (files.fit);
    if (scene.fit.numVertices () == 0)
      throw FileError (files.fit, "the fit has no vertices");
    scene.caption.push_back ("fit: " + fileName (files.fit));
    // A fit on the model's grid in a format without a mask (OBJ) has the template's: its filled vertices known.
    if (!scene.fit.hasMask () && model && scene.fit.numVertices () == model->getFaceTemplate ().numVertices ())
      scene.fit.mask = model->getFaceTemplate ().mask ();
    const Mesh* reference = !files.ground_truth.empty () ? &ground_truth : (scene.hasScan () ? &scene.scan : nullptr);
    if (reference) {
      scene.fit_scalars = distancesToData (scene.fit.vertices, *reference, files.threads);
      // Filled vertices carry no data: grey, and out of every figure (as mlw_fit's scan_distance).
      if (scene.fit.hasMask ())
        for (Eigen::Index v = 0; v < scene.fit_scalars.size (); ++v)
          if (scene.fit.mask[static_cast<std::size_t> (v)])
            scene.fit_scalars[v] = std::numeric_limits<double>::quiet_NaN ();
      scene.scalar_name = !files.ground_truth.empty () ? "distance to the ground truth" : "distance to the scan";
      scene.histogram_vertices = measuredVertices (scene.fit);
      std::vector<int> detail;
      if (model && scene.fit.numVertices () == model->getFaceTemplate ().numVertices ())
        if (const GridRegion* region = model->getFaceTemplate ().findRegion (FaceTemplate::kCharacteristicDetailRegion))
          detail = region->vertices;
      scene.caption.push_back ("colour: " + scene.scalar_name + " (exact, to the surface" +
                               std::string (scene.fit.hasMask () ? "; filled vertices grey)" : ")"));
      for (const std::string& line : regionSummary (scene.fit_scalars, scene.histogram_vertices, detail, files.tau_mm))
        scene.caption.push_back (line);
    }
  }
  if (!scene.hasScan () && !files.ground_truth.empty ()) {
    scene.scan = std::move (ground_truth);
    scene.caption.insert (scene.caption.begin (), "ground truth: " + fileName (files.ground_truth));
  }

  if (!files.landmarks.empty ())
    scene.data_landmarks = loadLandmarks (files.landmarks);
  if (!files.fit_landmarks.empty ())
    scene.fit_landmarks = loadLandmarks (files.fit_landmarks);
  else if (model && scene.hasFit () && scene.fit.numVertices () == model->getFaceTemplate ().numVertices ())
    scene.fit_landmarks = model->getFaceTemplate ().landmarkPositions (scene.fit.vertices);
  if (!scene.data_landmarks.empty () && !scene.fit_landmarks.empty ()) {
    LandmarkMapping mapping;
    if (!files.landmark_map.empty ())
      mapping = loadLandmarkMapping (files.landmark_map);
    scene.landmark_pairs = landmarkPairs (scene.data_landmarks, scene.fit_landmarks,
                                          files.landmark_map.empty () ? nullptr : &mapping);
    scene.caption.push_back ("landmarks: " + std::to_string (scene.data_landmarks.size ()) + " data, " +
                             std::to_string (scene.fit_landmarks.size ()) + " fit, " +
                             std::to_string (scene.landmark_pairs.size ()) + " pairs");
  }
  return scene;
}

} // namespace view
} // namespace mlwave
} // namespace pcl
