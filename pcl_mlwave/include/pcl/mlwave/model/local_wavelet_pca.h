#pragma once

#include <pcl/mlwave/template/face_template.h>
#include <pcl/mlwave/wavelet/lifting_wavelet.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy.h>
#include <pcl/mlwave/wavelet/synthesis_basis.h>
#include <pcl/mlwave/common/units.h>

#include <Eigen/Core>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief The PCA of every wavelet coefficient over the identities of one expression.
  *
  * Coefficient c (hierarchy order) is modelled as mean.col (c) + C_c w with C_c the 3 x 3 matrix of
  * components.col (c) (column-major: entry k + 3 j is coordinate k of component j), whose columns are
  * orthonormal and ordered by decreasing variance, and w its 3 weights; stddev.col (c) holds the standard
  * deviations of the training weights (population, i.e. the square roots of the covariance eigenvalues).
  */
struct CoefficientPca
{
  Eigen::Matrix3Xd mean;        ///< 3 x n
  Eigen::MatrixXd components;   ///< 9 x n
  Eigen::Matrix3Xd stddev;      ///< 3 x n
};

/** \brief The localized wavelet PCA face model (Brunton et al. 2011), the second baseline of the paper's
  * section 6: per expression and per wavelet coefficient, a 3-component PCA over the identities.
  *
  * It does not model expression: one set of PCAs is trained per training expression, and fitting is given
  * the correct expression (paper 6.1). A face of expression e is the wavelet synthesis of all
  * coefficients mean_ec + C_ec w_c. Like MultilinearWaveletModel it carries the hierarchy, the wavelet,
  * its synthesis basis and the face template; public vertex positions use the template's row-major grid
  * order, coefficients and weights the hierarchy's.
  */
class LocalWaveletPca
{
public:
  using Ptr = std::shared_ptr<LocalWaveletPca>;
  using ConstPtr = std::shared_ptr<const LocalWaveletPca>;

  /** \brief Assembles a model; throws InvalidInputError when sizes disagree, the hierarchy is not a grid
    * hierarchy matching the template, a value is not finite, a spread is negative or the labels are not
    * one per expression. */
  LocalWaveletPca (SubdivisionHierarchy::ConstPtr hierarchy, WaveletBasis basis, int cubic_update_rings,
                   FaceTemplate::ConstPtr face_template, int num_identities, std::vector<std::string> expression_labels,
                   std::vector<CoefficientPca> expressions);

  const SubdivisionHierarchy& getHierarchy () const { return *hierarchy_; }
  const SubdivisionHierarchy::ConstPtr& getHierarchyPtr () const { return hierarchy_; }
  const LiftingWavelet& getWavelet () const { return *wavelet_; }
  WaveletBasis getBasis () const { return wavelet_->basis (); }
  int getCubicUpdateRings () const { return wavelet_->cubicUpdateRings (); }
  const FaceTemplate& getFaceTemplate () const { return *face_template_; }
  const FaceTemplate::ConstPtr& getFaceTemplatePtr () const { return face_template_; }
  const SynthesisBasis& getSynthesisBasis () const { return synthesis_basis_; }
  const std::vector<int>& gridToHierarchy () const { return grid_to_hierarchy_; }

  int numCoefficients () const { return hierarchy_->numCoefficients (); }
  int numExpressions () const { return static_cast<int> (expressions_.size ()); }
  int numTrainingIdentities () const { return num_identities_; }
  const std::vector<std::string>& expressionLabels () const { return labels_; }
  /** \brief The index of the expression labelled \a label; throws InvalidInputError if there is none. */
  int expressionIndex (const std::string& label) const;
  const CoefficientPca& expression (int e) const;

