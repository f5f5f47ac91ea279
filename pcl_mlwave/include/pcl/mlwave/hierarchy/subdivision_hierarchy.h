#pragma once

#include <pcl/mlwave/hierarchy/grid_layout.h>
#include <pcl/mlwave/hierarchy/index_span.h>
#include <pcl/mlwave/common/polygon_list.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

class SubdivisionHierarchyFactory;
namespace detail {
struct SubdivisionLevelBuilder;
} // namespace detail

/** \brief How a vertex of a subdivision level came into being. */
enum class VertexKind : std::uint8_t
{
  Base,        ///< a vertex of the base mesh (level 0)
  VertexChild, ///< even: the child of a vertex of the previous level (same index)
  FaceChild,   ///< odd: inserted at the centre of a face of the previous level
  EdgeChild    ///< odd: inserted on an edge of the previous level
};

/** \brief "base", "vertex-child", "face-child" or "edge-child". */
std::string
toString (VertexKind kind);

/** \brief Where a wavelet coefficient lives: the level that introduced its vertex, and the
  * vertex's index at that level. */
struct CoefficientLocation
{
  int level = 0;
  int local = 0;

  bool operator== (const CoefficientLocation& other) const
  {
    return level == other.level && local == other.local;
  }
};

/** \brief The topology of one level of a Catmull-Clark subdivision hierarchy (read only).
  *
  * Numbering is nested: a vertex keeps its index at every finer level, so the first
  * numEvenVertices() vertices of level l are the vertices of level l-1 in the same order
  * (VertexKind::VertexChild, "even"), followed by one face child per face of level l-1 (in face
  * order) and one edge child per edge of level l-1 (in edge order), the "odd" vertices.
  * Faces and edges are numbered as OpenSubdiv numbers them. Rings are ordered around the vertex
  * as OpenSubdiv orders them (consistently with the face orientation; a boundary vertex starts
  * and ends with a boundary edge). Accessors do not check their index argument.
  */
class SubdivisionLevel
{
public:
  /** \brief 0 for the base mesh, up to SubdivisionHierarchy::finestLevel(). */
  int getLevel () const { return level_; }

  int numVertices () const { return static_cast<int> (kinds_.size ()); }
  int numFaces () const { return static_cast<int> (faces_.size ()); }
  int numEdges () const { return static_cast<int> (edge_vertices_.size ()); }
  /** \brief Vertices inherited from the previous level (indices [0, numEvenVertices())); 0 at level 0. */
  int numEvenVertices () const { return num_even_; }

  /** \brief The quads of this level, in level-local vertex indices. */
  const PolygonList& faces () const { return faces_; }
  IndexSpan faceVertices (int face) const { return span (faces_, face); }
  IndexSpan faceEdges (int face) const { return span (face_edges_, face); }

  std::array<int, 2> edgeVertices (int edge) const { return edge_vertices_[edge]; }
  /** \brief The one or two faces beside \a edge. */
  IndexSpan edgeFaces (int edge) const { return span (edge_faces_, edge); }
  /** \brief True for an edge with a single face. */
  bool isBoundaryEdge (int edge) const { return edge_boundary_[edge] != 0; }

  /** \brief Edges incident to \a vertex, ordered around it. */
  IndexSpan vertexEdges (int vertex) const { return span (vertex_edges_, vertex); }
  /** \brief The one-ring: the other end of each of vertexEdges(), in the same order. */
  IndexSpan neighbours (int vertex) const { return span (neighbours_, vertex); }
  /** \brief Faces incident to \a vertex, ordered around it. */
  IndexSpan vertexFaces (int vertex) const { return span (vertex_faces_, vertex); }
  /** \brief Number of incident edges. */
  int valence (int vertex) const { return static_cast<int> (vertexEdges (vertex).size ()); }
  /** \brief True for a vertex on a boundary edge. */
  bool isBoundaryVertex (int vertex) const { return vertex_boundary_[vertex] != 0; }
  /** \brief True for a boundary vertex with a single face (kept pinned by the boundary rule). */
  bool isCornerVertex (int vertex) const { return isBoundaryVertex (vertex) && vertexFaces (vertex).size () == 1; }

  VertexKind vertexKind (int vertex) const { return kinds_[vertex]; }
  /** \brief Base vertices and vertex children. */
  bool isEven (int vertex) const { return kinds_[vertex] == VertexKind::Base || kinds_[vertex] == VertexKind::VertexChild; }
  /** \brief Face children and edge children: the vertices that carry this level's details. */
  bool isOdd (int vertex) const { return !isEven (vertex); }

  /** \brief The vertex, face or edge of the previous level that \a vertex is the child of; -1 at level 0. */
  int parentComponent (int vertex) const { return parent_component_.empty () ? -1 : parent_component_[vertex]; }
  /** \brief Vertices of the previous level that define \a vertex: the parent itself (vertex
    * child), the parent face's corners (face child) or the parent edge's endpoints (edge child).
    * Empty at level 0. Thanks to nested numbering they are also indices of this level. */
  IndexSpan parentVertices (int vertex) const { return parent_vertices_.empty () ? IndexSpan () : span (parent_vertices_, vertex); }
  /** \brief For an edge child: the face children (indices of this level) of the one or two faces
    * beside its parent edge; empty for other vertices. */
  IndexSpan parentFaceChildren (int vertex) const { return parent_face_children_.empty () ? IndexSpan () : span (parent_face_children_, vertex); }

  /** \brief Index at the next level of the vertex inserted at \a face; -1 at the finest level. */
  int faceChild (int face) const { return face_child_.empty () ? -1 : face_child_[face]; }
  /** \brief Index at the next level of the vertex inserted on \a edge; -1 at the finest level. */
  int edgeChild (int edge) const { return edge_child_.empty () ? -1 : edge_child_[edge]; }
  /** \brief Index at the next level of the child of \a vertex: \a vertex itself (nested numbering). */
  int vertexChild (int vertex) const { return vertex; }

