#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>

#include "subdivision_meshes.h"
#include "test_support.h"

#include <algorithm>
#include <set>

using namespace pcl::mlwave;

namespace {

SubdivisionHierarchy::ConstPtr
hierarchyOf (const test::QuadMesh& mesh, int levels)
{
  return SubdivisionHierarchyFactory::fromPolygons (mesh.quads, mesh.numVertices (), levels);
}

int
eulerCharacteristic (const SubdivisionLevel& level)
{
  return level.numVertices () - level.numEdges () + level.numFaces ();
}

/** Checks everything that must hold for any hierarchy: kinds in nested order, parents,
  * rings symmetric and matching edges, boundary flags matching edge faces. */
void
expectConsistentHierarchy (const SubdivisionHierarchy& hierarchy)
{
  for (int l = 0; l <= hierarchy.finestLevel (); ++l) {
    const SubdivisionLevel& level = hierarchy.level (l);
    ASSERT_EQ (level.getLevel (), l);
    for (int v = 0; v < level.numVertices (); ++v) {
      const IndexSpan ring = level.neighbours (v);
      const IndexSpan edges = level.vertexEdges (v);
      ASSERT_EQ (ring.size (), edges.size ());
      bool boundary = false;
      for (std::size_t k = 0; k < ring.size (); ++k) {
        const std::array<int, 2> ends = level.edgeVertices (edges[k]);
        EXPECT_TRUE ((ends[0] == v && ends[1] == ring[k]) || (ends[1] == v && ends[0] == ring[k]));
        EXPECT_TRUE (level.neighbours (ring[k]).contains (v)) << "ring not symmetric at level " << l;
        boundary = boundary || level.isBoundaryEdge (edges[k]);
      }
      EXPECT_EQ (level.isBoundaryVertex (v), boundary);
      for (int f : level.vertexFaces (v))
        EXPECT_TRUE (level.faceVertices (f).contains (v));
    }
    for (int e = 0; e < level.numEdges (); ++e)
      EXPECT_EQ (level.isBoundaryEdge (e), level.edgeFaces (e).size () == 1);
    if (l == 0) {
      EXPECT_EQ (level.numEvenVertices (), 0);
      for (int v = 0; v < level.numVertices (); ++v)
        EXPECT_EQ (level.vertexKind (v), VertexKind::Base);
      continue;
    }
    const SubdivisionLevel& coarse = hierarchy.level (l - 1);
    ASSERT_EQ (level.numVertices (), coarse.numVertices () + coarse.numFaces () + coarse.numEdges ());
    ASSERT_EQ (level.numEvenVertices (), coarse.numVertices ());
    ASSERT_EQ (level.numFaces (), 4 * coarse.numFaces ());
    for (int v = 0; v < level.numVertices (); ++v) {
      const IndexSpan parents = level.parentVertices (v);
      if (v < coarse.numVertices ()) {
        EXPECT_EQ (level.vertexKind (v), VertexKind::VertexChild);
        EXPECT_TRUE (level.isEven (v));
        EXPECT_EQ (parents.size (), 1u);
        EXPECT_EQ (parents[0], v);
        // Valence and boundary status survive refinement.
        EXPECT_EQ (level.valence (v), coarse.valence (v));
        EXPECT_EQ (level.isBoundaryVertex (v), coarse.isBoundaryVertex (v));
      }
      else if (level.vertexKind (v) == VertexKind::FaceChild) {
        const int f = level.parentComponent (v);
        EXPECT_EQ (coarse.faceChild (f), v);
        EXPECT_TRUE (std::equal (parents.begin (), parents.end (), coarse.faceVertices (f).begin ()));
        EXPECT_EQ (level.valence (v), 4);
        EXPECT_FALSE (level.isBoundaryVertex (v));
        // The face child is connected to the children of the parent face's edges.
        for (int e : coarse.faceEdges (f))
          EXPECT_TRUE (level.neighbours (v).contains (coarse.edgeChild (e)));
      }
      else {
        ASSERT_EQ (level.vertexKind (v), VertexKind::EdgeChild);
        EXPECT_TRUE (level.isOdd (v));
        const int e = level.parentComponent (v);
        EXPECT_EQ (coarse.edgeChild (e), v);
        const std::array<int, 2> ends = coarse.edgeVertices (e);
        ASSERT_EQ (parents.size (), 2u);
        EXPECT_EQ (parents[0], ends[0]);
        EXPECT_EQ (parents[1], ends[1]);
        EXPECT_EQ (level.parentFaceChildren (v).size (), coarse.edgeFaces (e).size ());
        for (int child : level.parentFaceChildren (v))
          EXPECT_TRUE (level.neighbours (v).contains (child));
        EXPECT_TRUE (level.neighbours (v).contains (ends[0]));
        EXPECT_TRUE (level.neighbours (v).contains (ends[1]));
        EXPECT_EQ (level.isBoundaryVertex (v), coarse.isBoundaryEdge (e));
        EXPECT_EQ (level.valence (v), coarse.isBoundaryEdge (e) ? 3 : 4);
      }
    }
  }
}

} // namespace

