#pragma once

#include <pcl/mlwave/hierarchy/index_span.h>
#include <pcl/mlwave/wavelet/lifting_wavelet.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy.h>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <cstddef>
#include <vector>

namespace pcl {
namespace mlwave {

/** \brief How many finest vertices the coefficients of one level move. */
struct SupportStatistics
{
  int level = 0;
  int coefficients = 0;
  std::size_t min_size = 0;
  double mean_size = 0.0;
  std::size_t max_size = 0;
  std::size_t nnz = 0;  ///< sum of the level's support sizes
};

/** \brief The synthesis operator D^-1 as explicit sparse basis functions: for every wavelet
  * coefficient, the finest vertices it moves and by how much.
  *
  * Compressed rows by coefficient (float64): coefficient c moves vertices()[offsets()[c] ..
  * offsets()[c+1]) (ascending) by weights()[...] times its value; the weights are scalars
  * because the transform treats x, y and z alike. So vertices = sum_c weight * coefficient_c,
  * which is exactly LiftingWavelet::synthesise(). This is all the fitter needs: it never runs the
  * lifting.
  */
class SynthesisBasis
{
public:
  /** \brief Relative size below which composed weights are dropped as cancellation residue. */
  static constexpr double kDefaultPruneThreshold = 1e-14;

  SynthesisBasis () = default;

  /** \brief A basis from compressed rows (as read from a model file); throws
    * InvalidInputError unless offsets has numCoefficients+1 non-decreasing entries from 0 to
    * vertices.size() == weights.size(), every vertex is in [0, num_vertices) and ascending
    * within its coefficient, and every weight is finite. */
  SynthesisBasis (int num_vertices, std::vector<std::size_t> offsets, std::vector<int> vertices,
                  std::vector<double> weights);

  /** \brief The basis of \a wavelet, built by composing the per-level lifting steps as sparse
    * matrices (B_{l+1} = A_l diag(B_l, I)), O(nnz); weights with |w| <= \a prune_threshold are
    * dropped. */
  static SynthesisBasis
  fromWavelet (const LiftingWavelet& wavelet, double prune_threshold = kDefaultPruneThreshold);

  int numCoefficients () const { return offsets_.empty () ? 0 : static_cast<int> (offsets_.size ()) - 1; }
  int numVertices () const { return num_vertices_; }
  /** \brief Total number of (coefficient, vertex, weight) entries. */
  std::size_t nnz () const { return weights_.size (); }

  /** \brief Vertices moved by coefficient \a c (ascending). */
  IndexSpan
  supportVertices (int c) const
  {
    return {vertices_.data () + offsets_[static_cast<std::size_t> (c)], vertices_.data () + offsets_[static_cast<std::size_t> (c) + 1]};
  }
  /** \brief Weights parallel to supportVertices(c). */
  const double* supportWeights (int c) const { return weights_.data () + offsets_[static_cast<std::size_t> (c)]; }
  std::size_t supportSize (int c) const { return offsets_[static_cast<std::size_t> (c) + 1] - offsets_[static_cast<std::size_t> (c)]; }

  const std::vector<std::size_t>& offsets () const { return offsets_; }
  const std::vector<int>& vertices () const { return vertices_; }
  const std::vector<double>& weights () const { return weights_; }

  /** \brief Vertex data from coefficients (rows = coefficients, any columns); throws
    * InvalidInputError for a wrong row count. */
  Eigen::MatrixXd synthesise (const Eigen::MatrixXd& coefficients) const;

  /** \brief The operator as a numVertices() x numCoefficients() matrix (column c = basis function c). */
  Eigen::SparseMatrix<double> toSparseMatrix () const;

  /** \brief Support sizes per coefficient level of \a hierarchy (which must match the basis). */
  std::vector<SupportStatistics> supportStatistics (const SubdivisionHierarchy& hierarchy) const;

private:
  int num_vertices_ = 0;
  std::vector<std::size_t> offsets_;
  std::vector<int> vertices_;
  std::vector<double> weights_;
};

} // namespace mlwave
} // namespace pcl
