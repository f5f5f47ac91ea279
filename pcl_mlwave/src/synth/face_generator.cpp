#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/synth/face_generator.h>

namespace pcl {
namespace mlwave {

FaceGenerator::FaceGenerator (IctFaceKit::ConstPtr kit, ExpressionCoupling coupling)
: kit_ (std::move (kit)), coupling_ (coupling)
{
  if (!kit_)
    throw InvalidInputError ("FaceGenerator needs an ICT-FaceKit");
  if (coupling_ == ExpressionCoupling::IdentityDependent)
    transfer_ = std::make_unique<DeformationTransfer> (kit_->getNeutral ().vertices, kit_->getNeutral ().faces);
}

Eigen::Matrix3Xd
FaceGenerator::expressionDelta (const BlendWeights& weights) const
{
  Eigen::Matrix3Xd delta = Eigen::Matrix3Xd::Zero (3, kit_->getNeutral ().numVertices ());
  for (const auto& shape : weights)
    delta += shape.second * kit_->getExpressionDelta (shape.first);
  return delta;
}

Eigen::Matrix3Xd
FaceGenerator::face (const Eigen::Ref<const Eigen::VectorXd>& coefficients, const BlendWeights& weights) const
{
  const Eigen::Matrix3Xd identity = kit_->identityShape (coefficients);
  if (weights.empty ())
    return identity;
  const Eigen::Matrix3Xd delta = expressionDelta (weights);
  if (coupling_ == ExpressionCoupling::Additive)
    return identity + delta;
  return transfer_->transfer (kit_->getNeutral ().vertices + delta, identity);
}

} // namespace mlwave
} // namespace pcl