TEST (SubdivisionHierarchy, DefaultGridHasTheReferenceVertexCountsPerLevel)
{
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid ();
  EXPECT_EQ (hierarchy->finestLevel (), 5);
  EXPECT_EQ (hierarchy->vertexCounts (), (std::vector<int> {35, 117, 425, 1617, 6305, 24897}));
  EXPECT_EQ (hierarchy->numCoefficients (), 24897);
  for (int l = 0; l <= 5; ++l) {
    EXPECT_EQ (hierarchy->numVertices (l), (4 * (1 << l) + 1) * (6 * (1 << l) + 1));
    EXPECT_EQ (hierarchy->level (l).numFaces (), 24 << (2 * l));
  }
  const GridLayout& grid = hierarchy->gridLayout ();
  EXPECT_EQ (grid.finestRows (), 129);
  EXPECT_EQ (grid.finestCols (), 193);
  EXPECT_EQ (grid.rows (2), 17);
  EXPECT_EQ (grid.cols (2), 25);
}

TEST (SubdivisionHierarchy, DefaultGridIsTopologicallyConsistentAtEveryLevel)
{
  expectConsistentHierarchy (*SubdivisionHierarchyFactory::defaultGrid (3));
}

TEST (SubdivisionHierarchy, GridLevelsSplitIntoEvenFaceAndEdgeChildren)
{
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid (2);
  const SubdivisionLevel& level1 = hierarchy->level (1);
  int even = 0, faces = 0, edges = 0;
  for (int v = 0; v < level1.numVertices (); ++v) {
    even += level1.vertexKind (v) == VertexKind::VertexChild;
    faces += level1.vertexKind (v) == VertexKind::FaceChild;
    edges += level1.vertexKind (v) == VertexKind::EdgeChild;
  }
  // 35 vertices, 24 quads, 4*7 + 5*6 = 58 edges of the 5 x 7 base.
  EXPECT_EQ (even, 35);
  EXPECT_EQ (faces, 24);
  EXPECT_EQ (edges, 58);
  EXPECT_EQ (toString (VertexKind::EdgeChild), "edge-child");
}

TEST (SubdivisionHierarchy, GridParentsSitAroundTheirChildren)
{
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid (3);
  const GridLayout& grid = hierarchy->gridLayout ();
  for (int l = 1; l <= 3; ++l) {
    const SubdivisionLevel& level = hierarchy->level (l);
    for (int v = 0; v < level.numVertices (); ++v) {
      const GridCell cell = grid.cell (l, v);
      std::set<std::pair<int, int>> expected;
      const int r0 = cell.row / 2, c0 = cell.col / 2;
      const bool odd_row = cell.row % 2 != 0, odd_col = cell.col % 2 != 0;
      for (int dr = 0; dr <= (odd_row ? 1 : 0); ++dr)
        for (int dc = 0; dc <= (odd_col ? 1 : 0); ++dc)
          expected.insert ({r0 + dr, c0 + dc});
      std::set<std::pair<int, int>> actual;
      for (int p : level.parentVertices (v)) {
        const GridCell parent = grid.cell (l - 1, p);
        actual.insert ({parent.row, parent.col});
      }
      ASSERT_EQ (actual, expected) << "level " << l << " vertex " << v;
      const VertexKind kind = level.vertexKind (v);
      EXPECT_EQ (kind, odd_row && odd_col ? VertexKind::FaceChild
                       : (odd_row || odd_col) ? VertexKind::EdgeChild : VertexKind::VertexChild);
    }
  }
}

