#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/model/multilinear_model.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <string>

namespace pcl {
namespace mlwave {

namespace {

/** Mode-2 unfolding of the centred tensor: d2 x (d1 * d3), row i holds identity i's slab. */
Eigen::MatrixXd
identityUnfolding (const Eigen::MatrixXd& centred, int identities, int expressions)
{
  const Eigen::Index d1 = centred.rows ();
  Eigen::MatrixXd unfolding (identities, d1 * expressions);
  for (int i = 0; i < identities; ++i)
    unfolding.row (i) = Eigen::Map<const Eigen::RowVectorXd> (centred.col (static_cast<Eigen::Index> (i) * expressions).data (),
                                                              d1 * expressions);
  return unfolding;
}

/** Mode-3 unfolding: d3 x (d1 * d2), row e holds expression e over all identities. */
Eigen::MatrixXd
expressionUnfolding (const Eigen::MatrixXd& centred, int identities, int expressions)
{
  const Eigen::Index d1 = centred.rows ();
  Eigen::MatrixXd unfolding (expressions, d1 * identities);
  for (int e = 0; e < expressions; ++e)
    for (int i = 0; i < identities; ++i)
      unfolding.row (e).segment (static_cast<Eigen::Index> (i) * d1, d1) =
        centred.col (static_cast<Eigen::Index> (i) * expressions + e).transpose ();
  return unfolding;
}

/** Completes \a basis (orthonormal columns, possibly fewer than wanted) to \a rank orthonormal columns. */
Eigen::MatrixXd
completeOrthonormal (const Eigen::MatrixXd& basis, Eigen::Index rank)
{
  const Eigen::Index n = basis.rows ();
  Eigen::MatrixXd candidates (n, basis.cols () + n);
  candidates << basis, Eigen::MatrixXd::Identity (n, n);
  // Column-pivoted QR keeps the given columns' span first when they are orthonormal and leading.
  Eigen::HouseholderQR<Eigen::MatrixXd> qr (candidates);
  Eigen::MatrixXd q = qr.householderQ () * Eigen::MatrixXd::Identity (n, rank);
  // Householder QR may flip signs; keep the given columns exactly.
  q.leftCols (basis.cols ()) = basis;
  return q;
}

/** Leading \a rank left singular vectors of \a unfolding and all its singular values, through the smaller of
  * the two Gram matrices (for per-coefficient models d1 * d3 = 75 is far smaller than d2 = 100). */
Eigen::MatrixXd
leadingLeftSingularVectors (const Eigen::MatrixXd& unfolding, Eigen::Index rank, Eigen::VectorXd* singular_values)
{
  const Eigen::Index rows = unfolding.rows (), cols = unfolding.cols ();
  const bool row_side = rows <= cols;
  const Eigen::MatrixXd gram = row_side ? Eigen::MatrixXd (unfolding * unfolding.transpose ())
                                        : Eigen::MatrixXd (unfolding.transpose () * unfolding);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver (gram);
  const Eigen::Index n = gram.rows ();
  // Eigenvalues come in increasing order; reverse for largest first.
  const Eigen::VectorXd eigenvalues = solver.eigenvalues ().reverse ().cwiseMax (0.0);
  const Eigen::MatrixXd eigenvectors = solver.eigenvectors ().rowwise ().reverse ();
  if (singular_values)
    *singular_values = eigenvalues.cwiseSqrt ();
  const double tolerance = std::max (1e-300, eigenvalues.size () > 0 ? eigenvalues[0] : 0.0) * 1e-24 *
                           static_cast<double> (std::max (rows, cols));
  Eigen::Index numerical_rank = 0;
  while (numerical_rank < std::min (rank, n) && eigenvalues[numerical_rank] > tolerance)
    ++numerical_rank;
  Eigen::MatrixXd basis (rows, numerical_rank);
  if (row_side)
    basis = eigenvectors.leftCols (numerical_rank);
  else
    for (Eigen::Index k = 0; k < numerical_rank; ++k)
      basis.col (k) = unfolding * eigenvectors.col (k) / std::sqrt (eigenvalues[k]);
  return numerical_rank < rank ? completeOrthonormal (basis, rank) : basis;
}

void
checkLayout (const Eigen::Ref<const Eigen::MatrixXd>& data, int identities, int expressions)
{
  if (identities < 1 || expressions < 1 || data.cols () != static_cast<Eigen::Index> (identities) * expressions)
    throw InvalidInputError ("multilinear data has " + std::to_string (data.cols ()) + " columns, expected " +
                             std::to_string (identities) + " identities x " + std::to_string (expressions) +
                             " expressions");
  if (data.rows () < 1)
    throw InvalidInputError ("multilinear data has no shape dimension");
  if (!data.allFinite ())
    throw InvalidInputError ("multilinear data contains NaN or Inf");
}

} // namespace

MultilinearModel::MultilinearModel (Eigen::VectorXd mean, Eigen::MatrixXd core, Eigen::MatrixXd identity_basis,
                                    Eigen::MatrixXd expression_basis)
: mean_ (std::move (mean))
, core_ (std::move (core))
, identity_basis_ (std::move (identity_basis))
, expression_basis_ (std::move (expression_basis))
{
  if (core_.rows () != mean_.size () || core_.cols () != identity_basis_.cols () * expression_basis_.cols ())
    throw InvalidInputError ("multilinear model parts disagree: core " + std::to_string (core_.rows ()) + " x " +
                             std::to_string (core_.cols ()) + ", mean " + std::to_string (mean_.size ()) + ", ranks " +
                             std::to_string (identity_basis_.cols ()) + " and " + std::to_string (expression_basis_.cols ()));
}

MultilinearModel
MultilinearModel::train (const Eigen::Ref<const Eigen::MatrixXd>& data, int identities, int expressions,
                         const Options& options)
{
  checkLayout (data, identities, expressions);
  if (options.identity_rank < 1 || options.identity_rank > identities || options.expression_rank < 1 ||
      options.expression_rank > expressions)
    throw InvalidInputError ("multilinear ranks (" + std::to_string (options.identity_rank) + ", " +
                             std::to_string (options.expression_rank) + ") must lie in [1, " + std::to_string (identities) +
                             "] x [1, " + std::to_string (expressions) + "]");
  const Eigen::VectorXd mean = data.rowwise ().mean ();
  const Eigen::MatrixXd centred = data.colwise () - mean;
  Eigen::MatrixXd u2 = leadingLeftSingularVectors (identityUnfolding (centred, identities, expressions),
                                                   options.identity_rank, nullptr);
  Eigen::MatrixXd u3 = leadingLeftSingularVectors (expressionUnfolding (centred, identities, expressions),
                                                   options.expression_rank, nullptr);
  // Core M = A x2 U2^T x3 U3^T, contracted one mode at a time.
  const Eigen::Index d1 = data.rows ();
  const int m2 = options.identity_rank, m3 = options.expression_rank;
  Eigen::MatrixXd core = Eigen::MatrixXd::Zero (d1, static_cast<Eigen::Index> (m2) * m3);
  for (int i = 0; i < identities; ++i) {
    const Eigen::MatrixXd projected = centred.middleCols (static_cast<Eigen::Index> (i) * expressions, expressions) * u3;
    for (int j2 = 0; j2 < m2; ++j2)
      core.middleCols (static_cast<Eigen::Index> (j2) * m3, m3) += u2 (i, j2) * projected;
  }
  return MultilinearModel (mean, std::move (core), std::move (u2), std::move (u3));
}

Eigen::VectorXd
MultilinearModel::identityWeightMean () const
{
  return identity_basis_.colwise ().mean ().transpose ();
}

Eigen::VectorXd
MultilinearModel::expressionWeightMean () const
{
  return expression_basis_.colwise ().mean ().transpose ();
}

Eigen::VectorXd
MultilinearModel::evaluate (const Eigen::Ref<const Eigen::VectorXd>& identity,
                            const Eigen::Ref<const Eigen::VectorXd>& expression) const
{
  Eigen::VectorXd shape;
  evaluate (identity, expression, shape, nullptr, nullptr);
  return shape;
}

void
MultilinearModel::evaluate (const Eigen::Ref<const Eigen::VectorXd>& identity,
                            const Eigen::Ref<const Eigen::VectorXd>& expression, Eigen::VectorXd& shape,
                            Eigen::MatrixXd* identity_jacobian, Eigen::MatrixXd* expression_jacobian) const
{
  const Eigen::Index m2 = identity_basis_.cols (), m3 = expression_basis_.cols ();
  if (identity.size () != m2 || expression.size () != m3)
    throw InvalidInputError ("multilinear weights of sizes " + std::to_string (identity.size ()) + " and " +
                             std::to_string (expression.size ()) + " for ranks " + std::to_string (m2) + " and " +
                             std::to_string (m3));
  // J2 column j2 = sum_j3 w3[j3] M(:, j2, j3); then s = mean + J2 w2.
  Eigen::MatrixXd j2 (mean_.size (), m2);
  for (Eigen::Index a = 0; a < m2; ++a)
    j2.col (a).noalias () = core_.middleCols (a * m3, m3) * expression;
  shape = mean_;
  shape.noalias () += j2 * identity;
  if (expression_jacobian) {
    expression_jacobian->setZero (mean_.size (), m3);
    for (Eigen::Index a = 0; a < m2; ++a)
      *expression_jacobian += identity[a] * core_.middleCols (a * m3, m3);
  }
  if (identity_jacobian)
    *identity_jacobian = std::move (j2);
}

Eigen::VectorXd
MultilinearModel::reconstruct (int identity, int expression) const
{
  if (identity < 0 || identity >= numIdentities () || expression < 0 || expression >= numExpressions ())
    throw InvalidInputError ("no training sample (" + std::to_string (identity) + ", " + std::to_string (expression) + ")");
  return evaluate (identity_basis_.row (identity).transpose (), expression_basis_.row (expression).transpose ());
}

ModeSpectra
computeModeSpectra (const Eigen::Ref<const Eigen::MatrixXd>& data, int identities, int expressions)
{
  checkLayout (data, identities, expressions);
  const Eigen::MatrixXd centred = data.colwise () - data.rowwise ().mean ();
  ModeSpectra spectra;
  leadingLeftSingularVectors (identityUnfolding (centred, identities, expressions), 1, &spectra.identity);
  leadingLeftSingularVectors (expressionUnfolding (centred, identities, expressions), 1, &spectra.expression);
  return spectra;
}

} // namespace mlwave
} // namespace pcl
