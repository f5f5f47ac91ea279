#include "fitting/small_model.h"

#include "fitting/bi_laplacian_smoothing_residual.h"
#include "fitting/landmark_residual.h"
#include "fitting/point_to_plane_residual.h"
#include "fitting/projected_synthesis_patch.h"
#include "fitting/temporal_residual.h"

#include <pcl/mlwave/common/exceptions.h>

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <gtest/gtest.h>

using namespace pcl::mlwave;
using namespace fitting_test;

namespace {
struct Fixture
{
  MultilinearWaveletModel model = smallModel ();
  VertexCoefficientMap map {model};
  Eigen::MatrixXd identity, expression;
  SimilarityTransform similarity;

  Fixture ()
  {
    randomWeights (model, 0.7, 11, identity, expression);
    similarity.scale = 1.3;
    similarity.rotation = Eigen::AngleAxisd (0.4, Eigen::Vector3d (1, 2, -1).normalized ()).toRotationMatrix ();
    similarity.translation = Eigen::Vector3d (5, -8, 20);
  }

  Eigen::Matrix3Xd face () const { return model.synthesise (identity, expression); }
};

/** Probes \a cost against central differences at the fixture's weights. GradientChecker's own verdict is
  * entrywise relative, which flags entries that cancel to ~1e-18 in stencils; compare against the largest
  * derivative instead. */
void
expectJacobiansMatchNumericDifferences (const ceres::CostFunction& cost, const SynthesisedPoint& point, Fixture& f)
{
  Eigen::MatrixXd joint (f.identity.rows () + f.expression.rows (), f.identity.cols ());
  joint << f.identity, f.expression;
  const std::vector<double*> blocks = point.layout () == SynthesisedPoint::BlockLayout::Joint
                                        ? point.parameterBlocks (joint)
                                        : point.parameterBlocks (f.identity, f.expression);
  ceres::NumericDiffOptions options;
  options.relative_step_size = 1e-6;
  const std::vector<const ceres::Manifold*>* euclidean = nullptr;
  const ceres::GradientChecker checker (&cost, euclidean, options);
  ceres::GradientChecker::ProbeResults results;
  checker.Probe (blocks.data (), 1e-6, &results);
  ASSERT_TRUE (results.return_value);
  ASSERT_EQ (results.jacobians.size (), blocks.size ());
  double largest = 0.0, worst = 0.0;
  for (std::size_t b = 0; b < blocks.size (); ++b) {
    largest = std::max (largest, results.numeric_jacobians[b].cwiseAbs ().maxCoeff ());
    worst = std::max (worst, (results.jacobians[b] - results.numeric_jacobians[b]).cwiseAbs ().maxCoeff ());
  }
  EXPECT_GT (largest, 1e-3);  // the check saw real derivatives
  EXPECT_LT (worst, 1e-7 * largest) << "largest derivative " << largest;
}

Eigen::VectorXd
evaluate (const ceres::CostFunction& cost, const SynthesisedPoint& point, Fixture& f)
{
  const std::vector<double*> blocks = point.parameterBlocks (f.identity, f.expression);
  Eigen::VectorXd residuals (cost.num_residuals ());
  EXPECT_TRUE (cost.Evaluate (blocks.data (), residuals.data (), nullptr));
  return residuals;
}

const std::vector<GridWeight> kLandmark {{4 * 13 + 5, 0.5}, {4 * 13 + 6, 0.3}, {5 * 13 + 5, 0.2}};
} // namespace

