// Training cost of the multilinear wavelet model at the paper's size: 99 identities x 25 expressions of
// 24,897-vertex grid shapes (2,475 shapes). The shapes are synthetic here (HOSVD cost does not depend on
// the values); mesh parsing and resampling are reported by mlw_train itself, separately.
#include <pcl/mlwave/model/multilinear_wavelet_trainer.h>
#include <pcl/mlwave/hierarchy/subdivision_hierarchy_factory.h>

#include <benchmark/benchmark.h>

#include <random>

using namespace pcl::mlwave;

namespace {
struct Fixture
{
  SubdivisionHierarchy::ConstPtr hierarchy = SubdivisionHierarchyFactory::defaultGrid ();
  FaceTemplate::ConstPtr face_template;
  Eigen::MatrixXd shapes;

  Fixture (int identities, int expressions)
  {
    const GridSize grid;
    Eigen::Matrix3Xd neutral (3, grid.numVertices ());
    for (int r = 0; r < grid.rows; ++r)
      for (int c = 0; c < grid.cols; ++c)
        neutral.col (grid.index (r, c)) << c, -r, 0.0;
    face_template = std::make_shared<FaceTemplate> (grid, neutral, std::vector<std::uint8_t> (grid.numVertices (), 0));
    std::mt19937 rng (1);
    std::normal_distribution<double> normal;
    shapes.resize (grid.numVertices (), 3 * identities * expressions);
    for (Eigen::Index i = 0; i < shapes.size (); ++i)
      shapes.data ()[i] = normal (rng);
  }
};

void
BM_TrainMultilinearWavelet (benchmark::State& state)
{
  const int identities = static_cast<int> (state.range (0)), expressions = 25;
  static Fixture fixture (99, 25);
  const Eigen::MatrixXd shapes = fixture.shapes.leftCols (3 * identities * expressions);
  const MultilinearWaveletTrainer trainer (fixture.hierarchy, fixture.face_template);
  MultilinearWaveletTrainer::Options options;
  options.threads = static_cast<unsigned> (state.range (1));
  for (auto _ : state)
    benchmark::DoNotOptimize (trainer.train (shapes, identities, expressions, options));
  state.counters["shapes"] = identities * expressions;
  state.counters["threads"] = static_cast<double> (state.range (1));
}
BENCHMARK (BM_TrainMultilinearWavelet)
  ->Args ({99, 1})
  ->Args ({99, 2})
  ->Args ({50, 2})
  ->Unit (benchmark::kSecond)
  ->Iterations (1)
  ->UseRealTime ();
} // namespace

BENCHMARK_MAIN ();
