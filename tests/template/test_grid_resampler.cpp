// The resampling operator on synthetic registered patches (no data set needed).
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/grid_resampler.h>
#include <pcl/mlwave/geometry/triangle_mesh_search.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

using namespace pcl::mlwave;

namespace {
/** A (n+1) x (n+1) vertex quad patch over [-half, half]^2 in x, y with height z = height (x, y). */
Mesh
patch (int n, double half_x, double half_y, const std::function<double (double, double)>& height)
{
  Mesh mesh;
  mesh.vertices.resize (3, (n + 1) * (n + 1));
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = -half_x + 2 * half_x * i / n, y = -half_y + 2 * half_y * j / n;
      mesh.vertices.col (j * (n + 1) + i) << x, y, height (x, y);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i;
      mesh.faces.add ({a, a + 1, a + n + 2, a + n + 1});
    }
  return mesh;
}

/** A cap of the sphere of radius 100 mm around the origin, facing +z, 80 mm across. */
Mesh
sphereCap (int n = 60)
{
  return patch (n, 40, 40, [] (double x, double y) { return std::sqrt (100.0 * 100.0 - x * x - y * y); });
}

GridSize
smallGrid ()
{
  return GridSize::forLevel (3);  // 33 x 49
}

Eigen::MatrixXd
randomShapes (Eigen::Index rows, Eigen::Index cols, unsigned seed)
{
  std::mt19937 random (seed);
  std::normal_distribution<double> normal (0.0, 10.0);
  Eigen::MatrixXd shapes (rows, cols);
  for (Eigen::Index i = 0; i < shapes.size (); ++i)
    shapes.data ()[i] = normal (random);
  return shapes;
}
} // namespace

TEST (GridSize, LevelsFollowTheFiveBySevenHierarchyAndIndexRowMajor)
{
  EXPECT_EQ (GridSize::forLevel (0), (GridSize {5, 7}));
  EXPECT_EQ (GridSize::forLevel (5), (GridSize {129, 193}));
  EXPECT_EQ (GridSize ().numVertices (), 24897);
  const GridSize grid;
  EXPECT_EQ (grid.index (2, 5), 2 * 193 + 5);
  EXPECT_EQ (grid.rowOf (grid.index (128, 17)), 128);
  EXPECT_EQ (grid.colOf (grid.index (128, 17)), 17);
  EXPECT_THROW (GridSize::forLevel (-1), InvalidInputError);
  EXPECT_THROW ((GridSize {1, 5}).validate (), InvalidInputError);
}

TEST (GridSize, BilinearStencilReproducesAffineFunctionsAndClampsToTheGrid)
{
  const GridSize grid {5, 7};
  auto affine = [&] (int g) { return 3.0 * grid.rowOf (g) - 2.0 * grid.colOf (g) + 1.0; };
  for (const auto& rc : {std::pair {1.25, 3.5}, std::pair {4.0, 6.0}, std::pair {0.0, 0.0}, std::pair {2.0, 5.75}}) {
    double value = 0.0, total = 0.0;
    for (const GridWeight& w : bilinearStencil (grid, rc.first, rc.second)) {
      value += w.weight * affine (w.vertex);
      total += w.weight;
    }
    EXPECT_NEAR (total, 1.0, 1e-15);
    EXPECT_NEAR (value, 3.0 * rc.first - 2.0 * rc.second + 1.0, 1e-12);
  }
  EXPECT_EQ (bilinearStencil (grid, 2.0, 3.0).size (), 1u);  // on a vertex: that vertex alone
  const std::vector<GridWeight> outside = bilinearStencil (grid, -3.0, 9.0);
  ASSERT_EQ (outside.size (), 1u);
  EXPECT_EQ (outside[0].vertex, grid.index (0, 6));
}

TEST (GridSize, QuadsSkipMaskedCornersAndFaceTheViewerOfTheImageLayout)
{
  const GridSize grid {3, 4};
  EXPECT_EQ (gridQuads (grid).size (), 6u);
  std::vector<std::uint8_t> mask (12, 0);
  mask[grid.index (1, 1)] = 1;  // touches 4 quads
  const PolygonList quads = gridQuads (grid, mask);
  ASSERT_EQ (quads.size (), 2u);
  // (r,c), (r+1,c), (r+1,c+1), (r,c+1): with col -> +x and row -> -y this turns counter-clockwise about +z.
  const PolygonList all = gridQuads (grid);
  const PolygonView first = all[0];
  Eigen::Vector3d corners[4];
  for (int k = 0; k < 4; ++k)
    corners[k] = Eigen::Vector3d (grid.colOf (first[k]), -grid.rowOf (first[k]), 0.0);
  EXPECT_GT ((corners[1] - corners[0]).cross (corners[2] - corners[1]).z (), 0.0);
}

