#include "../parallel_for.h"
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/model/global_multilinear_model.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

namespace {

/** Vertices per slab: 512 vertices x 2475 shapes of doubles is a 30 MB slab per thread. */
constexpr Eigen::Index kSlabVertices = 512;

using StridedMap = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

/** Rows [3 g0, 3 g1) of the centred d1 x samples data, vertex-interleaved, read from the grid layout. */
void
centredSlab (const Eigen::Ref<const Eigen::MatrixXd>& grid_shapes, const Eigen::VectorXd& mean, Eigen::Index g0,
             Eigen::Index g1, Eigen::MatrixXd& slab)
{
  const Eigen::Index vertices = g1 - g0, samples = grid_shapes.cols () / 3;
  slab.resize (3 * vertices, samples);
  for (Eigen::Index s = 0; s < samples; ++s)
    for (int k = 0; k < 3; ++k) {
      const auto column = grid_shapes.col (3 * s + k).segment (g0, vertices);
      double* out = slab.col (s).data () + k;
      const double* centre = mean.data () + 3 * g0 + k;
      for (Eigen::Index v = 0; v < vertices; ++v)
        out[3 * v] = column[v] - centre[3 * v];
    }
}

/** Runs \a work (slab begin, slab end, thread index) over all vertex slabs on \a threads threads. */
template <typename Work> void
forEachSlab (Eigen::Index vertices, unsigned threads, const Work& work)
{
  const Eigen::Index slabs = (vertices + kSlabVertices - 1) / kSlabVertices;
  detail::parallelForWorkers (slabs, threads, [&] (Eigen::Index b, unsigned t) {
    work (b * kSlabVertices, std::min (vertices, (b + 1) * kSlabVertices), t);
  });
}

/** Completes \a basis (orthonormal columns) to \a rank orthonormal columns, keeping the given ones. */
Eigen::MatrixXd
completeOrthonormal (const Eigen::MatrixXd& basis, Eigen::Index rank)
{
  const Eigen::Index n = basis.rows ();
  Eigen::MatrixXd candidates (n, basis.cols () + n);
  candidates << basis, Eigen::MatrixXd::Identity (n, n);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr (candidates);
  Eigen::MatrixXd q = qr.householderQ () * Eigen::MatrixXd::Identity (n, rank);
  q.leftCols (basis.cols ()) = basis;  // Householder QR may flip signs; keep the given columns exactly
  return q;
}

/** Leading \a rank eigenvectors of the Gram \a gram of an unfolding with \a unfolding_cols columns, and the
  * singular values of that unfolding (all, largest first); numerically null directions are completed
  * orthonormally, as MultilinearModel::train does. */
Eigen::MatrixXd
leadingEigenvectors (const Eigen::MatrixXd& gram, Eigen::Index unfolding_cols, Eigen::Index rank,
                     Eigen::VectorXd& singular_values)
{
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver (gram);
  const Eigen::VectorXd eigenvalues = solver.eigenvalues ().reverse ().cwiseMax (0.0);
  const Eigen::MatrixXd eigenvectors = solver.eigenvectors ().rowwise ().reverse ();
  singular_values = eigenvalues.cwiseSqrt ();
  const double tolerance = std::max (1e-300, eigenvalues.size () > 0 ? eigenvalues[0] : 0.0) * 1e-24 *
                           static_cast<double> (std::max (gram.rows (), unfolding_cols));
  Eigen::Index numerical_rank = 0;
  while (numerical_rank < std::min (rank, gram.rows ()) && eigenvalues[numerical_rank] > tolerance)
    ++numerical_rank;
  const Eigen::MatrixXd basis = eigenvectors.leftCols (numerical_rank);
  return numerical_rank < rank ? completeOrthonormal (basis, rank) : basis;
}

GlobalMultilinearModel::WeightStatistics
statisticsOf (const Eigen::MatrixXd& weights)
{
  GlobalMultilinearModel::WeightStatistics statistics;
  statistics.mean = weights.colwise ().mean ().transpose ();
  statistics.stddev =
    ((weights.rowwise () - statistics.mean.transpose ()).colwise ().squaredNorm () / static_cast<double> (weights.rows ()))
      .cwiseSqrt ()
      .transpose ();
  return statistics;
}

double
keptFraction (const Eigen::VectorXd& singular_values, int rank)
{
  const double total = singular_values.squaredNorm ();
  if (total <= 0.0)
    return 1.0;
  return singular_values.head (std::min<Eigen::Index> (rank, singular_values.size ())).squaredNorm () / total;
}

void
checkSpectrum (const Eigen::VectorXd& values, Eigen::Index expected, const char* what)
{
  if (values.size () != expected)
    throw InvalidInputError (std::string ("global model ") + what + " spectrum has " + std::to_string (values.size ()) +
                             " values, expected " + std::to_string (expected));
  for (Eigen::Index k = 0; k < values.size (); ++k)
    if (!std::isfinite (values[k]) || values[k] < 0.0 || (k > 0 && values[k] > values[k - 1]))
      throw InvalidInputError (std::string ("global model ") + what +
                               " spectrum must be finite, non-negative and non-increasing");
}

void
checkStatistics (const GlobalMultilinearModel::WeightStatistics& statistics, int rank, const char* what)
{
  if (statistics.mean.size () != rank || statistics.stddev.size () != rank)
    throw InvalidInputError (std::string ("global model ") + what + " weight statistics do not match rank " +
                             std::to_string (rank));
  if (!statistics.mean.allFinite () || !statistics.stddev.allFinite () || (statistics.stddev.array () < 0.0).any ())
    throw InvalidInputError (std::string ("global model ") + what + " weight statistics must be finite, spreads >= 0");
}

} // namespace

