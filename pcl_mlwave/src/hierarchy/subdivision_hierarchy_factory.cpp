#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>

#include "hierarchy/opensubdiv_topology.h"
#include "hierarchy/subdivision_level_builder.h"

#include <opensubdiv/far/topologyLevel.h>
#include <opensubdiv/far/topologyRefiner.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

namespace {

using OpenSubdiv::Far::ConstIndexArray;
using OpenSubdiv::Far::TopologyLevel;
using OpenSubdiv::Far::TopologyRefiner;

void
checkLevels (int levels)
{
  if (levels < 0 || levels > SubdivisionHierarchyFactory::kMaxLevels)
    throw InvalidInputError ("subdivision hierarchy: " + std::to_string (levels) + " levels requested, expected 0 to " +
                             std::to_string (SubdivisionHierarchyFactory::kMaxLevels));
}

/** Everything OpenSubdiv would either reject with a console message or silently treat as
  * non-manifold, reported as InvalidInputError with the offending face or vertex. */
void
validateQuadMesh (const PolygonList& quads, int num_vertices)
{
  if (num_vertices <= 0 || quads.empty ())
    throw InvalidInputError ("subdivision hierarchy: the base mesh has no vertices or no faces");
  std::vector<std::uint8_t> used (static_cast<std::size_t> (num_vertices), 0);
  struct DirectedEdge
  {
    std::uint64_t key;
    bool forward;
    int face;
  };
  std::vector<DirectedEdge> edges;
  edges.reserve (quads.size () * 4);
  for (std::size_t f = 0; f < quads.size (); ++f) {
    const PolygonView face = quads[f];
    if (face.size () != 4)
      throw InvalidInputError ("subdivision hierarchy: face " + std::to_string (f) + " has " +
                               std::to_string (face.size ()) + " vertices; the base mesh must be all quads");
    for (std::size_t k = 0; k < 4; ++k) {
      const int v = face[k];
      if (v < 0 || v >= num_vertices)
        throw InvalidInputError ("subdivision hierarchy: face " + std::to_string (f) + " references vertex " +
                                 std::to_string (v) + " of " + std::to_string (num_vertices));
      for (std::size_t j = 0; j < k; ++j)
        if (face[j] == v)
          throw InvalidInputError ("subdivision hierarchy: face " + std::to_string (f) + " repeats vertex " +
                                   std::to_string (v));
      used[static_cast<std::size_t> (v)] = 1;
    }
    for (std::size_t k = 0; k < 4; ++k) {
      const int a = face[k];
      const int b = face[(k + 1) % 4];
      const auto lo = static_cast<std::uint64_t> (std::min (a, b));
      const auto hi = static_cast<std::uint64_t> (std::max (a, b));
      edges.push_back ({lo * static_cast<std::uint64_t> (num_vertices) + hi, a < b, static_cast<int> (f)});
    }
  }
  for (int v = 0; v < num_vertices; ++v)
    if (!used[static_cast<std::size_t> (v)])
      throw InvalidInputError ("subdivision hierarchy: vertex " + std::to_string (v) + " belongs to no face");
  std::sort (edges.begin (), edges.end (), [] (const DirectedEdge& x, const DirectedEdge& y) { return x.key < y.key; });
  for (std::size_t i = 0; i < edges.size ();) {
    std::size_t j = i;
    while (j < edges.size () && edges[j].key == edges[i].key)
      ++j;
    const auto n = static_cast<std::uint64_t> (num_vertices);
    const std::string name = std::to_string (edges[i].key / n) + "-" + std::to_string (edges[i].key % n);
    if (j - i > 2)
      throw InvalidInputError ("subdivision hierarchy: non-manifold edge " + name + " is shared by " +
                               std::to_string (j - i) + " faces");
    if (j - i == 2 && edges[i].forward == edges[i + 1].forward)
      throw InvalidInputError ("subdivision hierarchy: faces " + std::to_string (edges[i].face) + " and " +
                               std::to_string (edges[i + 1].face) + " traverse edge " + name +
                               " in the same direction (inconsistent orientation)");
    i = j;
  }
}

/** CSR lists filled from OpenSubdiv index arrays, optionally renumbered. */
template <typename Map> void
appendList (PolygonList& lists, const ConstIndexArray& items, const Map& map, std::vector<int>& scratch)
{
  scratch.resize (static_cast<std::size_t> (items.size ()));
  for (int k = 0; k < items.size (); ++k)
    scratch[static_cast<std::size_t> (k)] = map (items[k]);
  lists.add (scratch.begin (), scratch.end ());
}

/** Copies one OpenSubdiv level into our arrays. ours_to_osd renumbers vertices into the nested
  * order (faces and edges keep OpenSubdiv's numbering). */
SubdivisionLevel
extractLevel (const TopologyLevel& osd, int level, const std::vector<int>& ours_to_osd)
{
  const int n = osd.GetNumVertices ();
  std::vector<int> osd_to_ours (static_cast<std::size_t> (n), -1);
  for (int v = 0; v < n; ++v)
    osd_to_ours[static_cast<std::size_t> (ours_to_osd[static_cast<std::size_t> (v)])] = v;
  const auto toOurs = [&] (int osd_vertex) { return osd_to_ours[static_cast<std::size_t> (osd_vertex)]; };
  const auto same = [] (int index) { return index; };

  PolygonList faces, face_edges, edge_faces, vertex_edges, neighbours, vertex_faces;
  std::vector<int> scratch;
  const auto num_faces = static_cast<std::size_t> (osd.GetNumFaces ());
  const auto num_corners = static_cast<std::size_t> (osd.GetNumFaceVertices ());
  const auto num_edges = static_cast<std::size_t> (osd.GetNumEdges ());
  faces.reserve (num_faces, num_corners);
  face_edges.reserve (num_faces, num_corners);
  for (int f = 0; f < osd.GetNumFaces (); ++f) {
    appendList (faces, osd.GetFaceVertices (f), toOurs, scratch);
    appendList (face_edges, osd.GetFaceEdges (f), same, scratch);
  }
  std::vector<std::array<int, 2>> edge_vertices (num_edges);
  std::vector<std::uint8_t> edge_boundary (num_edges);
  edge_faces.reserve (num_edges, num_edges * 2);
  for (int e = 0; e < osd.GetNumEdges (); ++e) {
    const ConstIndexArray ends = osd.GetEdgeVertices (e);
    edge_vertices[static_cast<std::size_t> (e)] = {toOurs (ends[0]), toOurs (ends[1])};
    appendList (edge_faces, osd.GetEdgeFaces (e), same, scratch);
    edge_boundary[static_cast<std::size_t> (e)] = osd.GetEdgeFaces (e).size () == 1 ? 1 : 0;
  }
  std::vector<std::uint8_t> vertex_boundary (static_cast<std::size_t> (n));
  vertex_edges.reserve (static_cast<std::size_t> (n), num_edges * 2);
  neighbours.reserve (static_cast<std::size_t> (n), num_edges * 2);
  vertex_faces.reserve (static_cast<std::size_t> (n), num_corners);
  std::vector<int> ring;
  for (int v = 0; v < n; ++v) {
    const int o = ours_to_osd[static_cast<std::size_t> (v)];
    const ConstIndexArray incident = osd.GetVertexEdges (o);
    appendList (vertex_edges, incident, same, scratch);
    ring.clear ();
    bool boundary = false;
    for (int k = 0; k < incident.size (); ++k) {
      const std::array<int, 2>& ends = edge_vertices[static_cast<std::size_t> (incident[k])];
      ring.push_back (ends[0] == v ? ends[1] : ends[0]);
      boundary = boundary || edge_boundary[static_cast<std::size_t> (incident[k])] != 0;
    }
    neighbours.add (ring.begin (), ring.end ());
    appendList (vertex_faces, osd.GetVertexFaces (o), same, scratch);
    vertex_boundary[static_cast<std::size_t> (v)] = boundary ? 1 : 0;
  }
  SubdivisionLevel result;
  detail::SubdivisionLevelBuilder::setTopology (result, level, std::move (faces), std::move (face_edges),
                                                std::move (edge_vertices), std::move (edge_faces),
                                                std::move (edge_boundary), std::move (vertex_edges), std::move (neighbours),
                                                std::move (vertex_faces), std::move (vertex_boundary), ours_to_osd);
  return result;
}

} // namespace

