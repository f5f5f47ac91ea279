// Fitting a ~35k-point scan (the shipped sample) with the shipped default model (paper section 6.1: 5.37 s
// with rho_S = 0 and 14.76 s with rho_S = 100, single-threaded). The "paper" schedule (every coefficient
// optimised on its own) runs in the same process, so that the ratio of the two holds on a noisy machine.
//   build/benchmarks/bench_fit --benchmark_repetitions=3
// BM_CorrespondenceSearch/0 and /1: one correspondence search without and with the previous search's hints;
// BM_PoseStep/0 and /1: one pose step of the fitter run to a negligible step or stopped at its motion tolerance;
// BM_AutomaticInitialisation: the pose search of a fit without landmarks.
#include "fitting/fitting_support.h"

#include <pcl/mlwave/fitting/automatic_initialisation.h>
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/fitting/similarity_refinement.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>
#include <pcl/mlwave/common/launch_config.h>
#include <pcl/mlwave/common/statistics.h>

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <memory>

namespace {

using namespace pcl::mlwave;

struct Sample
{
  std::shared_ptr<const MultilinearWaveletModel> model;
  std::unique_ptr<FittingTarget> target;
  LandmarkSet landmarks;
  std::unique_ptr<MultilinearWaveletFitter> fitter;
};

Sample&
sample ()
{
  static Sample s = [] {
    Sample loaded;
    loaded.model = std::make_shared<const MultilinearWaveletModel> (loadModel (MLW_SOURCE_DIR "/models/default.mlw.gz"));
    const Mesh scan = loadMesh (MLW_SOURCE_DIR "/data/sample/bs000_E_HAPPY_0.bnt.gz");
    loaded.target = std::make_unique<FittingTarget> (FittingTarget::fromMesh (scan));
    loaded.landmarks = loadLandmarkMapping (MLW_SOURCE_DIR "/launch_configs/landmarks/bosphorus.yaml")
                         .apply (loadLandmarks (MLW_SOURCE_DIR "/data/sample/bs000_E_HAPPY_0.lm3"));
    loaded.fitter = std::make_unique<MultilinearWaveletFitter> (loaded.model);
    // One untimed fit builds the fitter's smoothing-stencil cache (once per fitter, shared by every fit).
    loaded.fitter->fit (*loaded.target, loaded.landmarks);
    return loaded;
  }();
  return s;
}

/** The sample fitted once with fit_static.yaml: the pairs and pose the search and pose-step benchmarks start from. */
const FitResult&
shippedFit ()
{
  static const FitResult fit = [] {
    Sample& s = sample ();
    s.fitter->setOptions (loadFittingOptions (LaunchConfig::load (MLW_SOURCE_DIR "/launch_configs/fit_static.yaml")));
    return s.fitter->fit (*s.target, s.landmarks);
  } ();
  return fit;
}

/** One fit with the shipped launch config \a config, the solver and thread count given. */
void
fitSample (benchmark::State& state, const char* config, FittingSolver solver)
{
  Sample& s = sample ();
  FittingOptions options = loadFittingOptions (LaunchConfig::load (std::string (MLW_SOURCE_DIR "/launch_configs/") + config));
  options.solver = solver;
  options.threads = static_cast<unsigned> (state.range (0));
  s.fitter->setOptions (options);
  double median = 0.0;
  for (auto _ : state) {
    const FitResult result = s.fitter->fit (*s.target, s.landmarks);
    std::vector<double> d;
    for (Eigen::Index g = 0; g < result.vertex_distances.size (); ++g)
      if (result.vertex_has_correspondence[static_cast<std::size_t> (g)])
        d.push_back (result.vertex_distances[g]);
    median = pcl::mlwave::median (std::move (d));
    state.counters["nn_s"] = result.report.correspondence_seconds;
    state.counters["solve_s"] = result.report.solve_seconds;
  }
  state.counters["median_mm"] = median;
  state.counters["points"] = static_cast<double> (s.target->size ());
}

/** The correspondence search between two passes: every unmasked vertex of a fit of the sample, moved by 0.2 mm (a
  * late pass's step), searched within tau = 10 mm, with (range 1) or without (0) the previous search's nearest
  * points as hints. The answers are the same (FittingTarget::nearest); the ratio of the two is the hints' gain. */
void
BM_CorrespondenceSearch (benchmark::State& state)
{
  Sample& s = sample ();
  const FitResult& fit = shippedFit ();
  const std::vector<std::uint8_t>& mask = s.model->getFaceTemplate ().mask ();
  const std::vector<NearestTargetPoint> before = s.target->nearest (fit.fitted_vertices, 1, mask, 10.0);
  std::vector<int> hints;
  if (state.range (0))
    for (const NearestTargetPoint& p : before)
      hints.push_back (p.index);
  const Eigen::Matrix3Xd moved = fit.fitted_vertices.array () + 0.2 / std::sqrt (3.0);
  double found = 0.0;
  for (auto _ : state) {
    const std::vector<NearestTargetPoint> nearest = s.target->nearest (moved, 1, mask, 10.0, hints);
    found = static_cast<double> (std::count_if (nearest.begin (), nearest.end (), [] (const NearestTargetPoint& p) { return p.index >= 0; }));
  }
  state.counters["paired"] = found;
}

/** One pose step of the surface stage as the fitter runs it (fitting_detail::surfaceSimilarityProblem and
  * surfaceSimilarityOptions with fit_static.yaml: the finest level's pairs, the landmarks, the scale prior), over a fit
  * of the sample, from its pose moved by 0.05 degrees and 0.1 mm (a late pass's start); range 0: until the step itself
  * is negligible, 1: stopped at the fitter's kPoseStepMotionMm. Counters: the steps taken and how far the two answers'
  * faces lie apart (max over vertices, mm). */
void
BM_PoseStep (benchmark::State& state)
{
  Sample& s = sample ();
  const FitResult& fit = shippedFit ();
  const FittingOptions fitting = loadFittingOptions (LaunchConfig::load (MLW_SOURCE_DIR "/launch_configs/fit_static.yaml"));
  const FaceTemplate& face = s.model->getFaceTemplate ();
  const int finest = s.model->getHierarchy ().finestLevel ();
  const std::vector<int> pairs =
    fitting_detail::findCorrespondences (face, fit.fitted_vertices, *s.target, fitting, fitting_detail::FarDistances::Skipped,
                                         finest)
      .index;
  const LandmarkSet on_model = s.fitter->modelLandmarks (fit.model_shape, s.landmarks);
  Eigen::Matrix3Xd model_landmarks (3, static_cast<Eigen::Index> (on_model.size ()));
  Eigen::Matrix3Xd data_landmarks (3, model_landmarks.cols ());
  for (std::size_t i = 0; i < on_model.size (); ++i) {
    model_landmarks.col (static_cast<Eigen::Index> (i)) = on_model[i].position;
    data_landmarks.col (static_cast<Eigen::Index> (i)) = s.landmarks.find (on_model[i].name)->position;
  }
  const SimilarityRefinementProblem problem = fitting_detail::surfaceSimilarityProblem (
    fit.model_shape, pairs, *s.target, model_landmarks, data_landmarks, static_cast<int> (face.numUnmasked ()), fitting);
  SimilarityTransform start = fit.similarity;
  start.rotation = Eigen::AngleAxisd (0.05 * M_PI / 180.0, Eigen::Vector3d::UnitY ()).toRotationMatrix () * start.rotation;
  start.translation += Eigen::Vector3d (0.1, 0.0, 0.0);
  SimilarityRefinementOptions options = fitting_detail::surfaceSimilarityOptions (fitting);
  SimilarityRefinementOptions converged = options;
  converged.min_step_motion = 0.0;
  if (!state.range (0))
    options = converged;
  SimilarityRefinementResult result;
  for (auto _ : state)
    result = refineSimilarity (start, problem, options);
  const SimilarityRefinementResult reference = refineSimilarity (start, problem, converged);
  state.counters["steps"] = result.iterations;
  state.counters["apart_mm"] =
    (result.transform.apply (fit.model_shape) - reference.transform.apply (fit.model_shape)).colwise ().norm ().maxCoeff ();
  state.counters["pairs"] = static_cast<double> (problem.model_points.cols ());
}

/** The pose search of a fit without landmarks (initialisePoseAutomatically with fit_static.yaml's `initialisation:`
  * section) on the sample, on range (0) threads: compare with BM_FitLevelStatic in the same run. */
void
BM_AutomaticInitialisation (benchmark::State& state)
{
  Sample& s = sample ();
  AutomaticInitialisationOptions options =
    loadAutomaticInitialisationOptions (LaunchConfig::load (MLW_SOURCE_DIR "/launch_configs/fit_static.yaml"));
  options.threads = static_cast<unsigned> (state.range (0));
  double residual = 0.0;
  for (auto _ : state)
    residual = initialisePoseAutomatically (*s.model, *s.target, options).robust_residual;
  state.counters["residual_mm2"] = residual;
}

void BM_FitLevelStatic (benchmark::State& state) { fitSample (state, "fit_static.yaml", FittingSolver::LevelProblem); }
void BM_FitLevelSmooth (benchmark::State& state) { fitSample (state, "fit_smooth.yaml", FittingSolver::LevelProblem); }
void BM_FitPaperStatic (benchmark::State& state) { fitSample (state, "fit_static.yaml", FittingSolver::PerCoefficient); }
void BM_FitPaperSmooth (benchmark::State& state) { fitSample (state, "fit_smooth.yaml", FittingSolver::PerCoefficient); }

} // namespace

BENCHMARK (BM_CorrespondenceSearch)->Arg (0)->Arg (1)->Unit (benchmark::kMillisecond);
BENCHMARK (BM_PoseStep)->Arg (0)->Arg (1)->Unit (benchmark::kMillisecond);
BENCHMARK (BM_AutomaticInitialisation)->Arg (1)->Unit (benchmark::kSecond)->Iterations (3)->UseRealTime ();
BENCHMARK (BM_FitLevelStatic)->Arg (2)->Arg (1)->Unit (benchmark::kSecond)->Iterations (1)->UseRealTime ();
BENCHMARK (BM_FitLevelSmooth)->Arg (2)->Unit (benchmark::kSecond)->Iterations (1)->UseRealTime ();
BENCHMARK (BM_FitPaperStatic)->Arg (1)->Unit (benchmark::kSecond)->Iterations (1)->UseRealTime ();
BENCHMARK (BM_FitPaperSmooth)->Arg (1)->Unit (benchmark::kSecond)->Iterations (1)->UseRealTime ();
BENCHMARK_MAIN ();
