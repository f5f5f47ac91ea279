#pragma once

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/fitting/scan_fit.h>
#include <pcl/mlwave/registration/multilinear_wavelet_registration.h>
#include <pcl/mlwave/pcl/pcl_conversions.h>

#include <pcl/point_types.h>

#include <cmath>
#include <type_traits>

namespace pcl {
namespace mlwave {

template <typename PointT>
MultilinearWaveletRegistration<PointT>::MultilinearWaveletRegistration ()
{
  this->reg_name_ = "MultilinearWaveletRegistration";
  this->max_iterations_ = options_.max_solver_iterations;
  this->corr_dist_threshold_ = options_.max_correspondence_distance;
}

template <typename PointT> void
MultilinearWaveletRegistration<PointT>::setModel (const MultilinearWaveletModel::ConstPtr& model)
{
  if (!model)
    throw InvalidInputError ("MultilinearWaveletRegistration: null model");
  model_ = model;
  fitter_ = std::make_shared<MultilinearWaveletFitter> (model_);
  fitter_->setOptions (options_);
  // Registration::align needs an input source: the model's mean face stands for it.
  const Eigen::Matrix3Xd mean = model_->meanShape ();
  auto source = std::make_shared<PointCloud> ();
  for (Eigen::Index g = 0; g < mean.cols (); ++g)
    if (!model_->getFaceTemplate ().isMasked (g)) {
      PointT point;
      point.getVector3fMap () = mean.col (g).template cast<float> ();
      source->push_back (point);
    }
  Base::setInputSource (source);
}

template <typename PointT> void
MultilinearWaveletRegistration<PointT>::setFittingOptions (const FittingOptions& options)
{
  options.validate ();
  options_ = options;
  this->max_iterations_ = options_.max_solver_iterations;
  this->corr_dist_threshold_ = options_.max_correspondence_distance;
  if (fitter_)
    fitter_->setOptions (options_);
}

template <typename PointT> Mesh
MultilinearWaveletRegistration<PointT>::getFittedMesh () const
{
  if (!model_ || result_.fitted_vertices.cols () == 0)
    throw InvalidInputError ("MultilinearWaveletRegistration: no fit yet (call align first)");
  return model_->getFaceTemplate ().mesh (result_.fitted_vertices);
}

template <typename PointT> void
MultilinearWaveletRegistration<PointT>::getFittedPolygonMesh (pcl::PolygonMesh& mesh) const
{
  toPolygonMesh (getFittedMesh (), mesh);
}

template <typename PointT> void
MultilinearWaveletRegistration<PointT>::computeTransformation (PointCloud& output, const Matrix4& guess)
{
  if (!fitter_)
    throw InvalidInputError ("MultilinearWaveletRegistration: setModel before align");
  // pcl::Registration's own knobs, set since the options were: tau and the iterations per solve.
  FittingOptions options = options_;
  options.max_correspondence_distance = static_cast<double> (this->corr_dist_threshold_);
  options.max_solver_iterations = this->max_iterations_;
  options.validate ();
  fitter_->setOptions (options);
  // The target as a FittingTarget: finite points, with the point type's normals when it has any.
  Eigen::Matrix3Xd points (3, static_cast<Eigen::Index> (target_->size ()));
  Eigen::Matrix3Xd normals;
  constexpr bool with_normals = pcl::traits::has_normal_v<PointT>;
  if (with_normals)
    normals.resize (3, points.cols ());
  Eigen::Index kept = 0;
  bool any_normal = false;
  for (const PointT& point : target_->points) {
    if (!std::isfinite (point.x) || !std::isfinite (point.y) || !std::isfinite (point.z))
      continue;
    points.col (kept) = point.getVector3fMap ().template cast<double> ();
    if constexpr (with_normals) {
      const Eigen::Vector3d normal (point.normal_x, point.normal_y, point.normal_z);
      const double length = normal.norm ();
      const bool usable = length > 0.0 && std::isfinite (length);
      normals.col (kept) = usable ? Eigen::Vector3d (normal / length)
                                  : Eigen::Vector3d::Constant (std::numeric_limits<double>::quiet_NaN ());
      any_normal = any_normal || usable;
    }
    ++kept;
  }
  points.conservativeResize (3, kept);
  if (with_normals)
    normals.conservativeResize (3, kept);
  FittingTarget target (std::move (points), any_normal ? std::move (normals) : Eigen::Matrix3Xd ());
  if (!any_normal)
    target.estimateNormals (normal_neighbours_);

  FittingStart start;
  initialisation_.reset ();
  if (landmarks_.empty () && guess.isIdentity ()) {
    // No landmarks and no guess: fitScan's landmark-free fit. The face and its pose are found on the target (throws
    // NoFaceError without one), fitted, and turned back by the target's symmetry when the options ask for it.
    ScanFit fit = fitScan (*fitter_, target, std::nullopt, initialisation_options_);
    initialisation_ = std::move (fit.initialisation);
    result_ = std::move (fit.result);
  }
  else if (landmarks_.empty ()) {
    // No landmarks: the guess is the similarity, and there is no initialisation stage.
    const Eigen::Matrix3d linear = guess.template topLeftCorner<3, 3> ().template cast<double> ();
    SimilarityTransform similarity;
    similarity.scale = std::cbrt (linear.determinant ());
    if (!(similarity.scale > 0.0))
      throw InvalidInputError ("MultilinearWaveletRegistration: without landmarks the guess must be a similarity");
    similarity.rotation = linear / similarity.scale;
    similarity.translation = guess.template topRightCorner<3, 1> ().template cast<double> ();
    start.similarity = similarity;
    start.run_initialisation = false;
  }
  if (!initialisation_)
    result_ = fitter_->fit (target, landmarks_, start);

  output.clear ();
  for (Eigen::Index g = 0; g < result_.fitted_vertices.cols (); ++g)
    if (!model_->getFaceTemplate ().isMasked (g)) {
      PointT point;
      point.getVector3fMap () = result_.fitted_vertices.col (g).template cast<float> ();
      output.push_back (point);
    }
  output.header = target_->header;
  transformation_ = final_transformation_ = result_.similarity.matrix ().template cast<float> ();
  converged_ = result_.report.settled ();
}

} // namespace mlwave
} // namespace pcl

#define PCL_INSTANTIATE_MultilinearWaveletRegistration(T) template class pcl::mlwave::MultilinearWaveletRegistration<T>;
