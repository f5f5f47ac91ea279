#pragma once
// Internal: many fitting terms over the same coefficients as one Ceres residual block.

#include "coefficient_table.h"
#include "projected_synthesis_cost.h"

#include <memory>
#include <vector>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

/** \brief Terms (ProjectedSynthesisCost) whose points combine exactly the same free coefficients, as one cost
  * function: residual block m is member m's projection * x_m + offset, x_m = sum_k alpha_mk s_k (w_k).
  *
  * Why: a level problem holds ~20k vertex terms, but at levels 0-4 they share only a few thousand distinct
  * coefficient sets (level 3: 19,506 vertices over 1,576 sets). Ceres' cost per residual block (evaluation
  * preparation, validity checks, Jacobian bookkeeping) then outweighs the arithmetic; one block per set keeps
  * the Jacobian's nonzeros exactly as they were (every member depends on every coefficient of the set, so
  * nothing is padded) and evaluates each coefficient's s_k and ds_k/dw once per set instead of once per term.
  * The sum of squares equals the members' sum exactly: only the grouping changes. */
class ProjectedSynthesisPatch : public ceres::CostFunction
{
public:
  /** \brief \a members all share the same coefficients (in the same order) and block layout; at least one. Their
    * points may be descriptions (SynthesisedPoint::description): the means and cores come from \a model. */
  ProjectedSynthesisPatch (const MultilinearWaveletModel& model,
                           const std::vector<std::unique_ptr<ProjectedSynthesisCost>>& members);
  /** \brief The same, reading every coefficient's value and derivative from \a table (which must hold them all, be
    * the problem's evaluation callback and outlive the patch) instead of computing them. */
  ProjectedSynthesisPatch (const MultilinearWaveletModel& model,
                           const std::vector<std::unique_ptr<ProjectedSynthesisCost>>& members, const CoefficientTable* table);

  bool
  Evaluate (double const* const* parameters, double* residuals, double** jacobians) const override;

  int numMembers () const { return static_cast<int> (row_offsets_.size ()) - 1; }

private:
  template <int M2, int M3> bool
  evaluateFixed (double const* const* parameters, double* residuals, double** jacobians) const;

  int m2_ = 0;
  int m3_ = 0;
  const CoefficientTable* table_ = nullptr;
  std::vector<int> coefficients_;    ///< the K coefficients, in the members' block order
  Eigen::Matrix3Xd means_;           ///< 3 x K
  Eigen::MatrixXd cores_;            ///< (3 m2 m3) x K
  Eigen::MatrixXd alphas_;           ///< K x members: column m holds member m's weights of the K coefficients
  Eigen::Matrix<double, Eigen::Dynamic, 3> projections_;  ///< the members' projections stacked (rows x 3)
  Eigen::VectorXd offsets_;          ///< the members' offsets stacked
  std::vector<int> row_offsets_;     ///< member m's residuals are rows [row_offsets_[m], row_offsets_[m + 1])
};

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
