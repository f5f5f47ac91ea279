#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/wavelet/lifting_wavelet.h>
#include "hierarchy/opensubdiv_refinement.h"

#include "test_support.h"
#include "wavelet_cases.h"

using namespace pcl::mlwave;
using test::relativeError;

namespace {

struct Param
{
  std::size_t mesh;
  WaveletBasis basis;
};

const std::vector<test::WaveletCase>&
cases ()
{
  static const std::vector<test::WaveletCase> all = test::allCases ();
  return all;
}

class LiftingWaveletOnMesh : public ::testing::TestWithParam<Param>
{
protected:
  const test::WaveletCase& meshCase () const { return cases ()[GetParam ().mesh]; }
  LiftingWavelet wavelet () const { return LiftingWavelet (meshCase ().hierarchy, GetParam ().basis); }
};

void
PrintTo (const Param& param, std::ostream* os)
{
  *os << cases ()[param.mesh].name << "/" << toString (param.basis);
}

std::vector<Param>
allParams ()
{
  std::vector<Param> params;
  for (std::size_t m = 0; m < cases ().size (); ++m)
    for (WaveletBasis basis : {WaveletBasis::Linear, WaveletBasis::Cubic})
      params.push_back ({m, basis});
  return params;
}

std::string
paramName (const ::testing::TestParamInfo<Param>& info)
{
  return cases ()[info.param.mesh].name + "_" + toString (info.param.basis);
}

/** Largest |coefficient| over the detail rows (levels >= 1). */
double
maxDetail (const SubdivisionHierarchy& hierarchy, const Eigen::MatrixXd& coefficients)
{
  const int begin = hierarchy.coefficientBegin (std::min (1, hierarchy.finestLevel ()));
  if (begin >= coefficients.rows ())
    return 0.0;
  return coefficients.bottomRows (coefficients.rows () - begin).cwiseAbs ().maxCoeff ();
}

/** The coefficient rows of level \a level. */
Eigen::MatrixXd
levelDetails (const SubdivisionHierarchy& hierarchy, const Eigen::MatrixXd& coefficients, int level)
{
  const int begin = hierarchy.coefficientBegin (level);
  return coefficients.middleRows (begin, hierarchy.coefficientEnd (level) - begin);
}

} // namespace

TEST_P (LiftingWaveletOnMesh, SynthesisInvertsAnalysisOnRandomData)
{
  const LiftingWavelet transform = wavelet ();
  const Eigen::MatrixXd data = test::randomMatrix (transform.numRows (), 6, 17);
  EXPECT_LT (relativeError (transform.synthesise (transform.analyse (data)), data), 1e-10);
  EXPECT_LT (relativeError (transform.analyse (transform.synthesise (data)), data), 1e-10);
}

TEST_P (LiftingWaveletOnMesh, SynthesisInvertsAnalysisOnASmoothSurface)
{
  const LiftingWavelet transform = wavelet ();
  const Eigen::MatrixXd& surface = meshCase ().smooth;
  EXPECT_LT (relativeError (transform.synthesise (transform.analyse (surface)), surface), 1e-10);
}

TEST_P (LiftingWaveletOnMesh, IsLinear)
{
  const LiftingWavelet transform = wavelet ();
  const Eigen::MatrixXd x = test::randomMatrix (transform.numRows (), 3, 3);
  const Eigen::MatrixXd y = meshCase ().smooth;
  const double a = 2.5, b = -0.75;
  const Eigen::MatrixXd combined = transform.analyse (a * x + b * y);
  EXPECT_LT (relativeError (combined, a * transform.analyse (x) + b * transform.analyse (y)), 1e-12);
  EXPECT_LT (relativeError (transform.synthesise (a * x + b * y), a * transform.synthesise (x) + b * transform.synthesise (y)),
             1e-12);
}

