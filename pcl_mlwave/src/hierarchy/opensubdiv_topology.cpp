#include <pcl/mlwave/common/exceptions.h>

#include "hierarchy/opensubdiv_topology.h"

#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <vector>

namespace pcl {
namespace mlwave {
namespace detail {

std::unique_ptr<OpenSubdiv::Far::TopologyRefiner>
createCatmullClarkRefiner (const PolygonList& quads, int num_vertices)
{
  using namespace OpenSubdiv;
  std::vector<int> sizes (quads.size ());
  for (std::size_t f = 0; f < quads.size (); ++f)
    sizes[f] = static_cast<int> (quads[f].size ());
  Far::TopologyDescriptor descriptor;
  descriptor.numVertices = num_vertices;
  descriptor.numFaces = static_cast<int> (quads.size ());
  descriptor.numVertsPerFace = sizes.data ();
  descriptor.vertIndicesPerFace = quads.indices ().data ();

  Sdc::Options scheme_options;
  // The default (VTX_BOUNDARY_NONE) would turn every boundary face into a hole.
  scheme_options.SetVtxBoundaryInterpolation (Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
  using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
  std::unique_ptr<Far::TopologyRefiner> refiner (
      Factory::Create (descriptor, Factory::Options (Sdc::SCHEME_CATMARK, scheme_options)));
  if (!refiner)
    throw MlwException ("OpenSubdiv could not build a topology refiner for the base mesh");
  return refiner;
}

} // namespace detail
} // namespace mlwave
} // namespace pcl
