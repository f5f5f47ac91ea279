#pragma once
// Holes of a mesh on the template grid (test helper): the grid vertices no face uses, grouped into 8-connected
// pieces, those joined to the grid's border dropped (beyond the face outline); and the Euler characteristic
// V - E + F of the used part (1 for a disc, 1 - h for a disc with h holes).

#include <pcl/mlwave/template/grid_size.h>
#include <pcl/mlwave/common/mesh.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

namespace pcl {
namespace mlwave {
namespace test {

struct MeshHoles
{
  std::vector<std::vector<Eigen::Index>> holes;  ///< grid vertices of each hole
  long euler_characteristic = 0;
};

inline MeshHoles
meshHoles (const GridSize& grid, const Mesh& mesh)
{
  std::vector<std::uint8_t> used (static_cast<std::size_t> (grid.numVertices ()), 0);
  std::set<std::pair<int, int>> edges;
  for (std::size_t f = 0; f < mesh.faces.size (); ++f) {
    const auto polygon = mesh.faces[f];
    for (std::size_t k = 0; k < polygon.size (); ++k) {
      const int a = polygon[k], b = polygon[(k + 1) % polygon.size ()];
      used[static_cast<std::size_t> (a)] = 1;
      edges.insert ({std::min (a, b), std::max (a, b)});
    }
  }
  MeshHoles result;
  result.euler_characteristic = static_cast<long> (std::count (used.begin (), used.end (), 1)) -
                                static_cast<long> (edges.size ()) + static_cast<long> (mesh.faces.size ());
  std::vector<std::uint8_t> seen (used.size (), 0);
  for (Eigen::Index seed = 0; seed < grid.numVertices (); ++seed) {
    if (used[seed] || seen[seed])
      continue;
    std::vector<Eigen::Index> piece {seed}, stack {seed};
    seen[seed] = 1;
    bool border = false;
    while (!stack.empty ()) {
      const Eigen::Index g = stack.back ();
      stack.pop_back ();
      const int r = grid.rowOf (g), c = grid.colOf (g);
      border = border || r == 0 || c == 0 || r + 1 == grid.rows || c + 1 == grid.cols;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          if (!grid.contains (r + dr, c + dc))
            continue;
          const Eigen::Index n = grid.index (r + dr, c + dc);
          if (!used[n] && !seen[n]) {
            seen[n] = 1;
            piece.push_back (n);
            stack.push_back (n);
          }
        }
    }
    if (!border)
      result.holes.push_back (std::move (piece));
  }
  return result;
}

} // namespace test
} // namespace mlwave
} // namespace pcl
