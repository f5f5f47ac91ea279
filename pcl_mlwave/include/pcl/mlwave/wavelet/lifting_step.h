#pragma once

#include <pcl/mlwave/hierarchy/index_span.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <string>
#include <utility>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief One lifting step: a batch of independent local updates of rows of a data matrix,
  *
  *   x[t] <- a_t * x[t] + sum_k w_tk * x[s_tk]     (synthesis direction, apply())
  *
  * for every target row t, with sources s_tk that are never targets of the same step. That rule
  * makes the batch order-independent, lets it run in place, and makes it exactly invertible
  * (applyInverse(): x[t] <- (x[t] - sum_k w_tk x[s_tk]) / a_t) whenever every a_t is nonzero.
  * Rows are vertices, columns are independent signals (x, y, z of many shapes); every column is
  * transformed the same way.
  */
class LiftingStep
{
public:
  /** \brief An empty step; \a name says what it does ("face predict", ...). */
  explicit LiftingStep (std::string name = {}) : name_ (std::move (name)) {}

  /** \brief Adds target row \a target with scale \a scale and (source, weight) pairs; repeated
    * sources are merged. Throws InvalidInputError for a zero or non-finite scale, a negative
    * index, a repeated target, or a target that is a source (of this or another target). */
  void
  addTarget (int target, double scale, const std::vector<std::pair<int, double>>& sources);

  const std::string& name () const { return name_; }
  std::size_t numTargets () const { return targets_.size (); }
  int target (std::size_t i) const { return targets_[i]; }
  double scale (std::size_t i) const { return scales_[i]; }
  IndexSpan sources (std::size_t i) const { return {sources_.data () + offsets_[i], sources_.data () + offsets_[i + 1]}; }
  const double* weights (std::size_t i) const { return weights_.data () + offsets_[i]; }
  /** \brief Number of (target, source) weights. */
  std::size_t numWeights () const { return sources_.size (); }
  /** \brief One past the largest row index the step touches (0 when empty). */
  int rowsNeeded () const { return rows_needed_; }

  /** \brief Synthesis direction, in place on every column of \a data. */
  void apply (Eigen::Ref<Eigen::MatrixXd> data) const;
  /** \brief Exact inverse of apply(). */
  void applyInverse (Eigen::Ref<Eigen::MatrixXd> data) const;
  /** \brief Transpose of apply() as a matrix (used to carry integrals of basis functions). */
  void applyTranspose (Eigen::Ref<Eigen::MatrixXd> data) const;

  /** \brief Column kernels: \a columns columns of \a data starting at \a data, \a stride apart. */
  void applyColumns (double* data, Eigen::Index stride, Eigen::Index columns) const;
  void applyInverseColumns (double* data, Eigen::Index stride, Eigen::Index columns) const;
  void applyTransposeColumns (double* data, Eigen::Index stride, Eigen::Index columns) const;

  /** \brief The step as an explicit \a size x \a size matrix (identity outside the targets). */
  Eigen::SparseMatrix<double>
  toSparseMatrix (int size) const;

private:
  void checkRows (Eigen::Index rows) const;

  std::string name_;
  std::vector<int> targets_;
  std::vector<double> scales_;
  std::vector<double> inverse_scales_;
  std::vector<int> offsets_ {0};
  std::vector<int> sources_;
  std::vector<double> weights_;
  std::vector<char> is_target_;
  std::vector<char> is_source_;
  int rows_needed_ = 0;
};

} // namespace mlwave
} // namespace pcl
