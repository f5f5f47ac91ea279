#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/common/similarity_transform.h>

namespace pcl {
namespace mlwave {

Eigen::Matrix3Xd
SimilarityTransform::apply (const Eigen::Matrix3Xd& points) const
{
  return ((scale * rotation) * points).colwise () + translation;
}

Eigen::Matrix4d
SimilarityTransform::matrix () const
{
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity ();
  m.topLeftCorner<3, 3> () = scale * rotation;
  m.topRightCorner<3, 1> () = translation;
  return m;
}

SimilarityTransform
SimilarityTransform::inverse () const
{
  if (!(scale != 0.0))
    throw InvalidInputError ("a similarity with scale 0 has no inverse");
  SimilarityTransform result;
  result.scale = 1.0 / scale;
  result.rotation = rotation.transpose ();
  result.translation = -(result.scale * (result.rotation * translation));
  return result;
}

SimilarityTransform
operator* (const SimilarityTransform& a, const SimilarityTransform& b)
{
  SimilarityTransform ab;
  ab.scale = a.scale * b.scale;
  ab.rotation = a.rotation * b.rotation;
  ab.translation = a.scale * (a.rotation * b.translation) + a.translation;
  return ab;
}

} // namespace mlwave
} // namespace pcl
