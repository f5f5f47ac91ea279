// Lifting wavelet timings: analysis and synthesis on the default 5 x 7 grid refined 5, 6 and 7
// times (24,897 / 98,945 / 394,497 vertices), both bases, plus hierarchy, wavelet and
// synthesis-basis construction. "per_vertex" is time per finest vertex (per shape of 3 columns).
//   ninja -C build bench_wavelet && build/benchmarks/bench_wavelet

#include <pcl/mlwave/wavelet/lifting_wavelet.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>
#include <pcl/mlwave/wavelet/synthesis_basis.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

using namespace pcl::mlwave;

namespace {

SubdivisionHierarchy::ConstPtr
gridHierarchy (int levels)
{
  static std::map<int, SubdivisionHierarchy::ConstPtr> cache;
  SubdivisionHierarchy::ConstPtr& entry = cache[levels];
  if (!entry)
    entry = SubdivisionHierarchyFactory::defaultGrid (levels);
  return entry;
}

const LiftingWavelet&
gridWavelet (int levels, WaveletBasis basis)
{
  static std::map<std::pair<int, int>, std::unique_ptr<LiftingWavelet>> cache;
  std::unique_ptr<LiftingWavelet>& entry = cache[{levels, static_cast<int> (basis)}];
  if (!entry)
    entry = std::make_unique<LiftingWavelet> (gridHierarchy (levels), basis);
  return *entry;
}

/** A smooth face-sized surface, \a shapes of them side by side (3 columns each). */
Eigen::MatrixXd
surfaces (const SubdivisionHierarchy& hierarchy, int shapes)
{
  const GridLayout& grid = hierarchy.gridLayout ();
  Eigen::MatrixXd data (hierarchy.numFinestVertices (), 3 * shapes);
  for (int v = 0; v < data.rows (); ++v) {
    const GridCell cell = grid.finestCell (v);
    const double u = static_cast<double> (cell.col) / (grid.finestCols () - 1);
    const double w = static_cast<double> (cell.row) / (grid.finestRows () - 1);
    for (int s = 0; s < shapes; ++s)
      data.block (v, 3 * s, 1, 3) << 150.0 * u, 100.0 * w, 20.0 * std::sin (3.0 * u + 0.1 * s) * std::cos (2.0 * w);
  }
  return data;
}

WaveletBasis
basisArg (const benchmark::State& state)
{
  return state.range (1) == 0 ? WaveletBasis::Linear : WaveletBasis::Cubic;
}

void
setPerVertex (benchmark::State& state, Eigen::Index vertices, int shapes)
{
  state.counters["vertices"] = static_cast<double> (vertices);
  state.counters["per_vertex"] = benchmark::Counter (static_cast<double> (vertices) * shapes,
                                                     benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.SetLabel (toString (basisArg (state)));
}

void
BM_Analysis (benchmark::State& state)
{
  const LiftingWavelet& wavelet = gridWavelet (static_cast<int> (state.range (0)), basisArg (state));
  const int shapes = static_cast<int> (state.range (2));
  const Eigen::MatrixXd pristine = surfaces (wavelet.hierarchy (), shapes);
  Eigen::MatrixXd data = pristine;
  for (auto _ : state) {
    state.PauseTiming ();
    data = pristine;
    state.ResumeTiming ();
    wavelet.analyseInPlace (data);
    benchmark::DoNotOptimize (data.data ());
  }
  setPerVertex (state, data.rows (), shapes);
}

void
BM_Synthesis (benchmark::State& state)
{
  const LiftingWavelet& wavelet = gridWavelet (static_cast<int> (state.range (0)), basisArg (state));
  const int shapes = static_cast<int> (state.range (2));
  const Eigen::MatrixXd pristine = wavelet.analyse (surfaces (wavelet.hierarchy (), shapes));
  Eigen::MatrixXd data = pristine;
  for (auto _ : state) {
    state.PauseTiming ();
    data = pristine;
    state.ResumeTiming ();
    wavelet.synthesiseInPlace (data);
    benchmark::DoNotOptimize (data.data ());
  }
  setPerVertex (state, data.rows (), shapes);
}

void
BM_HierarchyConstruction (benchmark::State& state)
{
  Eigen::Index vertices = 0;
  for (auto _ : state) {
    const SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid (static_cast<int> (state.range (0)));
    vertices = hierarchy->numFinestVertices ();
    benchmark::DoNotOptimize (hierarchy.get ());
  }
  state.counters["vertices"] = static_cast<double> (vertices);
  state.counters["per_vertex"] = benchmark::Counter (static_cast<double> (vertices),
                                                     benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void
BM_WaveletConstruction (benchmark::State& state)
{
  const SubdivisionHierarchy::ConstPtr hierarchy = gridHierarchy (static_cast<int> (state.range (0)));
  for (auto _ : state) {
    LiftingWavelet wavelet (hierarchy, basisArg (state));
    benchmark::DoNotOptimize (&wavelet);
  }
  state.SetLabel (toString (basisArg (state)));
}

void
BM_SynthesisBasisBuild (benchmark::State& state)
{
  const LiftingWavelet& wavelet = gridWavelet (static_cast<int> (state.range (0)), basisArg (state));
  std::size_t nnz = 0;
  for (auto _ : state) {
    const SynthesisBasis basis = SynthesisBasis::fromWavelet (wavelet);
    nnz = basis.nnz ();
    benchmark::DoNotOptimize (basis.weights ().data ());
  }
  state.counters["nnz"] = static_cast<double> (nnz);
  state.SetLabel (toString (basisArg (state)));
}

} // namespace

// Args: levels, basis (0 linear, 1 cubic), shapes (3 columns each).
BENCHMARK (BM_Analysis)
    ->ArgsProduct ({{5, 6, 7}, {0, 1}, {1}})
    ->Args ({5, 0, 100})
    ->Args ({5, 1, 100})
    ->Unit (benchmark::kMillisecond);
BENCHMARK (BM_Synthesis)
    ->ArgsProduct ({{5, 6, 7}, {0, 1}, {1}})
    ->Args ({5, 0, 100})
    ->Args ({5, 1, 100})
    ->Unit (benchmark::kMillisecond);
BENCHMARK (BM_HierarchyConstruction)->DenseRange (5, 7)->Unit (benchmark::kMillisecond);
BENCHMARK (BM_WaveletConstruction)->ArgsProduct ({{5, 7}, {0, 1}})->Unit (benchmark::kMillisecond);
BENCHMARK (BM_SynthesisBasisBuild)->ArgsProduct ({{5}, {0, 1}})->Args ({6, 0})->Unit (benchmark::kMillisecond)->Iterations (3);

BENCHMARK_MAIN ();
