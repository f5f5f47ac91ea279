#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/grid_resampler.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <utility>

namespace pcl {
namespace mlwave {

namespace {
/** Centre of the least-squares sphere through \a points (|p - c|^2 = r^2, linear in c and r^2 - |c|^2);
  * nullopt when the points are (nearly) planar or collinear. */
std::optional<Eigen::Vector3d>
fitSphereCentre (const Eigen::Matrix3Xd& points, double extent)
{
  const Eigen::Vector3d mean = points.rowwise ().mean ();
  Eigen::MatrixXd design (points.cols (), 4);
  Eigen::VectorXd target (points.cols ());
  for (Eigen::Index i = 0; i < points.cols (); ++i) {
    const Eigen::Vector3d p = (points.col (i) - mean) / extent;  // centred and scaled for conditioning
    design.row (i) << 2 * p.x (), 2 * p.y (), 2 * p.z (), 1.0;
    target[i] = p.squaredNorm ();
  }
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr (design);
  qr.setThreshold (1e-9);
  if (qr.rank () < 4)
    return std::nullopt;
  const Eigen::Vector4d solution = qr.solve (target);
  const Eigen::Vector3d centre = solution.head<3> ();
  // A nearly flat template fits a huge sphere: its centre says nothing useful.
  if (!centre.allFinite () || centre.norm () > 100.0)
    return std::nullopt;
  return Eigen::Vector3d (mean + extent * centre);
}

/** Barycentric coordinates of \a p in the 2D triangle (a, b, c); nullopt for a degenerate triangle. */
std::optional<Eigen::Vector3d>
barycentric2d (const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c)
{
  const Eigen::Vector2d e0 = b - a, e1 = c - a, d = p - a;
  const double area = e0.x () * e1.y () - e0.y () * e1.x ();
  const double size = std::max (e0.squaredNorm (), e1.squaredNorm ());
  if (!(std::abs (area) > 1e-14 * size) || !(size > 0.0))
    return std::nullopt;
  const double v = (d.x () * e1.y () - d.y () * e1.x ()) / area;
  const double w = (e0.x () * d.y () - e0.y () * d.x ()) / area;
  return Eigen::Vector3d (1.0 - v - w, v, w);
}

constexpr double kInsideTolerance = 1e-9;
/** Columns (3 per shape) handled per pass in batch products and fills. */
constexpr Eigen::Index kColumnsPerPass = 24;

/** Bounded shortest paths along the edges of a polygon mesh, to tell one sheet of the surface from another. */
class EdgeGraph
{
public:
  explicit EdgeGraph (const Mesh& mesh) : vertices_ (mesh.vertices)
  {
    const Eigen::Index n = mesh.numVertices ();
    std::vector<std::pair<int, int>> edges;
    for (std::size_t f = 0; f < mesh.faces.size (); ++f) {
      const PolygonView polygon = mesh.faces[f];
      for (std::size_t k = 0; k < polygon.size (); ++k) {
        const int a = polygon[k], b = polygon[(k + 1) % polygon.size ()];
        edges.emplace_back (a, b);
        edges.emplace_back (b, a);
      }
    }
    std::sort (edges.begin (), edges.end ());
    edges.erase (std::unique (edges.begin (), edges.end ()), edges.end ());
    offsets_.assign (n + 1, 0);
    for (const auto& edge : edges)
      ++offsets_[edge.first + 1];
    for (Eigen::Index v = 0; v < n; ++v)
      offsets_[v + 1] += offsets_[v];
    targets_.resize (edges.size ());
    lengths_.resize (edges.size ());
    for (std::size_t e = 0; e < edges.size (); ++e) {
      targets_[e] = edges[e].second;
      lengths_[e] = (vertices_.col (edges[e].first) - vertices_.col (edges[e].second)).norm ();
    }
    distance_.assign (n, kUnreached);
  }

