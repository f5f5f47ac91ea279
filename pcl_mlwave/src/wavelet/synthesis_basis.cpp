#include "../parallel_for.h"
#include <pcl/mlwave/common/exceptions.h>
#include <pcl/mlwave/wavelet/synthesis_basis.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace pcl {
namespace mlwave {

SynthesisBasis::SynthesisBasis (int num_vertices, std::vector<std::size_t> offsets, std::vector<int> vertices,
                                std::vector<double> weights)
: num_vertices_ (num_vertices)
, offsets_ (std::move (offsets))
, vertices_ (std::move (vertices))
, weights_ (std::move (weights))
{
  if (num_vertices_ < 0 || offsets_.empty () || offsets_.front () != 0 || offsets_.back () != vertices_.size () ||
      vertices_.size () != weights_.size ())
    throw InvalidInputError ("synthesis basis: offsets, vertices and weights do not describe compressed rows");
  for (std::size_t c = 0; c + 1 < offsets_.size (); ++c) {
    if (offsets_[c] > offsets_[c + 1])
      throw InvalidInputError ("synthesis basis: offsets decrease at coefficient " + std::to_string (c));
    for (std::size_t k = offsets_[c]; k < offsets_[c + 1]; ++k) {
      if (vertices_[k] < 0 || vertices_[k] >= num_vertices_)
        throw InvalidInputError ("synthesis basis: coefficient " + std::to_string (c) + " moves vertex " +
                                 std::to_string (vertices_[k]) + " of " + std::to_string (num_vertices_));
      if (k > offsets_[c] && vertices_[k] <= vertices_[k - 1])
        throw InvalidInputError ("synthesis basis: vertices of coefficient " + std::to_string (c) +
                                 " are not strictly ascending");
      if (!std::isfinite (weights_[k]))
        throw InvalidInputError ("synthesis basis: non-finite weight for coefficient " + std::to_string (c));
    }
  }
}

namespace {

/** One lifting step prepared for sparse propagation: the scale of every target row and, for
  * every source row, the (target, weight) pairs that read it. */
struct PropagationStep
{
  std::vector<double> scale;        // row -> scale if the row is a target, 1 otherwise
  std::vector<int> reader_offsets;  // row -> [offsets[row], offsets[row+1]) in readers
  std::vector<int> readers;         // target rows reading that row
  std::vector<double> reader_weights;

