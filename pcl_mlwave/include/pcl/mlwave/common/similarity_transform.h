#pragma once
// The similarity value type, below io/ and fitting/: the fit's files (io/fit_result_io.h) store one, the fitters
// and the estimation from landmarks (fitting/similarity_estimation.h) produce one.

#include <Eigen/Core>

namespace pcl {
namespace mlwave {

/** \brief A similarity transform y = scale * rotation * x + translation (rotation proper, det +1). */
struct SimilarityTransform
{
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity ();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero ();

  /** \brief The image of \a point. */
  Eigen::Vector3d apply (const Eigen::Vector3d& point) const { return scale * (rotation * point) + translation; }
  /** \brief The images of \a points (3 x n). */
  Eigen::Matrix3Xd apply (const Eigen::Matrix3Xd& points) const;
  /** \brief The linear part, scale * rotation. */
  Eigen::Matrix3d linear () const { return scale * rotation; }
  /** \brief The homogeneous 4 x 4 matrix. */
  Eigen::Matrix4d matrix () const;
  /** \brief The inverse transform (scale must be nonzero). */
  SimilarityTransform inverse () const;
};

/** \brief The composition a o b: b first, then a. */
SimilarityTransform
operator* (const SimilarityTransform& a, const SimilarityTransform& b);

} // namespace mlwave
} // namespace pcl