  /** Whether the surface points \a from (on triangle \a from_corners) and \a to are joined by a path along
    * the mesh no longer than \a bound: from the point to a corner, along edges, from a corner to the point. */
  bool
  connected (const Eigen::Vector3d& from, const Eigen::Vector3i& from_corners, const Eigen::Vector3d& to,
             const Eigen::Vector3i& to_corners, double bound)
  {
    using Entry = std::pair<double, int>;
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> queue;
    for (int k = 0; k < 3; ++k)
      relax (from_corners[k], (from - vertices_.col (from_corners[k])).norm (), queue);
    double best = kUnreached;
    while (!queue.empty ()) {
      const auto [distance, v] = queue.top ();
      queue.pop ();
      if (distance > distance_[v])
        continue;
      if (distance >= best || distance > bound)
        break;
      for (int k = 0; k < 3; ++k)
        if (to_corners[k] == v)
          best = std::min (best, distance + (to - vertices_.col (v)).norm ());
      for (std::size_t e = offsets_[v]; e < offsets_[v + 1]; ++e)
        relax (targets_[e], distance + lengths_[e], queue);
    }
    for (int v : touched_)
      distance_[v] = kUnreached;
    touched_.clear ();
    return best <= bound;
  }

private:
  static constexpr double kUnreached = std::numeric_limits<double>::infinity ();

  template <typename Queue> void
  relax (int v, double distance, Queue& queue)
  {
    if (distance < distance_[v]) {
      if (distance_[v] == kUnreached)
        touched_.push_back (v);
      distance_[v] = distance;
      queue.emplace (distance, v);
    }
  }

  const Eigen::Matrix3Xd& vertices_;
  std::vector<std::size_t> offsets_;
  std::vector<int> targets_;
  std::vector<double> lengths_;
  std::vector<double> distance_;
  std::vector<int> touched_;
};
} // namespace

struct GridResampler::Impl
{
  GridSize grid;
  GridResamplerOptions options;
  GridOrientation orientation = GridOrientation::Landscape;
  Eigen::Vector3d view, up, right, centre;
  Eigen::Vector2d plane_centre;  // bounding-box centre of the stereographic coordinates
  double scale = 1.0;
  Eigen::Index num_template = 0;
  LengthUnit unit = LengthUnit::Millimetre;  // the template's

  std::vector<std::uint8_t> mask;
  Eigen::Index num_covered = 0;
  Eigen::Index num_cliff = 0;
  SparseRowMatrix sampling;
  Eigen::Matrix2Xd template_positions;
  std::vector<std::uint8_t> visibility;
  SparseRowMatrix template_operator;

  std::vector<Eigen::Index> filled;  // grid indices of the vertices no triangle covers, in order
  SparseRowMatrix fill_coupling;     // filled x grid: +1 per sampled 4-neighbour
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> fill_solver;

  /** Stereographic coordinates (s along right, t along up) of the direction from the centre to \a p. */
  Eigen::Vector2d
  stereographic (const Eigen::Vector3d& p) const
  {
    const Eigen::Vector3d offset = p - centre;
    const double length = offset.norm ();
    if (!(length > 0.0))
      throw InvalidInputError ("a template vertex sits on the projection centre");
    const Eigen::Vector3d q = offset / length;
    const double denominator = 1.0 + q.dot (view);
    if (!(denominator > 1e-6))
      throw InvalidInputError ("the template wraps around to the pole of the stereographic projection "
                               "(straight behind its centre); give another view direction or centre");
    return Eigen::Vector2d (q.dot (right), q.dot (up)) / denominator;
  }

