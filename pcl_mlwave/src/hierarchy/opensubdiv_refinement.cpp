#include <pcl/mlwave/common/exceptions.h>
#include "opensubdiv_refinement.h"

#include "hierarchy/opensubdiv_topology.h"

#include <opensubdiv/far/primvarRefiner.h>

#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

namespace {

/** The vertex interface Far::PrimvarRefiner expects (Clear, AddWithWeight), over one row of a
  * row-major buffer. */
struct RowRef
{
  double* values;
  int columns;

  void
  Clear (void* = nullptr)
  {
    for (int c = 0; c < columns; ++c)
      values[c] = 0.0;
  }

  void
  AddWithWeight (const RowRef& source, double weight)
  {
    for (int c = 0; c < columns; ++c)
      values[c] += weight * source.values[c];
  }
};

struct RowBuffer
{
  std::vector<double> values;
  int columns;

  RowBuffer (int rows, int cols) : values (static_cast<std::size_t> (rows) * static_cast<std::size_t> (cols), 0.0), columns (cols) {}
  RowRef operator[] (int row) { return {values.data () + static_cast<std::size_t> (row) * static_cast<std::size_t> (columns), columns}; }
  RowRef operator[] (int row) const
  {
    return {const_cast<double*> (values.data ()) + static_cast<std::size_t> (row) * static_cast<std::size_t> (columns), columns};
  }
};

} // namespace

Eigen::MatrixXd
refineWithOpenSubdiv (const SubdivisionHierarchy& hierarchy, const Eigen::MatrixXd& base_rows, int level)
{
  using namespace OpenSubdiv;
  const SubdivisionLevel& base = hierarchy.base ();
  if (base_rows.rows () != base.numVertices ())
    throw InvalidInputError ("OpenSubdiv refinement: " + std::to_string (base_rows.rows ()) + " rows for " +
                             std::to_string (base.numVertices ()) + " base vertices");
  const SubdivisionLevel& target = hierarchy.level (level);  // throws when out of range
  std::unique_ptr<Far::TopologyRefiner> refiner = detail::createCatmullClarkRefiner (base.faces (), base.numVertices ());
  Far::TopologyRefiner::UniformOptions options (level);
  options.fullTopologyInLastLevel = true;  // as in the hierarchy, so the numbering agrees
  refiner->RefineUniform (options);

  const int columns = static_cast<int> (base_rows.cols ());
  RowBuffer current (base.numVertices (), columns);
  for (int v = 0; v < base.numVertices (); ++v)
    for (int c = 0; c < columns; ++c)
      current[base.openSubdivIndex (v)].values[c] = base_rows (v, c);
  Far::PrimvarRefinerReal<double> primvar (*refiner);
  for (int l = 1; l <= level; ++l) {
    RowBuffer next (refiner->GetLevel (l).GetNumVertices (), columns);
    primvar.Interpolate (l, current, next);
    current = std::move (next);
  }
  Eigen::MatrixXd result (target.numVertices (), columns);
  for (int v = 0; v < target.numVertices (); ++v)
    for (int c = 0; c < columns; ++c)
      result (v, c) = current[target.openSubdivIndex (v)].values[c];
  return result;
}

} // namespace mlwave
} // namespace pcl
