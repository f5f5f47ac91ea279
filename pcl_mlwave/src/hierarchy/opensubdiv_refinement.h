#pragma once

#include <pcl/mlwave/hierarchy/subdivision_hierarchy.h>

#include <Eigen/Core>

namespace pcl {
namespace mlwave {

/** \brief Catmull-Clark refinement of per-vertex data computed by OpenSubdiv itself
  * (Far::PrimvarRefiner in double precision, the hierarchy's scheme and boundary rule).
  *
  * \a base_rows has one row per base vertex and any number of columns; the result has one row
  * per vertex of level \a level, in the hierarchy's (nested) numbering. It is the independent
  * reference that the Cubic wavelet's zero-detail synthesis is checked against.
  * Throws InvalidInputError for a wrong row count or a level out of range.
  */
Eigen::MatrixXd
refineWithOpenSubdiv (const SubdivisionHierarchy& hierarchy, const Eigen::MatrixXd& base_rows, int level);

} // namespace mlwave
} // namespace pcl