  /** (row, col) of stereographic coordinates under the fitted layout. */
  Eigen::Vector2d
  toGrid (const Eigen::Vector2d& st) const
  {
    const Eigen::Vector2d d = st - plane_centre;
    const double mid_row = 0.5 * (grid.rows - 1), mid_col = 0.5 * (grid.cols - 1);
    if (orientation == GridOrientation::Landscape)
      return {mid_row - scale * d.y (), mid_col + scale * d.x ()};
    return {mid_row - scale * d.x (), mid_col - scale * d.y ()};
  }
};

GridResampler::GridResampler (const Mesh& registered_template, const GridSize& grid,
                              const GridResamplerOptions& options)
: impl_ (std::make_unique<Impl> ())
{
  Impl& m = *impl_;
  registered_template.validate ("registered template");
  grid.validate ();
  if (registered_template.faces.empty ())
    throw InvalidInputError ("the registered template needs faces; got a point cloud");
  if (!(options.margin_cells >= 0.0) || !std::isfinite (options.margin_cells))
    throw InvalidInputError ("margin_cells must be finite and non-negative");
  if (!(options.cliff_ratio >= 0.0) || !std::isfinite (options.cliff_ratio) || !(options.cliff_slope >= 0.0) ||
      !std::isfinite (options.cliff_slope))
    throw InvalidInputError ("cliff_ratio and cliff_slope must be finite and non-negative");
  m.grid = grid;
  m.options = options;
  m.num_template = registered_template.numVertices ();
  m.unit = registered_template.unit;
  const Eigen::Matrix3Xd& vertices = registered_template.vertices;

  // An orthonormal frame: view towards the viewer, up in the image, right = up x view (viewer's right).
  if (!(options.view_direction.norm () > 0.0) || !options.view_direction.allFinite ())
    throw InvalidInputError ("view_direction must be a finite non-zero vector");
  m.view = options.view_direction.normalized ();
  m.up = options.up_direction - options.up_direction.dot (m.view) * m.view;
  if (!(m.up.norm () > 1e-6 * options.up_direction.norm ()) || !m.up.allFinite ())
    throw InvalidInputError ("up_direction must not be parallel to view_direction");
  m.up.normalize ();
  m.right = m.up.cross (m.view);

  // Projection centre: the fitted sphere's centre; near-flat templates (or a fit in front of the surface)
  // fall back to a point one bounding-box diagonal behind the centroid.
  const Eigen::Vector3d low = vertices.rowwise ().minCoeff (), high = vertices.rowwise ().maxCoeff ();
  const double extent = std::max ((high - low).norm (), 1e-300);
  const Eigen::Vector3d centroid = vertices.rowwise ().mean ();
  if (options.projection_centre) {
    if (!options.projection_centre->allFinite ())
      throw InvalidInputError ("projection_centre must be finite");
    m.centre = *options.projection_centre;
  }
  else {
    const std::optional<Eigen::Vector3d> fitted = fitSphereCentre (vertices, extent);
    if (fitted && (centroid - *fitted).dot (m.view) > 0.0)
      m.centre = *fitted;
    else
      m.centre = centroid - extent * m.view;
  }

  // Flatten and fit isotropically into the grid rectangle, choosing the layout with the finer sampling.
  Eigen::Matrix2Xd st (2, m.num_template);
  for (Eigen::Index v = 0; v < m.num_template; ++v)
    st.col (v) = m.stereographic (vertices.col (v));
  const Eigen::Vector2d st_low = st.rowwise ().minCoeff (), st_high = st.rowwise ().maxCoeff ();
  const Eigen::Vector2d span = (st_high - st_low).cwiseMax (1e-300);
  m.plane_centre = 0.5 * (st_low + st_high);
  const double usable_rows = grid.rows - 1 - 2 * options.margin_cells;
  const double usable_cols = grid.cols - 1 - 2 * options.margin_cells;
  if (!(usable_rows > 0.0) || !(usable_cols > 0.0))
    throw InvalidInputError ("margin_cells leaves no room on a " + std::to_string (grid.rows) + " x " +
                             std::to_string (grid.cols) + " grid");
  const double landscape = std::min (usable_cols / span.x (), usable_rows / span.y ());
  const double portrait = std::min (usable_cols / span.y (), usable_rows / span.x ());
  m.orientation = options.orientation;
  if (m.orientation == GridOrientation::Automatic)
    m.orientation = landscape >= portrait ? GridOrientation::Landscape : GridOrientation::Portrait;
  m.scale = m.orientation == GridOrientation::Landscape ? landscape : portrait;

  // The flattened template: (col, row) in the plane, the distance from the centre as height, so that a ray
  // from above finds the sheet nearest the viewer first.
  Mesh flat;
  flat.faces = registered_template.faces;
  flat.vertices.resize (3, m.num_template);
  m.template_positions.resize (2, m.num_template);
  for (Eigen::Index v = 0; v < m.num_template; ++v) {
    const Eigen::Vector2d rc = m.toGrid (st.col (v));
    m.template_positions.col (v) = rc;
    flat.vertices.col (v) << rc.y (), rc.x (), (vertices.col (v) - m.centre).norm ();
  }
  const double top = flat.vertices.row (2).maxCoeff () + 1.0;
  const TriangleMeshSearch search (flat);

  // The front-most triangle under (row, col) with its 2D barycentric coordinates.
  struct Sample
  {
    Eigen::Vector3i corners;
    Eigen::Vector3d weights;
    double height;
  };
  auto sampleAt = [&] (const Eigen::Vector2d& rc) -> std::optional<Sample> {
    const std::optional<SurfacePoint> hit = search.firstHit ({rc.y (), rc.x (), top}, {0.0, 0.0, -1.0});
    if (!hit)
      return std::nullopt;
    auto planar = [&] (int k) { return Eigen::Vector2d (flat.vertices (1, hit->corners[k]), flat.vertices (0, hit->corners[k])); };
    const std::optional<Eigen::Vector3d> weights = barycentric2d (rc, planar (0), planar (1), planar (2));
    if (!weights || weights->minCoeff () < -kInsideTolerance)
      return std::nullopt;  // a sheet seen edge-on: nothing to interpolate from
    double height = 0.0;
    for (int k = 0; k < 3; ++k)
      height += (*weights)[k] * flat.vertices (2, hit->corners[k]);
    return Sample {hit->corners, *weights, height};
  };

  const Eigen::Index n = grid.numVertices ();
  std::vector<std::optional<Sample>> samples (n);
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c)
      samples[grid.index (r, c)] = sampleAt (Eigen::Vector2d (r, c));

