#pragma once

#include <pcl/mlwave/template/grid_size.h>
#include <pcl/mlwave/hierarchy/index_span.h>
#include <pcl/mlwave/wavelet/synthesis_basis.h>

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace pcl {
namespace mlwave {

class MultilinearWaveletModel;

/** \brief One wavelet coefficient's share in a linear combination of grid vertices. */
struct CoefficientContribution
{
  int coefficient = 0;
  double weight = 0.0;

  bool operator== (const CoefficientContribution& other) const
  {
    return coefficient == other.coefficient && weight == other.weight;
  }
};

/** \brief The synthesis basis inverted: for every grid vertex, the coefficients that move it and by how much.
  *
  * The SynthesisBasis is stored by coefficient (coefficient -> finest vertices); every fitting term asks the
  * other way round (which coefficients move this vertex). This is the transposed CSR, built once, indexed by
  * row-major grid vertex: x(g) = sum_k weight_k * coefficient value c_k.
  */
class VertexCoefficientMap
{
public:
  VertexCoefficientMap () = default;

  /** \brief The map of \a basis (hierarchy vertex order) for grid vertices, where grid vertex g is hierarchy
    * vertex \a grid_to_hierarchy[g]; throws InvalidInputError when the sizes disagree. */
  VertexCoefficientMap (const SynthesisBasis& basis, const std::vector<int>& grid_to_hierarchy);

  /** \brief The map of \a model's synthesis basis and grid. */
  explicit VertexCoefficientMap (const MultilinearWaveletModel& model);

  int numVertices () const { return offsets_.empty () ? 0 : static_cast<int> (offsets_.size ()) - 1; }

  /** \brief The coefficients moving grid vertex \a g (ascending). */
  IndexSpan
  coefficients (int g) const
  {
    return {coefficients_.data () + offsets_[static_cast<std::size_t> (g)],
            coefficients_.data () + offsets_[static_cast<std::size_t> (g) + 1]};
  }
  /** \brief Weights parallel to coefficients (g). */
  const double* weights (int g) const { return weights_.data () + offsets_[static_cast<std::size_t> (g)]; }

  /** \brief Every grid vertex x(g) from the coefficient values (3 x coefficients), gathered on \a threads threads
    * (0: all cores): the same products summed in the same (ascending coefficient) order as the synthesis basis'
    * scatter, so the shape is bit for bit MultilinearWaveletModel::synthesiseCoefficients's, without its transposed
    * and permuted copies. */
  Eigen::Matrix3Xd synthesise (const Eigen::Matrix3Xd& values, unsigned threads) const;

  /** \brief The coefficients of the combination sum_i w_i x(g_i), merged, ascending by coefficient; entries
    * whose merged weight is at most \a relative_tolerance times the largest are dropped (they cancel).
    * Throws InvalidInputError for a vertex out of range. */
  std::vector<CoefficientContribution>
  contributions (const std::vector<GridWeight>& vertices, double relative_tolerance = 1e-14) const;

private:
  std::vector<std::size_t> offsets_;
  std::vector<int> coefficients_;
  std::vector<double> weights_;
};

} // namespace mlwave
} // namespace pcl
