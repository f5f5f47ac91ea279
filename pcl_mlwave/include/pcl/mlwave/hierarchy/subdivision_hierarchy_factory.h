#pragma once

#include <pcl/mlwave/common/mesh.h>
#include <pcl/mlwave/common/polygon_list.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy.h>

namespace pcl {
namespace mlwave {

/** \brief Builds SubdivisionHierarchy objects (OpenSubdiv Far style: the factory owns the
  * construction, the product is immutable topology).
  *
  * Refinement is OpenSubdiv's uniform Catmull-Clark refinement with boundary interpolation
  * VTX_BOUNDARY_EDGE_AND_CORNER (boundary edges are creases, boundary vertices with one face
  * stay pinned). Everything is copied into the hierarchy's own arrays; no OpenSubdiv type leaks.
  */
class SubdivisionHierarchyFactory
{
public:
  /** \brief Base grid of the reference implementation: 5 rows of 7 vertices (4 x 6 quads). */
  static constexpr int kDefaultGridRows = 5;
  static constexpr int kDefaultGridCols = 7;
  /** \brief Refinements of the reference implementation (finest 129 x 193 = 24,897 vertices). */
  static constexpr int kDefaultLevels = 5;
  /** \brief The deepest hierarchy the factory builds (memory grows 4x per level). */
  static constexpr int kMaxLevels = 10;

  /** \brief Hierarchy of a quad mesh given as polygons over \a num_vertices vertices.
    *
    * Throws InvalidInputError for a face that is not a quad, an index out of range, a vertex
    * repeated in a face or used by no face, an edge shared by more than two faces or by two
    * faces in the same direction (inconsistent orientation), a non-manifold vertex, or
    * \a levels outside [0, kMaxLevels].
    */
  static SubdivisionHierarchy::ConstPtr
  fromPolygons (const PolygonList& quads, int num_vertices, int levels);

  /** \brief Hierarchy of the faces of \a mesh (its positions are data and are not used). */
  static SubdivisionHierarchy::ConstPtr
  fromMesh (const Mesh& mesh, int levels);

  /** \brief Hierarchy of a regular grid of \a rows x \a cols vertices (row-major, vertex
    * (r, c) = r*cols + c), with a GridLayout. Needs rows, cols >= 2. */
  static SubdivisionHierarchy::ConstPtr
  regularGrid (int rows, int cols, int levels);

  /** \brief The reference domain: the 5 x 7 grid refined \a levels times (default 5). */
  static SubdivisionHierarchy::ConstPtr
  defaultGrid (int levels = kDefaultLevels);

  /** \brief The quads of a \a rows x \a cols vertex grid, quad (r, c) =
    * (r*C+c, r*C+c+1, (r+1)*C+c+1, (r+1)*C+c). */
  static PolygonList
  gridQuads (int rows, int cols);

private:
  static std::shared_ptr<SubdivisionHierarchy>
  build (const PolygonList& quads, int num_vertices, int levels);
};

} // namespace mlwave
} // namespace pcl
