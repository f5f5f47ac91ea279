// Building the ICT face template and resampling shapes onto the grid (needs ICT-FaceKit).
#include <pcl/mlwave/template/ict_face_template.h>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>

using namespace pcl::mlwave;

namespace {
bool
haveIct (benchmark::State& state)
{
  if (std::filesystem::exists (std::string (MLW_ICT_DIR) + "/FaceXModel/generic_neutral_mesh.obj.gz"))
    return true;
  state.SkipWithError ("ICT-FaceKit not found");
  return false;
}

const IctTemplate&
ict ()
{
  static const IctTemplate built = buildIctTemplate (MLW_ICT_DIR);
  return built;
}

/** 100 ICT identities, one row per template vertex and 3 columns per shape. */
const Eigen::MatrixXd&
identities ()
{
  static const Eigen::MatrixXd shapes = [] {
    Eigen::MatrixXd all (ict ().registered_template.numVertices (), 300);
    for (int i = 0; i < 100; ++i) {
      char name[32];
      std::snprintf (name, sizeof (name), "identity%03d", i);
      all.middleCols (3 * i, 3) = loadIctFaceRegion (MLW_ICT_DIR, name).vertices.transpose ();
    }
    return all;
  }();
  return shapes;
}
} // namespace

/** Everything from the neutral OBJ to the FaceTemplate: load, project, sample, cliffs, fill factor, regions. */
static void
BM_BuildIctTemplate (benchmark::State& state)
{
  if (!haveIct (state))
    return;
  for (auto _ : state)
    benchmark::DoNotOptimize (buildIctTemplate (MLW_ICT_DIR));
}
BENCHMARK (BM_BuildIctTemplate)->Unit (benchmark::kMillisecond);

/** The operator alone: GridResampler on the loaded neutral face. */
static void
BM_BuildResampler (benchmark::State& state)
{
  if (!haveIct (state))
    return;
  const Mesh& face = ict ().registered_template;
  for (auto _ : state)
    benchmark::DoNotOptimize (GridResampler (face, GridSize ()));
}
BENCHMARK (BM_BuildResampler)->Unit (benchmark::kMillisecond);

static void
BM_ResampleOne (benchmark::State& state)
{
  if (!haveIct (state))
    return;
  const Eigen::Matrix3Xd shape = identities ().leftCols (3).transpose ();
  for (auto _ : state)
    benchmark::DoNotOptimize (ict ().resampler->resample (shape));
}
BENCHMARK (BM_ResampleOne)->Unit (benchmark::kMillisecond);

static void
BM_ResampleBatch100 (benchmark::State& state)
{
  if (!haveIct (state))
    return;
  const Eigen::MatrixXd& shapes = identities ();
  for (auto _ : state)
    benchmark::DoNotOptimize (ict ().resampler->resampleBatch (shapes));
}
BENCHMARK (BM_ResampleBatch100)->Unit (benchmark::kMillisecond);

/** The same into a reused result (as a training loop would). */
static void
BM_ResampleBatch100Reused (benchmark::State& state)
{
  if (!haveIct (state))
    return;
  const Eigen::MatrixXd& shapes = identities ();
  Eigen::MatrixXd grids;
  for (auto _ : state) {
    ict ().resampler->resampleBatch (shapes, grids);
    benchmark::DoNotOptimize (grids.data ());
  }
}
BENCHMARK (BM_ResampleBatch100Reused)->Unit (benchmark::kMillisecond);

BENCHMARK_MAIN ();
