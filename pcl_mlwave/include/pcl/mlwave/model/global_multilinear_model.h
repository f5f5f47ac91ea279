#pragma once

#include <pcl/mlwave/template/face_template.h>
#include <pcl/mlwave/model/multilinear_model.h>
#include <pcl/mlwave/common/units.h>

#include <Eigen/Core>

#include <map>
#include <memory>
#include <string>

namespace pcl {
namespace mlwave {

/** \brief Truncation of the two weight modes of GlobalMultilinearModel (GlobalMultilinearModel::Options). */
struct GlobalMultilinearOptions
{
  /** \brief The default share of each mode's variance that automatic truncation keeps. */
  static constexpr double kDefaultVarianceFraction = 0.98;

  /** m2; 0 = the smallest rank keeping variance_fraction of the identity mode's variance. */
  int identity_rank = 0;
  /** m3; 0 = the smallest rank keeping variance_fraction of the expression mode's variance. */
  int expression_rank = 0;
  /** Used for the ranks left at 0; in (0, 1]. */
  double variance_fraction = kDefaultVarianceFraction;
  /** Worker threads for the Gram and core passes; 0 = all cores. */
  unsigned threads = 0;
};

/** \brief The global multilinear face model (Bolkart and Wuhrer), the baseline of the paper's section 6.
  *
  * One truncated HOSVD of whole faces on the template grid: the shape vector has d1 = 3 x grid vertices
  * entries, vertex-interleaved (entry 3 g + k is coordinate k of row-major grid vertex g, the memory layout
  * of a 3 x vertices Eigen::Matrix3Xd), and a face is s(w2, w3) = mean + M x2 w2 x3 w3 with one identity
  * vector w2 (m2 entries) and one expression vector w3 (m3) for the whole face.
  *
  * The model keeps the face template it lives on, the mode spectra of its training data (for compactness
  * curves and for choosing ranks), and the statistics of the training weights (the rows of U2 and U3) that
  * a box prior is centred on and scaled by.
  */
class GlobalMultilinearModel
{
public:
  using Ptr = std::shared_ptr<GlobalMultilinearModel>;
  using ConstPtr = std::shared_ptr<const GlobalMultilinearModel>;

  /** \brief The default share of each mode's variance that automatic truncation keeps. */
  static constexpr double kDefaultVarianceFraction = GlobalMultilinearOptions::kDefaultVarianceFraction;
  using Options = GlobalMultilinearOptions;

  /** \brief Mean and spread (population standard deviation) of the training weights of one mode. */
  struct WeightStatistics
  {
    Eigen::VectorXd mean;
    Eigen::VectorXd stddev;
  };

  /** \brief Assembles a model (e.g. when loading). \a tensor must have shape dimension 3 x template vertices;
    * \a spectra hold the training data's singular values (numIdentities / numExpressions of them,
    * non-negative, largest first); the statistics match the ranks. Throws InvalidInputError otherwise. */
  GlobalMultilinearModel (FaceTemplate::ConstPtr face_template, MultilinearModel tensor, ModeSpectra spectra,
                          WeightStatistics identity_statistics, WeightStatistics expression_statistics);

  /** \brief Trains on \a grid_shapes: rows = grid vertices in the template's row-major order, 3 columns per
    * shape, column 3 * (i * expressions + e) + k holding coordinate k of identity i in expression e (the
    * MultilinearWaveletTrainer layout).
    *
    * The HOSVD is computed without materialising the centred tensor or its unfoldings (which would take
    * three more copies of the data, 1.5 GB each for 99 x 25 shapes on the default grid): the mode Grams
    * (identities^2 and expressions^2) and the core are accumulated over slabs of vertex rows, each slab
    * centred on the fly. The result is the same decomposition MultilinearModel::train computes.
    * Throws InvalidInputError for wrong sizes, non-finite data, ranks outside [0, mode size] or a bad
    * variance fraction. */
  static GlobalMultilinearModel
  train (FaceTemplate::ConstPtr face_template, const Eigen::Ref<const Eigen::MatrixXd>& grid_shapes, int identities,
         int expressions, const Options& options = Options ());

  /** \brief The smallest rank whose leading singular values keep \a fraction of the variance (sum of
    * squares) of \a singular_values; at least 1, at most their number. */
  static int
  rankForVarianceFraction (const Eigen::VectorXd& singular_values, double fraction);

  const FaceTemplate& getFaceTemplate () const { return *face_template_; }
  const FaceTemplate::ConstPtr& getFaceTemplatePtr () const { return face_template_; }
  /** \brief The underlying tensor model (shape dimension 3 x vertices, vertex-interleaved). */
  const MultilinearModel& getTensor () const { return tensor_; }
  /** \brief Singular values of the training data's identity and expression unfoldings (all of them). */
  const ModeSpectra& getSpectra () const { return spectra_; }
  const WeightStatistics& getIdentityStatistics () const { return identity_statistics_; }
  const WeightStatistics& getExpressionStatistics () const { return expression_statistics_; }

  int numVertices () const { return static_cast<int> (face_template_->numVertices ()); }
  int identityRank () const { return tensor_.identityRank (); }
  int expressionRank () const { return tensor_.expressionRank (); }
  int numTrainingIdentities () const { return tensor_.numIdentities (); }
  int numTrainingExpressions () const { return tensor_.numExpressions (); }

  /** \brief The share of the identity mode's variance that the identity rank keeps. */
  double keptIdentityVariance () const;
  /** \brief The share of the expression mode's variance that the expression rank keeps. */
  double keptExpressionVariance () const;

  /** \brief Training weights of identity \a i (row i of U2) and of expression \a e (row e of U3). */
  Eigen::VectorXd trainingIdentityWeights (int i) const;
  Eigen::VectorXd trainingExpressionWeights (int e) const;

  /** \brief The face s(w2, w3), 3 x vertices in row-major grid order. */
  Eigen::Matrix3Xd evaluate (const Eigen::Ref<const Eigen::VectorXd>& identity,
                             const Eigen::Ref<const Eigen::VectorXd>& expression) const;

  /** \brief s(w2, w3) and, when asked, ds/dw2 ((3 x vertices) x m2) and ds/dw3 ((3 x vertices) x m3), rows
    * vertex-interleaved (row 3 g + k). */
  void evaluate (const Eigen::Ref<const Eigen::VectorXd>& identity, const Eigen::Ref<const Eigen::VectorXd>& expression,
                 Eigen::Matrix3Xd& shape, Eigen::MatrixXd* identity_jacobian, Eigen::MatrixXd* expression_jacobian) const;

  /** \brief The mean training face (3 x vertices). */
  Eigen::Matrix3Xd meanShape () const;

  LengthUnit getUnit () const { return unit_; }
  void setUnit (LengthUnit unit) { unit_ = unit; }
  const std::map<std::string, std::string>& getMetadata () const { return metadata_; }
  void setMetadata (std::map<std::string, std::string> metadata) { metadata_ = std::move (metadata); }

private:
  FaceTemplate::ConstPtr face_template_;
  MultilinearModel tensor_;
  ModeSpectra spectra_;
  WeightStatistics identity_statistics_;
  WeightStatistics expression_statistics_;
  LengthUnit unit_ = LengthUnit::Millimetre;
  std::map<std::string, std::string> metadata_;
};

} // namespace mlwave
} // namespace pcl