std::shared_ptr<SubdivisionHierarchy>
SubdivisionHierarchyFactory::build (const PolygonList& quads, int num_vertices, int levels)
{
  checkLevels (levels);
  validateQuadMesh (quads, num_vertices);
  std::unique_ptr<TopologyRefiner> refiner = detail::createCatmullClarkRefiner (quads, num_vertices);
  {
    const TopologyLevel& base = refiner->GetLevel (0);
    for (int v = 0; v < base.GetNumVertices (); ++v)
      if (base.IsVertexNonManifold (v))
        throw InvalidInputError ("subdivision hierarchy: vertex " + std::to_string (v) +
                                 " is non-manifold (its faces do not form one fan)");
    for (int e = 0; e < base.GetNumEdges (); ++e)
      if (base.IsEdgeNonManifold (e))
        throw InvalidInputError ("subdivision hierarchy: edge " + std::to_string (e) + " is non-manifold");
  }
  TopologyRefiner::UniformOptions options (levels);
  options.fullTopologyInLastLevel = true;  // rings and edges are needed at the finest level too
  refiner->RefineUniform (options);

  std::shared_ptr<SubdivisionHierarchy> hierarchy (new SubdivisionHierarchy);
  hierarchy->levels_.reserve (static_cast<std::size_t> (levels + 1));
  std::vector<int> ours_to_osd (static_cast<std::size_t> (num_vertices));
  for (int v = 0; v < num_vertices; ++v)
    ours_to_osd[static_cast<std::size_t> (v)] = v;
  for (int l = 0; l <= levels; ++l) {
    const TopologyLevel& osd = refiner->GetLevel (l);
    hierarchy->levels_.push_back (extractLevel (osd, l, ours_to_osd));
    if (l > 0)
      detail::SubdivisionLevelBuilder::linkLevels (hierarchy->levels_[static_cast<std::size_t> (l - 1)],
                                                   hierarchy->levels_.back ());
    if (l == levels)
      break;
    // Nested numbering of the next level: vertex children, then face children, then edge children.
    std::vector<int> next;
    next.reserve (static_cast<std::size_t> (refiner->GetLevel (l + 1).GetNumVertices ()));
    for (int v = 0; v < osd.GetNumVertices (); ++v)
      next.push_back (osd.GetVertexChildVertex (ours_to_osd[static_cast<std::size_t> (v)]));
    for (int f = 0; f < osd.GetNumFaces (); ++f)
      next.push_back (osd.GetFaceChildVertex (f));
    for (int e = 0; e < osd.GetNumEdges (); ++e)
      next.push_back (osd.GetEdgeChildVertex (e));
    std::vector<std::uint8_t> seen (next.size (), 0);
    for (int child : next) {
      if (child < 0 || child >= static_cast<int> (next.size ()) || seen[static_cast<std::size_t> (child)])
        throw MlwException ("subdivision hierarchy: OpenSubdiv level " + std::to_string (l + 1) +
                            " does not consist of one child per vertex, face and edge");
      seen[static_cast<std::size_t> (child)] = 1;
    }
    ours_to_osd = std::move (next);
  }
  for (const SubdivisionLevel& level : hierarchy->levels_)
    hierarchy->vertex_counts_.push_back (level.numVertices ());
  return hierarchy;
}

