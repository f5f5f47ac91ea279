#pragma once

#include <pcl/mlwave/model/multilinear_model.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>
#include <pcl/mlwave/common/progress.h>

#include <Eigen/Core>

namespace pcl {
namespace mlwave {

/** \brief What MultilinearWaveletTrainer::train can report besides the model, for evaluation (leave-one-out
  * projections need each coefficient's training expression weights, compactness curves its mode spectra).
  * Column c belongs to coefficient c (hierarchy order). */
struct MultilinearWaveletTrainingDetails
{
  /** Request: also compute the mode spectra (one more small eigen-decomposition pair per coefficient). */
  bool want_spectra = false;
  /** (identities * m2) x n: U2 of coefficient c, column-major (entry i + identities * j2). */
  Eigen::MatrixXd identity_weights;
  /** (expressions * m3) x n: U3 of coefficient c, column-major (entry e + expressions * j3). */
  Eigen::MatrixXd expression_weights;
  /** min (identities, 3 * expressions) x n: squared singular values of the coefficient's centred identity
    * unfolding, largest first (only with want_spectra). */
  Eigen::MatrixXd identity_variances;
  /** min (expressions, 3 * identities) x n: the same for the expression unfolding. */
  Eigen::MatrixXd expression_variances;
};

/** \brief Learns a MultilinearWaveletModel from a registered database on the template grid (paper section 4).
  *
  * Every training shape is wavelet-analysed (one batched pass of D over all shapes); then each coefficient's
  * 3 x identities x expressions tensor gets its own truncated HOSVD, in parallel over coefficients.
  */
class MultilinearWaveletTrainer
{
public:
  struct Options
  {
    int identity_rank = 3;
    int expression_rank = 3;
    WaveletBasis basis = WaveletBasis::Linear;
    /** Worker threads; 0 = all cores. */
    unsigned threads = 0;
    /** Told of each coefficient model trained (empty: nothing reported). */
    ProgressCallback progress;
  };

  /** \brief Sets the hierarchy and template the shapes live on (the grid sizes must agree). */
  MultilinearWaveletTrainer (SubdivisionHierarchy::ConstPtr hierarchy, FaceTemplate::ConstPtr face_template);

  /** \brief Trains on \a grid_shapes: rows = grid vertices in the template's row-major order, columns
    * 3 * (identities * expressions), column 3 * (i * expressions + e) + k holding coordinate k of identity i
    * in expression e. Throws InvalidInputError for wrong sizes, non-finite data or bad ranks.
    * \param[out] details when not null, receives the per-coefficient training weights (and spectra). */
  MultilinearWaveletModel train (const Eigen::Ref<const Eigen::MatrixXd>& grid_shapes, int identities, int expressions,
                                 const Options& options, MultilinearWaveletTrainingDetails* details = nullptr) const;

private:
  SubdivisionHierarchy::ConstPtr hierarchy_;
  FaceTemplate::ConstPtr face_template_;
};

/** \brief The mean and the spread (population standard deviation) of each column of \a weights (rows =
  * training samples): the centre and scale of the box prior of one mode. */
void
weightStatistics (const Eigen::MatrixXd& weights, Eigen::Ref<Eigen::VectorXd> mean, Eigen::Ref<Eigen::VectorXd> stddev);

} // namespace mlwave
} // namespace pcl
