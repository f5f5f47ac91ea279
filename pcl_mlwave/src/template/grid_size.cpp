#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/grid_size.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace pcl {
namespace mlwave {

GridSize
GridSize::forLevel (int level)
{
  if (level < 0 || level > 12)
    throw InvalidInputError ("grid level " + std::to_string (level) + " outside [0, 12]");
  return {4 * (1 << level) + 1, 6 * (1 << level) + 1};
}

void
GridSize::validate () const
{
  if (rows < 2 || cols < 2)
    throw InvalidInputError ("grid of " + std::to_string (rows) + " x " + std::to_string (cols) +
                             " vertices: both sides need at least 2");
  if (static_cast<long long> (rows) * cols > std::numeric_limits<int>::max ())
    throw InvalidInputError ("grid of " + std::to_string (rows) + " x " + std::to_string (cols) +
                             " vertices is too large");
}

std::vector<GridWeight>
bilinearStencil (const GridSize& grid, double row, double col)
{
  if (!std::isfinite (row) || !std::isfinite (col))
    throw InvalidInputError ("bilinear stencil at a NaN or Inf grid position");
  row = std::clamp (row, 0.0, static_cast<double> (grid.rows - 1));
  col = std::clamp (col, 0.0, static_cast<double> (grid.cols - 1));
  // The cell's lower corner; positions on the last row/col use the cell before it.
  const int r0 = std::min (static_cast<int> (std::floor (row)), grid.rows - 2);
  const int c0 = std::min (static_cast<int> (std::floor (col)), grid.cols - 2);
  const double fr = row - r0, fc = col - c0;
  const double weights[4] = {(1 - fr) * (1 - fc), (1 - fr) * fc, fr * (1 - fc), fr * fc};
  const int vertices[4] = {static_cast<int> (grid.index (r0, c0)), static_cast<int> (grid.index (r0, c0 + 1)),
                           static_cast<int> (grid.index (r0 + 1, c0)), static_cast<int> (grid.index (r0 + 1, c0 + 1))};
  std::vector<GridWeight> stencil;
  for (int k = 0; k < 4; ++k)
    if (weights[k] != 0.0)
      stencil.push_back ({vertices[k], weights[k]});
  return stencil;
}

PolygonList
gridQuads (const GridSize& grid, const std::vector<std::uint8_t>& mask)
{
  grid.validate ();
  if (!mask.empty () && static_cast<Eigen::Index> (mask.size ()) != grid.numVertices ())
    throw InvalidInputError ("grid mask has " + std::to_string (mask.size ()) + " entries for " +
                             std::to_string (grid.numVertices ()) + " grid vertices");
  PolygonList quads;
  quads.reserve (static_cast<std::size_t> (grid.rows - 1) * (grid.cols - 1),
                 4 * static_cast<std::size_t> (grid.rows - 1) * (grid.cols - 1));
  auto masked = [&] (Eigen::Index g) { return !mask.empty () && mask[g] != 0; };
  for (int r = 0; r + 1 < grid.rows; ++r)
    for (int c = 0; c + 1 < grid.cols; ++c) {
      const int corners[4] = {static_cast<int> (grid.index (r, c)), static_cast<int> (grid.index (r + 1, c)),
                              static_cast<int> (grid.index (r + 1, c + 1)), static_cast<int> (grid.index (r, c + 1))};
      if (masked (corners[0]) || masked (corners[1]) || masked (corners[2]) || masked (corners[3]))
        continue;
      quads.add (corners, corners + 4);
    }
  return quads;
}

} // namespace mlwave
} // namespace pcl
