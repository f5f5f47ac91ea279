#pragma once

#include <pcl/mlwave/template/grid_size.h>
#include <pcl/mlwave/common/mesh.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief How the projected face is laid on the grid. */
enum class GridOrientation
{
  /** Pick whichever of the two below gives the larger (isotropic) scale, i.e. the finest sampling. */
  Automatic,
  /** Image layout: row 0 at the top of the face, rows run downwards, cols from the viewer's left to right. */
  Landscape,
  /** The image turned by 90 degrees: col 0 at the top of the face, cols run downwards, row 0 on the viewer's right. */
  Portrait
};

/** \brief How well the grid represents one template vertex, from the worst to the best. */
enum class TemplateCoverage : std::uint8_t
{
  /** Behind a nearer sheet of the template at its own grid position (inside a nostril, inner lips). */
  Hidden,
  /** Visible, but a corner of its grid cell has no data (face outline, hole and cliff rims). */
  OffGrid,
  /** Its cell has data, but a grid vertex next to the cell has none. */
  NearMask,
  /** Its cell and the ring of cells around it have data. */
  Interior
};

/** \brief Options of the registration-preserving resampling; every default is documented. */
struct GridResamplerOptions
{
  /** From the face towards a frontal viewer (the face "looks" this way); normalised internally. */
  Eigen::Vector3d view_direction = Eigen::Vector3d::UnitZ ();
  /** Up in the face (chin to forehead); only its part orthogonal to view_direction is used. */
  Eigen::Vector3d up_direction = Eigen::Vector3d::UnitY ();
  GridOrientation orientation = GridOrientation::Automatic;
  /** Grid cells left empty on every side of the projected template's bounding box. */
  double margin_cells = 1.0;
  /** Centre of the stereographic projection; unset: the centre of a least-squares sphere fitted to the
    * template vertices (the pole of the projection is then the sphere's point opposite the viewer), or, for
    * a near-planar template or a fit in front of it, a point one bounding-box diagonal behind its centroid. */
  std::optional<Eigen::Vector3d> projection_centre;
  /** Depth cliffs, part 1 (two sheets): two neighbouring grid vertices whose samples are joined along the
    * template only by a path longer than cliff_ratio times their distance (plus the local edge length) see
    * different sheets (upper and lower lip); the one farther from the viewer is masked. 0 disables. */
  double cliff_ratio = 1.5;
  /** Depth cliffs, part 2 (walls seen edge-on): neighbouring samples farther apart than cliff_slope times the
    * lateral distance one grid step spans there (a surface steeper than atan(cliff_slope) to the viewing ray,
    * e.g. a nostril's wall); the one farther from the viewer is masked. 0 disables. */
  double cliff_slope = 2.5;
};

/** \brief Registration-preserving resampling of a registered template onto the regular wavelet grid.
  *
  * The template (any topology) is flattened by a stereographic projection seen from the viewer: every
  * vertex p goes to the direction q = (p - c) / |p - c| from the projection centre c, and q to the plane by
  * the stereographic map from the pole -view_direction, (q.right, q.up) / (1 + q.view). The flattened
  * template is scaled isotropically (the map stays conformal) and centred into the grid rectangle with
  * margin_cells empty cells on each side. Each grid vertex then lies in some flattened template triangle;
  * where several overlap (folds: nostrils, inner lips) the one nearest the viewer wins, as a depth-tested
  * rasteriser would. The grid vertex becomes that triangle's barycentric combination of 3 template vertices.
  *
  * Grid vertices outside the flattened template (outside the face, in the eye holes) are masked and filled
  * by the harmonic extension of the sampled ones (the discrete Laplace equation on the 4-neighbour grid graph
  * with the sampled vertices as Dirichlet data; the converged limit of repeated masked neighbour averaging),
  * prefactored once (sparse LDLT). Sampled vertices at a depth cliff (see cliff_ratio, cliff_slope: the slit
  * between closed lips, nostrils, the alar grooves) are masked too but keep their sample. Everything is
  * linear in the template vertices: grid = Fill (B * template), B sparse with 3 nonzeros per sampled row.
  *
  * Since the operator is fixed, every shape registered to the same template (same vertex count and order)
  * resamples consistently, which is what the per-coefficient models need. Nothing here is specific to one
  * data set; a template is only its vertices and polygons.
  */
