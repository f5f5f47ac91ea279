#pragma once

#include <pcl/mlwave/common/polygon_list.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The shape of the regular wavelet grid (a "geometry image"): rows x cols vertices, row-major.
  *
  * Vertex (row, col) has index row * cols + col. The default is the finest level of the reference
  * hierarchy: a 5 x 7 base grid refined 5 times, 129 x 193 = 24,897 vertices.
  */
struct GridSize
{
  int rows = 129;
  int cols = 193;

  /** \brief Level \a level of the 5 x 7 base hierarchy: (4 * 2^level + 1) x (6 * 2^level + 1). */
  static GridSize
  forLevel (int level);

  Eigen::Index numVertices () const { return static_cast<Eigen::Index> (rows) * cols; }
  Eigen::Index index (int row, int col) const { return static_cast<Eigen::Index> (row) * cols + col; }
  int rowOf (Eigen::Index g) const { return static_cast<int> (g / cols); }
  int colOf (Eigen::Index g) const { return static_cast<int> (g % cols); }
  bool contains (int row, int col) const { return row >= 0 && row < rows && col >= 0 && col < cols; }

  /** \brief Throws InvalidInputError unless both sides have at least 2 vertices and the total fits an int. */
  void validate () const;

  bool operator== (const GridSize& other) const { return rows == other.rows && cols == other.cols; }
  bool operator!= (const GridSize& other) const { return !(*this == other); }
};

/** \brief One grid vertex and its weight in a sparse combination. */
struct GridWeight
{
  int vertex = 0;
  double weight = 0.0;

  bool operator== (const GridWeight& other) const { return vertex == other.vertex && weight == other.weight; }
};

/** \brief Bilinear weights of the fractional grid position (\a row, \a col), clamped into the grid.
  *
  * Returns the up to 4 corners of the containing cell with nonzero weight (weights sum to 1), so that the
  * interpolated value is sum_i weight_i * value(vertex_i).
  */
std::vector<GridWeight>
bilinearStencil (const GridSize& grid, double row, double col);

/** \brief The grid's quads (r,c), (r+1,c), (r+1,c+1), (r,c+1), skipping those with a masked corner.
  *
  * \param[in] mask one flag per grid vertex, nonzero where the vertex has no data; empty keeps every quad.
  * The corner order is counter-clockwise when the grid is seen as an image (row down, col right) from the
  * front, so face normals point towards the viewer for a grid laid out that way.
  */
PolygonList
gridQuads (const GridSize& grid, const std::vector<std::uint8_t>& mask = {});

} // namespace mlwave
} // namespace pcl