TEST (VertexCoefficientMap, SynthesisedVerticesAndLandmarksMatchTheModelsSynthesis)
{
  Fixture f;
  const Eigen::Matrix3Xd face = f.face ();
  for (int g : {0, 12, 40, 58, 116}) {
    const SynthesisedPoint point (f.model, f.map, {{g, 1.0}});
    EXPECT_LT ((point.value (f.identity, f.expression) - face.col (g)).norm (), 1e-10) << "vertex " << g;
  }
  const SynthesisedPoint landmark (f.model, f.map, kLandmark);
  const Eigen::Vector3d expected = 0.5 * face.col (57) + 0.3 * face.col (58) + 0.2 * face.col (70);
  EXPECT_LT ((landmark.value (f.identity, f.expression) - expected).norm (), 1e-10);
  // Every coefficient whose support covers a vertex appears, and nothing else.
  const std::vector<CoefficientContribution> one = f.map.contributions ({{58, 1.0}});
  const SynthesisBasis& basis = f.model.getSynthesisBasis ();
  const int h = f.model.gridToHierarchy ()[58];
  int covering = 0;
  for (int c = 0; c < basis.numCoefficients (); ++c) {
    const IndexSpan support = basis.supportVertices (c);
    covering += std::binary_search (support.begin (), support.end (), h) ? 1 : 0;
  }
  EXPECT_EQ (static_cast<int> (one.size ()), covering);
  EXPECT_THROW (f.map.contributions ({{117, 1.0}}), InvalidInputError);
  // The whole shape gathered by vertex equals the model's scatter synthesis bit for bit, on any thread count.
  const Eigen::Matrix3Xd values = f.model.coefficientsFor (f.identity, f.expression).transpose ();
  EXPECT_EQ (f.map.synthesise (values, 1), face);
  EXPECT_EQ (f.map.synthesise (values, 3), face);
}

TEST (BiLaplacianStencil, AnnihilatesAffineFunctionsAndMatchesTheDoubleUmbrella)
{
  const FaceTemplate::Ptr face_template = smallTemplate ();
  const GridSize& grid = face_template->grid ();
  const int g = static_cast<int> (grid.index (4, 6));
  const std::vector<GridWeight> stencil = biLaplacianStencil (*face_template, g);
  ASSERT_EQ (stencil.size (), 25u);
  double sum = 0.0, affine = 0.0, quartic = 0.0;
  for (const GridWeight& w : stencil) {
    sum += w.weight;
    const double r = grid.rowOf (w.vertex) - 4.0, c = grid.colOf (w.vertex) - 6.0;
    affine += w.weight * (3.0 * r - 2.0 * c + 7.0);
    quartic += w.weight * r * r * r * r;
  }
  EXPECT_NEAR (sum, 0.0, 1e-14);
  EXPECT_NEAR (affine, 0.0, 1e-12);
  // For f depending on the row only, the 8-neighbour umbrella is U f (r) = (3 f (r-1) + 2 f (r) + 3 f (r+1)) / 8 - f (r);
  // applying it twice to r^4 by hand must give the stencil's value (nonzero: r^4 is not biharmonic).
  auto umbrella = [] (auto&& fn, double r) { return (3 * fn (r - 1) + 2 * fn (r) + 3 * fn (r + 1)) / 8.0 - fn (r); };
  auto f4 = [] (double r) { return r * r * r * r; };
  auto u1 = [&] (double r) { return umbrella (f4, r); };
  EXPECT_GT (std::abs (quartic), 0.1);
  EXPECT_NEAR (quartic, umbrella (u1, 0.0), 1e-12);
}

TEST (BiLaplacianStencil, SkipsBorderAndMaskedNeighbourhoods)
{
  std::vector<std::uint8_t> mask (117, 0);
  mask[static_cast<std::size_t> (6 * 13 + 9)] = 1;
  const FaceTemplate::Ptr face_template = smallTemplate (mask);
  const GridSize& grid = face_template->grid ();
  EXPECT_TRUE (biLaplacianStencil (*face_template, static_cast<int> (grid.index (1, 5))).empty ());  // neighbour on the border
  EXPECT_FALSE (biLaplacianStencil (*face_template, static_cast<int> (grid.index (2, 5))).empty ());
  EXPECT_TRUE (biLaplacianStencil (*face_template, static_cast<int> (grid.index (5, 8))).empty ());  // next to the masked vertex
  EXPECT_TRUE (biLaplacianStencil (*face_template, static_cast<int> (grid.index (6, 9))).empty ());  // masked itself
  EXPECT_FALSE (biLaplacianStencil (*face_template, static_cast<int> (grid.index (4, 8))).empty ());  // two away
}

