#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/face_openings.h>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <vector>

namespace pcl {
namespace mlwave {

namespace {

/** Components of the vertices where \a member is set, 4- or (\a diagonal) 8-connected: per vertex its component
  * (-1 elsewhere). */
std::vector<int>
components (const GridSize& grid, const std::vector<std::uint8_t>& member, bool diagonal, int& count)
{
  std::vector<int> label (member.size (), -1);
  std::vector<Eigen::Index> stack;
  count = 0;
  for (Eigen::Index seed = 0; seed < grid.numVertices (); ++seed) {
    if (!member[seed] || label[seed] >= 0)
      continue;
    label[seed] = count;
    stack.assign (1, seed);
    while (!stack.empty ()) {
      const Eigen::Index g = stack.back ();
      stack.pop_back ();
      const int r = grid.rowOf (g), c = grid.colOf (g);
      const std::array<std::array<int, 2>, 8> steps {{{-1, 0}, {1, 0}, {0, -1}, {0, 1}, {-1, -1}, {-1, 1}, {1, -1}, {1, 1}}};
      for (std::size_t s = 0; s < (diagonal ? 8u : 4u); ++s) {
        const int nr = r + steps[s][0], nc = c + steps[s][1];
        if (!grid.contains (nr, nc))
          continue;
        const Eigen::Index n = grid.index (nr, nc);
        if (member[n] && label[n] < 0) {
          label[n] = count;
          stack.push_back (n);
        }
      }
    }
    ++count;
  }
  return label;
}

/** (row, col) of a template landmark: its weights applied to the grid positions of its vertices. */
std::optional<Eigen::Vector2d>
landmarkGridPosition (const FaceTemplate& face_template, const std::string& name)
{
  const GridLandmark* landmark = face_template.findLandmark (name);
  if (!landmark)
    return std::nullopt;
  Eigen::Vector2d position = Eigen::Vector2d::Zero ();
  double total = 0.0;
  for (const GridWeight& w : landmark->weights) {
    position += w.weight * Eigen::Vector2d (face_template.grid ().rowOf (w.vertex), face_template.grid ().colOf (w.vertex));
    total += w.weight;
  }
  if (!(std::abs (total) > 1e-12))
    return std::nullopt;
  return position / total;
}

bool
excluded (const MaskRegions& regions, HoleMode mode, Eigen::Index g)
{
  return regions.outside[g] || (mode == HoleMode::Keep && regions.openings[g]);
}

} // namespace

HoleMode
parseHoleMode (const std::string& text)
{
  if (text == "keep")
    return HoleMode::Keep;
  if (text == "fill")
    return HoleMode::Fill;
  throw InvalidInputError ("hole mode '" + text + "': expected keep or fill");
}

const char*
toString (HoleMode mode)
{
  return mode == HoleMode::Keep ? "keep" : "fill";
}

MaskRegions
maskRegions (const FaceTemplate& face_template)
{
  const GridSize& grid = face_template.grid ();
  const std::vector<std::uint8_t>& mask = face_template.mask ();
  MaskRegions regions;
  regions.outside.assign (mask.size (), 0);
  regions.openings.assign (mask.size (), 0);
  // Beyond the outline: masked and 4-connected to the grid's border through masked vertices.
  int count = 0;
  const std::vector<int> border_label = components (grid, mask, false, count);
  std::vector<std::uint8_t> touches_border (static_cast<std::size_t> (count), 0);
  for (Eigen::Index g = 0; g < grid.numVertices (); ++g) {
    const int r = grid.rowOf (g), c = grid.colOf (g);
    if (border_label[g] >= 0 && (r == 0 || c == 0 || r + 1 == grid.rows || c + 1 == grid.cols))
      touches_border[border_label[g]] = 1;
  }
  std::vector<std::uint8_t> inside (mask.size (), 0);
  for (Eigen::Index g = 0; g < grid.numVertices (); ++g) {
    regions.outside[g] = border_label[g] >= 0 && touches_border[border_label[g]] ? 1 : 0;
    inside[g] = mask[g] && !regions.outside[g] ? 1 : 0;
  }
  // The masked pieces inside the outline, 8-connected so that a lip line of diagonal steps is one piece. None
  // 4-touches the outside (it would belong to it), so a filled vertex never 4-touches an excluded one.
  const std::vector<int> label = components (grid, inside, true, count);

  // An opening is found from the corners that bound it: the masked piece nearest the middle of the segment between
  // them, within a quarter of their distance (the middle itself may fall on a bridge, or beside a curved lip line).
  const std::array<std::array<const char*, 2>, 3> corner_pairs {{{"eye_left_inner_corner", "eye_left_outer_corner"},
                                                                 {"eye_right_inner_corner", "eye_right_outer_corner"},
                                                                 {"mouth_left_corner", "mouth_right_corner"}}};
  std::vector<int> taken;
  for (const auto& pair : corner_pairs) {
    const auto a = landmarkGridPosition (face_template, pair[0]);
    const auto b = landmarkGridPosition (face_template, pair[1]);
    if (!a || !b)
      continue;
    const Eigen::Vector2d middle = 0.5 * (*a + *b);
    const double radius = 0.25 * (*b - *a).norm ();
    int found = -1;
    double best = radius;
    for (int r = static_cast<int> (std::floor (middle.x () - radius)); r <= static_cast<int> (std::ceil (middle.x () + radius)); ++r)
      for (int c = static_cast<int> (std::floor (middle.y () - radius)); c <= static_cast<int> (std::ceil (middle.y () + radius)); ++c) {
        if (!grid.contains (r, c) || label[grid.index (r, c)] < 0)
          continue;
        const double distance = (Eigen::Vector2d (r, c) - middle).norm ();
        if (distance <= best) {
          best = distance;
          found = label[grid.index (r, c)];
        }
      }
    if (found < 0 || std::find (taken.begin (), taken.end (), found) != taken.end ())
      continue;
    taken.push_back (found);
    int size = 0;
    for (Eigen::Index g = 0; g < grid.numVertices (); ++g)
      if (label[g] == found) {
        regions.openings[g] = 1;
        ++size;
      }
    regions.opening_sizes.push_back (size);
  }
  for (Eigen::Index g = 0; g < grid.numVertices (); ++g)
    regions.interior_filled += mask[g] && !regions.outside[g] && !regions.openings[g] ? 1 : 0;
  return regions;
}

PolygonList
outputFaces (const FaceTemplate& face_template, const MaskRegions& regions, HoleMode mode)
{
  const GridSize& grid = face_template.grid ();
  PolygonList faces;
  for (int r = 0; r + 1 < grid.rows; ++r)
    for (int c = 0; c + 1 < grid.cols; ++c) {
      const std::array<int, 4> corners {static_cast<int> (grid.index (r, c)), static_cast<int> (grid.index (r + 1, c)),
                                        static_cast<int> (grid.index (r + 1, c + 1)), static_cast<int> (grid.index (r, c + 1))};
      int off = 0, off_at = -1;
      for (int k = 0; k < 4; ++k)
        if (excluded (regions, mode, corners[k])) {
          ++off;
          off_at = k;
        }
      if (off == 0)
        faces.add (corners.begin (), corners.end ());
      else if (off == 1)
        faces.add ({corners[(off_at + 1) % 4], corners[(off_at + 2) % 4], corners[(off_at + 3) % 4]});
    }
  return faces;
}

Eigen::Matrix3Xd
harmonicFill (const FaceTemplate& face_template, const MaskRegions& regions, HoleMode mode,
              const Eigen::Matrix3Xd& geometry)
{
  const GridSize& grid = face_template.grid ();
  if (geometry.cols () != grid.numVertices () || static_cast<Eigen::Index> (regions.outside.size ()) != grid.numVertices ())
    throw InvalidInputError ("harmonic fill: " + std::to_string (geometry.cols ()) + " vertices for a grid of " +
                             std::to_string (grid.numVertices ()));
  // Unknowns: the masked vertices the faces use. None is outside, so each has its 4 neighbours on the grid, and
  // none touches an excluded vertex (they would share a masked component): the neighbours are unknowns or data.
  std::vector<int> unknown (static_cast<std::size_t> (grid.numVertices ()), -1);
  std::vector<Eigen::Index> vertices;
  for (Eigen::Index g = 0; g < grid.numVertices (); ++g)
    if (face_template.isMasked (g) && !excluded (regions, mode, g)) {
      unknown[g] = static_cast<int> (vertices.size ());
      vertices.push_back (g);
    }
  Eigen::Matrix3Xd result = geometry;
  if (vertices.empty ())
    return result;
  const Eigen::Index n = static_cast<Eigen::Index> (vertices.size ());
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero (n, 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const int r = grid.rowOf (vertices[i]), c = grid.colOf (vertices[i]);
    const std::array<std::array<int, 2>, 4> steps {{{-1, 0}, {1, 0}, {0, -1}, {0, 1}}};
    double degree = 0.0;
    for (const auto& step : steps) {
      if (!grid.contains (r + step[0], c + step[1]))
        continue;
      const Eigen::Index m = grid.index (r + step[0], c + step[1]);
      degree += 1.0;
      if (unknown[m] >= 0)
        entries.emplace_back (i, unknown[m], -1.0);
      else
        rhs.row (i) += geometry.col (m).transpose ();
    }
    entries.emplace_back (i, i, degree);
  }
  Eigen::SparseMatrix<double> laplacian (n, n);
  laplacian.setFromTriplets (entries.begin (), entries.end ());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver (laplacian);
  if (solver.info () != Eigen::Success)
    throw InvalidInputError ("harmonic fill: a masked region without data around it");
  const Eigen::MatrixXd filled = solver.solve (rhs);
  for (Eigen::Index i = 0; i < n; ++i)
    result.col (vertices[i]) = filled.row (i).transpose ();
  return result;
}

Mesh
outputMesh (const FaceTemplate& face_template, const Eigen::Matrix3Xd& geometry, HoleMode mode)
{
  const MaskRegions regions = maskRegions (face_template);
  Mesh mesh;
  mesh.vertices = harmonicFill (face_template, regions, mode, geometry);
  mesh.faces = outputFaces (face_template, regions, mode);
  mesh.mask = face_template.mask ();
  mesh.unit = LengthUnit::Millimetre;
  return mesh;
}

} // namespace mlwave
} // namespace pcl