TEST (SubdivisionHierarchy, GridRingsAreTheFourGridNeighbours)
{
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid (2);
  const GridLayout& grid = hierarchy->gridLayout ();
  const SubdivisionLevel& level = hierarchy->level (2);
  int corners = 0, boundary = 0;
  for (int v = 0; v < level.numVertices (); ++v) {
    const GridCell cell = grid.cell (2, v);
    int expected = 0;
    for (const std::pair<int, int>& d : std::vector<std::pair<int, int>> {{-1, 0}, {1, 0}, {0, -1}, {0, 1}}) {
      const int r = cell.row + d.first, c = cell.col + d.second;
      if (r < 0 || c < 0 || r >= grid.rows (2) || c >= grid.cols (2))
        continue;
      ++expected;
      EXPECT_TRUE (level.neighbours (v).contains (grid.vertex (2, r, c)));
    }
    EXPECT_EQ (level.valence (v), expected);
    const bool on_border = cell.row == 0 || cell.col == 0 || cell.row == grid.rows (2) - 1 || cell.col == grid.cols (2) - 1;
    EXPECT_EQ (level.isBoundaryVertex (v), on_border);
    corners += level.isCornerVertex (v);
    boundary += level.isBoundaryVertex (v);
  }
  EXPECT_EQ (corners, 4);
  EXPECT_EQ (boundary, 2 * (17 + 25) - 4);
}

TEST (SubdivisionHierarchy, GridLayoutIsNestedAndRoundTrips)
{
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid ();
  const GridLayout& grid = hierarchy->gridLayout ();
  // Base vertices are numbered row-major.
  EXPECT_EQ (grid.vertex (0, 3, 5), 3 * 7 + 5);
  EXPECT_EQ (grid.finestVertex (128, 192), grid.vertex (0, 4, 6));
  std::vector<char> seen (24897, 0);
  for (int r = 0; r < grid.finestRows (); ++r)
    for (int c = 0; c < grid.finestCols (); ++c) {
      const int v = grid.finestVertex (r, c);
      ASSERT_GE (v, 0);
      ASSERT_LT (v, 24897);
      EXPECT_FALSE (seen[static_cast<std::size_t> (v)]);
      seen[static_cast<std::size_t> (v)] = 1;
      EXPECT_EQ (grid.finestCell (v), (GridCell {r, c}));
      // Nested: a vertex existing at level l sits on the sub-grid of spacing 2^(5-l).
      const int level = hierarchy->introductionLevel (v);
      const int spacing = 1 << (5 - level);
      EXPECT_EQ (r % spacing, 0);
      EXPECT_EQ (c % spacing, 0);
      EXPECT_EQ (grid.vertex (level, r / spacing, c / spacing), v);
    }
  EXPECT_THROW (grid.cell (0, 40), InvalidInputError);  // a level-1 vertex has no level-0 cell
  EXPECT_THROW (grid.vertex (5, 129, 0), InvalidInputError);
}