  /** \brief The vertex's index in OpenSubdiv's numbering of this level (for comparisons with
    * Far::PrimvarRefiner output). */
  int openSubdivIndex (int vertex) const { return osd_index_[vertex]; }

private:
  friend struct detail::SubdivisionLevelBuilder;

  static IndexSpan
  span (const PolygonList& lists, int i)
  {
    const PolygonView view = lists[static_cast<std::size_t> (i)];
    return {view.begin (), view.end ()};
  }

  int level_ = 0;
  int num_even_ = 0;
  PolygonList faces_;
  PolygonList face_edges_;
  std::vector<std::array<int, 2>> edge_vertices_;
  PolygonList edge_faces_;
  std::vector<std::uint8_t> edge_boundary_;
  PolygonList vertex_edges_;
  PolygonList neighbours_;
  PolygonList vertex_faces_;
  std::vector<std::uint8_t> vertex_boundary_;
  std::vector<VertexKind> kinds_;
  std::vector<int> parent_component_;
  PolygonList parent_vertices_;
  PolygonList parent_face_children_;
  std::vector<int> face_child_;
  std::vector<int> edge_child_;
  std::vector<int> osd_index_;
};

/** \brief A uniform Catmull-Clark subdivision hierarchy of a quad base mesh: topology only.
  *
  * Built once by SubdivisionHierarchyFactory (with OpenSubdiv Far, boundary rule
  * VTX_BOUNDARY_EDGE_AND_CORNER) and immutable afterwards; vertex data lives elsewhere (the
  * wavelet works on matrices whose rows are vertices). Levels run from 0 (the base mesh) to
  * finestLevel().
  *
  * Coefficient ordering: coefficient index = [level-0 vertices, level-1 odd vertices, ...,
  * finest-level odd vertices]; there are as many coefficients as finest vertices. Because the
  * numbering is nested, the coefficient index of a vertex equals its finest-level index, and the
  * coefficients of level l occupy [coefficientBegin(l), coefficientEnd(l)) =
  * [numVertices(l-1), numVertices(l)).
  */
class SubdivisionHierarchy
{
public:
  using Ptr = std::shared_ptr<SubdivisionHierarchy>;
  using ConstPtr = std::shared_ptr<const SubdivisionHierarchy>;

  /** \brief Number of levels, finestLevel() + 1. */
  int numLevels () const { return static_cast<int> (levels_.size ()); }
  /** \brief The number of refinements applied to the base mesh. */
  int finestLevel () const { return numLevels () - 1; }

  /** \brief Topology of level \a l; throws InvalidInputError when out of range. */
  const SubdivisionLevel& level (int l) const;
  const SubdivisionLevel& base () const { return levels_.front (); }
  const SubdivisionLevel& finest () const { return levels_.back (); }

  /** \brief Vertex count of level \a l (throws when out of range). */
  int numVertices (int l) const { return level (l).numVertices (); }
  int numFinestVertices () const { return finest ().numVertices (); }
  /** \brief Vertex counts of all levels, coarse to fine. */
  const std::vector<int>& vertexCounts () const { return vertex_counts_; }

  /** \brief Finest-level index of vertex \a local of level \a l (following vertex children
    * down): \a local itself, since numbering is nested. Throws when out of range. */
  int finestIndex (int l, int local) const;
  /** \brief Index at level \a l of finest vertex \a finest_vertex; throws if it does not exist
    * at that level yet (finest_vertex >= numVertices(l)). */
  int localIndex (int l, int finest_vertex) const;
  /** \brief The coarsest level at which finest vertex \a finest_vertex exists. */
  int introductionLevel (int finest_vertex) const { return coefficientLevel (finest_vertex); }

  int numCoefficients () const { return numFinestVertices (); }
  /** \brief The level whose details (or, for level 0, base positions) coefficient \a c holds. */
  int coefficientLevel (int c) const;
  /** \brief Level and level-local vertex index of coefficient \a c. */
  CoefficientLocation coefficientLocation (int c) const;
  /** \brief Inverse of coefficientLocation(): \a local must be new at \a l (any vertex at level 0,
    * an odd vertex above); throws InvalidInputError otherwise. */
  int coefficientIndex (int l, int local) const;
  int coefficientIndex (const CoefficientLocation& location) const { return coefficientIndex (location.level, location.local); }
  /** \brief First coefficient of level \a l. */
  int coefficientBegin (int l) const { return l == 0 ? 0 : numVertices (l - 1); }
  /** \brief One past the last coefficient of level \a l. */
  int coefficientEnd (int l) const { return numVertices (l); }
  /** \brief The finest vertex that coefficient \a c sits on (the same index). */
  int finestVertexOfCoefficient (int c) const;
  /** \brief The coefficient sitting on finest vertex \a v (the same index). */
  int coefficientOfFinestVertex (int v) const { return finestVertexOfCoefficient (v); }

  /** \brief True when the hierarchy was made from a regular grid by the factory. */
  bool hasGridLayout () const { return grid_ != nullptr; }
  /** \brief The (row, col) layout of a grid hierarchy; throws InvalidInputError for other meshes. */
  const GridLayout& gridLayout () const;

private:
  friend class SubdivisionHierarchyFactory;
  SubdivisionHierarchy () = default;

  std::vector<SubdivisionLevel> levels_;
  std::vector<int> vertex_counts_;
  std::shared_ptr<const GridLayout> grid_;
};

} // namespace mlwave
} // namespace pcl
