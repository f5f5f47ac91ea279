#pragma once

#include "synthesised_point.h"

#include <ceres/cost_function.h>

#include <Eigen/Core>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

/** \brief The shape shared by every fitting term: residual = projection * x + offset, with x a
  * SynthesisedPoint; analytic Jacobians per (identity, expression) block pair. Internal: the named terms
  * below say what projection and offset are. */
class ProjectedSynthesisCost : public ceres::CostFunction
{
public:
  using Projection = Eigen::Matrix<double, Eigen::Dynamic, 3>;

  ProjectedSynthesisCost (SynthesisedPoint point, Projection projection, Eigen::VectorXd offset);

  bool
  Evaluate (double const* const* parameters, double* residuals, double** jacobians) const override;

  /** \brief The combination of grid vertices this term measures; its coefficients() give the block order. */
  const SynthesisedPoint& point () const { return point_; }
  const Projection& projection () const { return projection_; }
  const Eigen::VectorXd& offset () const { return offset_; }

private:
  SynthesisedPoint point_;
  Projection projection_;
  Eigen::VectorXd offset_;
};

/** \brief sqrt (weight), throwing InvalidInputError unless weight is finite and non-negative. */
double
checkedSqrtWeight (double weight, const char* term);

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