TEST (SubdivisionHierarchy, CoefficientMapsAgreeWithLevelsAndFinestIndices)
{
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid ();
  const std::vector<int> begins {0, 35, 117, 425, 1617, 6305};
  for (int l = 0; l <= 5; ++l) {
    EXPECT_EQ (hierarchy->coefficientBegin (l), begins[static_cast<std::size_t> (l)]);
    EXPECT_EQ (hierarchy->coefficientEnd (l), hierarchy->numVertices (l));
  }
  for (int c = 0; c < hierarchy->numCoefficients (); c += 7) {
    const CoefficientLocation location = hierarchy->coefficientLocation (c);
    EXPECT_GE (c, begins[static_cast<std::size_t> (location.level)]);
    EXPECT_EQ (hierarchy->coefficientIndex (location), c);
    EXPECT_EQ (hierarchy->finestIndex (location.level, location.local), hierarchy->finestVertexOfCoefficient (c));
    EXPECT_EQ (hierarchy->coefficientOfFinestVertex (hierarchy->finestVertexOfCoefficient (c)), c);
    // A coefficient above level 0 sits on an odd vertex of its level, an even one above it.
    if (location.level > 0)
      EXPECT_TRUE (hierarchy->level (location.level).isOdd (location.local));
    for (int finer = location.level + 1; finer <= 5; ++finer)
      EXPECT_TRUE (hierarchy->level (finer).isEven (hierarchy->localIndex (finer, c)));
  }
  EXPECT_EQ (hierarchy->coefficientLevel (34), 0);
  EXPECT_EQ (hierarchy->coefficientLevel (35), 1);
  EXPECT_EQ (hierarchy->coefficientLevel (24896), 5);
  EXPECT_THROW (hierarchy->coefficientIndex (2, 50), InvalidInputError);  // even at level 2
  EXPECT_THROW (hierarchy->coefficientLevel (24897), InvalidInputError);
  EXPECT_THROW (hierarchy->localIndex (1, 200), InvalidInputError);
  EXPECT_THROW (hierarchy->level (6), InvalidInputError);
}

TEST (SubdivisionHierarchy, OpenSubdivNumberingIsAPermutationPerLevel)
{
  const SubdivisionHierarchy::ConstPtr hierarchy = hierarchyOf (test::irregularDisc (), 3);
  for (int l = 0; l <= 3; ++l) {
    const SubdivisionLevel& level = hierarchy->level (l);
    std::vector<int> indices;
    for (int v = 0; v < level.numVertices (); ++v)
      indices.push_back (level.openSubdivIndex (v));
    std::sort (indices.begin (), indices.end ());
    for (int v = 0; v < level.numVertices (); ++v)
      ASSERT_EQ (indices[static_cast<std::size_t> (v)], v);
  }
}

TEST (SubdivisionHierarchy, IrregularDiscKeepsItsExtraordinaryVertices)
{
  const test::QuadMesh disc = test::irregularDisc ();
  const SubdivisionHierarchy::ConstPtr hierarchy = hierarchyOf (disc, 3);
  expectConsistentHierarchy (*hierarchy);
  const SubdivisionLevel& base = hierarchy->base ();
  EXPECT_EQ (base.numVertices (), 23);
  EXPECT_EQ (base.numFaces (), 16);
  EXPECT_EQ (base.valence (0), 5);
  EXPECT_FALSE (base.isBoundaryVertex (0));
  int interior_valence3 = 0, corners = 0, boundary_three_faces = 0;
  for (int v = 0; v < base.numVertices (); ++v) {
    interior_valence3 += !base.isBoundaryVertex (v) && base.valence (v) == 3;
    corners += base.isCornerVertex (v);
    boundary_three_faces += base.isBoundaryVertex (v) && base.vertexFaces (v).size () == 3;
  }
  EXPECT_EQ (interior_valence3, 5);
  EXPECT_EQ (corners, 2);
  EXPECT_EQ (boundary_three_faces, 2);
  for (int l = 0; l <= 3; ++l)
    EXPECT_EQ (eulerCharacteristic (hierarchy->level (l)), 1) << "a disc at level " << l;
  EXPECT_EQ (hierarchy->finest ().valence (0), 5);
  EXPECT_FALSE (hierarchy->hasGridLayout ());
  EXPECT_THROW (hierarchy->gridLayout (), InvalidInputError);
}

TEST (SubdivisionHierarchy, ClosedCubeHasNoBoundaryAndStaysASphere)
{
  const SubdivisionHierarchy::ConstPtr hierarchy = hierarchyOf (test::cube (), 3);
  expectConsistentHierarchy (*hierarchy);
  EXPECT_EQ (hierarchy->vertexCounts (), (std::vector<int> {8, 26, 98, 386}));
  for (int l = 0; l <= 3; ++l) {
    const SubdivisionLevel& level = hierarchy->level (l);
    EXPECT_EQ (eulerCharacteristic (level), 2);
    for (int v = 0; v < level.numVertices (); ++v)
      EXPECT_FALSE (level.isBoundaryVertex (v));
  }
}