TEST_P (LiftingWaveletOnMesh, ConstantShapesHaveZeroDetailsAndKeepTheConstant)
{
  const LiftingWavelet transform = wavelet ();
  Eigen::MatrixXd constant (transform.numRows (), 3);
  constant.col (0).setConstant (3.5);
  constant.col (1).setConstant (-12.0);
  constant.col (2).setConstant (0.25);
  const Eigen::MatrixXd coefficients = transform.analyse (constant);
  EXPECT_LT (maxDetail (transform.hierarchy (), coefficients), 1e-12);
  const int base = transform.hierarchy ().numVertices (0);
  EXPECT_LT (relativeError (coefficients.topRows (base), constant.topRows (base)), 1e-12);
}

TEST_P (LiftingWaveletOnMesh, AnalysisPreservesTheIntegralOfTheSurface)
{
  // sum_v I_v c_v over level-0 coefficients equals the sum of the finest values, because every
  // lifted wavelet integrates to zero.
  const LiftingWavelet transform = wavelet ();
  const Eigen::MatrixXd data = test::randomMatrix (transform.numRows (), 3, 5);
  const Eigen::MatrixXd coefficients = transform.analyse (data);
  const Eigen::VectorXd& integrals = transform.scalingIntegrals (0);
  const Eigen::RowVectorXd weighted = integrals.transpose () * coefficients.topRows (integrals.size ());
  const Eigen::RowVectorXd sums = data.colwise ().sum ();
  EXPECT_LT ((weighted - sums).cwiseAbs ().maxCoeff (), 1e-9 * data.rows ());
  EXPECT_NEAR (integrals.sum (), static_cast<double> (transform.numRows ()), 1e-9 * transform.numRows ());
}

TEST_P (LiftingWaveletOnMesh, DetailsOfSmoothSurfacesShrinkFromLevelToLevel)
{
  const LiftingWavelet transform = wavelet ();
  const SubdivisionHierarchy& hierarchy = transform.hierarchy ();
  const Eigen::MatrixXd coefficients = transform.analyse (meshCase ().smooth);
  double previous = 0.0;
  for (int l = 1; l <= hierarchy.finestLevel (); ++l) {
    const double largest = levelDetails (hierarchy, coefficients, l).cwiseAbs ().maxCoeff ();
    if (l > 1)
      EXPECT_LT (largest, 0.7 * previous) << "level " << l;
    previous = largest;
  }
}

TEST_P (LiftingWaveletOnMesh, ColumnsAreTransformedIndependently)
{
  const LiftingWavelet transform = wavelet ();
  for (Eigen::Index columns : {1, 2, 5, 13}) {
    const Eigen::MatrixXd data = test::randomMatrix (transform.numRows (), columns, static_cast<unsigned> (columns));
    const Eigen::MatrixXd together = transform.analyse (data);
    for (Eigen::Index c = 0; c < columns; ++c)
      EXPECT_EQ (Eigen::MatrixXd (transform.analyse (data.col (c))), Eigen::MatrixXd (together.col (c)));
  }
}

TEST_P (LiftingWaveletOnMesh, SynthesisToTheFinestLevelIsFullSynthesis)
{
  const LiftingWavelet transform = wavelet ();
  const Eigen::MatrixXd coefficients = test::randomMatrix (transform.numRows (), 3, 9);
  Eigen::MatrixXd staged = coefficients;
  transform.synthesiseToLevelInPlace (staged, transform.hierarchy ().finestLevel ());
  EXPECT_EQ (staged, transform.synthesise (coefficients));
}

INSTANTIATE_TEST_SUITE_P (Meshes, LiftingWaveletOnMesh, ::testing::ValuesIn (allParams ()), paramName);