TEST (LandmarkResidual, ValueIsTheWeightedSimilarityResidualAndJacobiansMatch)
{
  Fixture f;
  const SynthesisedPoint landmark (f.model, f.map, kLandmark);
  const Eigen::Vector3d target (1, 2, 3);
  const LandmarkResidual cost (landmark, f.similarity, target, 4.0);
  const Eigen::Vector3d x = landmark.value (f.identity, f.expression);
  EXPECT_LT ((evaluate (cost, landmark, f) - 2.0 * (f.similarity.apply (x) - target)).norm (), 1e-10);
  EXPECT_EQ (cost.parameter_block_sizes ().size (), 2 * static_cast<std::size_t> (landmark.numContributions ()));
  expectJacobiansMatchNumericDifferences (cost, landmark, f);
}

TEST (PointToPlaneResidual, MeasuresAlongTheNormalOnlyAndJacobiansMatch)
{
  Fixture f;
  const SynthesisedPoint vertex (f.model, f.map, {{60, 1.0}});
  const Eigen::Vector3d y = f.similarity.apply (vertex.value (f.identity, f.expression));
  const Eigen::Vector3d normal (0, 0, 2);
  // A target moved within the tangent plane costs nothing; along the normal it costs the distance.
  EXPECT_NEAR (evaluate (PointToPlaneResidual (vertex, f.similarity, y + Eigen::Vector3d (3, -4, 0), normal), vertex, f)[0], 0.0, 1e-10);
  EXPECT_NEAR (evaluate (PointToPlaneResidual (vertex, f.similarity, y + Eigen::Vector3d (0, 0, 1.5), normal, 9.0), vertex, f)[0], -4.5, 1e-10);
  expectJacobiansMatchNumericDifferences (PointToPlaneResidual (vertex, f.similarity, y + Eigen::Vector3d (1, 1, 1), Eigen::Vector3d (1, -2, 3)), vertex, f);
  EXPECT_THROW (PointToPlaneResidual (vertex, f.similarity, y, Eigen::Vector3d::Zero ()), InvalidInputError);
}

TEST (SynthesisedPoint, TheJointBlockLayoutGivesTheSameValueAndMatchingJacobians)
{
  Fixture f;
  const std::vector<CoefficientContribution> contributions = f.map.contributions ({{60, 0.7}, {61, 0.3}});
  const SynthesisedPoint separate (f.model, contributions);
  const SynthesisedPoint joint (f.model, contributions, SynthesisedPoint::BlockLayout::Joint);
  EXPECT_EQ (joint.parameterBlockSizes (), std::vector<int> (contributions.size (), 6));
  Eigen::MatrixXd weights (6, f.identity.cols ());
  weights << f.identity, f.expression;
  const std::vector<double*> blocks = joint.parameterBlocks (weights);
  const Eigen::Matrix<double, Eigen::Dynamic, 3> none (0, 3);
  EXPECT_LT ((joint.evaluate (blocks.data (), none, nullptr) - separate.value (f.identity, f.expression)).norm (), 1e-12);
  EXPECT_THROW (joint.parameterBlocks (f.identity, f.expression), InvalidInputError);
  EXPECT_THROW (separate.parameterBlocks (weights), InvalidInputError);
  const Eigen::Vector3d y = f.similarity.apply (separate.value (f.identity, f.expression));
  expectJacobiansMatchNumericDifferences (PointToPlaneResidual (joint, f.similarity, y + Eigen::Vector3d (1, 1, 1),
                                                                Eigen::Vector3d (1, -2, 3)), joint, f);
  expectJacobiansMatchNumericDifferences (LandmarkResidual (joint, f.similarity, y), joint, f);
}

