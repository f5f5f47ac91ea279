#include <pcl/mlwave/fitting/local_pca_adapter.h>

namespace pcl {
namespace mlwave {

MultilinearWaveletModel
localPcaAsMultilinearWavelet (const LocalWaveletPca& pca, int expression)
{
  const CoefficientPca& source = pca.expression (expression);  // throws for a bad index
  const Eigen::Index n = pca.numCoefficients ();
  MultilinearWaveletModel::Coefficients coefficients;
  coefficients.mean = source.mean;
  // LocalWaveletPca stores C_c column-major (k + 3 j), the core's layout k + 3 (j2 m3 + j3) for m3 = 1.
  coefficients.core = source.components;
  coefficients.identity_mean = Eigen::MatrixXd::Zero (3, n);
  coefficients.identity_stddev = source.stddev;
  coefficients.expression_mean = Eigen::MatrixXd::Ones (1, n);
  coefficients.expression_stddev = Eigen::MatrixXd::Zero (1, n);
  MultilinearWaveletModel model (pca.getHierarchyPtr (), pca.getBasis (), pca.getFaceTemplatePtr (),
                                 pca.numTrainingIdentities (), 1, std::move (coefficients), pca.getCubicUpdateRings ());
  model.setUnit (pca.getUnit ());
  auto metadata = pca.getMetadata ();
  metadata["local_pca_expression"] = pca.expressionLabels ()[static_cast<std::size_t> (expression)];
  model.setMetadata (std::move (metadata));
  return model;
}

} // namespace mlwave
} // namespace pcl