class GridResampler
{
public:
  using Ptr = std::shared_ptr<GridResampler>;
  using ConstPtr = std::shared_ptr<const GridResampler>;
  using SparseRowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

  /** \brief Builds the operator for \a registered_template; throws InvalidInputError for a template without
    * faces, a grid that is too small, degenerate directions, or a template that covers no grid vertex. */
  GridResampler (const Mesh& registered_template, const GridSize& grid,
                 const GridResamplerOptions& options = GridResamplerOptions ());
  ~GridResampler ();
  GridResampler (GridResampler&&) noexcept;
  GridResampler& operator= (GridResampler&&) noexcept;

  const GridSize& grid () const;
  Eigen::Index numTemplateVertices () const;
  const GridResamplerOptions& options () const;
  /** \brief The orientation actually used (Automatic resolved). */
  GridOrientation orientation () const;
  /** \brief The projection centre used (given or fitted). */
  const Eigen::Vector3d& projectionCentre () const;
  /** \brief Grid cells per unit of the stereographic plane (the isotropic fit). */
  double scale () const;

  /** \brief One flag per grid vertex: nonzero where the grid has no data (not covered by the template, or
    * at a depth cliff); masked vertices get no data term and no output quads. */
  const std::vector<std::uint8_t>& mask () const;
  /** \brief How many grid vertices carry data (covered by the template and not masked at a depth cliff). */
  Eigen::Index numCovered () const;
  /** \brief How many covered grid vertices were masked at depth cliffs. */
  Eigen::Index numCliffMasked () const;

  /** \brief B: grid vertices x template vertices; row g holds the 3 barycentric weights of the template
    * triangle sampled at g, and is empty where no triangle covers g (those rows are filled). */
  const SparseRowMatrix& samplingOperator () const;

  /** \brief Resamples one shape (3 x template vertices) to the grid (3 x grid vertices), masked ones filled. */
  Eigen::Matrix3Xd
  resample (const Eigen::Matrix3Xd& template_vertices) const;

  /** \brief Resamples one registered shape given as a mesh (same vertex order as the template; its unit is
    * converted to the template's). */
  Eigen::Matrix3Xd
  resample (const Mesh& shape) const;

  /** \brief Resamples many shapes at once: \a shapes has one row per template vertex and 3 columns (x, y, z)
    * per shape; the result has one row per grid vertex in the same column layout. */
  Eigen::MatrixXd
  resampleBatch (const Eigen::MatrixXd& shapes) const;

  /** \brief resampleBatch into \a grid_values, reusing its memory when it has the right size already
    * (a fresh 100-shape result is 60 MB, whose first touch costs more than the arithmetic). */
  void
  resampleBatch (const Eigen::MatrixXd& shapes, Eigen::MatrixXd& grid_values) const;

  /** \brief Overwrites the rows of \a grid_values (grid vertices x any columns) that no template triangle
    * covers by the harmonic fill of the others. Linear; used by resample, public for data made on the grid. */
  void
  fill (Eigen::MatrixXd& grid_values) const;

  /** \brief Where the projection puts \a point: (row, col) in fractional grid coordinates. */
  Eigen::Vector2d
  gridPosition (const Eigen::Vector3d& point) const;

  /** \brief (row, col) of every template vertex (2 x template vertices), as placed by the projection. */
  const Eigen::Matrix2Xd& templateGridPositions () const;

  /** \brief One flag per template vertex: nonzero where the vertex is what the grid sees at its own position
    * (not hidden behind a nearer fold of the template). */
  const std::vector<std::uint8_t>& templateVisibility () const;

  /** \brief The inverse direction: template vertices x grid vertices, each row the bilinear weights of the
    * template vertex's grid position (4 nonzeros at most). Exact only for visible vertices. */
  const SparseRowMatrix& templateOperator () const;

  /** \brief How well the grid represents each template vertex (see TemplateCoverage). */
  std::vector<TemplateCoverage>
  templateCoverage () const;

  /** \brief Maps a grid shape (3 x grid vertices) back onto the template vertices (bilinear). */
  Eigen::Matrix3Xd
  mapToTemplate (const Eigen::Matrix3Xd& grid_vertices) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace mlwave
} // namespace pcl
