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

namespace pcl {
namespace mlwave {

/** \brief The multilinear wavelet model (paper section 3): one tiny multilinear model per wavelet coefficient.
  *
  * Coefficient c (in the hierarchy's coefficient order, c = finest vertex index) is modelled as
  * s_c(w2_c, w3_c) = mean_c + M_c x2 w2_c x3 w3_c, with M_c a 3 x m2 x m3 core and (w2_c, w3_c) its own
  * identity and expression weights. The face is the wavelet synthesis of all s_c. The model also carries
  * what fitting needs around it: the hierarchy, the wavelet basis, the face template on the grid (mask,
  * faces, landmarks, evaluation regions), the statistics of the training weights for the box prior, the
  * unit, and the training metadata.
  *
  * Vertex orders: the template indexes the grid row-major (FaceTemplate); the hierarchy nests its levels.
  * gridToHierarchy()[g] maps one to the other; every public function taking or returning vertex
  * positions uses the template's row-major order (3 x vertices), coefficients use the hierarchy's.
  */
class MultilinearWaveletModel
{
public:
  using Ptr = std::shared_ptr<MultilinearWaveletModel>;
  using ConstPtr = std::shared_ptr<const MultilinearWaveletModel>;

  /** \brief The per-coefficient parameters, one column per coefficient. */
  struct Coefficients
  {
    Eigen::Matrix3Xd mean;              ///< 3 x n
    Eigen::MatrixXd core;               ///< (3 * m2 * m3) x n; column c is M_c, entry k + 3 * (j2 * m3 + j3)
    Eigen::MatrixXd identity_mean;      ///< m2 x n: mean of the training identity weights (box centre)
    Eigen::MatrixXd expression_mean;    ///< m3 x n
    Eigen::MatrixXd identity_stddev;    ///< m2 x n: spread of the training identity weights
    Eigen::MatrixXd expression_stddev;  ///< m3 x n
  };

  /** \brief Assembles a model; throws InvalidInputError when sizes disagree (template vs hierarchy vs
    * coefficients) or the hierarchy is not a grid hierarchy matching the template. */
  MultilinearWaveletModel (SubdivisionHierarchy::ConstPtr hierarchy, WaveletBasis basis,
                           FaceTemplate::ConstPtr face_template, int num_identities, int num_expressions,
                           Coefficients coefficients, int cubic_update_rings = LiftingWavelet::kDefaultCubicUpdateRings);

  const SubdivisionHierarchy& getHierarchy () const { return *hierarchy_; }
  const SubdivisionHierarchy::ConstPtr& getHierarchyPtr () const { return hierarchy_; }
  const LiftingWavelet& getWavelet () const { return *wavelet_; }
  WaveletBasis getBasis () const { return wavelet_->basis (); }
  const FaceTemplate& getFaceTemplate () const { return *face_template_; }
  const FaceTemplate::ConstPtr& getFaceTemplatePtr () const { return face_template_; }
  /** \brief The synthesis basis (built once, at construction). */
  const SynthesisBasis& getSynthesisBasis () const { return synthesis_basis_; }

  int numCoefficients () const { return static_cast<int> (coefficients_.mean.cols ()); }
  int identityRank () const { return static_cast<int> (coefficients_.identity_mean.rows ()); }
  int expressionRank () const { return static_cast<int> (coefficients_.expression_mean.rows ()); }
  /** \brief Training samples per mode (N in the reference's box half-width k / sqrt (N)). */
  int numTrainingIdentities () const { return num_identities_; }
  int numTrainingExpressions () const { return num_expressions_; }
  const Coefficients& getCoefficients () const { return coefficients_; }
  /** \brief Row-major grid vertex g -> hierarchy finest vertex (= coefficient) index. */
  const std::vector<int>& gridToHierarchy () const { return grid_to_hierarchy_; }

  LengthUnit getUnit () const { return unit_; }
  void setUnit (LengthUnit unit) { unit_ = unit; }
  const std::map<std::string, std::string>& getMetadata () const { return metadata_; }
  void setMetadata (std::map<std::string, std::string> metadata) { metadata_ = std::move (metadata); }

  /** \brief s_c (w2, w3) and, when asked, ds/dw2 (3 x m2) and ds/dw3 (3 x m3): the model is bilinear. */
  void evaluateCoefficient (int c, const Eigen::Ref<const Eigen::VectorXd>& identity,
                            const Eigen::Ref<const Eigen::VectorXd>& expression, Eigen::Vector3d& value,
                            Eigen::Matrix3Xd* identity_jacobian = nullptr,
                            Eigen::Matrix3Xd* expression_jacobian = nullptr) const;

  /** \brief Every coefficient for per-coefficient weights (m2 x n, m3 x n); n x 3 in coefficient order. */
  Eigen::MatrixXd coefficientsFor (const Eigen::MatrixXd& identity, const Eigen::MatrixXd& expression) const;

  /** \brief The face (3 x vertices, row-major grid order) of per-coefficient weights. */
  Eigen::Matrix3Xd synthesise (const Eigen::MatrixXd& identity, const Eigen::MatrixXd& expression) const;
  /** \brief The face of n x 3 coefficients (3 x vertices, row-major grid order). */
  Eigen::Matrix3Xd synthesiseCoefficients (const Eigen::MatrixXd& coefficients) const;
  /** \brief The synthesis of every coefficient's training mean: exactly the mean training shape (the
    * wavelet is linear). Evaluating at the mean weights gives it only at full rank. */
  Eigen::Matrix3Xd meanShape () const;

private:
  SubdivisionHierarchy::ConstPtr hierarchy_;
  std::unique_ptr<LiftingWavelet> wavelet_;
  FaceTemplate::ConstPtr face_template_;
  int num_identities_;
  int num_expressions_;
  Coefficients coefficients_;
  SynthesisBasis synthesis_basis_;
  std::vector<int> grid_to_hierarchy_;
  LengthUnit unit_ = LengthUnit::Millimetre;
  std::map<std::string, std::string> metadata_;
};

/** \brief The permutation from row-major grid vertices to the finest vertices of a grid hierarchy whose
  * finest level has the template's rows and columns; throws InvalidInputError if they do not match. */
std::vector<int>
gridToHierarchyPermutation (const SubdivisionHierarchy& hierarchy, const GridSize& grid);

} // namespace mlwave
} // namespace pcl