  /** \brief Coefficient c of expression e for \a weights (3); the Jacobian is C_ec, constant. */
  void evaluateCoefficient (int e, int c, const Eigen::Ref<const Eigen::Vector3d>& weights, Eigen::Vector3d& value,
                            Eigen::Matrix3d* jacobian = nullptr) const;
  /** \brief Every coefficient of expression e for weights (3 x n); n x 3 in coefficient order. */
  Eigen::MatrixXd coefficientsFor (int e, const Eigen::Matrix3Xd& weights) const;
  /** \brief The weights (3 x n) whose coefficients are the orthogonal projection of \a coefficients (n x 3)
    * onto expression e's model: C_ec^T (x_c - mean_ec). Exact for any coefficient, since the three
    * orthonormal components span R^3. */
  Eigen::Matrix3Xd project (int e, const Eigen::MatrixXd& coefficients) const;

  /** \brief The face (3 x vertices, row-major grid order) of expression e and weights (3 x n). */
  Eigen::Matrix3Xd synthesise (int e, const Eigen::Matrix3Xd& weights) const;
  /** \brief The face of n x 3 coefficients (3 x vertices, row-major grid order). */
  Eigen::Matrix3Xd synthesiseCoefficients (const Eigen::MatrixXd& coefficients) const;
  /** \brief The mean face of expression e over the training identities. */
  Eigen::Matrix3Xd meanShape (int e) const;
  /** \brief The wavelet coefficients (n x 3, coefficient order) of a face (3 x vertices, row-major grid). */
  Eigen::MatrixXd analyse (const Eigen::Matrix3Xd& face) const;

  LengthUnit getUnit () const { return unit_; }
  void setUnit (LengthUnit unit) { unit_ = unit; }
  const std::map<std::string, std::string>& getMetadata () const { return metadata_; }
  void setMetadata (std::map<std::string, std::string> metadata) { metadata_ = std::move (metadata); }

private:
  SubdivisionHierarchy::ConstPtr hierarchy_;
  std::unique_ptr<LiftingWavelet> wavelet_;
  FaceTemplate::ConstPtr face_template_;
  int num_identities_;
  std::vector<std::string> labels_;
  std::vector<CoefficientPca> expressions_;
  SynthesisBasis synthesis_basis_;
  std::vector<int> grid_to_hierarchy_;
  LengthUnit unit_ = LengthUnit::Millimetre;
  std::map<std::string, std::string> metadata_;
};

/** \brief Learns a LocalWaveletPca from a registered database on the template grid.
  *
  * Every shape is wavelet-analysed; then for each expression e and coefficient c the 3 x identities sample
  * of the coefficient gets its mean, covariance (divided by identities) and eigen-decomposition. Component
  * signs are fixed so that each component's largest-magnitude entry is positive (deterministic output).
  */
class LocalWaveletPcaTrainer
{
public:
  struct Options
  {
    WaveletBasis basis = WaveletBasis::Linear;
    int cubic_update_rings = LiftingWavelet::kDefaultCubicUpdateRings;
    /** Worker threads; 0 = all cores. */
    unsigned threads = 0;
  };

  /** \brief Sets the hierarchy and template the shapes live on (the grid sizes must agree). */
  LocalWaveletPcaTrainer (SubdivisionHierarchy::ConstPtr hierarchy, FaceTemplate::ConstPtr face_template);

  /** \brief Trains on \a grid_shapes in the MultilinearWaveletTrainer layout (rows = row-major grid vertices,
    * column 3 * (i * expressions + e) + k). \a expression_labels: one per expression, or empty for "0", "1",
    * ...; throws InvalidInputError for wrong sizes, non-finite data or fewer than 2 identities. */
  LocalWaveletPca train (const Eigen::Ref<const Eigen::MatrixXd>& grid_shapes, int identities, int expressions,
                         const Options& options, std::vector<std::string> expression_labels = {}) const;

private:
  SubdivisionHierarchy::ConstPtr hierarchy_;
  FaceTemplate::ConstPtr face_template_;
};

} // namespace mlwave
} // namespace pcl