GlobalMultilinearModel::GlobalMultilinearModel (FaceTemplate::ConstPtr face_template, MultilinearModel tensor,
                                                ModeSpectra spectra, WeightStatistics identity_statistics,
                                                WeightStatistics expression_statistics)
: face_template_ (std::move (face_template))
, tensor_ (std::move (tensor))
, spectra_ (std::move (spectra))
, identity_statistics_ (std::move (identity_statistics))
, expression_statistics_ (std::move (expression_statistics))
{
  if (!face_template_)
    throw InvalidInputError ("a global multilinear model needs a face template");
  if (tensor_.shapeDimension () != 3 * face_template_->numVertices () || tensor_.identityRank () < 1 ||
      tensor_.expressionRank () < 1)
    throw InvalidInputError ("global model of dimension " + std::to_string (tensor_.shapeDimension ()) + " and ranks " +
                             std::to_string (tensor_.identityRank ()) + " x " + std::to_string (tensor_.expressionRank ()) +
                             " for a template of " + std::to_string (face_template_->numVertices ()) + " vertices");
  if (!tensor_.getMean ().allFinite () || !tensor_.getCore ().allFinite () || !tensor_.getIdentityBasis ().allFinite () ||
      !tensor_.getExpressionBasis ().allFinite ())
    throw InvalidInputError ("global model contains NaN or Inf");
  checkSpectrum (spectra_.identity, tensor_.numIdentities (), "identity");
  checkSpectrum (spectra_.expression, tensor_.numExpressions (), "expression");
  checkStatistics (identity_statistics_, tensor_.identityRank (), "identity");
  checkStatistics (expression_statistics_, tensor_.expressionRank (), "expression");
}

int
GlobalMultilinearModel::rankForVarianceFraction (const Eigen::VectorXd& singular_values, double fraction)
{
  if (!(fraction > 0.0 && fraction <= 1.0))
    throw InvalidInputError ("variance fraction " + std::to_string (fraction) + " outside (0, 1]");
  const double total = singular_values.squaredNorm ();
  const Eigen::Index n = singular_values.size ();
  if (n == 0)
    throw InvalidInputError ("no singular values to choose a rank from");
  if (total <= 0.0)
    return 1;
  double kept = 0.0;
  for (Eigen::Index r = 0; r < n; ++r) {
    kept += singular_values[r] * singular_values[r];
    // A relative slack keeps fraction 1 from asking for directions lost in rounding.
    if (kept >= fraction * total * (1.0 - 1e-12))
      return static_cast<int> (r + 1);
  }
  return static_cast<int> (n);
}

