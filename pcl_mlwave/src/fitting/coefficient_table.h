#pragma once
// Internal: every free coefficient's value and derivative at the solver's current point, computed once per
// evaluation for all the residual blocks that read them.

#include <ceres/evaluation_callback.h>

#include <Eigen/Core>

namespace pcl {
namespace mlwave {

class MultilinearWaveletModel;

namespace fitting_detail {

/** \brief s_c (w) = mean_c + C_c x2 w2 x3 w3 and ds_c/d[w2; w3] (3 x (m2 + m3)) for the coefficients [begin, end) of a
  * level problem, read from the weight matrix the problem's parameter blocks live in.
  *
  * Why: a level-5 problem has one residual block per vertex over many coefficients, so every coefficient's value and
  * derivative was computed once per block that holds it. As a Ceres EvaluationCallback the table is refreshed once
  * before each evaluation (Ceres has then written the point to evaluate into the parameter blocks), on the fit's
  * threads; the patches (ProjectedSynthesisPatch) read it and ignore their parameter pointers, so it is valid only
  * inside the Solve of the problem it is the callback of. The arithmetic is the patches' own (evaluateCoefficient),
  * so the residuals and Jacobians are the same bit for bit. */
class CoefficientTable : public ceres::EvaluationCallback
{
public:
  /** \brief \a weights: (m2 + m3) x numCoefficients, column c the parameter block of coefficient c. */
  CoefficientTable (const MultilinearWaveletModel& model, const Eigen::MatrixXd& weights, int begin, int end,
                    unsigned threads);

  void PrepareForEvaluation (bool evaluate_jacobians, bool new_evaluation_point) override;

  /** \brief Recomputes every entry from the weights. */
  void update ();

  bool holds (int c) const { return c >= begin_ && c < end_; }
  /** \brief s_c (3 values). */
  const double* value (int c) const { return values_.data () + 3 * static_cast<std::ptrdiff_t> (c - begin_); }
  /** \brief ds_c/d[w2; w3], 3 x (m2 + m3), column-major. */
  const double* derivative (int c) const
  {
    return derivatives_.data () + 3 * block_ * static_cast<std::ptrdiff_t> (c - begin_);
  }

private:
  template <int M2, int M3> void updateFixed ();

  const MultilinearWaveletModel& model_;
  const Eigen::MatrixXd& weights_;
  int begin_ = 0;
  int end_ = 0;
  int m2_ = 0;
  int m3_ = 0;
  int block_ = 0;
  unsigned threads_ = 1;
  Eigen::Matrix3Xd values_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> derivatives_;
};

/** \brief s_k and ds_k/d[w2; w3] of one coefficient from its mean, core ((3 m2 m3), in the model's layout) and
  * weights: the one formula the table and the patches share. \a derivative is 3 x (m2 + m3), column-major. */
template <int M2, int M3>
inline void
evaluateCoefficient (const double* mean, const double* core, const double* w2_data, const double* w3_data, int m2,
                     int m3, double* value, double* derivative)
{
  constexpr int B = (M2 == Eigen::Dynamic || M3 == Eigen::Dynamic) ? Eigen::Dynamic : M2 + M3;
  using Derivative = Eigen::Matrix<double, 3, B>;
  const Eigen::Map<const Eigen::Matrix<double, M2, 1>> w2 (w2_data, m2);
  const Eigen::Map<const Eigen::Matrix<double, M3, 1>> w3 (w3_data, m3);
  Eigen::Map<Derivative> d (derivative, 3, m2 + m3);
  for (int a = 0; a < m2; ++a)
    d.col (a).noalias () = Eigen::Map<const Eigen::Matrix<double, 3, M3>> (core + 3 * m3 * a, 3, m3) * w3;
  d.rightCols (m3).noalias () = w2[0] * Eigen::Map<const Eigen::Matrix<double, 3, M3>> (core, 3, m3);
  for (int a = 1; a < m2; ++a)
    d.rightCols (m3).noalias () += w2[a] * Eigen::Map<const Eigen::Matrix<double, 3, M3>> (core + 3 * m3 * a, 3, m3);
  Eigen::Map<Eigen::Vector3d> (value).noalias () = Eigen::Map<const Eigen::Vector3d> (mean) + d.leftCols (m2) * w2;
}

} // namespace fitting_detail
} // namespace mlwave
} // namespace pcl