TEST (GridResampler, SampledVerticesLieExactlyOnTheCurvedTemplate)
{
  const Mesh cap = sphereCap ();
  const GridResampler resampler (cap, smallGrid ());
  EXPECT_NEAR (resampler.projectionCentre ().norm (), 0.0, 1e-6);  // the fitted sphere's centre
  const Eigen::Matrix3Xd grid = resampler.resample (cap.vertices);
  const TriangleMeshSearch surface (cap);
  int sampled = 0;
  for (Eigen::Index g = 0; g < grid.cols (); ++g) {
    if (resampler.samplingOperator ().row (g).nonZeros () == 0)
      continue;
    ++sampled;
    EXPECT_LT (surface.closestPoint (grid.col (g)).distance, 1e-9) << "grid vertex " << g;
  }
  EXPECT_EQ (sampled, resampler.numCovered () + resampler.numCliffMasked ());
  EXPECT_GT (resampler.numCovered (), smallGrid ().numVertices () / 2);  // a square on a 1.5:1 grid
}

TEST (GridResampler, ReproducesTheFlatteningItselfExactly)
{
  // Resampling the template's own grid positions gives every sampled grid vertex its (row, col):
  // the barycentric weights interpolate affine functions of the flattened plane exactly.
  const Mesh cap = sphereCap ();
  const GridResampler resampler (cap, smallGrid ());
  Eigen::Matrix3Xd flat = Eigen::Matrix3Xd::Zero (3, cap.numVertices ());
  flat.topRows (2) = resampler.templateGridPositions ();
  const Eigen::Matrix3Xd grid = resampler.resample (flat);
  const GridSize size = smallGrid ();
  for (Eigen::Index g = 0; g < grid.cols (); ++g)
    if (resampler.samplingOperator ().row (g).nonZeros () > 0) {
      EXPECT_NEAR (grid (0, g), size.rowOf (g), 1e-9);
      EXPECT_NEAR (grid (1, g), size.colOf (g), 1e-9);
    }
}

TEST (GridResampler, SamplingOperatorHasThreeConvexWeightsPerSampledRow)
{
  const GridResampler resampler (sphereCap (), smallGrid ());
  const GridResampler::SparseRowMatrix& b = resampler.samplingOperator ();
  EXPECT_EQ (b.rows (), smallGrid ().numVertices ());
  for (Eigen::Index g = 0; g < b.rows (); ++g) {
    const Eigen::Index nonzeros = b.row (g).nonZeros ();
    if (nonzeros == 0) {
      EXPECT_TRUE (resampler.mask ()[g]);
      continue;
    }
    EXPECT_LE (nonzeros, 3);
    double total = 0.0;
    for (GridResampler::SparseRowMatrix::InnerIterator it (b, g); it; ++it) {
      EXPECT_GE (it.value (), -1e-9);
      total += it.value ();
    }
    EXPECT_NEAR (total, 1.0, 1e-12);
  }
}

TEST (GridResampler, FlatPatchStaysInItsPlaneEverywhereFilledVerticesIncluded)
{
  // The fill is a convex combination of sampled values, so a planar template gives a planar grid.
  const Mesh flat = patch (20, 30, 20, [] (double x, double y) { return 0.3 * x - 0.2 * y + 50.0; });
  GridResamplerOptions options;
  options.projection_centre = Eigen::Vector3d (0, 0, -200);
  const GridResampler resampler (flat, smallGrid (), options);
  const Eigen::Matrix3Xd grid = resampler.resample (flat.vertices);
  for (Eigen::Index g = 0; g < grid.cols (); ++g)
    EXPECT_NEAR (grid (2, g), 0.3 * grid (0, g) - 0.2 * grid (1, g) + 50.0, 1e-9) << "grid vertex " << g;
  EXPECT_GT (std::count (resampler.mask ().begin (), resampler.mask ().end (), 1), 0);
}

TEST (GridResampler, MapsBackOntoTheTemplateWithinTheInterpolationError)
{
  const Mesh cap = sphereCap (80);
  const GridResampler resampler (cap, GridSize ());
  const Eigen::Matrix3Xd back = resampler.mapToTemplate (resampler.resample (cap.vertices));
  const std::vector<TemplateCoverage> coverage = resampler.templateCoverage ();
  double worst = 0.0;
  int interior = 0;
  for (Eigen::Index v = 0; v < cap.numVertices (); ++v)
    if (coverage[v] == TemplateCoverage::Interior) {
      ++interior;
      worst = std::max (worst, (back.col (v) - cap.vertices.col (v)).norm ());
    }
  EXPECT_GT (interior, 0.9 * cap.numVertices ());
  EXPECT_LT (worst, 0.01);  // mm; a 1 mm template on a 100 mm sphere, sampled at about 0.5 mm
}

