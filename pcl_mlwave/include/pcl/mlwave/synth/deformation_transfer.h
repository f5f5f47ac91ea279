#pragma once

#include <pcl/mlwave/common/polygon_list.h>

#include <Eigen/Core>

#include <memory>

namespace pcl {
namespace mlwave {

/** \brief Transfers a deformation of one face onto another face of the same topology (Sumner and
  * Popovic 2004, in its edge-gradient least-squares form).
  *
  * Each source triangle's deformation gradient S_j (with Sumner's fourth, normal vertex) is applied to the
  * target's own edges; the deformed target is the least-squares fit of those edges, plus a weak pull
  * (weight \a anchor_weight per vertex) towards target + source displacement that fixes the translation.
  * The system matrix depends only on the topology, so it is factorised once and every transfer is one
  * sparse back-substitution. Transferring onto the source itself reproduces the deformed source exactly.
  * This is what makes synthetic expressions identity dependent: a smile is carried by each face's geometry.
  */
class DeformationTransfer
{
public:
  using Ptr = std::shared_ptr<DeformationTransfer>;
  using ConstPtr = std::shared_ptr<const DeformationTransfer>;

  /** \brief Prepares transfers from \a source_neutral on the polygon topology \a faces (polygons are fanned). */
  DeformationTransfer (const Eigen::Matrix3Xd& source_neutral, const PolygonList& faces, double anchor_weight = 1e-3);
  ~DeformationTransfer ();

  /** \brief The deformation source_neutral -> \a source_deformed, carried onto \a target_neutral. */
  Eigen::Matrix3Xd
  transfer (const Eigen::Matrix3Xd& source_deformed, const Eigen::Matrix3Xd& target_neutral) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace mlwave
} // namespace pcl
