#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/face_template.h>

#include <algorithm>
#include <cmath>

namespace pcl {
namespace mlwave {

std::string
FaceTemplate::unoccludedRegionName (Occlusion occlusion)
{
  switch (occlusion) {
    case Occlusion::Eye: return "unoccluded_eye";
    case Occlusion::Glasses: return "unoccluded_glasses";
    case Occlusion::Mouth: return "unoccluded_mouth";
    case Occlusion::Hair: return "unoccluded_hair";
  }
  throw InvalidInputError ("unknown occlusion type");
}

FaceTemplate::FaceTemplate (const GridSize& grid, const Eigen::Matrix3Xd& neutral, const std::vector<std::uint8_t>& mask)
: grid_ (grid)
, neutral_ (neutral)
, mask_ (mask)
{
  grid.validate ();
  if (neutral.cols () != grid.numVertices ())
    throw InvalidInputError ("face template: " + std::to_string (neutral.cols ()) + " neutral vertices for a " +
                             std::to_string (grid.rows) + " x " + std::to_string (grid.cols) + " grid");
  if (static_cast<Eigen::Index> (mask.size ()) != grid.numVertices ())
    throw InvalidInputError ("face template: " + std::to_string (mask.size ()) + " mask entries for " +
                             std::to_string (grid.numVertices ()) + " grid vertices");
  if (!neutral.allFinite ())
    throw InvalidInputError ("face template: the neutral geometry contains NaN or Inf");
  for (std::uint8_t flag : mask)
    if (flag > 1)
      throw InvalidInputError ("face template: mask entries must be 0 or 1");
}

Eigen::Index
FaceTemplate::numUnmasked () const
{
  return static_cast<Eigen::Index> (std::count (mask_.begin (), mask_.end (), std::uint8_t (0)));
}

PolygonList
FaceTemplate::faces () const
{
  if (numVertices () == 0)
    return PolygonList ();
  return gridQuads (grid_, mask_);
}

Mesh
FaceTemplate::mesh (const Eigen::Matrix3Xd& geometry) const
{
  if (geometry.cols () != numVertices ())
    throw InvalidInputError ("face template mesh: " + std::to_string (geometry.cols ()) + " vertices for " +
                             std::to_string (numVertices ()) + " grid vertices");
  Mesh result;
  result.vertices = geometry;
  result.faces = faces ();
  result.mask = mask_;
  result.unit = LengthUnit::Millimetre;
  return result;
}

void
FaceTemplate::addLandmark (const std::string& name, const std::vector<GridWeight>& weights)
{
  if (name.empty ())
    throw InvalidInputError ("face template: landmark names must not be empty");
  if (findLandmark (name))
    throw InvalidInputError ("face template: duplicate landmark '" + name + "'");
  if (weights.empty ())
    throw InvalidInputError ("face template: landmark '" + name + "' has no weights");
  for (const GridWeight& w : weights) {
    if (w.vertex < 0 || w.vertex >= numVertices ())
      throw InvalidInputError ("face template: landmark '" + name + "' uses grid vertex " + std::to_string (w.vertex) +
                               " of " + std::to_string (numVertices ()));
    if (!std::isfinite (w.weight))
      throw InvalidInputError ("face template: landmark '" + name + "' has a NaN or Inf weight");
  }
  landmarks_.push_back ({name, weights});
}

const GridLandmark*
FaceTemplate::findLandmark (const std::string& name) const
{
  for (const GridLandmark& landmark : landmarks_)
    if (landmark.name == name)
      return &landmark;
  return nullptr;
}

std::vector<std::string>
FaceTemplate::landmarkNames () const
{
  std::vector<std::string> names;
  names.reserve (landmarks_.size ());
  for (const GridLandmark& landmark : landmarks_)
    names.push_back (landmark.name);
  return names;
}

Eigen::Vector3d
FaceTemplate::landmarkPosition (const GridLandmark& landmark, const Eigen::Matrix3Xd& geometry) const
{
  if (geometry.cols () != numVertices ())
    throw InvalidInputError ("landmark position: " + std::to_string (geometry.cols ()) + " vertices for " +
                             std::to_string (numVertices ()) + " grid vertices");
  Eigen::Vector3d position = Eigen::Vector3d::Zero ();
  for (const GridWeight& w : landmark.weights)
    position += w.weight * geometry.col (w.vertex);
  return position;
}

Eigen::Vector3d
FaceTemplate::landmarkPosition (const std::string& name, const Eigen::Matrix3Xd& geometry) const
{
  const GridLandmark* landmark = findLandmark (name);
  if (!landmark)
    throw InvalidInputError ("face template has no landmark '" + name + "'");
  return landmarkPosition (*landmark, geometry);
}

LandmarkSet
FaceTemplate::landmarkPositions (const Eigen::Matrix3Xd& geometry) const
{
  LandmarkSet result;
  result.setUnit (LengthUnit::Millimetre);
  for (const GridLandmark& landmark : landmarks_)
    result.add (landmark.name, landmarkPosition (landmark, geometry));
  return result;
}

FaceTemplate::SparseRowMatrix
FaceTemplate::landmarkOperator () const
{
  std::vector<Eigen::Triplet<double>> entries;
  for (std::size_t l = 0; l < landmarks_.size (); ++l)
    for (const GridWeight& w : landmarks_[l].weights)
      entries.emplace_back (static_cast<int> (l), w.vertex, w.weight);
  SparseRowMatrix result (static_cast<Eigen::Index> (landmarks_.size ()), numVertices ());
  result.setFromTriplets (entries.begin (), entries.end ());
  return result;
}

void
FaceTemplate::setRegion (const std::string& name, std::vector<int> vertices)
{
  if (name.empty ())
    throw InvalidInputError ("face template: region names must not be empty");
  std::sort (vertices.begin (), vertices.end ());
  vertices.erase (std::unique (vertices.begin (), vertices.end ()), vertices.end ());
  if (!vertices.empty () && (vertices.front () < 0 || vertices.back () >= numVertices ()))
    throw InvalidInputError ("face template: region '" + name + "' has a vertex outside [0, " +
                             std::to_string (numVertices ()) + ")");
  for (GridRegion& region : regions_)
    if (region.name == name) {
      region.vertices = std::move (vertices);
      return;
    }
  regions_.push_back ({name, std::move (vertices)});
}

const GridRegion*
FaceTemplate::findRegion (const std::string& name) const
{
  for (const GridRegion& region : regions_)
    if (region.name == name)
      return &region;
  return nullptr;
}

std::vector<std::uint8_t>
FaceTemplate::regionMask (const std::string& name) const
{
  const GridRegion* region = findRegion (name);
  if (!region)
    throw InvalidInputError ("face template has no region '" + name + "'");
  std::vector<std::uint8_t> flags (static_cast<std::size_t> (numVertices ()), 0);
  for (int g : region->vertices)
    flags[g] = 1;
  return flags;
}

bool
FaceTemplate::operator== (const FaceTemplate& other) const
{
  return grid_ == other.grid_ && neutral_.cols () == other.neutral_.cols () && neutral_ == other.neutral_ &&
         mask_ == other.mask_ && landmarks_ == other.landmarks_ && regions_ == other.regions_;
}

} // namespace mlwave
} // namespace pcl
