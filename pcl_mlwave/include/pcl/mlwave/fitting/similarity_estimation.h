#pragma once

#include <pcl/mlwave/common/landmark_set.h>
#include <pcl/mlwave/common/similarity_transform.h>

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief A fitted similarity with its residual: rms_error = sqrt (sum w |T x - y|^2 / sum w). */
struct SimilarityFit
{
  SimilarityTransform transform;
  double rms_error = 0.0;
  std::size_t num_pairs = 0;  ///< pairs with a positive weight
};

/** \brief Least-squares similarity between corresponding point pairs (Umeyama 1991).
  *
  * Minimises sum_i w_i |s R x_i + t - y_i|^2 over s > 0, R in SO(3) and t. With the weighted centroids and
  * cross-covariance Sigma = U D V^T, R = U S V^T with S = diag (1, 1, det (U V^T)) (reflection-safe), and
  * s = trace (D S) / var (x); for noise-free data s is the RMS ratio of the centred sets, as the reference
  * computes it. Needs at least 3 non-collinear pairs with positive weight.
  */
class SimilarityEstimation
{
public:
  /** \brief Relative second singular value of the centred source scatter below which the points count as
    * collinear. */
  static constexpr double kCollinearityTolerance = 1e-10;

  /** \brief The similarity mapping \a source onto \a target (both 3 x n, column i corresponds); \a weights
    * (n, non-negative) may be empty for equal weights. Throws InvalidInputError for size mismatches,
    * non-finite values, negative weights, fewer than 3 pairs with positive weight, or collinear points. */
  static SimilarityFit
  estimate (const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
            const Eigen::VectorXd& weights = Eigen::VectorXd ());

  /** \brief As estimate (), with the scale held at 1: the least-squares rigid motion (Kabsch). */
  static SimilarityFit
  estimateRigid (const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
                 const Eigen::VectorXd& weights = Eigen::VectorXd ());

  /** \brief The similarity mapping the landmarks of \a source onto the landmarks of \a target with the same
    * names (in \a source's order); names only one set holds are skipped. Throws as estimate () does. */
  static SimilarityFit
  estimate (const LandmarkSet& source, const LandmarkSet& target);

  /** \brief The rigid motion between the landmarks with the same names, as estimate (source, target) pairs them. */
  static SimilarityFit
  estimateRigid (const LandmarkSet& source, const LandmarkSet& target);
};

/** \brief Pairs of landmark names that trade places under a left/right mirror of the labelling. */
using LabelSwapTable = std::vector<std::pair<std::string, std::string>>;

/** \brief The left/right label pairs of the Bosphorus .lm3 labels ("Outer left eye corner" <-> "Outer right
  * eye corner", ...); midline labels (nose tip, chin, lips) map to themselves. */
const LabelSwapTable&
bosphorusLeftRightSwaps ();

/** \brief The left/right pairs of the pcl_mlwave template landmark names (eye_left_outer_corner <->
  * eye_right_outer_corner, ...), for sets already translated by a LandmarkMapping. */
const LabelSwapTable&
templateLeftRightSwaps ();

/** \brief Both fits of detectMirroredLabelling and its verdict. */
struct MirroredLabellingResult
{
  /** \brief True when the swapped labelling fits far better (see detectMirroredLabelling). */
  bool mirrored = false;
  /** \brief False when fewer than 4 common landmarks, no swap pair present, or a fit was impossible: then
    * mirrored is false and says nothing. */
  bool determined = false;
  SimilarityFit as_given;
  SimilarityFit swapped;
};

/** \brief The default factor: the swapped labelling must fit with an RMS error at most 1/3 of the labelling
  * as given. A correctly labelled face fits to the landmark noise, a mirrored one leaves errors of the order
  * of half the eye distance, so real cases differ by far more than 3; noise alone does not reach it. */
constexpr double kDefaultMirrorRmsRatio = 3.0;

/** \brief Detects a left/right mix-up in \a data's labels relative to \a model's.
  *
  * Fits the similarity model -> data once with the names as given and once with every name of \a swaps
  * replaced by its partner on the data side. Reports mirrored when both fits use at least 4 common landmarks
  * and rms (as given) > \a rms_ratio * rms (swapped). A similarity cannot reflect, so a mirrored labelling
  * leaves a large residual that swapping removes. mlw_fit can warn and refit with the swapped names.
  */
MirroredLabellingResult
detectMirroredLabelling (const LandmarkSet& model, const LandmarkSet& data, const LabelSwapTable& swaps,
                         double rms_ratio = kDefaultMirrorRmsRatio);

/** \brief \a landmarks with every name in \a swaps replaced by its partner (the correction after a mirrored
  * verdict); positions, order and unit are kept. */
LandmarkSet
swapLabels (const LandmarkSet& landmarks, const LabelSwapTable& swaps);

} // namespace mlwave
} // namespace pcl