TEST (SubdivisionHierarchy, OpenBoxAndTorusAreConsistent)
{
  const SubdivisionHierarchy::ConstPtr box = hierarchyOf (test::openBox (), 2);
  expectConsistentHierarchy (*box);
  EXPECT_EQ (eulerCharacteristic (box->finest ()), 1);
  const SubdivisionHierarchy::ConstPtr torus = hierarchyOf (test::torus (), 2);
  expectConsistentHierarchy (*torus);
  EXPECT_EQ (eulerCharacteristic (torus->finest ()), 0);
}

TEST (SubdivisionHierarchy, FromMeshMatchesFromPolygons)
{
  const test::QuadMesh disc = test::irregularDisc ();
  Mesh mesh;
  mesh.vertices = disc.positions.transpose ();
  mesh.faces = disc.quads;
  const SubdivisionHierarchy::ConstPtr a = SubdivisionHierarchyFactory::fromMesh (mesh, 2);
  const SubdivisionHierarchy::ConstPtr b = hierarchyOf (disc, 2);
  EXPECT_EQ (a->vertexCounts (), b->vertexCounts ());
  EXPECT_EQ (a->finest ().faces (), b->finest ().faces ());
}

TEST (SubdivisionHierarchy, ZeroLevelsGiveTheBaseMeshOnly)
{
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::regularGrid (2, 3, 0);
  EXPECT_EQ (hierarchy->numLevels (), 1);
  EXPECT_EQ (hierarchy->numCoefficients (), 6);
  EXPECT_EQ (hierarchy->gridLayout ().finestVertex (1, 2), 5);
}

TEST (SubdivisionHierarchy, RejectsMeshesThatAreNotManifoldQuadMeshes)
{
  const auto rejects = [] (const PolygonList& quads, int vertices, const std::string& message) {
    try {
      SubdivisionHierarchyFactory::fromPolygons (quads, vertices, 1);
      ADD_FAILURE () << "accepted: " << message;
    }
    catch (const InvalidInputError& error) {
      EXPECT_NE (std::string (error.what ()).find (message), std::string::npos) << error.what ();
    }
  };
  PolygonList triangle;
  triangle.add ({0, 1, 2});
  rejects (triangle, 3, "face 0 has 3 vertices");

  PolygonList out_of_range;
  out_of_range.add ({0, 1, 2, 4});
  rejects (out_of_range, 4, "references vertex 4");

  PolygonList repeated;
  repeated.add ({0, 1, 1, 2});
  rejects (repeated, 3, "repeats vertex 1");

  PolygonList unused;
  unused.add ({0, 1, 2, 3});
  rejects (unused, 5, "vertex 4 belongs to no face");

  // Three quads around edge 0-1: a fin.
  PolygonList fin;
  fin.add ({0, 1, 2, 3});
  fin.add ({1, 0, 4, 5});
  fin.add ({1, 0, 6, 7});
  rejects (fin, 8, "non-manifold edge 0-1 is shared by 3 faces");

  // Two quads traversing edge 1-2 the same way.
  PolygonList flipped;
  flipped.add ({0, 1, 2, 3});
  flipped.add ({1, 2, 4, 5});
  rejects (flipped, 6, "inconsistent orientation");

  // Two quads touching at vertex 0 only: a bow tie.
  PolygonList bowtie;
  bowtie.add ({0, 1, 2, 3});
  bowtie.add ({0, 4, 5, 6});
  rejects (bowtie, 7, "vertex 0 is non-manifold");

  rejects (PolygonList (), 0, "no vertices or no faces");
  EXPECT_THROW (SubdivisionHierarchyFactory::regularGrid (5, 7, -1), InvalidInputError);
  EXPECT_THROW (SubdivisionHierarchyFactory::regularGrid (5, 7, 11), InvalidInputError);
  EXPECT_THROW (SubdivisionHierarchyFactory::regularGrid (1, 7, 2), InvalidInputError);
}
