#pragma once

#include "projected_synthesis_cost.h"

#include <memory>

namespace pcl {
namespace mlwave {

/** \brief The smoothing term (paper eq. 10) at one grid vertex: r = sqrt (w) (U^2 x)_v, 3 residuals, in the
  * model frame (the fixed similarity would only scale it by s). The stencil is biLaplacianStencil (). */
class BiLaplacianSmoothingResidual : public fitting_detail::ProjectedSynthesisCost
{
public:
  /** \brief The term of a stencil point (a SynthesisedPoint of biLaplacianStencil ()); \a fixed_part is the
    * share of U^2 x of coefficients held out of the problem (r = sqrt (w) (x + fixed_part)). */
  BiLaplacianSmoothingResidual (SynthesisedPoint stencil, double weight,
                                const Eigen::Vector3d& fixed_part = Eigen::Vector3d::Zero ());

  /** \brief The term at grid vertex \a g, or nullptr where the reference skips it (masked or border
    * vertices in the stencil) or where every coefficient cancels. */
  static std::unique_ptr<BiLaplacianSmoothingResidual>
  atVertex (const MultilinearWaveletModel& model, const VertexCoefficientMap& map, int g, double weight);
};

} // namespace mlwave
} // namespace pcl
