#include "coefficient_table.h"

#include "../parallel_for.h"

#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <algorithm>

namespace pcl {
namespace mlwave {
namespace fitting_detail {

CoefficientTable::CoefficientTable (const MultilinearWaveletModel& model, const Eigen::MatrixXd& weights, int begin,
                                    int end, unsigned threads)
: model_ (model)
, weights_ (weights)
, begin_ (begin)
, end_ (end)
, m2_ (model.identityRank ())
, m3_ (model.expressionRank ())
, block_ (m2_ + m3_)
, threads_ (threads)
, values_ (3, end - begin)
, derivatives_ (3, static_cast<Eigen::Index> (end - begin) * block_)
{
  update ();  // valid before Ceres' first callback too
}

void
CoefficientTable::PrepareForEvaluation (bool /*evaluate_jacobians*/, bool new_evaluation_point)
{
  // Derivatives are computed even for a residual-only evaluation: Ceres asks for the Jacobian of an accepted step with
  // new_evaluation_point false, at the point it has just costed.
  if (new_evaluation_point)
    update ();
}

template <int M2, int M3>
void
CoefficientTable::updateFixed ()
{
  const MultilinearWaveletModel::Coefficients& coefficients = model_.getCoefficients ();
  constexpr int kChunk = 1024;
  const int count = end_ - begin_;
  detail::parallelFor<int> ((count + kChunk - 1) / kChunk, threads_, [&] (int chunk) {
    for (int i = chunk * kChunk; i < std::min (count, (chunk + 1) * kChunk); ++i) {
      const int c = begin_ + i;
      const double* w = weights_.col (c).data ();
      evaluateCoefficient<M2, M3> (coefficients.mean.col (c).data (), coefficients.core.col (c).data (), w, w + m2_, m2_,
                                   m3_, values_.col (i).data (), derivatives_.data () + 3 * block_ * static_cast<std::ptrdiff_t> (i));
    }
  });
}

void
CoefficientTable::update ()
{
  if (m2_ == 3 && m3_ == 3)
    updateFixed<3, 3> ();
  else
    updateFixed<Eigen::Dynamic, Eigen::Dynamic> ();
}

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
