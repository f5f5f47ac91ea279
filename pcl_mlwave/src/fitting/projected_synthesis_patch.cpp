#include "projected_synthesis_patch.h"

#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <string>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

ProjectedSynthesisPatch::ProjectedSynthesisPatch (const MultilinearWaveletModel& model,
                                                  const std::vector<std::unique_ptr<ProjectedSynthesisCost>>& members)
: ProjectedSynthesisPatch (model, members, nullptr)
{}

ProjectedSynthesisPatch::ProjectedSynthesisPatch (const MultilinearWaveletModel& model,
                                                  const std::vector<std::unique_ptr<ProjectedSynthesisCost>>& members,
                                                  const CoefficientTable* table)
: table_ (table)
{
  if (members.empty ())
    throw InvalidInputError ("fitting patch: no member terms");
  const SynthesisedPoint& first = members.front ()->point ();
  if (first.layout () != SynthesisedPoint::BlockLayout::Joint)
    throw InvalidInputError ("fitting patch: members need the joint block layout");
  m2_ = first.identityRank ();
  m3_ = first.expressionRank ();
  if (m2_ != model.identityRank () || m3_ != model.expressionRank ())
    throw InvalidInputError ("fitting patch: members of another model");
  const auto k = static_cast<Eigen::Index> (first.coefficients ().size ());
  coefficients_ = first.coefficients ();
  if (table_) {
    for (int c : coefficients_)
      if (!table_->holds (c))
        throw InvalidInputError ("fitting patch: coefficient " + std::to_string (c) + " is not in the table");
  }
  else {
    // Without a table each patch evaluates its coefficients itself, from its own copy of their means and cores.
    const MultilinearWaveletModel::Coefficients& coefficients = model.getCoefficients ();
    means_.resize (3, k);
    cores_.resize (coefficients.core.rows (), k);
    for (Eigen::Index i = 0; i < k; ++i) {
      const int c = coefficients_[static_cast<std::size_t> (i)];
      means_.col (i) = coefficients.mean.col (c);
      cores_.col (i) = coefficients.core.col (c);
    }
  }
  alphas_.resize (k, static_cast<Eigen::Index> (members.size ()));
  int rows = 0;
  row_offsets_.push_back (0);
  for (const auto& member : members) {
    if (member->point ().coefficients () != first.coefficients () || member->point ().layout () != first.layout ())
      throw InvalidInputError ("fitting patch: members combine different coefficients");
    rows += static_cast<int> (member->projection ().rows ());
    row_offsets_.push_back (rows);
  }
  projections_.resize (rows, 3);
  offsets_.resize (rows);
  for (std::size_t m = 0; m < members.size (); ++m) {
    const ProjectedSynthesisCost& member = *members[m];
    const std::vector<double>& alpha = member.point ().weights ();
    for (Eigen::Index i = 0; i < k; ++i)
      alphas_ (i, static_cast<Eigen::Index> (m)) = alpha[static_cast<std::size_t> (i)];
    const int begin = row_offsets_[m];
    const auto count = static_cast<Eigen::Index> (row_offsets_[m + 1] - begin);
    projections_.middleRows (begin, count) = member.projection ();
    offsets_.segment (begin, count) = member.offset ();
  }
  set_num_residuals (rows);
  *mutable_parameter_block_sizes () = first.parameterBlockSizes ();
}

