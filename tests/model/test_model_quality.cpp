// Model quality metrics on data with known answers: distances, compactness, the bilinear solvers, and
// the whole evaluation on exact low-rank and one-shape databases.
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/model/model_quality.h>
#include "model/model_quality_solvers.h"

#include "model/model_test_support.h"

#include <Eigen/QR>
#include <gtest/gtest.h>

#include <random>
#include <sstream>

using namespace pcl::mlwave;
using test::SmallDomain;

namespace {
Eigen::MatrixXd
randomMatrix (Eigen::Index rows, Eigen::Index cols, unsigned seed)
{
  std::mt19937 rng (seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m (rows, cols);
  for (Eigen::Index k = 0; k < m.size (); ++k)
    m.data ()[k] = normal (rng);
  return m;
}

/** The products w2 (x) w3 as a linear map of w2 for fixed w3, built explicitly. */
Eigen::MatrixXd
identityKronecker (int m2, const Eigen::VectorXd& w3)
{
  const Eigen::Index m3 = w3.size ();
  Eigen::MatrixXd k = Eigen::MatrixXd::Zero (m2 * m3, m2);
  for (int a = 0; a < m2; ++a)
    k.block (a * m3, a, m3, 1) = w3;
  return k;
}

QualityOptions
smallOptions ()
{
  QualityOptions options;
  options.held_out_identities = 2;
  options.specificity_samples = 4;
  options.global.variance_fraction = 1.0;
  options.threads = 2;
  return options;
}
} // namespace

TEST (ModelQuality, MeanVertexDistanceCountsUnmaskedVerticesOnly)
{
  Eigen::Matrix3Xd a = Eigen::Matrix3Xd::Zero (3, 4), b = a;
  b.col (0) << 3, 4, 0;
  b.col (1) << 0, 0, 1;
  b.col (3) << 100, 0, 0;
  EXPECT_DOUBLE_EQ (meanVertexDistance (a, b, {0, 0, 0, 1}), 2.0);  // (5 + 1 + 0) / 3
  EXPECT_DOUBLE_EQ (meanVertexDistance (a, b, {}), 26.5);
  EXPECT_THROW (meanVertexDistance (a, b, {0, 0}), InvalidInputError);
}

TEST (ModelQuality, NearestShapeDistanceFindsTheClosestTrainingShape)
{
  Eigen::MatrixXd shapes (3, 9);  // three shapes of 3 vertices
  for (int s = 0; s < 3; ++s)
    shapes.middleCols (3 * s, 3) = Eigen::MatrixXd::Constant (3, 3, 10.0 * s);
  Eigen::Matrix3Xd face = Eigen::Matrix3Xd::Constant (3, 3, 9.0);  // nearest: shape 1, distance sqrt (3)
  EXPECT_NEAR (nearestShapeDistance (face, shapes, {}), std::sqrt (3.0), 1e-12);
  face = shapes.middleCols (6, 3).transpose ();
  EXPECT_EQ (nearestShapeDistance (face, shapes, {}), 0.0);
  face.col (1) << 1e6, 0, 0;
  EXPECT_EQ (nearestShapeDistance (face, shapes, {0, 1, 0}), 0.0);
}

TEST (ModelQuality, CumulativeVarianceFractionOfAKnownSpectrum)
{
  const Eigen::VectorXd cumulative = cumulativeVarianceFraction (Eigen::Vector4d (4, 3, 2, 1));
  EXPECT_NEAR (cumulative[0], 0.4, 1e-15);
  EXPECT_NEAR (cumulative[1], 0.7, 1e-15);
  EXPECT_NEAR (cumulative[2], 0.9, 1e-15);
  EXPECT_EQ (cumulative[3], 1.0);
  EXPECT_EQ (cumulativeVarianceFraction (Eigen::Vector2d::Zero ()), Eigen::Vector2d::Ones ());
}

TEST (ModelQuality, SolveQuadraticIsExactUnconstrainedAndMeetsTheKktConditionsInABox)
{
  const Eigen::MatrixXd a = randomMatrix (8, 5, 1);
  const Eigen::MatrixXd h = a.transpose () * a;
  const Eigen::VectorXd g = randomMatrix (5, 1, 2) * 3.0;
  const Eigen::VectorXd free = solveQuadratic (h, g);
  EXPECT_LT ((h * free - g).norm (), 1e-10 * g.norm ());
  const WeightBounds bounds {Eigen::VectorXd::Constant (5, -0.2), Eigen::VectorXd::Constant (5, 0.3)};
  const Eigen::VectorXd boxed = solveQuadratic (h, g, &bounds);
  const Eigen::VectorXd gradient = 2.0 * (h * boxed - g);
  int active = 0;
  for (int i = 0; i < 5; ++i) {
    ASSERT_GE (boxed[i], -0.2 - 1e-15);
    ASSERT_LE (boxed[i], 0.3 + 1e-15);
    if (boxed[i] <= -0.2 + 1e-12) {
      EXPECT_GE (gradient[i], -1e-8);
      ++active;
    }
    else if (boxed[i] >= 0.3 - 1e-12) {
      EXPECT_LE (gradient[i], 1e-8);
      ++active;
    }
    else
      EXPECT_NEAR (gradient[i], 0.0, 1e-8);
  }
  EXPECT_GT (active, 0);  // the box does bind here
  // A singular system gets the minimum-norm solution.
  Eigen::Matrix2d singular;
  singular << 1, 1, 1, 1;
  EXPECT_LT ((solveQuadratic (singular, Eigen::Vector2d (2, 2)) - Eigen::Vector2d (1, 1)).norm (), 1e-12);
}

TEST (ModelQuality, BoxedQuadraticEqualsTheBestOfAllActiveSets)
{
  // Brute force: every assignment of each coordinate to its lower bound, its upper bound or free.
  for (unsigned seed = 10; seed < 210; ++seed) {
    const int m = 4;
    const Eigen::MatrixXd a = randomMatrix (m + (seed % 3 == 0 ? -1 : 2), m, seed);  // some singular
    const Eigen::MatrixXd h = a.transpose () * a;
    const Eigen::VectorXd g = randomMatrix (m, 1, seed + 100) * 2.0;
    const WeightBounds bounds {-0.3 * Eigen::VectorXd::Ones (m), 0.2 * Eigen::VectorXd::Ones (m)};
    const auto objective = [&] (const Eigen::VectorXd& w) { return w.dot (h * w) - 2.0 * g.dot (w); };
    double best = std::numeric_limits<double>::infinity ();
    for (int code = 0; code < 81; ++code) {
      std::vector<int> state (m);
      for (int i = 0, c = code; i < m; ++i, c /= 3)
        state[i] = c % 3;  // 0 lower, 1 upper, 2 free
      Eigen::VectorXd w (m);
      std::vector<int> free;
      for (int i = 0; i < m; ++i) {
        w[i] = state[i] == 0 ? bounds.lower[i] : bounds.upper[i];
        if (state[i] == 2)
          free.push_back (i);
      }
      if (!free.empty ()) {
        Eigen::MatrixXd hf (free.size (), free.size ());
        Eigen::VectorXd rf (free.size ());
        for (std::size_t p = 0; p < free.size (); ++p) {
          rf[p] = g[free[p]];
          for (int j = 0; j < m; ++j)
            if (state[j] != 2)
              rf[p] -= h (free[p], j) * w[j];
          for (std::size_t q = 0; q < free.size (); ++q)
            hf (p, q) = h (free[p], free[q]);
        }
        const Eigen::VectorXd x = hf.completeOrthogonalDecomposition ().solve (rf);
        for (std::size_t p = 0; p < free.size (); ++p)
          w[free[p]] = x[p];
      }
      if ((w.array () >= bounds.lower.array () - 1e-12).all () && (w.array () <= bounds.upper.array () + 1e-12).all ())
        best = std::min (best, objective (w));
    }
    const Eigen::VectorXd solved = solveQuadratic (h, g, &bounds);
    EXPECT_TRUE ((solved.array () >= bounds.lower.array ()).all () && (solved.array () <= bounds.upper.array ()).all ());
    EXPECT_NEAR (objective (solved), best, 1e-9 * (1.0 + std::abs (best))) << "seed " << seed;
  }
}

TEST (ModelQuality, BilinearSystemsEqualTheirExplicitKroneckerForms)
{
  const int m2 = 3, m3 = 2, d1 = 7;
  const Eigen::MatrixXd core = randomMatrix (d1, m2 * m3, 3);
  const Eigen::VectorXd residual = randomMatrix (d1, 1, 4);
  const Eigen::MatrixXd gram = core.transpose () * core;
  const Eigen::VectorXd rhs = core.transpose () * residual;
  const Eigen::Vector2d w3 (0.7, -1.3);
  const Eigen::Vector3d w2 (0.2, 0.5, -0.4);
  Eigen::MatrixXd h;
  Eigen::VectorXd g;
  identitySystem (gram, rhs, w3, h, g);
  const Eigen::MatrixXd k2 = core * identityKronecker (m2, w3);  // d1 x m2: the Jacobian in w2
  EXPECT_LT ((h - k2.transpose () * k2).norm (), 1e-12);
  EXPECT_LT ((g - k2.transpose () * residual).norm (), 1e-12);
  expressionSystem (gram, rhs, w2, h, g);
  Eigen::MatrixXd k3 (d1, m3);  // the Jacobian in w3
  for (int b = 0; b < m3; ++b) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero (m2 * m3);
    for (int a = 0; a < m2; ++a)
      x[a * m3 + b] = w2[a];
    k3.col (b) = core * x;
  }
  EXPECT_LT ((h - k3.transpose () * k3).norm (), 1e-12);
  EXPECT_LT ((g - k3.transpose () * residual).norm (), 1e-12);
}