GlobalMultilinearModel
GlobalMultilinearModel::train (FaceTemplate::ConstPtr face_template, const Eigen::Ref<const Eigen::MatrixXd>& grid_shapes,
                               int identities, int expressions, const Options& options)
{
  if (!face_template)
    throw InvalidInputError ("the global model needs a face template");
  const Eigen::Index n = face_template->numVertices ();
  const Eigen::Index samples = static_cast<Eigen::Index> (identities) * expressions;
  if (identities < 2 || expressions < 1 || grid_shapes.rows () != n || grid_shapes.cols () != 3 * samples)
    throw InvalidInputError ("training shapes are " + std::to_string (grid_shapes.rows ()) + " x " +
                             std::to_string (grid_shapes.cols ()) + ", expected " + std::to_string (n) + " x 3 * " +
                             std::to_string (identities) + " identities * " + std::to_string (expressions) +
                             " expressions (at least 2 identities)");
  if (options.identity_rank < 0 || options.identity_rank > identities || options.expression_rank < 0 ||
      options.expression_rank > expressions)
    throw InvalidInputError ("ranks (" + std::to_string (options.identity_rank) + ", " +
                             std::to_string (options.expression_rank) + ") must lie in [0, " + std::to_string (identities) +
                             "] x [0, " + std::to_string (expressions) + "] (0 = by variance)");
  if (!(options.variance_fraction > 0.0 && options.variance_fraction <= 1.0))
    throw InvalidInputError ("variance fraction " + std::to_string (options.variance_fraction) + " outside (0, 1]");
  if (!grid_shapes.allFinite ())
    throw InvalidInputError ("training shapes contain NaN or Inf");
  const unsigned threads = detail::workerCount (options.threads);

  // Mean shape, vertex-interleaved.
  Eigen::VectorXd mean (3 * n);
  {
    Eigen::Map<Eigen::Matrix3Xd> mean3 (mean.data (), 3, n);
    for (int k = 0; k < 3; ++k) {
      Eigen::VectorXd sum = Eigen::VectorXd::Zero (n);
      for (Eigen::Index s = 0; s < samples; ++s)
        sum += grid_shapes.col (3 * s + k);
      mean3.row (k) = sum.transpose () / static_cast<double> (samples);
    }
  }

  // Pass 1: the mode Grams, slab by slab. Identity Gram = sum_e S_e^T S_e with S_e the slab's columns of
  // expression e; expression Gram = sum_i T_i^T T_i with T_i identity i's contiguous columns.
  std::vector<Eigen::MatrixXd> identity_grams (threads, Eigen::MatrixXd::Zero (identities, identities));
  std::vector<Eigen::MatrixXd> expression_grams (threads, Eigen::MatrixXd::Zero (expressions, expressions));
  std::vector<Eigen::MatrixXd> slabs (threads), qs (threads), projections (threads);
  forEachSlab (n, threads, [&] (Eigen::Index g0, Eigen::Index g1, unsigned t) {
    Eigen::MatrixXd& slab = slabs[t];
    centredSlab (grid_shapes, mean, g0, g1, slab);
    const Eigen::Index rows = slab.rows ();
    for (int e = 0; e < expressions; ++e) {
      const StridedMap by_expression (slab.data () + e * rows, rows, identities, Eigen::OuterStride<> (expressions * rows));
      identity_grams[t].selfadjointView<Eigen::Lower> ().rankUpdate (by_expression.transpose ());
    }
    for (int i = 0; i < identities; ++i)
      expression_grams[t].selfadjointView<Eigen::Lower> ().rankUpdate (
        slab.middleCols (static_cast<Eigen::Index> (i) * expressions, expressions).transpose ());
  });
  for (unsigned t = 1; t < threads; ++t) {
    identity_grams[0] += identity_grams[t];
    expression_grams[0] += expression_grams[t];
  }
  const Eigen::MatrixXd identity_gram = identity_grams[0].selfadjointView<Eigen::Lower> ();
  const Eigen::MatrixXd expression_gram = expression_grams[0].selfadjointView<Eigen::Lower> ();

  ModeSpectra spectra;
  Eigen::VectorXd ignored;
  leadingEigenvectors (identity_gram, 3 * n * expressions, 1, spectra.identity);
  leadingEigenvectors (expression_gram, 3 * n * identities, 1, spectra.expression);
  const int m2 = options.identity_rank > 0 ? options.identity_rank
                                           : rankForVarianceFraction (spectra.identity, options.variance_fraction);
  const int m3 = options.expression_rank > 0 ? options.expression_rank
                                             : rankForVarianceFraction (spectra.expression, options.variance_fraction);
  const Eigen::MatrixXd u2 = leadingEigenvectors (identity_gram, 3 * n * expressions, m2, ignored);
  const Eigen::MatrixXd u3 = leadingEigenvectors (expression_gram, 3 * n * identities, m3, ignored);

  // Pass 2: the core M = A x2 U2^T x3 U3^T, column j2 * m3 + j3. Per slab, Q (column j3 * identities + i)
  // holds T_i U3; then the columns of one j3 are Q_j3 U2, a GEMM.
  const Eigen::Index d1 = 3 * n;
  Eigen::MatrixXd core (d1, static_cast<Eigen::Index> (m2) * m3);
  forEachSlab (n, threads, [&] (Eigen::Index g0, Eigen::Index g1, unsigned t) {
    Eigen::MatrixXd &slab = slabs[t], &q = qs[t], &projected = projections[t];
    centredSlab (grid_shapes, mean, g0, g1, slab);
    const Eigen::Index rows = slab.rows ();
    q.resize (rows, static_cast<Eigen::Index> (m3) * identities);
    for (int i = 0; i < identities; ++i) {
      projected.noalias () = slab.middleCols (static_cast<Eigen::Index> (i) * expressions, expressions) * u3;
      for (int j3 = 0; j3 < m3; ++j3)
        q.col (static_cast<Eigen::Index> (j3) * identities + i) = projected.col (j3);
    }
    for (int j3 = 0; j3 < m3; ++j3) {
      Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>> target (core.data () + j3 * d1 + 3 * g0, rows, m2,
                                                                  Eigen::OuterStride<> (m3 * d1));
      target.noalias () = q.middleCols (static_cast<Eigen::Index> (j3) * identities, identities) * u2;
    }
  });

  GlobalMultilinearModel model (std::move (face_template), MultilinearModel (std::move (mean), std::move (core), u2, u3),
                                std::move (spectra), statisticsOf (u2), statisticsOf (u3));
  model.setMetadata ({{"model", "global multilinear"},
                      {"identities", std::to_string (identities)},
                      {"expressions", std::to_string (expressions)},
                      {"identity_rank", std::to_string (m2)},
                      {"expression_rank", std::to_string (m3)}});
  return model;
}

