#pragma once
// The one place that turns our quads into an OpenSubdiv Far::TopologyRefiner (internal).

#include <pcl/mlwave/common/polygon_list.h>

#include <opensubdiv/far/topologyRefiner.h>

#include <memory>

namespace pcl {
namespace mlwave {
namespace detail {

/** \brief An unrefined Catmull-Clark refiner of \a quads (already validated) with boundary
  * interpolation VTX_BOUNDARY_EDGE_AND_CORNER; throws MlwException if OpenSubdiv refuses it. */
std::unique_ptr<OpenSubdiv::Far::TopologyRefiner>
createCatmullClarkRefiner (const PolygonList& quads, int num_vertices);

} // namespace detail
} // namespace mlwave
} // namespace pcl