TEST (GridResampler, IsLinearAndBatchEqualsSingle)
{
  const Mesh cap = sphereCap (30);
  const GridResampler resampler (cap, smallGrid ());
  const Eigen::Index n = cap.numVertices ();
  const Eigen::MatrixXd shapes = randomShapes (n, 9, 7);  // 3 shapes
  const Eigen::Matrix3Xd x = shapes.leftCols (3).transpose ();
  const Eigen::Matrix3Xd y = shapes.middleCols (3, 3).transpose ();
  const Eigen::Matrix3Xd combined = resampler.resample (2.5 * x - 0.75 * y);
  const Eigen::Matrix3Xd separate = 2.5 * resampler.resample (x) - 0.75 * resampler.resample (y);
  EXPECT_LT ((combined - separate).cwiseAbs ().maxCoeff (), 1e-9);

  const Eigen::MatrixXd batch = resampler.resampleBatch (shapes);
  ASSERT_EQ (batch.rows (), smallGrid ().numVertices ());
  ASSERT_EQ (batch.cols (), 9);
  for (int s = 0; s < 3; ++s) {
    const Eigen::Matrix3Xd single = resampler.resample (shapes.middleCols (3 * s, 3).transpose ());
    EXPECT_LT ((batch.middleCols (3 * s, 3).transpose () - single).cwiseAbs ().maxCoeff (), 1e-12);
  }
  Mesh in_cm = cap;
  in_cm.vertices = x / 10.0;
  in_cm.unit = LengthUnit::Centimetre;
  EXPECT_LT ((resampler.resample (in_cm) - resampler.resample (x)).cwiseAbs ().maxCoeff (), 1e-9);
  EXPECT_THROW (resampler.resampleBatch (shapes.leftCols (4)), InvalidInputError);
  EXPECT_THROW (resampler.resample (Eigen::Matrix3Xd (3, n - 1)), InvalidInputError);
}

TEST (GridResampler, FillIsHarmonicAndLeavesSampledRowsAlone)
{
  const GridResampler resampler (sphereCap (30), smallGrid ());
  const GridSize grid = smallGrid ();
  Eigen::MatrixXd values = Eigen::MatrixXd::Zero (grid.numVertices (), 1);
  for (Eigen::Index g = 0; g < grid.numVertices (); ++g)
    if (resampler.samplingOperator ().row (g).nonZeros () > 0)
      values (g, 0) = std::sin (0.3 * grid.rowOf (g)) + 0.1 * grid.colOf (g);
  const Eigen::MatrixXd before = values;
  resampler.fill (values);
  for (Eigen::Index g = 0; g < grid.numVertices (); ++g) {
    if (resampler.samplingOperator ().row (g).nonZeros () > 0) {
      EXPECT_EQ (values (g, 0), before (g, 0));
      continue;
    }
    // Each filled value is the mean of its grid neighbours.
    const int r = grid.rowOf (g), c = grid.colOf (g);
    double sum = 0.0;
    int count = 0;
    for (const auto& rc : {std::pair {r - 1, c}, std::pair {r + 1, c}, std::pair {r, c - 1}, std::pair {r, c + 1}})
      if (grid.contains (rc.first, rc.second)) {
        sum += values (grid.index (rc.first, rc.second), 0);
        ++count;
      }
    EXPECT_NEAR (values (g, 0), sum / count, 1e-9) << "grid vertex " << g;
  }
}