TEST (ProjectedSynthesisPatch, StacksItsMembersResidualsAndJacobiansExactly)
{
  Fixture f;
  // Three grid vertices restricted to one coefficient set (the union of their coefficients), as the level
  // problems see them, with different weights: a point-to-plane, a point-to-point and a temporal member.
  std::vector<CoefficientContribution> shared = f.map.contributions ({{60, 1.0}, {61, 1.0}, {73, 1.0}});
  ASSERT_GE (shared.size (), 3u);
  std::vector<std::unique_ptr<fitting_detail::ProjectedSynthesisCost>> members;
  std::vector<SynthesisedPoint> points;
  for (int m = 0; m < 3; ++m) {
    std::vector<CoefficientContribution> weighted = shared;
    for (std::size_t k = 0; k < weighted.size (); ++k)
      weighted[k].weight = 0.2 + 0.3 * m + 0.1 * static_cast<double> (k % 4);
    points.emplace_back (f.model, weighted, SynthesisedPoint::BlockLayout::Joint);
  }
  members.push_back (std::make_unique<PointToPlaneResidual> (points[0], f.similarity, Eigen::Vector3d (1, 2, 3),
                                                             Eigen::Vector3d (0.2, -1, 0.5), 2.0));
  members.push_back (std::make_unique<PointToPointResidual> (points[1], f.similarity, Eigen::Vector3d (-4, 0, 9), 0.5));
  members.push_back (std::make_unique<TemporalResidual> (points[2], Eigen::Vector3d (3, 3, -1), 7.0));
  const fitting_detail::ProjectedSynthesisPatch patch (f.model, members);
  ASSERT_EQ (patch.num_residuals (), 7);
  ASSERT_EQ (patch.numMembers (), 3);
  Eigen::MatrixXd joint (6, f.identity.cols ());
  joint << f.identity, f.expression;
  const std::vector<double*> blocks = points[0].parameterBlocks (joint);
  const int k_count = static_cast<int> (blocks.size ());
  Eigen::VectorXd residuals (7);
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>> jacobians (k_count, Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> (7, 6));
  std::vector<double*> jacobian_pointers;
  for (auto& j : jacobians)
    jacobian_pointers.push_back (j.data ());
  ASSERT_TRUE (patch.Evaluate (blocks.data (), residuals.data (), jacobian_pointers.data ()));
  int row = 0;
  for (const auto& member : members) {
    const int rows = member->num_residuals ();
    Eigen::VectorXd expected (rows);
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>> member_jacobians (
      k_count, Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> (rows, 6));
    std::vector<double*> pointers;
    for (auto& j : member_jacobians)
      pointers.push_back (j.data ());
    ASSERT_TRUE (member->Evaluate (blocks.data (), expected.data (), pointers.data ()));
    EXPECT_LT ((residuals.segment (row, rows) - expected).cwiseAbs ().maxCoeff (), 1e-12 * (1.0 + expected.norm ()));
    for (int k = 0; k < k_count; ++k)
      EXPECT_LT ((jacobians[k].middleRows (row, rows) - member_jacobians[k]).cwiseAbs ().maxCoeff (),
                 1e-12 * (1.0 + member_jacobians[k].norm ()));
    row += rows;
  }
  // The residual values alone (no Jacobians) agree too, and the Jacobians match numeric differences.
  Eigen::VectorXd values_only (7);
  ASSERT_TRUE (patch.Evaluate (blocks.data (), values_only.data (), nullptr));
  EXPECT_LT ((values_only - residuals).cwiseAbs ().maxCoeff (), 1e-14 * (1.0 + residuals.norm ()));
  expectJacobiansMatchNumericDifferences (patch, points[0], f);
  {
    // Reading the coefficients' values and derivatives from a CoefficientTable (refreshed once per evaluation, as
    // the level problems do) gives the same residuals and Jacobians bit for bit; a stale table gives others, so the
    // patch does read it; a coefficient the table does not hold is refused.
    fitting_detail::CoefficientTable table (f.model, joint, 0, f.model.numCoefficients (), 2);
    table.update ();
    const fitting_detail::ProjectedSynthesisPatch tabled (f.model, members, &table);
    Eigen::VectorXd tabled_residuals (7);
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>> tabled_jacobians (
      k_count, Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> (7, 6));
    std::vector<double*> tabled_pointers;
    for (auto& j : tabled_jacobians)
      tabled_pointers.push_back (j.data ());
    ASSERT_TRUE (tabled.Evaluate (blocks.data (), tabled_residuals.data (), tabled_pointers.data ()));
    EXPECT_EQ (tabled_residuals, residuals);
    for (int k = 0; k < k_count; ++k)
      EXPECT_EQ (tabled_jacobians[k], jacobians[k]) << k;
    joint.col (shared.front ().coefficient) *= 1.1;
    Eigen::VectorXd stale (7), fresh (7), direct (7);
    ASSERT_TRUE (tabled.Evaluate (blocks.data (), stale.data (), nullptr));
    EXPECT_EQ (stale, residuals);
    table.PrepareForEvaluation (false, true);
    ASSERT_TRUE (tabled.Evaluate (blocks.data (), fresh.data (), nullptr));
    ASSERT_TRUE (patch.Evaluate (blocks.data (), direct.data (), nullptr));
    EXPECT_EQ (fresh, direct);
    EXPECT_GT ((fresh - residuals).norm (), 1e-6);
    joint.col (shared.front ().coefficient) /= 1.1;
    fitting_detail::CoefficientTable partial (f.model, joint, shared.front ().coefficient + 1, f.model.numCoefficients (), 1);
    EXPECT_THROW ((fitting_detail::ProjectedSynthesisPatch {f.model, members, &partial}), InvalidInputError);
  }
  // Members whose points are descriptions (no copies of the model's data, as the level solver builds them) make
  // the same patch; a description alone cannot be evaluated.
  std::vector<std::unique_ptr<fitting_detail::ProjectedSynthesisCost>> described;
  described.push_back (std::make_unique<TemporalResidual> (
    SynthesisedPoint::description (f.model, shared, SynthesisedPoint::BlockLayout::Joint), Eigen::Vector3d (3, 3, -1), 7.0));
  EXPECT_FALSE (described.front ()->point ().hasModelData ());
  EXPECT_THROW (described.front ()->point ().value (f.identity, f.expression), MlwException);
  std::vector<std::unique_ptr<fitting_detail::ProjectedSynthesisCost>> full;
  full.push_back (std::make_unique<TemporalResidual> (SynthesisedPoint (f.model, shared, SynthesisedPoint::BlockLayout::Joint),
                                                      Eigen::Vector3d (3, 3, -1), 7.0));
  Eigen::Vector3d from_description, from_full;
  ASSERT_TRUE ((fitting_detail::ProjectedSynthesisPatch {f.model, described}).Evaluate (blocks.data (), from_description.data (), nullptr));
  ASSERT_TRUE (full.front ()->Evaluate (blocks.data (), from_full.data (), nullptr));
  EXPECT_LT ((from_description - from_full).norm (), 1e-12 * (1.0 + from_full.norm ()));
  // Members over different coefficients cannot share a patch.
  members.push_back (std::make_unique<PointToPointResidual> (
    SynthesisedPoint (f.model, f.map.contributions ({{33, 1.0}}), SynthesisedPoint::BlockLayout::Joint), f.similarity,
    Eigen::Vector3d::Zero ()));
  EXPECT_THROW ((fitting_detail::ProjectedSynthesisPatch {f.model, members}), InvalidInputError);
}

