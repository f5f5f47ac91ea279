#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/wavelet/synthesis_basis.h>

#include "test_support.h"
#include "wavelet_cases.h"

using namespace pcl::mlwave;
using test::relativeError;

namespace pcl {
namespace mlwave {
void
PrintTo (WaveletBasis basis, std::ostream* os)
{
  *os << toString (basis);
}
} // namespace mlwave
} // namespace pcl

namespace {

/** Synthesis of unit coefficient \a c, the definition the basis must match. */
Eigen::VectorXd
unitSynthesis (const LiftingWavelet& wavelet, int c)
{
  Eigen::MatrixXd unit = Eigen::MatrixXd::Zero (wavelet.numRows (), 1);
  unit (c, 0) = 1.0;
  return wavelet.synthesise (unit).col (0);
}

Eigen::VectorXd
denseColumn (const SynthesisBasis& basis, int c)
{
  Eigen::VectorXd column = Eigen::VectorXd::Zero (basis.numVertices ());
  const IndexSpan vertices = basis.supportVertices (c);
  for (std::size_t k = 0; k < vertices.size (); ++k)
    column[vertices[k]] = basis.supportWeights (c)[k];
  return column;
}

class SynthesisBasisOfBasis : public ::testing::TestWithParam<WaveletBasis>
{};

} // namespace

TEST_P (SynthesisBasisOfBasis, EqualsSynthesisOfUnitCoefficientsFromEveryLevelOfTheDefaultGrid)
{
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid ();
  const LiftingWavelet wavelet (hierarchy, GetParam ());
  const SynthesisBasis basis = SynthesisBasis::fromWavelet (wavelet);
  ASSERT_EQ (basis.numCoefficients (), 24897);
  ASSERT_EQ (basis.numVertices (), 24897);
  for (int l = 0; l <= 5; ++l) {
    const int begin = hierarchy->coefficientBegin (l), end = hierarchy->coefficientEnd (l);
    // First, last, and a spread of coefficients in between (corners, borders and interior).
    for (int c : {begin, end - 1, begin + (end - begin) / 3, begin + (end - begin) / 2, begin + 7 % (end - begin)}) {
      const Eigen::VectorXd expected = unitSynthesis (wavelet, c);
      EXPECT_LT ((denseColumn (basis, c) - expected).cwiseAbs ().maxCoeff (), 1e-12) << "coefficient " << c;
      // The support is exactly where the synthesis is nonzero.
      EXPECT_EQ (basis.supportSize (c), static_cast<std::size_t> ((expected.array ().abs () > 1e-14).count ()));
    }
  }
}

TEST_P (SynthesisBasisOfBasis, ApplyingTheBasisEqualsSynthesis)
{
  const test::WaveletCase grid = test::gridCase (5, 7, 4);
  const LiftingWavelet wavelet (grid.hierarchy, GetParam ());
  const SynthesisBasis basis = SynthesisBasis::fromWavelet (wavelet);
  const Eigen::MatrixXd coefficients = wavelet.analyse (grid.smooth);
  EXPECT_LT (relativeError (basis.synthesise (coefficients), grid.smooth), 1e-12);
  const Eigen::MatrixXd random = test::randomMatrix (wavelet.numRows (), 4, 21);
  EXPECT_LT (relativeError (basis.synthesise (random), wavelet.synthesise (random)), 1e-12);
  EXPECT_LT (relativeError (Eigen::MatrixXd (basis.toSparseMatrix () * random), wavelet.synthesise (random)), 1e-12);
}

TEST_P (SynthesisBasisOfBasis, FullOperatorEqualsDenseSynthesisOnSmallIrregularMeshes)
{
  for (const test::QuadMesh& mesh : {test::irregularDisc (), test::cube (), test::openBox ()}) {
    const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::fromPolygons (mesh.quads, mesh.numVertices (), 2);
    const LiftingWavelet wavelet (hierarchy, GetParam ());
    const SynthesisBasis basis = SynthesisBasis::fromWavelet (wavelet);
    const Eigen::MatrixXd dense = wavelet.synthesise (Eigen::MatrixXd::Identity (wavelet.numRows (), wavelet.numRows ()));
    EXPECT_LT ((Eigen::MatrixXd (basis.toSparseMatrix ()) - dense).cwiseAbs ().maxCoeff (), 1e-12) << mesh.name;
    std::size_t nonzero = static_cast<std::size_t> ((dense.array ().abs () > 1e-14).count ());
    EXPECT_EQ (basis.nnz (), nonzero) << mesh.name;
  }
}

