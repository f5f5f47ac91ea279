#pragma once

#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/fitting_options.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/common/mesh.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <pcl/PolygonMesh.h>
#include <pcl/registration/registration.h>

#include <memory>
#include <optional>
#include <string>

namespace pcl {
namespace mlwave {

/** \brief The multilinear wavelet face fit as a pcl::Registration, so that it drops into a PCL pipeline after
  * scan filtering: setModel (), setInputTarget (scan), setTargetLandmarks (), align (output).
  *
  * The "source" is the model: setModel () makes its mean face the input source. align () fits identity and
  * expression weights and a similarity (scale included) to the target (MultilinearWaveletFitter). The output
  * cloud holds the fitted surface's unmasked grid vertices in the target's frame, in grid order;
  * getFinalTransformation () is the similarity model -> target. Target normals are used where the point type
  * has finite ones, estimated from neighbours where it has none; point-to-point is used where no normal can
  * be had. Without landmarks (setTargetLandmarks not called, or given an empty set) a guess passed to align () is
  * taken as the model -> target similarity; with no guess either (identity) the face and its pose are found on the
  * target (initialisePoseAutomatically; getAutomaticInitialisation () says how well), the fit turned back by the
  * target's symmetry as fitScan does (refitBySymmetry, when the options' symmetry_refinement is on), and a target
  * holding no face throws NoFaceError. Errors (too few landmarks, landmarks off the surface, no model) throw pcl::mlwave exceptions.
  *
  * The pcl::Registration knobs map onto the fitting options: setMaxCorrespondenceDistance () is tau
  * (max_correspondence_distance, mm) and setMaximumIterations () the Levenberg-Marquardt iterations per solve
  * (max_solver_iterations); setFittingOptions () sets both back. hasConverged () is FitReport::settled (): the
  * last pass ended on the solver's convergence test, or its last iteration changed the cost by less than 0.01 %.
  */
template <typename PointT>
class MultilinearWaveletRegistration : public pcl::Registration<PointT, PointT, float>
{
public:
  using Base = pcl::Registration<PointT, PointT, float>;
  using PointCloud = pcl::PointCloud<PointT>;
  using Matrix4 = typename Base::Matrix4;
  using Ptr = std::shared_ptr<MultilinearWaveletRegistration<PointT>>;
  using ConstPtr = std::shared_ptr<const MultilinearWaveletRegistration<PointT>>;

  MultilinearWaveletRegistration ();

  /** \brief The model to fit; its mean face becomes the input source. */
  void setModel (const MultilinearWaveletModel::ConstPtr& model);
  const MultilinearWaveletModel::ConstPtr& getModel () const { return model_; }

  /** \brief Fitting parameters (launch_configs/fit_*.yaml through loadFittingOptions). */
  void setFittingOptions (const FittingOptions& options);
  const FittingOptions& getFittingOptions () const { return options_; }

  /** \brief Landmarks on the target, named as the template names them (any subset). */
  void setTargetLandmarks (const LandmarkSet& landmarks) { landmarks_ = landmarks; }
  const LandmarkSet& getTargetLandmarks () const { return landmarks_; }

  /** \brief How a fit without landmarks and guess finds the pose (automatic_initialisation.h). */
  void setAutomaticInitialisationOptions (const AutomaticInitialisationOptions& options)
  {
    options.validate ();
    initialisation_options_ = options;
  }
  /** \brief The pose found by the last align () without landmarks and guess; empty otherwise. */
  const std::optional<AutomaticInitialisation>& getAutomaticInitialisation () const { return initialisation_; }

  /** \brief Neighbours for normals estimated on a target without them. */
  void setNormalEstimationNeighbours (int neighbours) { normal_neighbours_ = neighbours; }

  /** \brief Everything the last align () found: weights per coefficient, shape, similarity, per-vertex
    * distances, convergence report. */
  const FitResult& getFitResult () const { return result_; }
  const Eigen::MatrixXd& getIdentityWeights () const { return result_.identity_weights; }
  const Eigen::MatrixXd& getExpressionWeights () const { return result_.expression_weights; }
  /** \brief Per grid vertex distance (mm) to the nearest target point; NaN for masked vertices. */
  const Eigen::VectorXd& getVertexResiduals () const { return result_.vertex_distances; }
  const FitReport& getConvergenceReport () const { return result_.report; }

  /** \brief The fitted surface as a mesh in the target frame (masked grid faces left out). */
  Mesh getFittedMesh () const;
  /** \brief The same as a pcl::PolygonMesh. */
  void getFittedPolygonMesh (pcl::PolygonMesh& mesh) const;

protected:
  void computeTransformation (PointCloud& output, const Matrix4& guess) override;

private:
  using Base::converged_;
  using Base::final_transformation_;
  using Base::target_;
  using Base::transformation_;

  MultilinearWaveletModel::ConstPtr model_;
  std::shared_ptr<MultilinearWaveletFitter> fitter_;
  FittingOptions options_ = recommendedFittingOptions ();
  LandmarkSet landmarks_;
  int normal_neighbours_ = 12;
  FitResult result_;
  AutomaticInitialisationOptions initialisation_options_;
  std::optional<AutomaticInitialisation> initialisation_;
};

} // namespace mlwave
} // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl/mlwave/registration/impl/multilinear_wavelet_registration.hpp>
#else
#include <pcl/point_types.h>
// Compiled once in the library for the shipped point types.
extern template class pcl::mlwave::MultilinearWaveletRegistration<pcl::PointXYZ>;
extern template class pcl::mlwave::MultilinearWaveletRegistration<pcl::PointNormal>;
extern template class pcl::mlwave::MultilinearWaveletRegistration<pcl::PointXYZRGBNormal>;
#endif