TEST (PointToPointResidual, ValueAndJacobiansMatch)
{
  Fixture f;
  const SynthesisedPoint vertex (f.model, f.map, {{33, 1.0}});
  const Eigen::Vector3d target (4, 4, 4);
  const PointToPointResidual cost (vertex, f.similarity, target, 0.25);
  EXPECT_LT ((evaluate (cost, vertex, f) - 0.5 * (f.similarity.apply (vertex.value (f.identity, f.expression)) - target)).norm (), 1e-10);
  expectJacobiansMatchNumericDifferences (cost, vertex, f);
  EXPECT_THROW (PointToPointResidual (vertex, f.similarity, target, -1.0), InvalidInputError);
}

TEST (BiLaplacianSmoothingResidual, IsTheDoubleUmbrellaOfTheFaceAndJacobiansMatch)
{
  Fixture f;
  const int g = 4 * 13 + 6;
  const auto cost = BiLaplacianSmoothingResidual::atVertex (f.model, f.map, g, 100.0);
  ASSERT_TRUE (cost);
  const Eigen::Matrix3Xd face = f.face ();
  Eigen::Vector3d expected = Eigen::Vector3d::Zero ();
  for (const GridWeight& w : biLaplacianStencil (f.model.getFaceTemplate (), g))
    expected += w.weight * face.col (w.vertex);
  EXPECT_GT (expected.norm (), 1e-3);  // the synthetic face is curved here
  EXPECT_LT ((evaluate (*cost, cost->point (), f) - 10.0 * expected).norm (), 1e-9);
  expectJacobiansMatchNumericDifferences (*cost, cost->point (), f);
  EXPECT_FALSE (BiLaplacianSmoothingResidual::atVertex (f.model, f.map, 13 + 1, 100.0));  // border neighbourhood
}