  // Depth cliffs: grid neighbours that see two different sheets of the template (the upper and the lower
  // lip, a nostril's rim and its far wall). Their samples are close in space but far apart along the
  // surface; the one farther from the viewer is masked, so no grid quad bridges the two sheets.
  std::vector<std::uint8_t> cliff (n, 0);
  if (options.cliff_ratio > 0.0 || options.cliff_slope > 0.0) {
    EdgeGraph graph (registered_template);
    auto point = [&] (const Sample& s) {
      return Eigen::Vector3d (s.weights[0] * vertices.col (s.corners[0]) + s.weights[1] * vertices.col (s.corners[1]) +
                              s.weights[2] * vertices.col (s.corners[2]));
    };
    auto longestSide = [&] (const Eigen::Vector3i& t) {
      return std::max ({(vertices.col (t[0]) - vertices.col (t[1])).norm (), (vertices.col (t[1]) - vertices.col (t[2])).norm (),
                        (vertices.col (t[2]) - vertices.col (t[0])).norm ()});
    };
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c) {
        const Eigen::Index g = grid.index (r, c);
        if (!samples[g])
          continue;
        const int next[2][2] = {{r + 1, c}, {r, c + 1}};
        for (const auto& rc : next) {
          if (!grid.contains (rc[0], rc[1]))
            continue;
          const Eigen::Index h = grid.index (rc[0], rc[1]);
          if (!samples[h])
            continue;
          const Sample& a = *samples[g];
          const Sample& b = *samples[h];
          bool shared = false;
          for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
              shared = shared || a.corners[i] == b.corners[j];
          const Eigen::Vector3d pa = point (a), pb = point (b);
          const double gap = (pa - pb).norm ();
          // The lateral distance one grid step spans at this place: stereographic s = tan(theta/2) gives
          // d theta = (1 + cos theta) ds, and one cell is 1 / scale in s.
          const Eigen::Vector3d ray = 0.5 * (pa + pb) - m.centre;
          const double lateral = ray.norm () * (1.0 + ray.normalized ().dot (m.view)) / m.scale;
          bool split = options.cliff_slope > 0.0 && gap > options.cliff_slope * lateral;
          if (!split && options.cliff_ratio > 0.0 && !shared) {
            const double bound = options.cliff_ratio * gap + std::max (longestSide (a.corners), longestSide (b.corners));
            split = !graph.connected (pa, a.corners, pb, b.corners, bound);
          }
          if (split)
            cliff[a.height < b.height ? g : h] = 1;
        }
      }
  }

  // Every sampled vertex keeps its sample (cliff vertices too: they lie on the template, on a farther
  // sheet); the mask says where the grid has no data term and no output quads.
  m.mask.assign (n, 1);
  std::vector<std::uint8_t> sampled (n, 0);
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve (3 * n);
  for (Eigen::Index g = 0; g < n; ++g) {
    if (!samples[g])
      continue;
    sampled[g] = 1;
    for (int k = 0; k < 3; ++k)
      entries.emplace_back (static_cast<int> (g), samples[g]->corners[k], samples[g]->weights[k]);
    if (cliff[g]) {
      ++m.num_cliff;
      continue;
    }
    m.mask[g] = 0;
    ++m.num_covered;
  }
  if (m.num_covered == 0)
    throw InvalidInputError ("the registered template leaves no grid vertex with data");
  m.sampling.resize (n, m.num_template);
  m.sampling.setFromTriplets (entries.begin (), entries.end ());

