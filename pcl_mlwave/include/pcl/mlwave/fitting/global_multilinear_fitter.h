#pragma once

#include <pcl/mlwave/fitting/fit_result.h>
#include <pcl/mlwave/fitting/fitting_options.h>
#include <pcl/mlwave/fitting/fitting_target.h>
#include <pcl/mlwave/model/global_multilinear_model.h>
#include <pcl/mlwave/common/landmark_set.h>

#include <memory>

namespace pcl {
namespace mlwave {

/** \brief Fits the global multilinear baseline (GlobalMultilinearModel) to a scan with the inputs and outputs of
  * MultilinearWaveletFitter, after the authors' global fitter (Bolkart and Wuhrer, CVIU 2015).
  *
  * Schedule: the similarity from the landmarks on the mean face; an initialisation of landmark_passes
  * rounds, each re-solving the similarity and then the landmark term alone over all weights (box half-width
  * landmark_box_half_width); then passes () surface passes with the similarity fixed, each a fresh
  * nearest-neighbour search (tau, the normal test, masked vertices skipped) and one Ceres problem over all
  * identity and expression weights: point-to-plane (point-to-point where the target has no normal) plus the
  * landmark term weighted rho_L |X| / |L|, bounds mean +- surface_box_half_width * stddev of the training
  * weights (widened to hold the initialisation). All residuals are one cost function whose Jacobian comes
  * from GlobalMultilinearModel::evaluate.
  *
  * FitResult::identity_weights and expression_weights hold the global weight vectors as m2 x 1 and m3 x 1.
  * The options' level schedule, smoothing and temporal weights and the solver choice do not apply.
  */
class GlobalMultilinearFitter
{
public:
  using Ptr = std::shared_ptr<GlobalMultilinearFitter>;

  /** \brief Surface passes of the authors' global fitter. */
  static constexpr int kDefaultSurfacePasses = 6;

  /** \brief Throws InvalidInputError for a null model. */
  explicit GlobalMultilinearFitter (GlobalMultilinearModel::ConstPtr model);

  /** \brief Sets the options; throws InvalidInputError when they are out of range. */
  void setOptions (const FittingOptions& options);
  const FittingOptions& getOptions () const { return options_; }
  const GlobalMultilinearModel& getModel () const { return *model_; }

  /** \brief Sets the number of surface passes (at least 0; InvalidInputError otherwise). */
  void setSurfacePasses (int passes);
  int getSurfacePasses () const { return surface_passes_; }

  /** \brief Fits \a target (scan frame, mm) given \a landmarks (template names, scan frame, mm; names the
    * template lacks are ignored). Throws InvalidInputError for fewer than min_landmarks template landmarks or
    * a landmark farther than max_landmark_surface_distance from the scan. */
  FitResult
  fit (const FittingTarget& target, const LandmarkSet& landmarks) const;

private:
  GlobalMultilinearModel::ConstPtr model_;
  FittingOptions options_;
  int surface_passes_ = kDefaultSurfacePasses;
};

} // namespace mlwave
} // namespace pcl
