#include "../parallel_for.h"
#include <pcl/mlwave/common/exceptions.h>
#include "vertex_coefficient_map.h"
#include <pcl/mlwave/model/multilinear_wavelet_model.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace pcl {
namespace mlwave {

VertexCoefficientMap::VertexCoefficientMap (const SynthesisBasis& basis, const std::vector<int>& grid_to_hierarchy)
{
  const int n = basis.numVertices ();
  if (static_cast<int> (grid_to_hierarchy.size ()) != n)
    throw InvalidInputError ("vertex coefficient map: " + std::to_string (grid_to_hierarchy.size ()) +
                             " grid vertices for a basis of " + std::to_string (n));
  std::vector<int> hierarchy_to_grid (static_cast<std::size_t> (n), -1);
  for (int g = 0; g < n; ++g) {
    const int h = grid_to_hierarchy[static_cast<std::size_t> (g)];
    if (h < 0 || h >= n || hierarchy_to_grid[static_cast<std::size_t> (h)] != -1)
      throw InvalidInputError ("vertex coefficient map: grid_to_hierarchy is not a permutation");
    hierarchy_to_grid[static_cast<std::size_t> (h)] = g;
  }
  // Transpose the coefficient-major CSR; coefficients come out ascending because c runs ascending.
  offsets_.assign (static_cast<std::size_t> (n) + 1, 0);
  for (int v : basis.vertices ())
    ++offsets_[static_cast<std::size_t> (hierarchy_to_grid[static_cast<std::size_t> (v)]) + 1];
  for (std::size_t g = 0; g < static_cast<std::size_t> (n); ++g)
    offsets_[g + 1] += offsets_[g];
  coefficients_.resize (basis.nnz ());
  weights_.resize (basis.nnz ());
  std::vector<std::size_t> cursor (offsets_.begin (), offsets_.end () - 1);
  for (int c = 0; c < basis.numCoefficients (); ++c) {
    const IndexSpan support = basis.supportVertices (c);
    const double* w = basis.supportWeights (c);
    for (std::size_t i = 0; i < support.size (); ++i) {
      const std::size_t slot = cursor[static_cast<std::size_t> (hierarchy_to_grid[static_cast<std::size_t> (support[i])])]++;
      coefficients_[slot] = c;
      weights_[slot] = w[i];
    }
  }
}

VertexCoefficientMap::VertexCoefficientMap (const MultilinearWaveletModel& model)
: VertexCoefficientMap (model.getSynthesisBasis (), model.gridToHierarchy ())
{}

Eigen::Matrix3Xd
VertexCoefficientMap::synthesise (const Eigen::Matrix3Xd& values, unsigned threads) const
{
  const int vertices = numVertices ();
  Eigen::Matrix3Xd result (3, vertices);
  constexpr int kBlock = 2048;
  detail::parallelFor<int> ((vertices + kBlock - 1) / kBlock, threads, [&] (int block) {
    for (int g = block * kBlock; g < std::min (vertices, (block + 1) * kBlock); ++g) {
      const std::size_t begin = offsets_[static_cast<std::size_t> (g)], end = offsets_[static_cast<std::size_t> (g) + 1];
      double x = 0.0, y = 0.0, z = 0.0;
      for (std::size_t k = begin; k < end; ++k) {
        const double* value = values.col (coefficients_[k]).data ();
        x += weights_[k] * value[0];
        y += weights_[k] * value[1];
        z += weights_[k] * value[2];
      }
      result.col (g) << x, y, z;
    }
  });
  return result;
}

std::vector<CoefficientContribution>
VertexCoefficientMap::contributions (const std::vector<GridWeight>& vertices, double relative_tolerance) const
{
  std::vector<CoefficientContribution> all;
  for (const GridWeight& gw : vertices) {
    if (gw.vertex < 0 || gw.vertex >= numVertices ())
      throw InvalidInputError ("vertex coefficient map: vertex " + std::to_string (gw.vertex) + " out of range [0, " +
                               std::to_string (numVertices ()) + ")");
    const IndexSpan c = coefficients (gw.vertex);
    const double* w = weights (gw.vertex);
    for (std::size_t i = 0; i < c.size (); ++i)
      all.push_back ({c[i], gw.weight * w[i]});
  }
  std::sort (all.begin (), all.end (),
             [] (const CoefficientContribution& a, const CoefficientContribution& b) { return a.coefficient < b.coefficient; });
  std::vector<CoefficientContribution> merged;
  for (const CoefficientContribution& entry : all) {
    if (!merged.empty () && merged.back ().coefficient == entry.coefficient)
      merged.back ().weight += entry.weight;
    else
      merged.push_back (entry);
  }
  double largest = 0.0;
  for (const CoefficientContribution& entry : merged)
    largest = std::max (largest, std::abs (entry.weight));
  merged.erase (std::remove_if (merged.begin (), merged.end (),
                                [&] (const CoefficientContribution& e) { return !(std::abs (e.weight) > relative_tolerance * largest); }),
                merged.end ());
  return merged;
}

} // namespace mlwave
} // namespace pcl
