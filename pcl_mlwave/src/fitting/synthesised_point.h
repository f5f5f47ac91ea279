#pragma once

#include "vertex_coefficient_map.h"

#include <Eigen/Core>

#include <vector>

namespace pcl {
namespace mlwave {

class FaceTemplate;
class MultilinearWaveletModel;

/** \brief A fixed linear combination of grid vertices as a function of the per-coefficient weights, with its
  * Jacobians: x = sum_k alpha_k s_{c_k} (w2_{c_k}, w3_{c_k}).
  *
  * This is what every fitting term evaluates (a landmark, one vertex, a bi-Laplacian stencil). It owns copies
  * of the means and cores of its coefficients only, so cost functions built on it do not keep the model
  * alive. Parameter blocks follow Ceres' layout: for the k-th coefficient, block 2k is its identity weights
  * (m2) and block 2k+1 its expression weights (m3). Because s_c is bilinear, ds/dw2 = sum_j3 w3_j3 M(:, :, j3)
  * and ds/dw3 = sum_j2 w2_j2 M(:, j2, :), as MultilinearWaveletModel::evaluateCoefficient gives them.
  */
class SynthesisedPoint
{
public:
  /** \brief How a coefficient's weights map to Ceres parameter blocks. */
  enum class BlockLayout
  {
    /** Two blocks per coefficient: identity (m2), then expression (m3). */
    Separate,
    /** One block per coefficient, [w2; w3] (m2 + m3): half the blocks per residual, and the block-Jacobi
      * preconditioner sees the identity-expression coupling. What the fitter uses. */
    Joint
  };

  /** \brief The point sum_k contributions[k].weight * s_{contributions[k].coefficient}; throws
    * InvalidInputError for a coefficient out of range, a repeated coefficient or no contribution. */
  SynthesisedPoint (const MultilinearWaveletModel& model, const std::vector<CoefficientContribution>& contributions,
                    BlockLayout layout = BlockLayout::Separate);

  /** \brief A point that records its coefficients and weights only, not their means and cores: a description
    * for cost functions that read those from the model once for many points (the fitter's patches). It cannot
    * be evaluated (evaluate () and value () throw). Same checks as the constructor. */
  static SynthesisedPoint
  description (const MultilinearWaveletModel& model, const std::vector<CoefficientContribution>& contributions,
               BlockLayout layout);
  /** \brief False for a description (). */
  bool hasModelData () const { return means_.cols () == static_cast<Eigen::Index> (coefficients_.size ()); }

  /** \brief The point sum_i w_i x(g_i) of grid vertices, through \a map. */
  SynthesisedPoint (const MultilinearWaveletModel& model, const VertexCoefficientMap& map,
                    const std::vector<GridWeight>& vertices);

  BlockLayout layout () const { return layout_; }

  int numContributions () const { return static_cast<int> (coefficients_.size ()); }
  int identityRank () const { return m2_; }
  int expressionRank () const { return m3_; }
  /** \brief Model coefficient of contribution k (parameter blocks 2k, 2k+1), ascending. */
  const std::vector<int>& coefficients () const { return coefficients_; }
  const std::vector<double>& weights () const { return weights_; }
  /** \brief Mean (3 x K) and core ((3 m2 m3) x K) of the contributing coefficients, in coefficients () order. */
  const Eigen::Matrix3Xd& means () const { return means_; }
  const Eigen::MatrixXd& cores () const { return cores_; }

  /** \brief The block sizes in Ceres order: m2, m3, m2, m3, ... (Separate) or m2 + m3, ... (Joint). */
  std::vector<int> parameterBlockSizes () const;

  /** \brief Pointers to the parameter blocks inside per-coefficient weight matrices (m2 x n and m3 x n, one
    * column per coefficient), in Ceres order; the matrices must outlive their use. Separate layout only. */
  std::vector<double*> parameterBlocks (Eigen::MatrixXd& identity, Eigen::MatrixXd& expression) const;

  /** \brief Pointers into one (m2 + m3) x n matrix whose column c is [w2_c; w3_c]. Joint layout only. */
  std::vector<double*> parameterBlocks (Eigen::MatrixXd& joint_weights) const;

  /** \brief x for the blocks \a parameters (Ceres order). When \a jacobians is not null, every non-null
    * jacobians[2k] receives projection * alpha_k * ds/dw2 (projection.rows () x m2, row-major, as Ceres wants
    * it) and jacobians[2k+1] likewise for w3: the Jacobian of projection * x. In the joint layout block k is
    * [w2; w3] and jacobians[k] is projection.rows () x (m2 + m3), [d/dw2 | d/dw3]. */
  Eigen::Vector3d
  evaluate (double const* const* parameters, const Eigen::Matrix<double, Eigen::Dynamic, 3>& projection,
            double** jacobians) const;

  /** \brief x for per-coefficient weight matrices (m2 x n, m3 x n). */
  Eigen::Vector3d value (const Eigen::MatrixXd& identity, const Eigen::MatrixXd& expression) const;

private:
  SynthesisedPoint (const MultilinearWaveletModel& model, const std::vector<CoefficientContribution>& contributions,
                    BlockLayout layout, bool copy_model_data);

  int m2_ = 0;
  int m3_ = 0;
  BlockLayout layout_ = BlockLayout::Separate;
  std::vector<int> coefficients_;
  std::vector<double> weights_;
  Eigen::Matrix3Xd means_;  ///< 3 x K
  Eigen::MatrixXd cores_;   ///< (3 m2 m3) x K, the model's core layout
};

/** \brief The double umbrella (discrete bi-Laplacian) at grid vertex \a g as weights on grid vertices:
  * U(x)_u = 1/8 sum_{8 neighbours} x - x_u, U^2(x)_g = 1/8 sum_{u in N8(g)} U(x)_u - U(x)_g.
  *
  * As the reference does, U is evaluated only at vertices that are neither masked nor on the grid border, so
  * U^2 exists at \a g only when \a g and its 8 neighbours all qualify; otherwise the result is empty (the
  * term is skipped). The stencil covers the 5 x 5 block around \a g, ascending by vertex; its weights sum to 0.
  */
std::vector<GridWeight>
biLaplacianStencil (const FaceTemplate& face_template, int g);

} // namespace mlwave
} // namespace pcl