TEST (TemporalResidual, PenalisesMotionFromThePreviousFrameAndJacobiansMatch)
{
  Fixture f;
  const SynthesisedPoint vertex (f.model, f.map, {{71, 1.0}});
  const Eigen::Vector3d x = vertex.value (f.identity, f.expression);
  EXPECT_LT (evaluate (TemporalResidual (vertex, x), vertex, f).norm (), 1e-12);
  const TemporalResidual cost (vertex, x - Eigen::Vector3d (1, 0, -2), 4.0);
  EXPECT_LT ((evaluate (cost, vertex, f) - Eigen::Vector3d (2, 0, -4)).norm (), 1e-10);
  expectJacobiansMatchNumericDifferences (cost, vertex, f);
}

namespace {
/** Landmarks at every other grid vertex plus two interpolated ones. */
std::vector<std::vector<GridWeight>>
testLandmarks ()
{
  std::vector<std::vector<GridWeight>> landmarks;
  for (int r = 0; r < 9; r += 2)
    for (int c = 0; c < 13; c += 2)
      landmarks.push_back ({{r * 13 + c, 1.0}});
  landmarks.push_back (kLandmark);
  landmarks.push_back ({{3 * 13 + 3, 0.25}, {3 * 13 + 4, 0.25}, {4 * 13 + 3, 0.25}, {4 * 13 + 4, 0.25}});
  return landmarks;
}

/** Solves for the identity weights of the level-0 coefficients from exact landmarks of the face of \a truth_*;
  * every other block is held at the truth. */
struct LandmarkProblem
{
  Fixture f;
  Eigen::MatrixXd truth_identity, truth_expression;
  int level0_end = 0;
  ceres::Solver::Summary summary;

  void
  solve (const Eigen::MatrixXd& lower, const Eigen::MatrixXd& upper)
  {
    level0_end = f.model.getHierarchy ().coefficientEnd (0);
    const Eigen::Matrix3Xd face = f.model.synthesise (truth_identity, truth_expression);
    f.identity = truth_identity;
    f.expression = truth_expression;
    f.identity.leftCols (level0_end) = f.model.getCoefficients ().identity_mean.leftCols (level0_end);  // start at the box centre
    ceres::Problem problem;
    for (const auto& landmark : testLandmarks ()) {
      const SynthesisedPoint point (f.model, f.map, landmark);
      Eigen::Vector3d x = Eigen::Vector3d::Zero ();
      for (const GridWeight& w : landmark)
        x += w.weight * face.col (w.vertex);
      std::vector<double*> blocks = point.parameterBlocks (f.identity, f.expression);
      problem.AddResidualBlock (new LandmarkResidual (point, f.similarity, f.similarity.apply (x)), nullptr, blocks);
    }
    const int n = f.model.numCoefficients ();
    for (int c = 0; c < n; ++c) {
      problem.SetParameterBlockConstant (f.expression.col (c).data ());
      if (c >= level0_end) {
        problem.SetParameterBlockConstant (f.identity.col (c).data ());
        continue;
      }
      for (int j = 0; j < f.model.identityRank (); ++j) {
        problem.SetParameterLowerBound (f.identity.col (c).data (), j, lower (j, c));
        problem.SetParameterUpperBound (f.identity.col (c).data (), j, upper (j, c));
      }
    }
    ceres::Solver::Options options;
    options.minimizer_type = ceres::TRUST_REGION;
    options.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = 200;
    options.function_tolerance = 1e-16;
    options.gradient_tolerance = 1e-16;
    options.parameter_tolerance = 1e-14;
    options.logging_type = ceres::SILENT;
    ceres::Solve (options, &problem, &summary);
  }
};
} // namespace

