#pragma once

#include "projected_synthesis_cost.h"

#include <pcl/mlwave/common/similarity_transform.h>

namespace pcl {
namespace mlwave {

/** \brief The landmark term (paper eq. 5) of one landmark: r = sqrt (w) (s R x_l + t - y), 3 residuals.
  *
  * x_l is the template landmark (a sparse combination of grid vertices) as a SynthesisedPoint; the similarity
  * is fixed (recomputed between solves, as the reference does); parameter blocks are the point's (identity,
  * expression) pairs. The paper's factor rho_L |X| / |L| belongs in \a weight.
  */
class LandmarkResidual : public fitting_detail::ProjectedSynthesisCost
{
public:
  LandmarkResidual (SynthesisedPoint landmark, const SimilarityTransform& similarity, const Eigen::Vector3d& target,
                    double weight = 1.0);
};

} // namespace mlwave
} // namespace pcl