TEST (GridResampler, NearestSheetWinsAndHiddenVerticesAreReported)
{
  // A small square 10 mm in front of a large one: the grid sees the small one where they overlap, the
  // large one's vertices behind it are hidden, and the depth cliff along the small square's outline is
  // masked on the far side.
  Mesh back = patch (40, 40, 40, [] (double, double) { return 0.0; });
  const Mesh front = patch (10, 10, 10, [] (double, double) { return 10.0; });
  const Eigen::Index offset = back.numVertices ();
  back.vertices.conservativeResize (3, offset + front.numVertices ());
  back.vertices.rightCols (front.numVertices ()) = front.vertices;
  for (std::size_t f = 0; f < front.faces.size (); ++f) {
    std::vector<int> polygon (front.faces[f].begin (), front.faces[f].end ());
    for (int& v : polygon)
      v += static_cast<int> (offset);
    back.faces.add (polygon.begin (), polygon.end ());
  }
  GridResamplerOptions options;
  options.projection_centre = Eigen::Vector3d (0, 0, -300);
  const GridResampler resampler (back, smallGrid (), options);
  const Eigen::Matrix3Xd grid = resampler.resample (back.vertices);
  const std::vector<TemplateCoverage> coverage = resampler.templateCoverage ();
  int hidden = 0;
  for (Eigen::Index v = 0; v < offset; ++v) {
    const Eigen::Vector3d p = back.vertices.col (v);
    if (std::abs (p.x ()) < 7 && std::abs (p.y ()) < 7) {
      EXPECT_EQ (coverage[v], TemplateCoverage::Hidden) << p.transpose ();
      ++hidden;
    }
  }
  EXPECT_GT (hidden, 0);
  for (Eigen::Index v = offset; v < back.numVertices (); ++v)
    EXPECT_NE (coverage[v], TemplateCoverage::Hidden);
  const Eigen::Vector2d centre = resampler.gridPosition (Eigen::Vector3d (0, 0, 10));
  const Eigen::Index middle = smallGrid ().index (static_cast<int> (std::lround (centre.x ())), static_cast<int> (std::lround (centre.y ())));
  EXPECT_NEAR (grid (2, middle), 10.0, 1e-9);
  EXPECT_GT (resampler.numCliffMasked (), 0);
  for (Eigen::Index g = 0; g < grid.cols (); ++g)
    if (resampler.mask ()[g] && resampler.samplingOperator ().row (g).nonZeros () > 0)
      EXPECT_NEAR (grid (2, g), 0.0, 1e-9) << "a cliff vertex on the near sheet";
}

TEST (GridResampler, OrientationFollowsTheProjectedAspect)
{
  GridResamplerOptions options;
  options.projection_centre = Eigen::Vector3d (0, 0, -500);
  const Mesh wide = patch (10, 30, 10, [] (double, double) { return 0.0; });
  const Mesh tall = patch (10, 10, 30, [] (double, double) { return 0.0; });
  const GridResampler landscape (wide, smallGrid (), options);
  const GridResampler portrait (tall, smallGrid (), options);
  EXPECT_EQ (landscape.orientation (), GridOrientation::Landscape);
  EXPECT_EQ (portrait.orientation (), GridOrientation::Portrait);
  // Landscape: up is row 0, the viewer's right (+x) is the last col. Portrait: up is col 0, +x is row 0.
  const Eigen::Vector2d top = landscape.gridPosition ({0, 10, 0}), right = landscape.gridPosition ({30, 0, 0});
  EXPECT_LT (top.x (), (smallGrid ().rows - 1) / 2.0);
  EXPECT_NEAR (right.y (), smallGrid ().cols - 2.0, 1e-9);  // the width binds: one margin cell
  const Eigen::Vector2d portrait_top = portrait.gridPosition ({0, 30, 0}), portrait_right = portrait.gridPosition ({10, 0, 0});
  EXPECT_NEAR (portrait_top.y (), 1.0, 1e-9);
  EXPECT_LT (portrait_right.x (), (smallGrid ().rows - 1) / 2.0);
  options.orientation = GridOrientation::Portrait;
  EXPECT_EQ (GridResampler (wide, smallGrid (), options).orientation (), GridOrientation::Portrait);
}

TEST (GridResampler, RejectsUnusableInput)
{
  Mesh cloud = sphereCap (4);
  cloud.faces.clear ();
  EXPECT_THROW (GridResampler (cloud, smallGrid ()), InvalidInputError);
  GridResamplerOptions parallel;
  parallel.up_direction = Eigen::Vector3d (0, 0, 2);
  EXPECT_THROW (GridResampler (sphereCap (4), smallGrid (), parallel), InvalidInputError);
  GridResamplerOptions zero;
  zero.view_direction = Eigen::Vector3d::Zero ();
  EXPECT_THROW (GridResampler (sphereCap (4), smallGrid (), zero), InvalidInputError);
  GridResamplerOptions margin;
  margin.margin_cells = 20;
  EXPECT_THROW (GridResampler (sphereCap (4), smallGrid (), margin), InvalidInputError);
  GridResamplerOptions in_front;
  in_front.projection_centre = Eigen::Vector3d (0, 0, 200);  // the cap's apex lies on the projection's pole
  EXPECT_THROW (GridResampler (sphereCap (4), smallGrid (), in_front), InvalidInputError);
}