SubdivisionHierarchy::ConstPtr
SubdivisionHierarchyFactory::fromPolygons (const PolygonList& quads, int num_vertices, int levels)
{
  return build (quads, num_vertices, levels);
}

SubdivisionHierarchy::ConstPtr
SubdivisionHierarchyFactory::fromMesh (const Mesh& mesh, int levels)
{
  return fromPolygons (mesh.faces, static_cast<int> (mesh.numVertices ()), levels);
}

PolygonList
SubdivisionHierarchyFactory::gridQuads (int rows, int cols)
{
  if (rows < 2 || cols < 2)
    throw InvalidInputError ("grid hierarchy: needs at least 2 x 2 vertices, got " + std::to_string (rows) + " x " +
                             std::to_string (cols));
  PolygonList quads;
  quads.reserve (static_cast<std::size_t> ((rows - 1) * (cols - 1)), static_cast<std::size_t> ((rows - 1) * (cols - 1) * 4));
  for (int r = 0; r + 1 < rows; ++r)
    for (int c = 0; c + 1 < cols; ++c)
      quads.add ({r * cols + c, r * cols + c + 1, (r + 1) * cols + c + 1, (r + 1) * cols + c});
  return quads;
}

SubdivisionHierarchy::ConstPtr
SubdivisionHierarchyFactory::regularGrid (int rows, int cols, int levels)
{
  checkLevels (levels);
  std::shared_ptr<SubdivisionHierarchy> hierarchy = build (gridQuads (rows, cols), rows * cols, levels);

  // Grid positions follow the parents: even children double, face and edge children sit at the
  // midpoint of their parents (on the doubled grid).
  std::vector<GridCell> cells (static_cast<std::size_t> (rows * cols));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      cells[static_cast<std::size_t> (r * cols + c)] = {r, c};
  for (int l = 1; l <= levels; ++l) {
    const SubdivisionLevel& level = hierarchy->level (l);
    std::vector<GridCell> next (static_cast<std::size_t> (level.numVertices ()));
    for (int v = 0; v < level.numVertices (); ++v) {
      GridCell sum;
      const IndexSpan parents = level.parentVertices (v);
      for (int p : parents) {
        sum.row += cells[static_cast<std::size_t> (p)].row;
        sum.col += cells[static_cast<std::size_t> (p)].col;
      }
      const int divisor = static_cast<int> (parents.size ()) / 2;  // 1 -> doubled, 2 -> sum, 4 -> sum / 2
      next[static_cast<std::size_t> (v)] = parents.size () == 1 ? GridCell {2 * sum.row, 2 * sum.col}
                                                                 : GridCell {sum.row / divisor, sum.col / divisor};
    }
    cells = std::move (next);
  }
  const int finest_rows = (rows - 1) * (1 << levels) + 1;
  const int finest_cols = (cols - 1) * (1 << levels) + 1;
  std::vector<int> vertex_at (static_cast<std::size_t> (finest_rows) * static_cast<std::size_t> (finest_cols), -1);
  for (std::size_t v = 0; v < cells.size (); ++v)
    vertex_at[static_cast<std::size_t> (cells[v].row) * static_cast<std::size_t> (finest_cols) +
              static_cast<std::size_t> (cells[v].col)] = static_cast<int> (v);
  hierarchy->grid_ = std::make_shared<const GridLayout> (rows, cols, levels, std::move (vertex_at));
  return hierarchy;
}

SubdivisionHierarchy::ConstPtr
SubdivisionHierarchyFactory::defaultGrid (int levels)
{
  return regularGrid (kDefaultGridRows, kDefaultGridCols, levels);
}

} // namespace mlwave
} // namespace pcl
