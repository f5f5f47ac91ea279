#pragma once

#include <Eigen/Core>

#include <memory>

namespace pcl {
namespace mlwave {

/** \brief A multilinear (Tucker) model of shapes varying in identity and expression (paper eqs. 1-2).
  *
  * Trained by a truncated higher-order SVD of the centred data tensor A (d1 x d2 x d3: shape dimension x
  * identities x expressions): A = M x2 U2 x3 U3. A shape is s(w2, w3) = mean + M x2 w2^T x3 w3^T, with
  * w2 in R^m2 the identity weights and w3 in R^m3 the expression weights. Training sample (i, e) has the
  * weights w2 = row i of U2 and w3 = row e of U3.
  *
  * The MLW model holds one of these per wavelet coefficient (d1 = 3); the global multilinear baseline holds
  * one for the whole face (d1 = 3 x vertices).
  *
  * Layouts: training data is d1 x (d2 * d3) with column i * d3 + e for identity i, expression e; the core
  * M is d1 x (m2 * m3) with column j2 * m3 + j3.
  */
class MultilinearModel
{
public:
  using Ptr = std::shared_ptr<MultilinearModel>;
  using ConstPtr = std::shared_ptr<const MultilinearModel>;

  /** \brief Truncation of the two weight modes. Ranks beyond the data's are completed orthonormally. */
  struct Options
  {
    int identity_rank = 3;
    int expression_rank = 3;
  };

  MultilinearModel () = default;

  /** \brief Assembles a model from its parts (e.g. when loading); checks that the sizes agree. */
  MultilinearModel (Eigen::VectorXd mean, Eigen::MatrixXd core, Eigen::MatrixXd identity_basis,
                    Eigen::MatrixXd expression_basis);

  /** \brief Truncated HOSVD of \a data (d1 x (identities * expressions), layout above).
    * Throws InvalidInputError when the sizes disagree or a rank is out of [1, mode size]. */
  static MultilinearModel
  train (const Eigen::Ref<const Eigen::MatrixXd>& data, int identities, int expressions, const Options& options);

  Eigen::Index shapeDimension () const { return mean_.size (); }
  int identityRank () const { return static_cast<int> (identity_basis_.cols ()); }
  int expressionRank () const { return static_cast<int> (expression_basis_.cols ()); }
  int numIdentities () const { return static_cast<int> (identity_basis_.rows ()); }
  int numExpressions () const { return static_cast<int> (expression_basis_.rows ()); }

  const Eigen::VectorXd& getMean () const { return mean_; }
  const Eigen::MatrixXd& getCore () const { return core_; }
  /** \brief U2: one row of identity weights per training identity (orthonormal columns). */
  const Eigen::MatrixXd& getIdentityBasis () const { return identity_basis_; }
  /** \brief U3: one row of expression weights per training expression (orthonormal columns). */
  const Eigen::MatrixXd& getExpressionBasis () const { return expression_basis_; }

  /** \brief Mean of the training identity weights (the rows of U2): the centre of the identity box prior. */
  Eigen::VectorXd identityWeightMean () const;
  /** \brief Mean of the training expression weights (the rows of U3). */
  Eigen::VectorXd expressionWeightMean () const;

  /** \brief s(w2, w3) = mean + M x2 w2 x3 w3. */
  Eigen::VectorXd
  evaluate (const Eigen::Ref<const Eigen::VectorXd>& identity, const Eigen::Ref<const Eigen::VectorXd>& expression) const;

  /** \brief s(w2, w3) and, when asked, its Jacobians ds/dw2 (d1 x m2) and ds/dw3 (d1 x m3). The model is
    * bilinear, so each Jacobian is the core contracted with the other mode's weights. */
  void
  evaluate (const Eigen::Ref<const Eigen::VectorXd>& identity, const Eigen::Ref<const Eigen::VectorXd>& expression,
            Eigen::VectorXd& shape, Eigen::MatrixXd* identity_jacobian, Eigen::MatrixXd* expression_jacobian) const;

  /** \brief The model's reconstruction of training sample (identity i, expression e). */
  Eigen::VectorXd reconstruct (int identity, int expression) const;

private:
  Eigen::VectorXd mean_;
  Eigen::MatrixXd core_;
  Eigen::MatrixXd identity_basis_;
  Eigen::MatrixXd expression_basis_;
};

/** \brief The singular values of the mode-2 (identity) and mode-3 (expression) unfoldings of the centred
  * data, largest first: the spectra that compactness curves and truncation choices are made from. */
struct ModeSpectra
{
  Eigen::VectorXd identity;
  Eigen::VectorXd expression;
};

ModeSpectra
computeModeSpectra (const Eigen::Ref<const Eigen::MatrixXd>& data, int identities, int expressions);

} // namespace mlwave
} // namespace pcl