TEST (LiftingWavelet, CubicZeroDetailSynthesisEqualsOpenSubdivRefinement)
{
  for (const test::WaveletCase& c : cases ()) {
    if (c.name.rfind ("cube_", 0) == 0)
      continue;  // the closed cube is the documented exception, tested below
    const LiftingWavelet transform (c.hierarchy, WaveletBasis::Cubic);
    EXPECT_TRUE (transform.catmullClarkDeviations ().empty ()) << c.name;
    Eigen::MatrixXd coefficients = Eigen::MatrixXd::Zero (transform.numRows (), 3);
    coefficients.topRows (c.base_positions.rows ()) = c.base_positions;
    const Eigen::MatrixXd expected = refineWithOpenSubdiv (*c.hierarchy, c.base_positions, c.hierarchy->finestLevel ());
    EXPECT_LT (relativeError (transform.synthesise (coefficients), expected), 1e-10) << c.name;
    // And analysis of OpenSubdiv's refinement recovers the base with zero details.
    const Eigen::MatrixXd analysed = transform.analyse (expected);
    EXPECT_LT (relativeError (analysed.topRows (c.base_positions.rows ()), c.base_positions), 1e-10) << c.name;
    EXPECT_LT (maxDetail (*c.hierarchy, analysed), 1e-10 * expected.cwiseAbs ().maxCoeff ()) << c.name;
  }
}

TEST (LiftingWavelet, CubeDeviatesFromCatmullClarkAtExactlyOneVertexBecauseCatmullClarkIsSingularThere)
{
  const test::QuadMesh cube = test::cube ();
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::fromPolygons (cube.quads, 8, 3);
  // Catmull-Clark maps the cube's alternating vector (+1 / -1 on the two vertex classes) to zero,
  // so no invertible transform can reproduce it with zero details.
  Eigen::MatrixXd alternating (8, 1);
  for (int v = 0; v < 8; ++v)
    alternating (v, 0) = (((v & 1) + ((v >> 1) & 1) + ((v >> 2) & 1)) % 2 == 0) ? 1.0 : -1.0;
  EXPECT_LT (refineWithOpenSubdiv (*hierarchy, alternating, 1).cwiseAbs ().maxCoeff (), 1e-15);

  const LiftingWavelet transform (hierarchy, WaveletBasis::Cubic);
  ASSERT_EQ (transform.catmullClarkDeviations ().size (), 1u);
  const VertexRuleDeviation deviation = transform.catmullClarkDeviations ().front ();
  EXPECT_EQ (deviation.level, 1);
  EXPECT_LT (deviation.vertex, 8);
  // Level 1 of the zero-detail synthesis equals Catmull-Clark everywhere but at that vertex.
  Eigen::MatrixXd coefficients = Eigen::MatrixXd::Zero (transform.numRows (), 3);
  coefficients.topRows (8) = cube.positions;
  transform.synthesiseToLevelInPlace (coefficients, 1);
  const Eigen::MatrixXd expected = refineWithOpenSubdiv (*hierarchy, cube.positions, 1);
  for (int v = 0; v < 26; ++v) {
    const double difference = (coefficients.row (v) - expected.row (v)).cwiseAbs ().maxCoeff ();
    if (v == deviation.vertex)
      EXPECT_GT (difference, 1e-3);
    else
      EXPECT_LT (difference, 1e-12) << "vertex " << v;
  }
  // Still exactly invertible, including on the alternating vector.
  Eigen::MatrixXd data = Eigen::MatrixXd::Zero (transform.numRows (), 1);
  data.topRows (8) = alternating;
  EXPECT_LT (relativeError (transform.analyse (transform.synthesise (data)), data), 1e-12);
  EXPECT_GT (transform.synthesise (data).cwiseAbs ().maxCoeff (), 1e-3);
}

TEST (LiftingWavelet, CubicDetailsOfASmoothGridSurfaceAreFarSmallerThanLinearOnes)
{
  const test::WaveletCase grid = test::gridCase (5, 7, 5);
  const LiftingWavelet linear (grid.hierarchy, WaveletBasis::Linear);
  const LiftingWavelet cubic (grid.hierarchy, WaveletBasis::Cubic);
  const double linear_finest = levelDetails (*grid.hierarchy, linear.analyse (grid.smooth), 5).cwiseAbs ().maxCoeff ();
  const double cubic_finest = levelDetails (*grid.hierarchy, cubic.analyse (grid.smooth), 5).cwiseAbs ().maxCoeff ();
  EXPECT_LT (cubic_finest, linear_finest / 5.0);
  EXPECT_LT (linear_finest, 1e-3 * 60.0);  // 60 = extent of the surface
}