TEST (ModelQuality, AlternatingLeastSquaresRecoversAnExactBilinearTarget)
{
  const int m2 = 3, m3 = 2;
  const Eigen::MatrixXd core = randomMatrix (20, m2 * m3, 5);
  const Eigen::Vector3d true2 (0.3, -0.2, 0.5);
  const Eigen::Vector2d true3 (0.6, 0.1);
  Eigen::VectorXd product (m2 * m3);
  Eigen::Map<Eigen::MatrixXd> (product.data (), m3, m2) = true3 * true2.transpose ();
  const Eigen::VectorXd target = core * product;
  Eigen::VectorXd w2 = Eigen::VectorXd::Constant (m2, 0.1), w3 = Eigen::Vector2d (0.5, 0.3);
  AlsOptions options;
  options.iterations = 200;
  const double objective = alternatingLeastSquares (core.transpose () * core, core.transpose () * target, w2, w3, options);
  EXPECT_NEAR (objective, -target.squaredNorm (), 1e-8 * target.squaredNorm ());
  Eigen::VectorXd fitted (m2 * m3);
  Eigen::Map<Eigen::MatrixXd> (fitted.data (), m3, m2) = w3 * w2.transpose ();
  EXPECT_LT ((core * fitted - target).norm (), 1e-5 * target.norm ());
}

