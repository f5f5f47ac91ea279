#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/template/face_template.h>
#include "synthesised_point.h"
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <map>
#include <string>

namespace pcl {
namespace mlwave {

SynthesisedPoint::SynthesisedPoint (const MultilinearWaveletModel& model,
                                    const std::vector<CoefficientContribution>& contributions, BlockLayout layout)
: SynthesisedPoint (model, contributions, layout, true)
{}

SynthesisedPoint
SynthesisedPoint::description (const MultilinearWaveletModel& model,
                               const std::vector<CoefficientContribution>& contributions, BlockLayout layout)
{
  return SynthesisedPoint (model, contributions, layout, false);
}

SynthesisedPoint::SynthesisedPoint (const MultilinearWaveletModel& model,
                                    const std::vector<CoefficientContribution>& contributions, BlockLayout layout,
                                    bool copy_model_data)
: m2_ (model.identityRank ()), m3_ (model.expressionRank ()), layout_ (layout)
{
  if (contributions.empty ())
    throw InvalidInputError ("synthesised point: no coefficient contributes");
  const auto k = static_cast<Eigen::Index> (contributions.size ());
  if (copy_model_data) {
    means_.resize (3, k);
    cores_.resize (3 * m2_ * m3_, k);
  }
  coefficients_.reserve (contributions.size ());
  weights_.reserve (contributions.size ());
  const MultilinearWaveletModel::Coefficients& model_coefficients = model.getCoefficients ();
  for (Eigen::Index i = 0; i < k; ++i) {
    const CoefficientContribution& entry = contributions[static_cast<std::size_t> (i)];
    if (entry.coefficient < 0 || entry.coefficient >= model.numCoefficients ())
      throw InvalidInputError ("synthesised point: coefficient " + std::to_string (entry.coefficient) + " out of range");
    if (i > 0 && entry.coefficient == coefficients_.back ())
      throw InvalidInputError ("synthesised point: coefficient " + std::to_string (entry.coefficient) + " repeats");
    coefficients_.push_back (entry.coefficient);
    weights_.push_back (entry.weight);
    if (!copy_model_data)
      continue;
    means_.col (i) = model_coefficients.mean.col (entry.coefficient);
    cores_.col (i) = model_coefficients.core.col (entry.coefficient);
  }
}

SynthesisedPoint::SynthesisedPoint (const MultilinearWaveletModel& model, const VertexCoefficientMap& map,
                                    const std::vector<GridWeight>& vertices)
: SynthesisedPoint (model, map.contributions (vertices))
{}

std::vector<int>
SynthesisedPoint::parameterBlockSizes () const
{
  std::vector<int> sizes;
  for (std::size_t k = 0; k < coefficients_.size (); ++k) {
    if (layout_ == BlockLayout::Joint)
      sizes.push_back (m2_ + m3_);
    else {
      sizes.push_back (m2_);
      sizes.push_back (m3_);
    }
  }
  return sizes;
}

std::vector<double*>
SynthesisedPoint::parameterBlocks (Eigen::MatrixXd& joint_weights) const
{
  if (layout_ != BlockLayout::Joint)
    throw InvalidInputError ("synthesised point: one weight matrix needs the joint block layout");
  std::vector<double*> blocks;
  for (int c : coefficients_) {
    if (joint_weights.rows () != m2_ + m3_ || c >= joint_weights.cols ())
      throw InvalidInputError ("synthesised point: joint weights must be " + std::to_string (m2_ + m3_) + " x n");
    blocks.push_back (joint_weights.col (c).data ());
  }
  return blocks;
}

std::vector<double*>
SynthesisedPoint::parameterBlocks (Eigen::MatrixXd& identity, Eigen::MatrixXd& expression) const
{
  if (layout_ != BlockLayout::Separate)
    throw InvalidInputError ("synthesised point: two weight matrices need the separate block layout");
  std::vector<double*> blocks;
  for (int c : coefficients_) {
    if (identity.rows () != m2_ || expression.rows () != m3_ || c >= identity.cols () || c >= expression.cols ())
      throw InvalidInputError ("synthesised point: weight matrices must be " + std::to_string (m2_) + " x n and " +
                               std::to_string (m3_) + " x n");
    blocks.push_back (identity.col (c).data ());
    blocks.push_back (expression.col (c).data ());
  }
  return blocks;
}

namespace {

/** evaluate () for compile-time ranks and residual rows: the fitting hot path (m2 = m3 = 3 in every model
  * the paper trains), free of heap temporaries. */
template <int M2, int M3, int Rows, bool Joint> Eigen::Vector3d
evaluateFixed (const std::vector<double>& alphas, const Eigen::Matrix3Xd& means, const Eigen::MatrixXd& cores,
               double const* const* parameters, const Eigen::Matrix<double, Eigen::Dynamic, 3>& projection_dynamic,
               double** jacobians)
{
  using Core = Eigen::Matrix<double, 3, M2 * M3>;
  const Eigen::Matrix<double, Rows, 3> projection = projection_dynamic;
  Eigen::Vector3d x = Eigen::Vector3d::Zero ();
  for (std::size_t k = 0; k < alphas.size (); ++k) {
    const Eigen::Map<const Eigen::Matrix<double, M2, 1>> w2 (Joint ? parameters[k] : parameters[2 * k]);
    const Eigen::Map<const Eigen::Matrix<double, M3, 1>> w3 (Joint ? parameters[k] + M2 : parameters[2 * k + 1]);
    const Eigen::Map<const Core> core (cores.col (static_cast<Eigen::Index> (k)).data ());
    Eigen::Matrix<double, 3, M2> j2;
    for (int a = 0; a < M2; ++a)
      j2.col (a).noalias () = core.template middleCols<M3> (a * M3) * w3;
    const double alpha = alphas[k];
    x += alpha * (means.col (static_cast<Eigen::Index> (k)) + j2 * w2);
    if (!jacobians)
      continue;
    const auto j3 = [&] {
      Eigen::Matrix<double, 3, M3> d = w2[0] * core.template middleCols<M3> (0);
      for (int a = 1; a < M2; ++a)
        d.noalias () += w2[a] * core.template middleCols<M3> (a * M3);
      return d;
    };
    if constexpr (Joint) {
      if (jacobians[k]) {
        Eigen::Map<Eigen::Matrix<double, Rows, M2 + M3, Eigen::RowMajor>> jacobian (jacobians[k]);
        jacobian.template leftCols<M2> ().noalias () = alpha * (projection * j2);
        jacobian.template rightCols<M3> ().noalias () = alpha * (projection * j3 ());
      }
    }
    else {
      if (jacobians[2 * k])
        Eigen::Map<Eigen::Matrix<double, Rows, M2, Eigen::RowMajor>> (jacobians[2 * k]).noalias () =
          alpha * (projection * j2);
      if (jacobians[2 * k + 1])
        Eigen::Map<Eigen::Matrix<double, Rows, M3, Eigen::RowMajor>> (jacobians[2 * k + 1]).noalias () =
          alpha * (projection * j3 ());
    }
  }
  return x;
}

} // namespace

Eigen::Vector3d
SynthesisedPoint::evaluate (double const* const* parameters, const Eigen::Matrix<double, Eigen::Dynamic, 3>& projection,
                            double** jacobians) const
{
  if (!hasModelData ())
    throw MlwException ("synthesised point: a description cannot be evaluated");
  if (m2_ == 3 && m3_ == 3 && (projection.rows () == 1 || projection.rows () == 3 || !jacobians)) {
    const Eigen::Matrix<double, Eigen::Dynamic, 3> zero = Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero (3, 3);
    const bool joint = layout_ == BlockLayout::Joint;
    if (projection.rows () == 1)
      return joint ? evaluateFixed<3, 3, 1, true> (weights_, means_, cores_, parameters, projection, jacobians)
                   : evaluateFixed<3, 3, 1, false> (weights_, means_, cores_, parameters, projection, jacobians);
    const auto& p = jacobians ? projection : zero;
    return joint ? evaluateFixed<3, 3, 3, true> (weights_, means_, cores_, parameters, p, jacobians)
                 : evaluateFixed<3, 3, 3, false> (weights_, means_, cores_, parameters, p, jacobians);
  }
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const Eigen::Index rows = projection.rows ();
  Eigen::Vector3d x = Eigen::Vector3d::Zero ();
  Eigen::Matrix3Xd j2 (3, m2_), j3 (3, m3_);
  const bool joint = layout_ == BlockLayout::Joint;
  for (std::size_t k = 0; k < coefficients_.size (); ++k) {
    const Eigen::Map<const Eigen::VectorXd> w2 (joint ? parameters[k] : parameters[2 * k], m2_);
    const Eigen::Map<const Eigen::VectorXd> w3 (joint ? parameters[k] + m2_ : parameters[2 * k + 1], m3_);
    const Eigen::Map<const Eigen::Matrix3Xd> core (cores_.col (static_cast<Eigen::Index> (k)).data (), 3, m2_ * m3_);
    for (int a = 0; a < m2_; ++a)
      j2.col (a).noalias () = core.middleCols (a * m3_, m3_) * w3;
    const double alpha = weights_[k];
    x += alpha * (means_.col (static_cast<Eigen::Index> (k)) + j2 * w2);
    if (!jacobians)
      continue;
    j3.setZero ();
    for (int a = 0; a < m2_; ++a)
      j3 += w2[a] * core.middleCols (a * m3_, m3_);
    if (joint) {
      if (jacobians[k]) {
        Eigen::Map<RowMajor> jacobian (jacobians[k], rows, m2_ + m3_);
        jacobian.leftCols (m2_).noalias () = alpha * projection * j2;
        jacobian.rightCols (m3_).noalias () = alpha * projection * j3;
      }
      continue;
    }
    if (jacobians[2 * k])
      Eigen::Map<RowMajor> (jacobians[2 * k], rows, m2_).noalias () = alpha * projection * j2;
    if (jacobians[2 * k + 1])
      Eigen::Map<RowMajor> (jacobians[2 * k + 1], rows, m3_).noalias () = alpha * projection * j3;
  }
  return x;
}

Eigen::Vector3d
SynthesisedPoint::value (const Eigen::MatrixXd& identity, const Eigen::MatrixXd& expression) const
{
  if (!hasModelData ())
    throw MlwException ("synthesised point: a description cannot be evaluated");
  Eigen::Vector3d x = Eigen::Vector3d::Zero ();
  Eigen::Vector3d value;
  for (std::size_t k = 0; k < coefficients_.size (); ++k) {
    const int c = coefficients_[k];
    if (identity.rows () != m2_ || expression.rows () != m3_ || c >= identity.cols () || c >= expression.cols ())
      throw InvalidInputError ("synthesised point: weight matrices have the wrong size");
    const Eigen::Map<const Eigen::Matrix3Xd> core (cores_.col (static_cast<Eigen::Index> (k)).data (), 3, m2_ * m3_);
    value = means_.col (static_cast<Eigen::Index> (k));
    for (int a = 0; a < m2_; ++a)
      value += identity (a, c) * (core.middleCols (a * m3_, m3_) * expression.col (c));
    x += weights_[k] * value;
  }
  return x;
}

namespace {
bool
umbrellaDefined (const FaceTemplate& face_template, int row, int col)
{
  const GridSize& grid = face_template.grid ();
  return row > 0 && col > 0 && row < grid.rows - 1 && col < grid.cols - 1 &&
         !face_template.isMasked (grid.index (row, col));
}
} // namespace

std::vector<GridWeight>
biLaplacianStencil (const FaceTemplate& face_template, int g)
{
  const GridSize& grid = face_template.grid ();
  if (g < 0 || g >= grid.numVertices ())
    throw InvalidInputError ("bi-Laplacian stencil: vertex " + std::to_string (g) + " out of range");
  const int row = grid.rowOf (g), col = grid.colOf (g);
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc)
      if (!umbrellaDefined (face_template, row + dr, col + dc))
        return {};
  std::map<int, double> weights;
  // U^2_g = 1/8 sum_{u != g} U_u - U_g, with U_u = 1/8 sum_{w in N8(u)} x_w - x_u.
  for (int dr = -1; dr <= 1; ++dr)
    for (int dc = -1; dc <= 1; ++dc) {
      const double outer = (dr == 0 && dc == 0) ? -1.0 : 1.0 / 8.0;
      const int ur = row + dr, uc = col + dc;
      weights[static_cast<int> (grid.index (ur, uc))] -= outer;
      for (int er = -1; er <= 1; ++er)
        for (int ec = -1; ec <= 1; ++ec)
          if (er != 0 || ec != 0)
            weights[static_cast<int> (grid.index (ur + er, uc + ec))] += outer / 8.0;
    }
  std::vector<GridWeight> stencil;
  for (const auto& [vertex, weight] : weights)
    if (weight != 0.0)
      stencil.push_back ({vertex, weight});
  return stencil;
}

} // namespace mlwave
} // namespace pcl