  // Visibility and the bilinear inverse.
  m.visibility.assign (m.num_template, 0);
  const double tolerance = 1e-6 * extent;
  std::vector<Eigen::Triplet<double>> inverse;
  inverse.reserve (4 * m.num_template);
  for (Eigen::Index v = 0; v < m.num_template; ++v) {
    const Eigen::Vector2d rc = m.template_positions.col (v);
    const std::optional<Sample> sample = sampleAt (rc);
    m.visibility[v] = sample && sample->height <= flat.vertices (2, v) + tolerance;
    for (const GridWeight& w : bilinearStencil (grid, rc.x (), rc.y ()))
      inverse.emplace_back (static_cast<int> (v), w.vertex, w.weight);
  }
  m.template_operator.resize (m.num_template, n);
  m.template_operator.setFromTriplets (inverse.begin (), inverse.end ());

  // Harmonic fill of the vertices no template triangle covers: for such g,
  // deg(g) x_g - sum_{unsampled nbr} x_h = sum_{sampled nbr} x_h.
  std::vector<Eigen::Index> filled_slot (n, -1);
  for (Eigen::Index g = 0; g < n; ++g)
    if (!sampled[g]) {
      filled_slot[g] = static_cast<Eigen::Index> (m.filled.size ());
      m.filled.push_back (g);
    }
  std::vector<Eigen::Triplet<double>> laplace, coupling;
  for (std::size_t i = 0; i < m.filled.size (); ++i) {
    const Eigen::Index g = m.filled[i];
    const int r = grid.rowOf (g), c = grid.colOf (g);
    const int neighbours[4][2] = {{r - 1, c}, {r + 1, c}, {r, c - 1}, {r, c + 1}};
    int degree = 0;
    for (const auto& rc : neighbours) {
      if (!grid.contains (rc[0], rc[1]))
        continue;
      ++degree;
      const Eigen::Index h = grid.index (rc[0], rc[1]);
      if (!sampled[h])
        laplace.emplace_back (static_cast<int> (i), static_cast<int> (filled_slot[h]), -1.0);
      else
        coupling.emplace_back (static_cast<int> (i), static_cast<int> (h), 1.0);
    }
    laplace.emplace_back (static_cast<int> (i), static_cast<int> (i), static_cast<double> (degree));
  }
  const Eigen::Index num_filled = static_cast<Eigen::Index> (m.filled.size ());
  m.fill_coupling.resize (num_filled, n);
  m.fill_coupling.setFromTriplets (coupling.begin (), coupling.end ());
  if (num_filled > 0) {
    Eigen::SparseMatrix<double> system (num_filled, num_filled);
    system.setFromTriplets (laplace.begin (), laplace.end ());
    m.fill_solver.compute (system);
    if (m.fill_solver.info () != Eigen::Success)
      throw InvalidInputError ("the harmonic fill system could not be factorised");
  }
}

GridResampler::~GridResampler () = default;
GridResampler::GridResampler (GridResampler&&) noexcept = default;
GridResampler& GridResampler::operator= (GridResampler&&) noexcept = default;

const GridSize&
GridResampler::grid () const
{
  return impl_->grid;
}

Eigen::Index
GridResampler::numTemplateVertices () const
{
  return impl_->num_template;
}

const GridResamplerOptions&
GridResampler::options () const
{
  return impl_->options;
}

GridOrientation
GridResampler::orientation () const
{
  return impl_->orientation;
}

const Eigen::Vector3d&
GridResampler::projectionCentre () const
{
  return impl_->centre;
}

double
GridResampler::scale () const
{
  return impl_->scale;
}

const std::vector<std::uint8_t>&
GridResampler::mask () const
{
  return impl_->mask;
}

Eigen::Index
GridResampler::numCovered () const
{
  return impl_->num_covered;
}

Eigen::Index
GridResampler::numCliffMasked () const
{
  return impl_->num_cliff;
}

const GridResampler::SparseRowMatrix&
GridResampler::samplingOperator () const
{
  return impl_->sampling;
}

Eigen::Matrix3Xd
GridResampler::resample (const Eigen::Matrix3Xd& template_vertices) const
{
  if (template_vertices.cols () != impl_->num_template)
    throw InvalidInputError ("resample: " + std::to_string (template_vertices.cols ()) + " vertices for a template of " +
                             std::to_string (impl_->num_template));
  const Eigen::MatrixXd shapes = template_vertices.transpose ();
  return resampleBatch (shapes).transpose ();
}

Eigen::Matrix3Xd
GridResampler::resample (const Mesh& shape) const
{
  return resample (Eigen::Matrix3Xd (shape.vertices * conversionFactor (shape.unit, impl_->unit)));
}

