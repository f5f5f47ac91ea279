#pragma once
// Hierarchies and smooth finest-level surfaces shared by the wavelet tests.

#include "hierarchy/opensubdiv_refinement.h"
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>

#include "subdivision_meshes.h"

#include <cmath>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {
namespace test {

struct WaveletCase
{
  std::string name;
  SubdivisionHierarchy::ConstPtr hierarchy;
  Eigen::MatrixXd base_positions;  // rows = base vertices
  Eigen::MatrixXd smooth;          // rows = finest vertices: a smooth surface over the hierarchy
};

/** A smooth height field over the default-style grid, x = col, y = row. */
inline Eigen::MatrixXd
gridSurface (const SubdivisionHierarchy& hierarchy)
{
  const GridLayout& grid = hierarchy.gridLayout ();
  Eigen::MatrixXd surface (hierarchy.numFinestVertices (), 3);
  const double rows = grid.finestRows () - 1, cols = grid.finestCols () - 1;
  for (int v = 0; v < hierarchy.numFinestVertices (); ++v) {
    const GridCell cell = grid.finestCell (v);
    const double u = cell.col / cols, w = cell.row / rows;
    surface.row (v) << 60.0 * u, 40.0 * w,
        8.0 * std::exp (-((u - 0.5) * (u - 0.5) + (w - 0.45) * (w - 0.45)) / 0.05) + 2.0 * std::sin (3.0 * u + 1.0) * std::cos (2.0 * w);
  }
  return surface;
}

inline WaveletCase
gridCase (int rows, int cols, int levels)
{
  WaveletCase result;
  result.name = "grid" + std::to_string (rows) + "x" + std::to_string (cols) + "_L" + std::to_string (levels);
  result.hierarchy = SubdivisionHierarchyFactory::regularGrid (rows, cols, levels);
  result.smooth = gridSurface (*result.hierarchy);
  result.base_positions = result.smooth.topRows (result.hierarchy->numVertices (0));
  return result;
}

/** The Catmull-Clark limit-like surface of a base mesh (OpenSubdiv's refinement of its positions)
  * plus a smooth bump, so the data is smooth but not exactly a refinement. */
inline WaveletCase
meshCase (const QuadMesh& mesh, int levels)
{
  WaveletCase result;
  result.name = mesh.name + "_L" + std::to_string (levels);
  result.hierarchy = SubdivisionHierarchyFactory::fromPolygons (mesh.quads, mesh.numVertices (), levels);
  result.base_positions = mesh.positions;
  result.smooth = refineWithOpenSubdiv (*result.hierarchy, mesh.positions, levels);
  for (Eigen::Index v = 0; v < result.smooth.rows (); ++v) {
    const double x = result.smooth (v, 0), y = result.smooth (v, 1);
    result.smooth (v, 2) += 0.1 * std::sin (1.3 * x + 0.4) * std::cos (0.9 * y);
  }
  return result;
}

/** Level 1 of the cube as a base mesh: closed, eight isolated valence-3 vertices. */
inline QuadMesh
refinedCube ()
{
  const QuadMesh coarse = cube ();
  const SubdivisionHierarchy::ConstPtr once = SubdivisionHierarchyFactory::fromPolygons (coarse.quads, 8, 1);
  QuadMesh mesh;
  mesh.name = "refined_cube";
  mesh.quads = once->finest ().faces ();
  mesh.positions = refineWithOpenSubdiv (*once, coarse.positions, 1);
  return mesh;
}

inline std::vector<WaveletCase>
allCases ()
{
  return {gridCase (5, 7, 5),           gridCase (3, 4, 3),          meshCase (irregularDisc (), 4),
          meshCase (openBox (), 4),     meshCase (cube (), 4),       meshCase (torus (), 3),
          meshCase (refinedCube (), 3)};
}

} // namespace test
} // namespace mlwave
} // namespace pcl