TEST (ModelQuality, ModelsOfDataOfLowRankGeneralizeWithoutErrorInThatSpan)
{
  // Identity and expression codes of 2 dimensions (affine): every held-out identity is an affine
  // combination of the others, so each model reproduces its faces exactly.
  const SmallDomain domain;
  const int identities = 7, expressions = 4;
  Eigen::MatrixXd shapes = test::lowRankShapes (*domain.face_template, identities, expressions, 2, 1);
  QualityOptions options = smallOptions ();
  options.box_k = 1e6;  // a box too wide to bind: box = shape
  const QualityReport report =
    evaluateModelQuality (shapes, identities, expressions, domain.hierarchy, domain.face_template, options);
  ASSERT_EQ (report.models.size (), 3u);
  for (const ModelQuality& m : report.models) {
    SCOPED_TRACE (toString (m.model));
    ASSERT_TRUE (m.shape.available);
    EXPECT_LT (m.shape.max_mm, 1e-6);
    EXPECT_LT (m.box.max_mm, 1e-6);
    EXPECT_EQ (m.shape.per_identity_mm.size (), 2u);
    if (m.model != QualityModel::LocalWaveletPca) {
      ASSERT_TRUE (m.identity.available);
      EXPECT_LT (m.identity.max_mm, 1e-6);
    }
    else
      EXPECT_FALSE (m.identity.available);
  }
  // The global model found the data's ranks: 3 = 2 + 1 (affine) in each mode.
  EXPECT_EQ (report.models[1].truncation.substr (0, 6), "m2 = 3");
  EXPECT_EQ (report.models[1].weights_per_face, 6);
}

