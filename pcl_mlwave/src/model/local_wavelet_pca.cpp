#include "../parallel_for.h"
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/model/local_wavelet_pca.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace pcl {
namespace mlwave {

namespace {

/** Orthonormality of decoded components is checked to this tolerance (float32 files round them). */
constexpr double kOrthonormalityTolerance = 1e-4;

} // namespace

LocalWaveletPca::LocalWaveletPca (SubdivisionHierarchy::ConstPtr hierarchy, WaveletBasis basis, int cubic_update_rings,
                                  FaceTemplate::ConstPtr face_template, int num_identities,
                                  std::vector<std::string> expression_labels, std::vector<CoefficientPca> expressions)
: hierarchy_ (std::move (hierarchy))
, face_template_ (std::move (face_template))
, num_identities_ (num_identities)
, labels_ (std::move (expression_labels))
, expressions_ (std::move (expressions))
{
  if (!hierarchy_ || !face_template_)
    throw InvalidInputError ("a local wavelet PCA needs a hierarchy and a face template");
  grid_to_hierarchy_ = gridToHierarchyPermutation (*hierarchy_, face_template_->grid ());
  if (num_identities_ < 1)
    throw InvalidInputError ("local wavelet PCA training identity count must be positive");
  if (expressions_.empty () || labels_.size () != expressions_.size ())
    throw InvalidInputError ("local wavelet PCA needs at least one expression and one label per expression (" +
                             std::to_string (labels_.size ()) + " labels, " + std::to_string (expressions_.size ()) +
                             " expressions)");
  for (std::size_t e = 0; e < labels_.size (); ++e) {
    if (labels_[e].empty ())
      throw InvalidInputError ("local wavelet PCA expression label " + std::to_string (e) + " is empty");
    if (std::find (labels_.begin (), labels_.begin () + static_cast<std::ptrdiff_t> (e), labels_[e]) !=
        labels_.begin () + static_cast<std::ptrdiff_t> (e))
      throw InvalidInputError ("duplicate local wavelet PCA expression label '" + labels_[e] + "'");
  }
  const Eigen::Index n = hierarchy_->numCoefficients ();
  for (std::size_t e = 0; e < expressions_.size (); ++e) {
    const CoefficientPca& pca = expressions_[e];
    const std::string what = "local wavelet PCA expression '" + labels_[e] + "'";
    if (pca.mean.cols () != n || pca.components.rows () != 9 || pca.components.cols () != n || pca.stddev.cols () != n)
      throw InvalidInputError (what + " does not have " + std::to_string (n) + " coefficients");
    if (!pca.mean.allFinite () || !pca.components.allFinite () || !pca.stddev.allFinite ())
      throw InvalidInputError (what + " contains NaN or Inf");
    if ((pca.stddev.array () < 0.0).any ())
      throw InvalidInputError (what + " has a negative spread");
    for (Eigen::Index c = 0; c < n; ++c) {
      const Eigen::Map<const Eigen::Matrix3d> components (pca.components.col (c).data ());
      if (((components.transpose () * components) - Eigen::Matrix3d::Identity ()).cwiseAbs ().maxCoeff () >
          kOrthonormalityTolerance)
        throw InvalidInputError (what + ": the components of coefficient " + std::to_string (c) + " are not orthonormal");
    }
  }
  wavelet_ = std::make_unique<LiftingWavelet> (hierarchy_, basis, cubic_update_rings);
  synthesis_basis_ = SynthesisBasis::fromWavelet (*wavelet_);
}

int
LocalWaveletPca::expressionIndex (const std::string& label) const
{
  const auto found = std::find (labels_.begin (), labels_.end (), label);
  if (found == labels_.end ())
    throw InvalidInputError ("the local wavelet PCA has no expression '" + label + "'");
  return static_cast<int> (found - labels_.begin ());
}

const CoefficientPca&
LocalWaveletPca::expression (int e) const
{
  if (e < 0 || e >= numExpressions ())
    throw InvalidInputError ("no local wavelet PCA expression " + std::to_string (e));
  return expressions_[static_cast<std::size_t> (e)];
}

void
LocalWaveletPca::evaluateCoefficient (int e, int c, const Eigen::Ref<const Eigen::Vector3d>& weights,
                                      Eigen::Vector3d& value, Eigen::Matrix3d* jacobian) const
{
  const CoefficientPca& pca = expression (e);
  if (c < 0 || c >= numCoefficients ())
    throw InvalidInputError ("no coefficient " + std::to_string (c));
  const Eigen::Map<const Eigen::Matrix3d> components (pca.components.col (c).data ());
  value = pca.mean.col (c) + components * weights;
  if (jacobian)
    *jacobian = components;
}

Eigen::MatrixXd
LocalWaveletPca::coefficientsFor (int e, const Eigen::Matrix3Xd& weights) const
{
  const CoefficientPca& pca = expression (e);
  const int n = numCoefficients ();
  if (weights.cols () != n)
    throw InvalidInputError ("local wavelet PCA weights must be 3 x " + std::to_string (n));
  Eigen::MatrixXd result (n, 3);
  for (int c = 0; c < n; ++c)
    result.row (c) = (pca.mean.col (c) + Eigen::Map<const Eigen::Matrix3d> (pca.components.col (c).data ()) * weights.col (c))
                       .transpose ();
  return result;
}

Eigen::Matrix3Xd
LocalWaveletPca::project (int e, const Eigen::MatrixXd& coefficients) const
{
  const CoefficientPca& pca = expression (e);
  const int n = numCoefficients ();
  if (coefficients.rows () != n || coefficients.cols () != 3)
    throw InvalidInputError ("coefficients to project must be " + std::to_string (n) + " x 3");
  Eigen::Matrix3Xd weights (3, n);
  for (int c = 0; c < n; ++c)
    weights.col (c) = Eigen::Map<const Eigen::Matrix3d> (pca.components.col (c).data ()).transpose () *
                      (coefficients.row (c).transpose () - pca.mean.col (c));
  return weights;
}

Eigen::Matrix3Xd
LocalWaveletPca::synthesiseCoefficients (const Eigen::MatrixXd& coefficients) const
{
  const Eigen::MatrixXd vertices = synthesis_basis_.synthesise (coefficients);  // hierarchy order, n x 3
  Eigen::Matrix3Xd grid (3, vertices.rows ());
  for (std::size_t g = 0; g < grid_to_hierarchy_.size (); ++g)
    grid.col (static_cast<Eigen::Index> (g)) = vertices.row (grid_to_hierarchy_[g]).transpose ();
  return grid;
}

Eigen::Matrix3Xd
LocalWaveletPca::synthesise (int e, const Eigen::Matrix3Xd& weights) const
{
  return synthesiseCoefficients (coefficientsFor (e, weights));
}

Eigen::Matrix3Xd
LocalWaveletPca::meanShape (int e) const
{
  return synthesiseCoefficients (expression (e).mean.transpose ());
}

Eigen::MatrixXd
LocalWaveletPca::analyse (const Eigen::Matrix3Xd& face) const
{
  if (face.cols () != static_cast<Eigen::Index> (grid_to_hierarchy_.size ()))
    throw InvalidInputError ("a face of " + std::to_string (face.cols ()) + " vertices for a grid of " +
                             std::to_string (grid_to_hierarchy_.size ()));
  Eigen::MatrixXd hierarchical (face.cols (), 3);
  for (std::size_t g = 0; g < grid_to_hierarchy_.size (); ++g)
    hierarchical.row (grid_to_hierarchy_[g]) = face.col (static_cast<Eigen::Index> (g)).transpose ();
  wavelet_->analyseInPlace (hierarchical);
  return hierarchical;
}

LocalWaveletPcaTrainer::LocalWaveletPcaTrainer (SubdivisionHierarchy::ConstPtr hierarchy,
                                                FaceTemplate::ConstPtr face_template)
: hierarchy_ (std::move (hierarchy)), face_template_ (std::move (face_template))
{
  if (!hierarchy_ || !face_template_)
    throw InvalidInputError ("the trainer needs a hierarchy and a face template");
  gridToHierarchyPermutation (*hierarchy_, face_template_->grid ());  // validates that they match
}

LocalWaveletPca
LocalWaveletPcaTrainer::train (const Eigen::Ref<const Eigen::MatrixXd>& grid_shapes, int identities, int expressions,
                               const Options& options, std::vector<std::string> expression_labels) const
{
  const int n = hierarchy_->numCoefficients ();
  const Eigen::Index samples = static_cast<Eigen::Index> (identities) * expressions;
  if (identities < 2 || expressions < 1 || grid_shapes.rows () != n || grid_shapes.cols () != 3 * samples)
    throw InvalidInputError ("training shapes are " + std::to_string (grid_shapes.rows ()) + " x " +
                             std::to_string (grid_shapes.cols ()) + ", expected " + std::to_string (n) + " x 3 * " +
                             std::to_string (identities) + " identities * " + std::to_string (expressions) +
                             " expressions (at least 2 identities)");
  if (!grid_shapes.allFinite ())
    throw InvalidInputError ("training shapes contain NaN or Inf");
  if (expression_labels.empty ())
    for (int e = 0; e < expressions; ++e)
      expression_labels.push_back (std::to_string (e));
  if (expression_labels.size () != static_cast<std::size_t> (expressions))
    throw InvalidInputError ("expected " + std::to_string (expressions) + " expression labels, got " +
                             std::to_string (expression_labels.size ()));

  const std::vector<int> order = gridToHierarchyPermutation (*hierarchy_, face_template_->grid ());
  Eigen::MatrixXd coefficients (n, grid_shapes.cols ());
  for (Eigen::Index g = 0; g < n; ++g)
    coefficients.row (order[static_cast<std::size_t> (g)]) = grid_shapes.row (g);
  LiftingWavelet (hierarchy_, options.basis, options.cubic_update_rings).analyseInPlace (coefficients);

  std::vector<CoefficientPca> models (static_cast<std::size_t> (expressions));
  for (CoefficientPca& pca : models) {
    pca.mean.resize (3, n);
    pca.components.resize (9, n);
    pca.stddev.resize (3, n);
  }
  const unsigned threads = detail::workerCount (options.threads);
  detail::parallelFor (n, threads, [&] (int c) {
    Eigen::Matrix3Xd sample (3, identities);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
    for (int e = 0; e < expressions; ++e) {
      for (int i = 0; i < identities; ++i)
        sample.col (i) = coefficients.block<1, 3> (c, 3 * (static_cast<Eigen::Index> (i) * expressions + e)).transpose ();
      const Eigen::Vector3d mean = sample.rowwise ().mean ();
      const Eigen::Matrix3Xd centred = sample.colwise () - mean;
      const Eigen::Matrix3d covariance = centred * centred.transpose () / static_cast<double> (identities);
      solver.compute (covariance);
      // Eigen orders eigenvalues ascending; components go largest first.
      Eigen::Matrix3d components = solver.eigenvectors ().rowwise ().reverse ();
      const Eigen::Vector3d variances = solver.eigenvalues ().reverse ().cwiseMax (0.0);
      for (int j = 0; j < 3; ++j) {
        Eigen::Index largest;
        components.col (j).cwiseAbs ().maxCoeff (&largest);
        if (components (largest, j) < 0.0)
          components.col (j) = -components.col (j);
      }
      CoefficientPca& pca = models[static_cast<std::size_t> (e)];
      pca.mean.col (c) = mean;
      pca.components.col (c) = Eigen::Map<const Eigen::Matrix<double, 9, 1>> (components.data ());
      pca.stddev.col (c) = variances.cwiseSqrt ();
    }
  });

  LocalWaveletPca model (hierarchy_, options.basis, options.cubic_update_rings, face_template_, identities,
                         std::move (expression_labels), std::move (models));
  model.setMetadata ({{"model", "local wavelet PCA"},
                      {"identities", std::to_string (identities)},
                      {"expressions", std::to_string (expressions)},
                      {"basis", toString (options.basis)}});
  return model;
}

} // namespace mlwave
} // namespace pcl
