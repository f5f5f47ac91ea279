#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/wavelet/lifting_step.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace pcl {
namespace mlwave {

namespace {

void
grow (std::vector<char>& flags, int index)
{
  if (static_cast<std::size_t> (index) >= flags.size ())
    flags.resize (static_cast<std::size_t> (index) + 1, 0);
}

bool
flagged (const std::vector<char>& flags, int index)
{
  return static_cast<std::size_t> (index) < flags.size () && flags[static_cast<std::size_t> (index)] != 0;
}

// The kernels process K columns per pass over the step's index arrays, so the arrays stream
// through the cache once per K columns instead of once per column.
template <int K> void
forwardKernel (const std::vector<int>& targets, const std::vector<double>& scales, const std::vector<int>& offsets,
               const std::vector<int>& sources, const std::vector<double>& weights, double* x, Eigen::Index ld)
{
  for (std::size_t i = 0; i < targets.size (); ++i) {
    const Eigen::Index t = targets[i];
    double acc[K];
    for (int c = 0; c < K; ++c)
      acc[c] = scales[i] * x[t + c * ld];
    for (int k = offsets[i]; k < offsets[i + 1]; ++k) {
      const double w = weights[static_cast<std::size_t> (k)];
      const Eigen::Index s = sources[static_cast<std::size_t> (k)];
      for (int c = 0; c < K; ++c)
        acc[c] += w * x[s + c * ld];
    }
    for (int c = 0; c < K; ++c)
      x[t + c * ld] = acc[c];
  }
}

template <int K> void
inverseKernel (const std::vector<int>& targets, const std::vector<double>& inverse_scales, const std::vector<int>& offsets,
               const std::vector<int>& sources, const std::vector<double>& weights, double* x, Eigen::Index ld)
{
  for (std::size_t i = 0; i < targets.size (); ++i) {
    const Eigen::Index t = targets[i];
    double acc[K];
    for (int c = 0; c < K; ++c)
      acc[c] = x[t + c * ld];
    for (int k = offsets[i]; k < offsets[i + 1]; ++k) {
      const double w = weights[static_cast<std::size_t> (k)];
      const Eigen::Index s = sources[static_cast<std::size_t> (k)];
      for (int c = 0; c < K; ++c)
        acc[c] -= w * x[s + c * ld];
    }
    for (int c = 0; c < K; ++c)
      x[t + c * ld] = acc[c] * inverse_scales[i];
  }
}

template <int K> void
transposeKernel (const std::vector<int>& targets, const std::vector<double>& scales, const std::vector<int>& offsets,
                 const std::vector<int>& sources, const std::vector<double>& weights, double* x, Eigen::Index ld)
{
  for (std::size_t i = 0; i < targets.size (); ++i) {
    const Eigen::Index t = targets[i];
    double value[K];
    for (int c = 0; c < K; ++c)
      value[c] = x[t + c * ld];
    for (int k = offsets[i]; k < offsets[i + 1]; ++k) {
      const double w = weights[static_cast<std::size_t> (k)];
      const Eigen::Index s = sources[static_cast<std::size_t> (k)];
      for (int c = 0; c < K; ++c)
        x[s + c * ld] += w * value[c];
    }
    for (int c = 0; c < K; ++c)
      x[t + c * ld] = scales[i] * value[c];
  }
}

/** Runs the kernel of \a Dispatch over all columns, four at a time, then the remainder. */
template <template <int> class Dispatch, typename... Args> void
overColumns (double* data, Eigen::Index stride, Eigen::Index columns, Args&&... args)
{
  Eigen::Index c = 0;
  for (; c + 4 <= columns; c += 4)
    Dispatch<4>::run (data + c * stride, stride, args...);
  switch (columns - c) {
    case 3:
      Dispatch<3>::run (data + c * stride, stride, args...);
      break;
    case 2:
      Dispatch<2>::run (data + c * stride, stride, args...);
      break;
    case 1:
      Dispatch<1>::run (data + c * stride, stride, args...);
      break;
    default:
      break;
  }
}

template <int K> struct Forward
{
  static void
  run (double* x, Eigen::Index ld, const std::vector<int>& t, const std::vector<double>& a,
       const std::vector<int>& o, const std::vector<int>& s, const std::vector<double>& w)
  {
    forwardKernel<K> (t, a, o, s, w, x, ld);
  }
};
template <int K> struct Inverse
{
  static void
  run (double* x, Eigen::Index ld, const std::vector<int>& t, const std::vector<double>& a,
       const std::vector<int>& o, const std::vector<int>& s, const std::vector<double>& w)
  {
    inverseKernel<K> (t, a, o, s, w, x, ld);
  }
};
template <int K> struct Transpose
{
  static void
  run (double* x, Eigen::Index ld, const std::vector<int>& t, const std::vector<double>& a,
       const std::vector<int>& o, const std::vector<int>& s, const std::vector<double>& w)
  {
    transposeKernel<K> (t, a, o, s, w, x, ld);
  }
};

} // namespace

void
LiftingStep::addTarget (int target, double scale, const std::vector<std::pair<int, double>>& sources)
{
  if (target < 0)
    throw InvalidInputError ("lifting step '" + name_ + "': negative target " + std::to_string (target));
  if (!(std::isfinite (scale) && scale != 0.0))
    throw InvalidInputError ("lifting step '" + name_ + "': target " + std::to_string (target) +
                             " has scale " + std::to_string (scale) + ", which cannot be inverted");
  if (flagged (is_target_, target) || flagged (is_source_, target))
    throw InvalidInputError ("lifting step '" + name_ + "': row " + std::to_string (target) +
                             " is already a target or a source of this step");
  std::vector<std::pair<int, double>> merged (sources);
  std::sort (merged.begin (), merged.end (),
             [] (const std::pair<int, double>& x, const std::pair<int, double>& y) { return x.first < y.first; });
  int written = 0;
  for (std::size_t k = 0; k < merged.size (); ++k) {
    if (written > 0 && merged[static_cast<std::size_t> (written - 1)].first == merged[k].first)
      merged[static_cast<std::size_t> (written - 1)].second += merged[k].second;
    else
      merged[static_cast<std::size_t> (written++)] = merged[k];
  }
  merged.resize (static_cast<std::size_t> (written));
  for (const std::pair<int, double>& source : merged) {
    if (source.first < 0 || source.first == target || flagged (is_target_, source.first))
      throw InvalidInputError ("lifting step '" + name_ + "': source " + std::to_string (source.first) + " of target " +
                               std::to_string (target) + " is negative or a target of this step");
    if (!std::isfinite (source.second))
      throw InvalidInputError ("lifting step '" + name_ + "': non-finite weight for target " + std::to_string (target));
  }
  grow (is_target_, target);
  is_target_[static_cast<std::size_t> (target)] = 1;
  rows_needed_ = std::max (rows_needed_, target + 1);
  targets_.push_back (target);
  scales_.push_back (scale);
  inverse_scales_.push_back (1.0 / scale);
  for (const std::pair<int, double>& source : merged) {
    grow (is_source_, source.first);
    is_source_[static_cast<std::size_t> (source.first)] = 1;
    rows_needed_ = std::max (rows_needed_, source.first + 1);
    sources_.push_back (source.first);
    weights_.push_back (source.second);
  }
  offsets_.push_back (static_cast<int> (sources_.size ()));
}

void
LiftingStep::checkRows (Eigen::Index rows) const
{
  if (rows < rows_needed_)
    throw InvalidInputError ("lifting step '" + name_ + "': data has " + std::to_string (rows) + " rows, the step needs " +
                             std::to_string (rows_needed_));
}

void
LiftingStep::applyColumns (double* data, Eigen::Index stride, Eigen::Index columns) const
{
  overColumns<Forward> (data, stride, columns, targets_, scales_, offsets_, sources_, weights_);
}

void
LiftingStep::applyInverseColumns (double* data, Eigen::Index stride, Eigen::Index columns) const
{
  overColumns<Inverse> (data, stride, columns, targets_, inverse_scales_, offsets_, sources_, weights_);
}

void
LiftingStep::applyTransposeColumns (double* data, Eigen::Index stride, Eigen::Index columns) const
{
  overColumns<Transpose> (data, stride, columns, targets_, scales_, offsets_, sources_, weights_);
}

void
LiftingStep::apply (Eigen::Ref<Eigen::MatrixXd> data) const
{
  checkRows (data.rows ());
  applyColumns (data.data (), data.outerStride (), data.cols ());
}

void
LiftingStep::applyInverse (Eigen::Ref<Eigen::MatrixXd> data) const
{
  checkRows (data.rows ());
  applyInverseColumns (data.data (), data.outerStride (), data.cols ());
}

void
LiftingStep::applyTranspose (Eigen::Ref<Eigen::MatrixXd> data) const
{
  checkRows (data.rows ());
  applyTransposeColumns (data.data (), data.outerStride (), data.cols ());
}

Eigen::SparseMatrix<double>
LiftingStep::toSparseMatrix (int size) const
{
  if (size < rows_needed_)
    throw InvalidInputError ("lifting step '" + name_ + "': matrix size " + std::to_string (size) + " below " +
                             std::to_string (rows_needed_) + " rows");
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve (static_cast<std::size_t> (size) + sources_.size ());
  for (int row = 0; row < size; ++row)
    if (!flagged (is_target_, row))
      entries.emplace_back (row, row, 1.0);
  for (std::size_t i = 0; i < targets_.size (); ++i) {
    entries.emplace_back (targets_[i], targets_[i], scales_[i]);
    for (int k = offsets_[i]; k < offsets_[i + 1]; ++k)
      entries.emplace_back (targets_[i], sources_[static_cast<std::size_t> (k)], weights_[static_cast<std::size_t> (k)]);
  }
  Eigen::SparseMatrix<double> matrix (size, size);
  matrix.setFromTriplets (entries.begin (), entries.end ());
  return matrix;
}

} // namespace mlwave
} // namespace pcl