TEST (ModelQuality, TruncatedGlobalModelDoesNotGeneralizeToFullRankData)
{
  // The negative control of the test above: the same measurement does report errors.
  const SmallDomain domain;
  const int identities = 6, expressions = 4;
  Eigen::MatrixXd shapes = test::syntheticShapes (*domain.face_template, identities, expressions, 2);
  QualityOptions options = smallOptions ();
  options.models = {QualityModel::GlobalMultilinear};
  options.global.identity_rank = 2;
  options.global.expression_rank = 2;
  const QualityReport report =
    evaluateModelQuality (shapes, identities, expressions, domain.hierarchy, domain.face_template, options);
  const ModelQuality& global = report.models.at (0);
  EXPECT_GT (global.shape.mean_mm, 1e-3);
  EXPECT_GT (global.identity.mean_mm, 1e-3);
  EXPECT_GT (global.box.mean_mm, 1e-3);
  EXPECT_GT (global.specificity.mean_mm, 0.0);
}

TEST (ModelQuality, SpecificityOfAOneShapeDatabaseIsZero)
{
  const SmallDomain domain;
  const int identities = 4, expressions = 3;
  Eigen::MatrixXd shapes (domain.vertices (), 3 * identities * expressions);
  const Eigen::MatrixXd one = test::syntheticShapes (*domain.face_template, 1, 1, 3);
  for (int s = 0; s < identities * expressions; ++s)
    shapes.middleCols (3 * s, 3) = one;
  QualityOptions options = smallOptions ();
  for (WeightPrior prior : {WeightPrior::Gaussian, WeightPrior::Box}) {
    options.prior = prior;
    const QualityReport report =
      evaluateModelQuality (shapes, identities, expressions, domain.hierarchy, domain.face_template, options);
    for (const ModelQuality& m : report.models) {
      SCOPED_TRACE (toString (m.model));
      ASSERT_TRUE (m.specificity.available);
      EXPECT_EQ (m.specificity.samples, 4);
      EXPECT_LT (m.specificity.mean_mm, 1e-9);
      EXPECT_LT (m.shape.max_mm, 1e-9);
    }
  }
}

TEST (ModelQuality, CompactnessCurvesFollowTheDataRank)
{
  const SmallDomain domain;
  const int identities = 6, expressions = 4;
  Eigen::MatrixXd shapes = test::lowRankShapes (*domain.face_template, identities, expressions, 1, 4);
  QualityOptions options = smallOptions ();
  options.held_out_identities = 0;
  options.specificity_samples = 0;
  const QualityReport report =
    evaluateModelQuality (shapes, identities, expressions, domain.hierarchy, domain.face_template, options);
  // Affine codes of 1 dimension: two components per mode hold everything, for the global model and
  // for every coefficient of the wavelet model.
  for (int m : {0, 1}) {
    for (const CompactnessCurve& curve : report.models[m].compactness) {
      SCOPED_TRACE (toString (report.models[m].model) + " " + curve.mode);
      EXPECT_LT (curve.cumulative[0], 1.0 - 1e-6);
      EXPECT_NEAR (curve.cumulative[1], 1.0, 1e-9);
      EXPECT_EQ (curve.cumulative[curve.cumulative.size () - 1], 1.0);
    }
  }
  EXPECT_EQ (report.models[0].compactness[0].cumulative.size (), identities);
  EXPECT_EQ (report.models[1].compactness[1].cumulative.size (), expressions);
  const CompactnessCurve& pca = report.models[2].compactness.at (0);
  EXPECT_EQ (pca.cumulative.size (), 3);
  EXPECT_TRUE (pca.cumulative[0] <= pca.cumulative[1] && pca.cumulative[1] <= pca.cumulative[2]);
  EXPECT_NEAR (pca.cumulative[2], 1.0, 1e-12);
  EXPECT_FALSE (report.models[0].shape.available);
  EXPECT_FALSE (report.models[0].specificity.available);
}

