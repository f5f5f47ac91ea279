#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/hierarchy/grid_layout.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

namespace pcl {
namespace mlwave {

std::vector<int>
gridToHierarchyPermutation (const SubdivisionHierarchy& hierarchy, const GridSize& grid)
{
  if (!hierarchy.hasGridLayout ())
    throw InvalidInputError ("the multilinear wavelet model needs a grid hierarchy");
  const GridLayout& layout = hierarchy.gridLayout ();
  if (layout.finestRows () != grid.rows || layout.finestCols () != grid.cols)
    throw InvalidInputError ("hierarchy grid " + std::to_string (layout.finestRows ()) + " x " +
                             std::to_string (layout.finestCols ()) + " does not match the template grid " +
                             std::to_string (grid.rows) + " x " + std::to_string (grid.cols));
  std::vector<int> permutation (static_cast<std::size_t> (grid.numVertices ()));
  for (int r = 0; r < grid.rows; ++r)
    for (int c = 0; c < grid.cols; ++c)
      permutation[static_cast<std::size_t> (grid.index (r, c))] = layout.finestVertex (r, c);
  return permutation;
}

MultilinearWaveletModel::MultilinearWaveletModel (SubdivisionHierarchy::ConstPtr hierarchy, WaveletBasis basis,
                                                  FaceTemplate::ConstPtr face_template, int num_identities,
                                                  int num_expressions, Coefficients coefficients, int cubic_update_rings)
: hierarchy_ (std::move (hierarchy))
, face_template_ (std::move (face_template))
, num_identities_ (num_identities)
, num_expressions_ (num_expressions)
, coefficients_ (std::move (coefficients))
{
  if (!hierarchy_ || !face_template_)
    throw InvalidInputError ("a multilinear wavelet model needs a hierarchy and a face template");
  grid_to_hierarchy_ = gridToHierarchyPermutation (*hierarchy_, face_template_->grid ());
  const Eigen::Index n = hierarchy_->numCoefficients ();
  const Coefficients& k = coefficients_;
  const Eigen::Index m2 = k.identity_mean.rows (), m3 = k.expression_mean.rows ();
  const auto check = [&] (const Eigen::MatrixXd& matrix, Eigen::Index rows, const char* what) {
    if (matrix.rows () != rows || matrix.cols () != n)
      throw InvalidInputError (std::string ("model ") + what + " is " + std::to_string (matrix.rows ()) + " x " +
                               std::to_string (matrix.cols ()) + ", expected " + std::to_string (rows) + " x " +
                               std::to_string (n));
    if (!matrix.allFinite ())
      throw InvalidInputError (std::string ("model ") + what + " contains NaN or Inf");
  };
  if (m2 < 1 || m3 < 1)
    throw InvalidInputError ("model ranks must be at least 1");
  check (k.mean, 3, "means");
  check (k.core, 3 * m2 * m3, "cores");
  check (k.identity_mean, m2, "identity weight means");
  check (k.expression_mean, m3, "expression weight means");
  check (k.identity_stddev, m2, "identity weight spreads");
  check (k.expression_stddev, m3, "expression weight spreads");
  if (num_identities_ < 1 || num_expressions_ < 1)
    throw InvalidInputError ("model training counts must be positive");
  wavelet_ = std::make_unique<LiftingWavelet> (hierarchy_, basis, cubic_update_rings);
  synthesis_basis_ = SynthesisBasis::fromWavelet (*wavelet_);
}

void
MultilinearWaveletModel::evaluateCoefficient (int c, const Eigen::Ref<const Eigen::VectorXd>& identity,
                                              const Eigen::Ref<const Eigen::VectorXd>& expression, Eigen::Vector3d& value,
                                              Eigen::Matrix3Xd* identity_jacobian,
                                              Eigen::Matrix3Xd* expression_jacobian) const
{
  const Eigen::Index m2 = identityRank (), m3 = expressionRank ();
  const Eigen::Map<const Eigen::Matrix3Xd> core (coefficients_.core.col (c).data (), 3, m2 * m3);
  // J2 column j2 = sum_j3 w3[j3] M(:, j2, j3); value = mean + J2 w2.
  Eigen::Matrix3Xd j2 (3, m2);
  for (Eigen::Index a = 0; a < m2; ++a)
    j2.col (a).noalias () = core.middleCols (a * m3, m3) * expression;
  value = coefficients_.mean.col (c) + j2 * identity;
  if (expression_jacobian) {
    expression_jacobian->setZero (3, m3);
    for (Eigen::Index a = 0; a < m2; ++a)
      *expression_jacobian += identity[a] * core.middleCols (a * m3, m3);
  }
  if (identity_jacobian)
    *identity_jacobian = j2;
}

Eigen::MatrixXd
MultilinearWaveletModel::coefficientsFor (const Eigen::MatrixXd& identity, const Eigen::MatrixXd& expression) const
{
  const int n = numCoefficients ();
  if (identity.rows () != identityRank () || identity.cols () != n || expression.rows () != expressionRank () ||
      expression.cols () != n)
    throw InvalidInputError ("per-coefficient weights must be " + std::to_string (identityRank ()) + " x " +
                             std::to_string (n) + " and " + std::to_string (expressionRank ()) + " x " + std::to_string (n));
  Eigen::MatrixXd result (n, 3);
  Eigen::Vector3d value;
  for (int c = 0; c < n; ++c) {
    evaluateCoefficient (c, identity.col (c), expression.col (c), value);
    result.row (c) = value.transpose ();
  }
  return result;
}

Eigen::Matrix3Xd
MultilinearWaveletModel::synthesiseCoefficients (const Eigen::MatrixXd& coefficients) const
{
  const Eigen::MatrixXd vertices = synthesis_basis_.synthesise (coefficients);  // hierarchy order, n x 3
  Eigen::Matrix3Xd grid (3, vertices.rows ());
  for (std::size_t g = 0; g < grid_to_hierarchy_.size (); ++g)
    grid.col (static_cast<Eigen::Index> (g)) = vertices.row (grid_to_hierarchy_[g]).transpose ();
  return grid;
}

Eigen::Matrix3Xd
MultilinearWaveletModel::synthesise (const Eigen::MatrixXd& identity, const Eigen::MatrixXd& expression) const
{
  return synthesiseCoefficients (coefficientsFor (identity, expression));
}

Eigen::Matrix3Xd
MultilinearWaveletModel::meanShape () const
{
  return synthesiseCoefficients (coefficients_.mean.transpose ());
}

} // namespace mlwave
} // namespace pcl
