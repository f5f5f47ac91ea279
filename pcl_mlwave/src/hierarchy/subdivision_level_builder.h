#pragma once
// Fills SubdivisionLevel's private arrays; only the factory uses it (internal).

#include <pcl/mlwave/hierarchy/subdivision_hierarchy.h>

#include <array>
#include <cstdint>
#include <vector>

namespace pcl {
namespace mlwave {
namespace detail {

struct SubdivisionLevelBuilder
{
  /** \brief Topology of one level; every vertex starts as VertexKind::Base. */
  static void
  setTopology (SubdivisionLevel& level, int index, PolygonList faces, PolygonList face_edges,
               std::vector<std::array<int, 2>> edge_vertices, PolygonList edge_faces,
               std::vector<std::uint8_t> edge_boundary, PolygonList vertex_edges, PolygonList neighbours,
               PolygonList vertex_faces, std::vector<std::uint8_t> vertex_boundary, std::vector<int> osd_index)
  {
    level.level_ = index;
    level.kinds_.assign (vertex_boundary.size (), VertexKind::Base);
    level.faces_ = std::move (faces);
    level.face_edges_ = std::move (face_edges);
    level.edge_vertices_ = std::move (edge_vertices);
    level.edge_faces_ = std::move (edge_faces);
    level.edge_boundary_ = std::move (edge_boundary);
    level.vertex_edges_ = std::move (vertex_edges);
    level.neighbours_ = std::move (neighbours);
    level.vertex_faces_ = std::move (vertex_faces);
    level.vertex_boundary_ = std::move (vertex_boundary);
    level.osd_index_ = std::move (osd_index);
  }

  /** \brief Child links of \a coarse and kinds/parents of \a fine, for the nested numbering
    * [vertex children, face children in face order, edge children in edge order]. */
  static void
  linkLevels (SubdivisionLevel& coarse, SubdivisionLevel& fine)
  {
    const int n = coarse.numVertices ();
    const int first_edge_child = n + coarse.numFaces ();
    coarse.face_child_.resize (static_cast<std::size_t> (coarse.numFaces ()));
    for (int f = 0; f < coarse.numFaces (); ++f)
      coarse.face_child_[static_cast<std::size_t> (f)] = n + f;
    coarse.edge_child_.resize (static_cast<std::size_t> (coarse.numEdges ()));
    for (int e = 0; e < coarse.numEdges (); ++e)
      coarse.edge_child_[static_cast<std::size_t> (e)] = first_edge_child + e;

    fine.num_even_ = n;
    fine.parent_component_.resize (static_cast<std::size_t> (fine.numVertices ()));
    fine.parent_vertices_.clear ();
    fine.parent_face_children_.clear ();
    std::vector<int> children;
    for (int v = 0; v < fine.numVertices (); ++v) {
      const auto vi = static_cast<std::size_t> (v);
      children.clear ();
      if (v < n) {
        fine.kinds_[vi] = VertexKind::VertexChild;
        fine.parent_component_[vi] = v;
        fine.parent_vertices_.add ({v});
      }
      else if (v < first_edge_child) {
        const int f = v - n;
        fine.kinds_[vi] = VertexKind::FaceChild;
        fine.parent_component_[vi] = f;
        const IndexSpan corners = coarse.faceVertices (f);
        fine.parent_vertices_.add (corners.begin (), corners.end ());
      }
      else {
        const int e = v - first_edge_child;
        fine.kinds_[vi] = VertexKind::EdgeChild;
        fine.parent_component_[vi] = e;
        const std::array<int, 2> ends = coarse.edgeVertices (e);
        fine.parent_vertices_.add (ends.begin (), ends.end ());
        for (int f : coarse.edgeFaces (e))
          children.push_back (coarse.faceChild (f));
      }
      fine.parent_face_children_.add (children.begin (), children.end ());
    }
  }
};

} // namespace detail
} // namespace mlwave
} // namespace pcl