TEST (LandmarkFitting, RecoversLevel0CoefficientsAndIdentifiableWeightsFromExactLandmarks)
{
  LandmarkProblem p;
  randomWeights (p.f.model, 0.5, 21, p.truth_identity, p.truth_expression);
  const auto& c = p.f.model.getCoefficients ();
  p.solve (c.identity_mean.array () - 3.0 * c.identity_stddev.array (), c.identity_mean.array () + 3.0 * c.identity_stddev.array ());
  ASSERT_TRUE (p.summary.IsSolutionUsable ()) << p.summary.BriefReport ();
  ASSERT_EQ (p.level0_end, 12);
  EXPECT_LT (p.summary.final_cost, 1e-16);
  // s_c is bilinear, so the identity weights are determined only modulo the null space of ds/dw2: compare the
  // coefficient values for all, and the weights themselves where ds/dw2 is well conditioned.
  int identifiable = 0;
  for (int k = 0; k < 12; ++k) {
    Eigen::Vector3d fitted, truth;
    Eigen::Matrix3Xd jacobian;
    p.f.model.evaluateCoefficient (k, p.f.identity.col (k), p.f.expression.col (k), fitted);
    p.f.model.evaluateCoefficient (k, p.truth_identity.col (k), p.truth_expression.col (k), truth, &jacobian);
    EXPECT_LT ((fitted - truth).norm (), 1e-8) << "coefficient " << k;
    const Eigen::Vector3d singular = Eigen::JacobiSVD<Eigen::Matrix3d> (jacobian).singularValues ();
    if (singular[2] > 1e-2 * singular[0]) {
      ++identifiable;
      EXPECT_LT ((p.f.identity.col (k) - p.truth_identity.col (k)).cwiseAbs ().maxCoeff (), 1e-6) << "coefficient " << k;
      EXPECT_GT ((c.identity_mean.col (k) - p.truth_identity.col (k)).cwiseAbs ().maxCoeff (), 1e-2);  // the start was wrong
    }
  }
  EXPECT_GE (identifiable, 4) << identifiable << " of 12 coefficients have well-conditioned ds/dw2";
}

TEST (LandmarkFitting, RespectsTheBoundsWhenTheTargetLiesOutside)
{
  LandmarkProblem p;
  randomWeights (p.f.model, 0.3, 22, p.truth_identity, p.truth_expression);
  const auto& c = p.f.model.getCoefficients ();
  const Eigen::MatrixXd lower = c.identity_mean.array () - c.identity_stddev.array ();
  const Eigen::MatrixXd upper = c.identity_mean.array () + c.identity_stddev.array ();
  // Coefficient 5's first identity weight lies far above its box; everything else inside it.
  p.truth_identity.leftCols (12) = p.truth_identity.leftCols (12).cwiseMax (lower.leftCols (12)).cwiseMin (upper.leftCols (12));
  p.truth_identity (0, 5) = upper (0, 5) + 3.0 * c.identity_stddev (0, 5);
  p.solve (lower, upper);
  ASSERT_TRUE (p.summary.IsSolutionUsable ()) << p.summary.BriefReport ();
  for (int k = 0; k < 12; ++k)
    for (int j = 0; j < 3; ++j) {
      EXPECT_GE (p.f.identity (j, k), lower (j, k) - 1e-12);
      EXPECT_LE (p.f.identity (j, k), upper (j, k) + 1e-12);
    }
  EXPECT_NEAR (p.f.identity (0, 5), upper (0, 5), 1e-6);  // pressed against its bound
  EXPECT_GT (p.summary.final_cost, 1e-6);                  // so the landmarks cannot be met exactly
}
