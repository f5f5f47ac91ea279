#pragma once

#include "projected_synthesis_cost.h"

#include <pcl/mlwave/common/similarity_transform.h>

namespace pcl {
namespace mlwave {

/** \brief The surface term (paper eq. 6) of one grid vertex with a normal: r = sqrt (w) n . (s R x_v + t - p),
  * 1 residual; \a normal is normalised (InvalidInputError if zero or non-finite). The reference's rho (x)
  * (0 beyond tau) is the caller's choice of adding the term at all. */
class PointToPlaneResidual : public fitting_detail::ProjectedSynthesisCost
{
public:
  PointToPlaneResidual (SynthesisedPoint vertex, const SimilarityTransform& similarity, const Eigen::Vector3d& target,
                        const Eigen::Vector3d& normal, double weight = 1.0);
};

/** \brief The surface term for targets without normals (clouds): r = sqrt (w) (s R x_v + t - p), 3 residuals. */
class PointToPointResidual : public fitting_detail::ProjectedSynthesisCost
{
public:
  PointToPointResidual (SynthesisedPoint vertex, const SimilarityTransform& similarity, const Eigen::Vector3d& target,
                        double weight = 1.0);
};

} // namespace mlwave
} // namespace pcl