  explicit PropagationStep (const LiftingStep& s)
  {
    const auto rows = static_cast<std::size_t> (s.rowsNeeded ());
    scale.assign (rows, 1.0);
    reader_offsets.assign (rows + 1, 0);
    for (std::size_t i = 0; i < s.numTargets (); ++i) {
      scale[static_cast<std::size_t> (s.target (i))] = s.scale (i);
      for (int source : s.sources (i))
        ++reader_offsets[static_cast<std::size_t> (source) + 1];
    }
    for (std::size_t r = 0; r < rows; ++r)
      reader_offsets[r + 1] += reader_offsets[r];
    readers.resize (static_cast<std::size_t> (reader_offsets[rows]));
    reader_weights.resize (readers.size ());
    std::vector<int> fill (reader_offsets.begin (), reader_offsets.end () - 1);
    for (std::size_t i = 0; i < s.numTargets (); ++i) {
      const IndexSpan sources = s.sources (i);
      for (std::size_t k = 0; k < sources.size (); ++k) {
        const auto slot = static_cast<std::size_t> (fill[static_cast<std::size_t> (sources[k])]++);
        readers[slot] = s.target (i);
        reader_weights[slot] = s.weights (i)[k];
      }
    }
  }
};

} // namespace

SynthesisBasis
SynthesisBasis::fromWavelet (const LiftingWavelet& wavelet, double prune_threshold)
{
  const SubdivisionHierarchy& hierarchy = wavelet.hierarchy ();
  const int finest = hierarchy.finestLevel ();
  const int n = hierarchy.numFinestVertices ();
  std::vector<std::vector<PropagationStep>> levels (static_cast<std::size_t> (finest));
  for (int l = 0; l < finest; ++l)
    for (const LiftingStep& step : wavelet.steps (l))
      levels[static_cast<std::size_t> (l)].emplace_back (step);

  // Each coefficient is a unit impulse pushed through the steps of its level and all finer
  // ones; only rows holding a nonzero, and the targets reading them, are touched. Coefficients
  // are independent: they are dealt to the threads one at a time (the coarse ones, the widest, come
  // first and spread over all threads), each thread with its own scratch vectors.
  struct Scratch
  {
    std::vector<double> x;
    std::vector<char> nonzero;
    std::vector<int> support;
  };
  const auto at = [] (int i) { return static_cast<std::size_t> (i); };
  std::vector<Scratch> scratch (detail::workersFor (n, 0));
  std::vector<std::vector<int>> column_vertices (at (n));
  std::vector<std::vector<double>> column_weights (at (n));
  detail::parallelForWorkers (n, 0, [&] (int c, unsigned worker) {
    Scratch& own = scratch[worker];
    if (own.x.empty ()) {
      own.x.assign (at (n), 0.0);
      own.nonzero.assign (at (n), 0);
    }
    std::vector<double>& x = own.x;
    std::vector<char>& nonzero = own.nonzero;
    std::vector<int>& support = own.support;
    const int first_level = std::max (0, hierarchy.coefficientLevel (c) - 1);
    support.assign (1, c);
    nonzero[at (c)] = 1;
    x[at (c)] = 1.0;
    for (int l = first_level; l < finest; ++l)
      for (const PropagationStep& step : levels[at (l)]) {
        const int rows = static_cast<int> (step.scale.size ());
        // x[t] <- a_t x[t] + sum_s w_ts x[s]: scale the targets that hold a value, then add the
        // contributions of the nonzero sources. Sources are never targets of the same step, so
        // the order is immaterial and rows that become nonzero here have no readers.
        const std::size_t held = support.size ();
        for (std::size_t k = 0; k < held; ++k)
          if (support[k] < rows)
            x[at (support[k])] *= step.scale[at (support[k])];
        for (std::size_t k = 0; k < held; ++k) {
          const int r = support[k];
          if (r >= rows)
            continue;
          const double value = x[at (r)];
          for (int e = step.reader_offsets[at (r)]; e < step.reader_offsets[at (r) + 1]; ++e) {
            const int t = step.readers[at (e)];
            x[at (t)] += step.reader_weights[at (e)] * value;
            if (!nonzero[at (t)]) {
              nonzero[at (t)] = 1;
              support.push_back (t);
            }
          }
        }
      }
    std::sort (support.begin (), support.end ());
    std::vector<int>& out_vertices = column_vertices[at (c)];
    std::vector<double>& out_weights = column_weights[at (c)];
    for (int r : support) {
      if (std::abs (x[at (r)]) > prune_threshold) {
        out_vertices.push_back (r);
        out_weights.push_back (x[at (r)]);
      }
      x[at (r)] = 0.0;
      nonzero[at (r)] = 0;
    }
  });

  std::vector<std::size_t> offsets (1, 0);
  offsets.reserve (at (n) + 1);
  std::size_t total = 0;
  for (const std::vector<int>& column : column_vertices)
    total += column.size ();
  std::vector<int> vertices;
  std::vector<double> weights;
  vertices.reserve (total);
  weights.reserve (total);
  for (int c = 0; c < n; ++c) {
    vertices.insert (vertices.end (), column_vertices[at (c)].begin (), column_vertices[at (c)].end ());
    weights.insert (weights.end (), column_weights[at (c)].begin (), column_weights[at (c)].end ());
    std::vector<int> ().swap (column_vertices[at (c)]);  // freed as it goes: the basis is large
    std::vector<double> ().swap (column_weights[at (c)]);
    offsets.push_back (vertices.size ());
  }
  return SynthesisBasis (n, std::move (offsets), std::move (vertices), std::move (weights));
}

Eigen::MatrixXd
SynthesisBasis::synthesise (const Eigen::MatrixXd& coefficients) const
{
  if (coefficients.rows () != numCoefficients ())
    throw InvalidInputError ("synthesis basis: " + std::to_string (coefficients.rows ()) + " coefficient rows, expected " +
                             std::to_string (numCoefficients ()));
  Eigen::MatrixXd result = Eigen::MatrixXd::Zero (num_vertices_, coefficients.cols ());
  for (Eigen::Index j = 0; j < coefficients.cols (); ++j) {
    double* out = result.col (j).data ();
    for (int c = 0; c < numCoefficients (); ++c) {
      const double value = coefficients (c, j);
      if (value == 0.0)
        continue;
      for (std::size_t k = offsets_[static_cast<std::size_t> (c)]; k < offsets_[static_cast<std::size_t> (c) + 1]; ++k)
        out[vertices_[k]] += weights_[k] * value;
    }
  }
  return result;
}

Eigen::SparseMatrix<double>
SynthesisBasis::toSparseMatrix () const
{
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve (weights_.size ());
  for (int c = 0; c < numCoefficients (); ++c)
    for (std::size_t k = offsets_[static_cast<std::size_t> (c)]; k < offsets_[static_cast<std::size_t> (c) + 1]; ++k)
      entries.emplace_back (vertices_[k], c, weights_[k]);
  Eigen::SparseMatrix<double> matrix (num_vertices_, numCoefficients ());
  matrix.setFromTriplets (entries.begin (), entries.end ());
  return matrix;
}

std::vector<SupportStatistics>
SynthesisBasis::supportStatistics (const SubdivisionHierarchy& hierarchy) const
{
  if (hierarchy.numCoefficients () != numCoefficients ())
    throw InvalidInputError ("synthesis basis: " + std::to_string (numCoefficients ()) +
                             " coefficients, the hierarchy has " + std::to_string (hierarchy.numCoefficients ()));
  std::vector<SupportStatistics> statistics;
  for (int l = 0; l <= hierarchy.finestLevel (); ++l) {
    SupportStatistics level;
    level.level = l;
    level.coefficients = hierarchy.coefficientEnd (l) - hierarchy.coefficientBegin (l);
    level.min_size = level.coefficients > 0 ? static_cast<std::size_t> (-1) : 0;
    for (int c = hierarchy.coefficientBegin (l); c < hierarchy.coefficientEnd (l); ++c) {
      const std::size_t size = supportSize (c);
      level.min_size = std::min (level.min_size, size);
      level.max_size = std::max (level.max_size, size);
      level.nnz += size;
    }
    level.mean_size = level.coefficients > 0 ? static_cast<double> (level.nnz) / level.coefficients : 0.0;
    statistics.push_back (level);
  }
  return statistics;
}

} // namespace mlwave
} // namespace pcl