double
GlobalMultilinearModel::keptIdentityVariance () const
{
  return keptFraction (spectra_.identity, identityRank ());
}

double
GlobalMultilinearModel::keptExpressionVariance () const
{
  return keptFraction (spectra_.expression, expressionRank ());
}

Eigen::VectorXd
GlobalMultilinearModel::trainingIdentityWeights (int i) const
{
  if (i < 0 || i >= numTrainingIdentities ())
    throw InvalidInputError ("no training identity " + std::to_string (i));
  return tensor_.getIdentityBasis ().row (i).transpose ();
}

Eigen::VectorXd
GlobalMultilinearModel::trainingExpressionWeights (int e) const
{
  if (e < 0 || e >= numTrainingExpressions ())
    throw InvalidInputError ("no training expression " + std::to_string (e));
  return tensor_.getExpressionBasis ().row (e).transpose ();
}

Eigen::Matrix3Xd
GlobalMultilinearModel::evaluate (const Eigen::Ref<const Eigen::VectorXd>& identity,
                                  const Eigen::Ref<const Eigen::VectorXd>& expression) const
{
  Eigen::Matrix3Xd shape;
  evaluate (identity, expression, shape, nullptr, nullptr);
  return shape;
}

void
GlobalMultilinearModel::evaluate (const Eigen::Ref<const Eigen::VectorXd>& identity,
                                  const Eigen::Ref<const Eigen::VectorXd>& expression, Eigen::Matrix3Xd& shape,
                                  Eigen::MatrixXd* identity_jacobian, Eigen::MatrixXd* expression_jacobian) const
{
  Eigen::VectorXd flat;
  tensor_.evaluate (identity, expression, flat, identity_jacobian, expression_jacobian);
  shape = Eigen::Map<const Eigen::Matrix3Xd> (flat.data (), 3, flat.size () / 3);
}

Eigen::Matrix3Xd
GlobalMultilinearModel::meanShape () const
{
  return Eigen::Map<const Eigen::Matrix3Xd> (tensor_.getMean ().data (), 3, tensor_.getMean ().size () / 3);
}

} // namespace mlwave
} // namespace pcl