TEST_P (SynthesisBasisOfBasis, SupportStatisticsCoverEveryCoefficient)
{
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid (4);
  const SynthesisBasis basis = SynthesisBasis::fromWavelet (LiftingWavelet (hierarchy, GetParam ()));
  const std::vector<SupportStatistics> statistics = basis.supportStatistics (*hierarchy);
  ASSERT_EQ (statistics.size (), 5u);
  std::size_t nnz = 0;
  int coefficients = 0;
  for (const SupportStatistics& level : statistics) {
    nnz += level.nnz;
    coefficients += level.coefficients;
    EXPECT_LE (level.min_size, level.mean_size);
    EXPECT_LE (level.mean_size, level.max_size);
    EXPECT_GE (level.min_size, 1u);
  }
  EXPECT_EQ (nnz, basis.nnz ());
  EXPECT_EQ (coefficients, 6305);
  // Finer wavelets are more local: from level 1 on the mean support shrinks level by level
  // (towards 4x per level once supports are not clipped by the grid border). A level-1 wavelet
  // is wider than a level-0 scaling function: through the update it contains nearby level-0
  // scaling functions.
  for (std::size_t l = 2; l < statistics.size (); ++l)
    EXPECT_LT (statistics[l].mean_size, 0.6 * statistics[l - 1].mean_size) << "level " << l;
  EXPECT_LT (statistics.back ().mean_size, 0.35 * statistics[statistics.size () - 2].mean_size);
}

INSTANTIATE_TEST_SUITE_P (Bases, SynthesisBasisOfBasis, ::testing::Values (WaveletBasis::Linear, WaveletBasis::Cubic),
                          [] (const ::testing::TestParamInfo<WaveletBasis>& info) { return toString (info.param); });

TEST (SynthesisBasis, FinestLinearEdgeWaveletIsItsVertexMinusAnEighthOfEachParentHat)
{
  // psi_j = e_j - 1/8 (hat_p1 + hat_p2): the edge child moves by 1 and each interior parent gives
  // back 1/8, which the bilinear prediction spreads over the parent's hat (half on edge
  // neighbours, a quarter on face neighbours). 15 vertices in all.
  const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::regularGrid (9, 9, 2);
  const SynthesisBasis basis = SynthesisBasis::fromWavelet (LiftingWavelet (hierarchy, WaveletBasis::Linear));
  const GridLayout& grid = hierarchy->gridLayout ();
  const int edge_child = grid.finestVertex (16, 17);
  ASSERT_EQ (hierarchy->finest ().vertexKind (edge_child), VertexKind::EdgeChild);
  const auto hat = [] (int dr, int dc) {
    return std::max (0.0, 1.0 - std::abs (dr) / 2.0) * std::max (0.0, 1.0 - std::abs (dc) / 2.0);
  };
  Eigen::VectorXd expected = Eigen::VectorXd::Zero (basis.numVertices ());
  for (int r = 0; r < grid.finestRows (); ++r)
    for (int c = 0; c < grid.finestCols (); ++c)
      expected[grid.finestVertex (r, c)] = (r == 16 && c == 17 ? 1.0 : 0.0) - (hat (r - 16, c - 16) + hat (r - 16, c - 18)) / 8.0;
  EXPECT_EQ (basis.supportSize (edge_child), 15u);
  EXPECT_LT ((denseColumn (basis, edge_child) - expected).cwiseAbs ().maxCoeff (), 1e-15);
}

TEST (SynthesisBasis, RejectsMalformedCompressedRows)
{
  EXPECT_NO_THROW (SynthesisBasis (3, {0, 1, 3}, {0, 1, 2}, {1.0, 0.5, 0.5}));
  EXPECT_THROW (SynthesisBasis (3, {0, 1, 2}, {0, 1, 2}, {1.0, 0.5, 0.5}), InvalidInputError);  // last offset
  EXPECT_THROW (SynthesisBasis (3, {0, 2, 1, 3}, {0, 1, 2}, {1.0, 0.5, 0.5}), InvalidInputError);  // decreasing
  EXPECT_THROW (SynthesisBasis (2, {0, 1, 3}, {0, 1, 2}, {1.0, 0.5, 0.5}), InvalidInputError);  // vertex range
  EXPECT_THROW (SynthesisBasis (3, {0, 1, 3}, {0, 2, 1}, {1.0, 0.5, 0.5}), InvalidInputError);  // not ascending
  EXPECT_THROW (SynthesisBasis (3, {0, 1, 3}, {0, 1, 2}, {1.0, NAN, 0.5}), InvalidInputError);
  EXPECT_THROW (SynthesisBasis (3, {0, 1, 3}, {0, 1, 2}, {1.0, 0.5}), InvalidInputError);
  const SynthesisBasis basis (3, {0, 1, 3}, {0, 1, 2}, {1.0, 0.5, 0.5});
  EXPECT_THROW (basis.synthesise (Eigen::MatrixXd::Zero (3, 1)), InvalidInputError);
  const Eigen::MatrixXd out = basis.synthesise ((Eigen::MatrixXd (2, 1) << 2.0, 4.0).finished ());
  EXPECT_EQ (out, (Eigen::MatrixXd (3, 1) << 2.0, 2.0, 2.0).finished ());
}