TEST (ModelQuality, EvaluationLeavesTheDatabaseAsItFoundIt)
{
  const SmallDomain domain;
  const int identities = 5, expressions = 3;
  Eigen::MatrixXd shapes = test::syntheticShapes (*domain.face_template, identities, expressions, 5);
  const Eigen::MatrixXd original = shapes;
  QualityOptions options = smallOptions ();
  options.held_out_identities = 3;
  const QualityReport report =
    evaluateModelQuality (shapes, identities, expressions, domain.hierarchy, domain.face_template, options);
  EXPECT_TRUE (shapes == original);
  EXPECT_EQ (report.held_out_identities, 3);
  EXPECT_EQ (report.models[0].shape.per_identity_mm.size (), 3u);
}

TEST (ModelQuality, TablesListEveryModelWithItsFigures)
{
  const SmallDomain domain;
  const int identities = 5, expressions = 3;
  Eigen::MatrixXd shapes = test::syntheticShapes (*domain.face_template, identities, expressions, 6);
  const QualityReport report =
    evaluateModelQuality (shapes, identities, expressions, domain.hierarchy, domain.face_template, smallOptions ());
  const std::string csv = formatQualityCsv (report);
  std::istringstream lines (csv);
  std::string header, line;
  std::getline (lines, header);
  EXPECT_EQ (header.substr (0, 40), "model,truncation,weights_per_face,traini");
  int rows = 0;
  while (std::getline (lines, line)) {
    ++rows;
    EXPECT_NE (line.find (",5,3,2,4,gaussian,1.000"), std::string::npos) << line;
  }
  EXPECT_EQ (rows, 3);
  EXPECT_NE (csv.find ("local wavelet PCA,\"3 components per coefficient and expression\",351,"), std::string::npos);
  const std::string markdown = formatQualityMarkdown (report);
  EXPECT_NE (markdown.find ("| multilinear wavelet | m2 = 3, m3 = 3 per coefficient | 702 |"), std::string::npos);
  EXPECT_NE (markdown.find ("| n/a |"), std::string::npos);  // local PCA has no identity-level figure
  const std::string compactness = formatCompactnessCsv (report);
  EXPECT_EQ (compactness.substr (0, 39), "model,mode,components,cumulative_varian");
  EXPECT_NE (compactness.find ("local wavelet PCA,pca,3,1.000000000\n"), std::string::npos);
  // 5 + 3 (wavelet: min (identities, 3 expressions) and min (expressions, 3 identities)), 5 + 3 (global), 3 (PCA).
  EXPECT_EQ (std::count (compactness.begin (), compactness.end (), '\n'), 1 + 8 + 8 + 3);
}

TEST (ModelQuality, RejectsBadOptions)
{
  const SmallDomain domain;
  Eigen::MatrixXd shapes = test::syntheticShapes (*domain.face_template, 3, 2, 7);
  QualityOptions options = smallOptions ();
  options.box_k = -1.0;
  EXPECT_THROW (evaluateModelQuality (shapes, 3, 2, domain.hierarchy, domain.face_template, options), InvalidInputError);
  EXPECT_THROW (evaluateModelQuality (shapes, 2, 3, domain.hierarchy, domain.face_template, smallOptions ()),
                InvalidInputError);
  EXPECT_THROW (parseWeightPrior ("uniform"), InvalidInputError);
  EXPECT_EQ (parseWeightPrior ("box"), WeightPrior::Box);
}
