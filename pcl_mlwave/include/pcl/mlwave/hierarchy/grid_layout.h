#pragma once

#include <vector>

namespace pcl {
namespace mlwave {

/** \brief A grid position: row and column. */
struct GridCell
{
  int row = 0;
  int col = 0;

  bool operator== (const GridCell& other) const { return row == other.row && col == other.col; }
  bool operator!= (const GridCell& other) const { return !(*this == other); }
};

/** \brief The (row, col) layout of a subdivision hierarchy built from a regular grid of quads.
  *
  * A base grid of R x C vertices refined L times has, at level l, (R-1)*2^l+1 rows and
  * (C-1)*2^l+1 columns (the reference's 5 x 7 base: (4*2^l+1) x (6*2^l+1), finest 129 x 193).
  * Vertex (row, col) of level l is vertex (row*2^(L-l), col*2^(L-l)) of the finest level and,
  * by nested numbering, has the same index there. Base vertex (r, c) has index r*C + c.
  */
class GridLayout
{
public:
  /** \brief Builds the layout from the finest vertex index of every finest grid position
    * (row-major, finestRows() x finestCols()); used by SubdivisionHierarchyFactory. */
  GridLayout (int base_rows, int base_cols, int finest_level, std::vector<int> vertex_at_finest_cell);

  int baseRows () const { return base_rows_; }
  int baseCols () const { return base_cols_; }
  int finestLevel () const { return finest_level_; }

  /** \brief Rows of level \a level: (baseRows()-1) * 2^level + 1. */
  int rows (int level) const { return (base_rows_ - 1) * (1 << level) + 1; }
  /** \brief Columns of level \a level: (baseCols()-1) * 2^level + 1. */
  int cols (int level) const { return (base_cols_ - 1) * (1 << level) + 1; }
  int finestRows () const { return rows (finest_level_); }
  int finestCols () const { return cols (finest_level_); }

  /** \brief Index (level-local, equal to finest) of the vertex at (row, col) of \a level;
    * throws InvalidInputError when out of range. */
  int vertex (int level, int row, int col) const;
  /** \brief Finest-level vertex at (row, col). */
  int finestVertex (int row, int col) const { return vertex (finest_level_, row, col); }

  /** \brief Grid position at \a level of vertex \a vertex; throws InvalidInputError if the vertex
    * does not exist at that level. */
  GridCell cell (int level, int vertex) const;
  /** \brief Finest grid position of finest vertex \a vertex. */
  GridCell finestCell (int vertex) const { return cell (finest_level_, vertex); }

private:
  int base_rows_;
  int base_cols_;
  int finest_level_;
  std::vector<int> vertex_at_;  // finest row-major cell -> vertex
  std::vector<GridCell> cell_of_;  // finest vertex -> finest cell
};

} // namespace mlwave
} // namespace pcl