TEST (LiftingWavelet, LinearFunctionsHaveZeroDetailsOnTheGrid)
{
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid ();
  const GridLayout& grid = hierarchy->gridLayout ();
  Eigen::MatrixXd linear (hierarchy->numFinestVertices (), 3);
  for (int v = 0; v < linear.rows (); ++v) {
    const GridCell cell = grid.finestCell (v);
    linear.row (v) << 0.5 * cell.col, 0.25 * cell.row, 3.0 - 0.125 * cell.col + 0.0625 * cell.row;
  }
  for (WaveletBasis basis : {WaveletBasis::Linear, WaveletBasis::Cubic}) {
    const LiftingWavelet transform (hierarchy, basis);
    const Eigen::MatrixXd coefficients = transform.analyse (linear);
    EXPECT_LT (maxDetail (*hierarchy, coefficients), 1e-10) << toString (basis);
    // The base coefficients are the linear function sampled at the base grid.
    EXPECT_LT (relativeError (coefficients.topRows (35), linear.topRows (35)), 1e-12) << toString (basis);
  }
}

TEST (LiftingWavelet, LinearPredictionIsBilinearInterpolation)
{
  // One coarse unit coefficient, zero details: without update the level-1 values are the
  // bilinear hat, halves on edges and quarters at face centres.
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::regularGrid (3, 3, 1);
  const LiftingWavelet transform (hierarchy, WaveletBasis::Linear);
  Eigen::MatrixXd coefficients = Eigen::MatrixXd::Zero (25, 1);
  coefficients (4, 0) = 1.0;  // the centre of the 3 x 3 base
  const Eigen::MatrixXd hat = transform.synthesise (coefficients);
  const GridLayout& grid = hierarchy->gridLayout ();
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c) {
      const double expected = std::max (0.0, 1.0 - std::abs (r - 2) / 2.0) * std::max (0.0, 1.0 - std::abs (c - 2) / 2.0);
      EXPECT_DOUBLE_EQ (hat (grid.finestVertex (r, c), 0), expected) << r << "," << c;
    }
}

TEST (LiftingWavelet, UpdateWeightsOnTheRegularInteriorAreAnEighthPerEdgeAndASixteenthPerFace)
{
  // At the finest step of a large grid, interior scaling functions integrate to 4 and odd
  // children to 1, so U = 1 / (2 * 4) for edge children and 1 / (4 * 4) for face children.
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::regularGrid (9, 9, 2);
  const LiftingWavelet transform (hierarchy, WaveletBasis::Linear);
  const LiftingStep& undo = transform.steps (1).front ();
  ASSERT_EQ (undo.name (), "undo update");
  const int centre = hierarchy->gridLayout ().vertex (1, 8, 8);
  EXPECT_DOUBLE_EQ (transform.scalingIntegrals (1)[centre], 4.0);
  for (std::size_t i = 0; i < undo.numTargets (); ++i) {
    if (undo.target (i) != centre)
      continue;
    ASSERT_EQ (undo.sources (i).size (), 8u);
    for (std::size_t k = 0; k < 8; ++k) {
      const VertexKind kind = hierarchy->finest ().vertexKind (undo.sources (i)[k]);
      EXPECT_DOUBLE_EQ (-undo.weights (i)[k], kind == VertexKind::EdgeChild ? 1.0 / 8.0 : 1.0 / 16.0);
    }
    return;
  }
  ADD_FAILURE () << "centre vertex has no update";
}