Eigen::MatrixXd
GridResampler::resampleBatch (const Eigen::MatrixXd& shapes) const
{
  Eigen::MatrixXd grid_values;
  resampleBatch (shapes, grid_values);
  return grid_values;
}

void
GridResampler::resampleBatch (const Eigen::MatrixXd& shapes, Eigen::MatrixXd& grid_values) const
{
  if (shapes.rows () != impl_->num_template || shapes.cols () % 3 != 0)
    throw InvalidInputError ("resampleBatch: a " + std::to_string (shapes.rows ()) + " x " +
                             std::to_string (shapes.cols ()) + " matrix; expected " +
                             std::to_string (impl_->num_template) + " rows and 3 columns per shape");
  grid_values.resize (impl_->grid.numVertices (), shapes.cols ());
  for (Eigen::Index first = 0; first < shapes.cols (); first += kColumnsPerPass) {
    const Eigen::Index width = std::min (kColumnsPerPass, shapes.cols () - first);
    grid_values.middleCols (first, width).noalias () = impl_->sampling * shapes.middleCols (first, width);
  }
  fill (grid_values);
}

void
GridResampler::fill (Eigen::MatrixXd& grid_values) const
{
  const Impl& m = *impl_;
  if (grid_values.rows () != m.grid.numVertices ())
    throw InvalidInputError ("fill: " + std::to_string (grid_values.rows ()) + " rows for " +
                             std::to_string (m.grid.numVertices ()) + " grid vertices");
  if (m.filled.empty ())
    return;
  // A few columns at a time: the sparse products and triangular solves then stay in cache.
  Eigen::MatrixXd boundary, values;
  for (Eigen::Index first = 0; first < grid_values.cols (); first += kColumnsPerPass) {
    const Eigen::Index width = std::min (kColumnsPerPass, grid_values.cols () - first);
    boundary.noalias () = m.fill_coupling * grid_values.middleCols (first, width);
    values = m.fill_solver.solve (boundary);
    for (Eigen::Index j = 0; j < width; ++j) {  // column by column: the matrices are column-major
      double* column = grid_values.col (first + j).data ();
      for (std::size_t i = 0; i < m.filled.size (); ++i)
        column[m.filled[i]] = values (static_cast<Eigen::Index> (i), j);
    }
  }
}

Eigen::Vector2d
GridResampler::gridPosition (const Eigen::Vector3d& point) const
{
  return impl_->toGrid (impl_->stereographic (point));
}

const Eigen::Matrix2Xd&
GridResampler::templateGridPositions () const
{
  return impl_->template_positions;
}

const std::vector<std::uint8_t>&
GridResampler::templateVisibility () const
{
  return impl_->visibility;
}

const GridResampler::SparseRowMatrix&
GridResampler::templateOperator () const
{
  return impl_->template_operator;
}

std::vector<TemplateCoverage>
GridResampler::templateCoverage () const
{
  const Impl& m = *impl_;
  std::vector<TemplateCoverage> coverage (m.num_template, TemplateCoverage::Hidden);
  auto masked = [&] (int r, int c) { return !m.grid.contains (r, c) || m.mask[m.grid.index (r, c)] != 0; };
  for (Eigen::Index v = 0; v < m.num_template; ++v) {
    if (!m.visibility[v])
      continue;
    bool cell = true, ring = true;
    for (GridResampler::SparseRowMatrix::InnerIterator it (m.template_operator, v); it; ++it) {
      const int r = m.grid.rowOf (it.col ()), c = m.grid.colOf (it.col ());
      cell = cell && !masked (r, c);
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc)
          ring = ring && !masked (r + dr, c + dc);
    }
    coverage[v] = !cell ? TemplateCoverage::OffGrid : !ring ? TemplateCoverage::NearMask : TemplateCoverage::Interior;
  }
  return coverage;
}

Eigen::Matrix3Xd
GridResampler::mapToTemplate (const Eigen::Matrix3Xd& grid_vertices) const
{
  if (grid_vertices.cols () != impl_->grid.numVertices ())
    throw InvalidInputError ("mapToTemplate: " + std::to_string (grid_vertices.cols ()) + " vertices for a grid of " +
                             std::to_string (impl_->grid.numVertices ()));
  return (impl_->template_operator * grid_vertices.transpose ()).transpose ();
}

} // namespace mlwave
} // namespace pcl
