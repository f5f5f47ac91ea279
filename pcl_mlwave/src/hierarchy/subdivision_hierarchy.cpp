#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy.h>

#include <algorithm>
#include <string>

namespace pcl {
namespace mlwave {

std::string
toString (VertexKind kind)
{
  switch (kind) {
    case VertexKind::Base:
      return "base";
    case VertexKind::VertexChild:
      return "vertex-child";
    case VertexKind::FaceChild:
      return "face-child";
    case VertexKind::EdgeChild:
      return "edge-child";
  }
  return "unknown";
}

const SubdivisionLevel&
SubdivisionHierarchy::level (int l) const
{
  if (l < 0 || l >= numLevels ())
    throw InvalidInputError ("subdivision hierarchy: level " + std::to_string (l) + " out of range [0, " +
                             std::to_string (finestLevel ()) + "]");
  return levels_[static_cast<std::size_t> (l)];
}

int
SubdivisionHierarchy::finestIndex (int l, int local) const
{
  if (local < 0 || local >= numVertices (l))
    throw InvalidInputError ("subdivision hierarchy: vertex " + std::to_string (local) + " out of range at level " +
                             std::to_string (l) + " (" + std::to_string (numVertices (l)) + " vertices)");
  return local;  // vertex children keep their parent's index
}

int
SubdivisionHierarchy::localIndex (int l, int finest_vertex) const
{
  if (finest_vertex < 0 || finest_vertex >= numVertices (l))
    throw InvalidInputError ("subdivision hierarchy: finest vertex " + std::to_string (finest_vertex) +
                             " does not exist at level " + std::to_string (l));
  return finest_vertex;
}

int
SubdivisionHierarchy::coefficientLevel (int c) const
{
  if (c < 0 || c >= numCoefficients ())
    throw InvalidInputError ("subdivision hierarchy: coefficient " + std::to_string (c) + " out of range [0, " +
                             std::to_string (numCoefficients ()) + ")");
  return static_cast<int> (std::upper_bound (vertex_counts_.begin (), vertex_counts_.end (), c) - vertex_counts_.begin ());
}

CoefficientLocation
SubdivisionHierarchy::coefficientLocation (int c) const
{
  return {coefficientLevel (c), c};
}

int
SubdivisionHierarchy::coefficientIndex (int l, int local) const
{
  if (local < coefficientBegin (l) || local >= coefficientEnd (l))
    throw InvalidInputError ("subdivision hierarchy: vertex " + std::to_string (local) + " of level " +
                             std::to_string (l) + " carries no coefficient of that level (new vertices are [" +
                             std::to_string (coefficientBegin (l)) + ", " + std::to_string (coefficientEnd (l)) + "))");
  return local;
}

int
SubdivisionHierarchy::finestVertexOfCoefficient (int c) const
{
  if (c < 0 || c >= numCoefficients ())
    throw InvalidInputError ("subdivision hierarchy: coefficient or vertex " + std::to_string (c) +
                             " out of range [0, " + std::to_string (numCoefficients ()) + ")");
  return c;
}

const GridLayout&
SubdivisionHierarchy::gridLayout () const
{
  if (!grid_)
    throw InvalidInputError ("subdivision hierarchy: not built from a regular grid, it has no grid layout");
  return *grid_;
}

GridLayout::GridLayout (int base_rows, int base_cols, int finest_level, std::vector<int> vertex_at_finest_cell)
: base_rows_ (base_rows)
, base_cols_ (base_cols)
, finest_level_ (finest_level)
, vertex_at_ (std::move (vertex_at_finest_cell))
{
  const std::size_t cells = static_cast<std::size_t> (finestRows ()) * static_cast<std::size_t> (finestCols ());
  if (base_rows < 2 || base_cols < 2 || finest_level < 0 || vertex_at_.size () != cells)
    throw InvalidInputError ("grid layout: " + std::to_string (vertex_at_.size ()) + " cells for a " +
                             std::to_string (base_rows) + " x " + std::to_string (base_cols) + " base refined " +
                             std::to_string (finest_level) + " times");
  cell_of_.assign (cells, GridCell {-1, -1});
  for (std::size_t i = 0; i < cells; ++i) {
    const int v = vertex_at_[i];
    if (v < 0 || static_cast<std::size_t> (v) >= cells || cell_of_[static_cast<std::size_t> (v)].row >= 0)
      throw InvalidInputError ("grid layout: cell " + std::to_string (i) + " holds invalid or repeated vertex " +
                               std::to_string (v));
    cell_of_[static_cast<std::size_t> (v)] = {static_cast<int> (i) / finestCols (), static_cast<int> (i) % finestCols ()};
  }
}

int
GridLayout::vertex (int level, int row, int col) const
{
  if (level < 0 || level > finest_level_ || row < 0 || row >= rows (level) || col < 0 || col >= cols (level))
    throw InvalidInputError ("grid layout: (" + std::to_string (row) + ", " + std::to_string (col) +
                             ") is not a grid position of level " + std::to_string (level));
  const int shift = finest_level_ - level;
  return vertex_at_[static_cast<std::size_t> (row << shift) * static_cast<std::size_t> (finestCols ()) +
                    static_cast<std::size_t> (col << shift)];
}

GridCell
GridLayout::cell (int level, int vertex) const
{
  if (level < 0 || level > finest_level_ || vertex < 0 || static_cast<std::size_t> (vertex) >= cell_of_.size ())
    throw InvalidInputError ("grid layout: vertex " + std::to_string (vertex) + " or level " + std::to_string (level) +
                             " out of range");
  const GridCell finest = cell_of_[static_cast<std::size_t> (vertex)];
  const int shift = finest_level_ - level;
  const int mask = (1 << shift) - 1;
  if ((finest.row & mask) != 0 || (finest.col & mask) != 0)
    throw InvalidInputError ("grid layout: vertex " + std::to_string (vertex) + " does not exist at level " +
                             std::to_string (level));
  return {finest.row >> shift, finest.col >> shift};
}

} // namespace mlwave
} // namespace pcl