namespace {
/** Row \a c of D (the analysis weights of coefficient c over the finest vertices), from the
  * transposed inverse lifting steps. */
Eigen::VectorXd
analysisRow (const LiftingWavelet& wavelet, int c)
{
  Eigen::VectorXd y = Eigen::VectorXd::Zero (wavelet.numRows ());
  y[c] = 1.0;
  for (int l = 0; l < wavelet.hierarchy ().finestLevel (); ++l)
    for (const LiftingStep& step : wavelet.steps (l))
      for (std::size_t i = 0; i < step.numTargets (); ++i) {
        const int t = step.target (i);
        const double scaled = y[t] / step.scale (i);
        const IndexSpan sources = step.sources (i);
        for (std::size_t k = 0; k < sources.size (); ++k)
          y[sources[k]] -= step.weights (i)[k] * scaled;
        y[t] = scaled;
      }
  return y;
}
} // namespace

TEST (LiftingWavelet, AnalysisRowsMatchAnalysis)
{
  const LiftingWavelet transform (SubdivisionHierarchyFactory::defaultGrid (2), WaveletBasis::Cubic);
  const Eigen::MatrixXd data = test::randomMatrix (transform.numRows (), 1, 4);
  const Eigen::MatrixXd coefficients = transform.analyse (data);
  for (int c : {0, 17, 100, 424})
    EXPECT_NEAR (analysisRow (transform, c).dot (data.col (0)), coefficients (c, 0), 1e-10);
}

TEST (LiftingWavelet, CubicLeastSquaresUpdateKeepsCoarseAnalysisBoundedAcrossLevels)
{
  // The analysis weights of the central level-0 coefficient: a lowpass keeps their L2 norm
  // bounded as levels are added. Linear: 0.52 -> 0.12. Cubic with the 2-ring update stays near
  // 1.5; with the update restricted to the parents (rings = 0) inverting the vertex rule
  // compounds to hundreds.
  double previous_cubic = 0.0;
  for (int levels = 2; levels <= 5; ++levels) {
    const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid (levels);
    const int centre = hierarchy->gridLayout ().vertex (0, 2, 3);
    const double linear = analysisRow (LiftingWavelet (hierarchy, WaveletBasis::Linear), centre).norm ();
    const double cubic = analysisRow (LiftingWavelet (hierarchy, WaveletBasis::Cubic), centre).norm ();
    EXPECT_LT (linear, 0.6);
    EXPECT_LT (cubic, 2.0) << levels << " levels";
    if (levels > 2)
      EXPECT_LT (cubic, 1.5 * previous_cubic);
    previous_cubic = cubic;
    if (levels == 5) {
      const double short_update = analysisRow (LiftingWavelet (hierarchy, WaveletBasis::Cubic, 0), centre).norm ();
      EXPECT_GT (short_update, 100.0);
    }
  }
}

TEST (LiftingWavelet, RejectsDataWithTheWrongNumberOfRows)
{
  const LiftingWavelet transform (SubdivisionHierarchyFactory::defaultGrid (2), WaveletBasis::Cubic);
  EXPECT_THROW (transform.analyse (Eigen::MatrixXd::Zero (424, 3)), InvalidInputError);
  EXPECT_THROW (transform.synthesise (Eigen::MatrixXd::Zero (426, 3)), InvalidInputError);
  EXPECT_THROW (LiftingWavelet (nullptr), InvalidInputError);
  EXPECT_THROW (transform.steps (2), InvalidInputError);
  EXPECT_THROW (LiftingWavelet (transform.hierarchyPtr (), WaveletBasis::Cubic, -1), InvalidInputError);
  EXPECT_THROW (LiftingWavelet (transform.hierarchyPtr (), WaveletBasis::Cubic, 5), InvalidInputError);
}

TEST (WaveletBasis, PrintsAndParsesBothBases)
{
  EXPECT_EQ (toString (WaveletBasis::Linear), "linear");
  EXPECT_EQ (toString (WaveletBasis::Cubic), "cubic");
  EXPECT_EQ (parseWaveletBasis ("linear"), WaveletBasis::Linear);
  EXPECT_EQ (parseWaveletBasis ("Cubic"), WaveletBasis::Cubic);
  EXPECT_EQ (parseWaveletBasis ("catmull-clark"), WaveletBasis::Cubic);
  EXPECT_THROW (parseWaveletBasis ("haar"), InvalidInputError);
}