template <int M2, int M3> bool
ProjectedSynthesisPatch::evaluateFixed (double const* const* parameters, double* residuals, double** jacobians) const
{
  // M2, M3: the ranks, or Eigen::Dynamic (then the sizes come from m2_, m3_).
  constexpr int B = (M2 == Eigen::Dynamic || M3 == Eigen::Dynamic) ? Eigen::Dynamic : M2 + M3;
  using Derivative = Eigen::Matrix<double, 3, B>;
  const int m2 = M2 == Eigen::Dynamic ? m2_ : M2;
  const int m3 = M3 == Eigen::Dynamic ? m3_ : M3;
  const int block = m2 + m3;
  const auto k_count = static_cast<Eigen::Index> (coefficients_.size ());
  // s_k and ds_k/d[w2; w3] (3 x block) of every coefficient, once for all members: from the table when the
  // problem keeps one (refreshed once per evaluation for all blocks), else computed here.
  Eigen::Matrix3Xd values;
  Eigen::Matrix<double, 3, Eigen::Dynamic> derivatives;
  if (!table_) {
    values.resize (3, k_count);
    derivatives.resize (3, k_count * block);
    for (Eigen::Index k = 0; k < k_count; ++k)
      evaluateCoefficient<M2, M3> (means_.col (k).data (), cores_.col (k).data (), parameters[k], parameters[k] + m2, m2,
                                   m3, values.col (k).data (), derivatives.data () + 3 * block * k);
  }
  const auto value = [&] (Eigen::Index k) {
    return Eigen::Map<const Eigen::Vector3d> (table_ ? table_->value (coefficients_[static_cast<std::size_t> (k)])
                                                     : values.col (k).data ());
  };
  const auto derivative = [&] (Eigen::Index k) {
    return Eigen::Map<const Derivative> (table_ ? table_->derivative (coefficients_[static_cast<std::size_t> (k)])
                                                : derivatives.data () + 3 * block * k,
                                         3, block);
  };
  const int members = numMembers ();
  for (int m = 0; m < members; ++m) {
    const int begin = row_offsets_[static_cast<std::size_t> (m)];
    const int rows = row_offsets_[static_cast<std::size_t> (m) + 1] - begin;
    const double* alpha = alphas_.col (m).data ();
    Eigen::Vector3d x = Eigen::Vector3d::Zero ();
    for (Eigen::Index k = 0; k < k_count; ++k)
      x += alpha[k] * value (k);
    if (rows == 1) {
      // A point-to-plane row: r = q x + o, dr/dw_k = alpha_k q D_k.
      const Eigen::RowVector3d q = projections_.row (begin);
      residuals[begin] = q.dot (x.transpose ()) + offsets_[begin];
      if (!jacobians)
        continue;
      for (Eigen::Index k = 0; k < k_count; ++k)
        if (jacobians[k])
          Eigen::Map<Eigen::Matrix<double, 1, B>> (jacobians[k] + static_cast<std::ptrdiff_t> (begin) * block, 1, block)
            .noalias () = alpha[k] * (q * derivative (k));
      continue;
    }
    if (rows == 3) {
      // A point-to-point, temporal or smoothing member: r = P x + o with P 3 x 3.
      const Eigen::Matrix3d projection = projections_.middleRows<3> (begin);
      Eigen::Map<Eigen::Vector3d> (residuals + begin) = projection * x + offsets_.segment<3> (begin);
      if (!jacobians)
        continue;
      for (Eigen::Index k = 0; k < k_count; ++k)
        if (jacobians[k])
          Eigen::Map<Eigen::Matrix<double, 3, B, Eigen::RowMajor>> (jacobians[k] + static_cast<std::ptrdiff_t> (begin) * block,
                                                                   3, block)
            .noalias () = alpha[k] * (projection * derivative (k));
      continue;
    }
    using Rows = Eigen::Matrix<double, Eigen::Dynamic, 3>;
    const Rows projection = projections_.middleRows (begin, rows);
    Eigen::Map<Eigen::VectorXd> (residuals + begin, rows).noalias () = projection * x + offsets_.segment (begin, rows);
    if (!jacobians)
      continue;
    for (Eigen::Index k = 0; k < k_count; ++k)
      if (jacobians[k]) {
        Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, B, Eigen::RowMajor>> jacobian (
          jacobians[k] + static_cast<std::ptrdiff_t> (begin) * block, rows, block);
        jacobian.noalias () = alpha[k] * (projection * derivative (k));
      }
  }
  return true;
}

bool
ProjectedSynthesisPatch::Evaluate (double const* const* parameters, double* residuals, double** jacobians) const
{
  if (m2_ == 3 && m3_ == 3)
    return evaluateFixed<3, 3> (parameters, residuals, jacobians);
  return evaluateFixed<Eigen::Dynamic, Eigen::Dynamic> (parameters, residuals, jacobians);
}

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
