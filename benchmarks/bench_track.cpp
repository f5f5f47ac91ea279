// Tracking: the time of one frame after the first, as mlw_track fits it with the shipped track_bu4dfe.yaml
// (the identity free on every frame, the previous frame's weights and pose as the start, the temporal term on);
// BM_TrackLevelFixedIdentity holds the identity after frame 0 as the paper does (and v2 did until session 6). The frames are the
// shipped sample scan moved rigidly a little from frame to frame (1 degree of yaw, 0.5 degree of pitch, 1 mm),
// like a head in a 25 fps capture. The "paper" solver (every coefficient optimised on its own) runs in the same
// process, so that the ratio of the two holds on a noisy machine. The paper: 4.35 s per frame (2014).
//   build/benchmarks/bench_track
#include <pcl/mlwave/fitting/multilinear_wavelet_fitter.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/io/model_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>
#include <pcl/mlwave/common/launch_config.h>
#include <pcl/mlwave/tracking/sequence_tracker.h>

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include <memory>
#include <optional>
#include <vector>

namespace {

using namespace pcl::mlwave;

constexpr int kFrames = 4;

struct Sequence
{
  std::shared_ptr<const MultilinearWaveletModel> model;
  std::vector<FittingTarget> frames;
  LandmarkSet landmarks;  ///< frame 0's
  std::unique_ptr<MultilinearWaveletFitter> fitter;
};

Sequence&
sequence ()
{
  static Sequence s = [] {
    Sequence loaded;
    loaded.model = std::make_shared<const MultilinearWaveletModel> (loadModel (MLW_SOURCE_DIR "/models/default.mlw.gz"));
    const Mesh scan = loadMesh (MLW_SOURCE_DIR "/data/sample/bs000_E_HAPPY_0.bnt.gz");
    loaded.landmarks = loadLandmarkMapping (MLW_SOURCE_DIR "/launch_configs/landmarks/bosphorus.yaml")
                         .apply (loadLandmarks (MLW_SOURCE_DIR "/data/sample/bs000_E_HAPPY_0.lm3"));
    const Eigen::Vector3d centre = scan.vertices.rowwise ().mean ();
    for (int f = 0; f < kFrames; ++f) {
      Mesh moved = scan;
      const Eigen::Matrix3d rotation = (Eigen::AngleAxisd (f * M_PI / 180.0, Eigen::Vector3d::UnitY ()) *
                                        Eigen::AngleAxisd (0.5 * f * M_PI / 180.0, Eigen::Vector3d::UnitX ()))
                                         .toRotationMatrix ();
      const Eigen::Vector3d shift (1.0 * f, 0.0, 0.0);
      moved.vertices = (rotation * (scan.vertices.colwise () - centre)).colwise () + (centre + shift);
      if (moved.normals.size ())
        moved.normals = rotation * scan.normals;
      loaded.frames.push_back (FittingTarget::fromMesh (moved));
    }
    loaded.fitter = std::make_unique<MultilinearWaveletFitter> (loaded.model);
    return loaded;
  }();
  return s;
}

/** Frames 1.. of the sequence tracked with the shipped tracking config and \a solver; frame 0 (a static fit) is
  * untimed. */
void
trackFrames (benchmark::State& state, FittingSolver solver, std::optional<int> identity_frames = std::nullopt)
{
  Sequence& s = sequence ();
  const LaunchConfig config = LaunchConfig::load (MLW_SOURCE_DIR "/launch_configs/track_bu4dfe.yaml");
  FittingOptions options = loadFittingOptions (config);
  TrackingOptions tracking = loadTrackingOptions (config);
  if (identity_frames)
    tracking.identity_frames = *identity_frames;
  options.solver = solver;
  options.threads = static_cast<unsigned> (state.range (0));
  s.fitter->setOptions (options);
  double frames = 0.0, surface_seconds = 0.0;
  for (auto _ : state) {
    state.PauseTiming ();
    SequenceTracker tracker (*s.fitter, tracking);
    FittingOptions first = options;
    first.solver = FittingSolver::LevelProblem;  // frame 0 is a static fit whatever the solver measured
    s.fitter->setOptions (first);
    tracker.track (s.frames[0], s.landmarks);
    s.fitter->setOptions (options);
    state.ResumeTiming ();
    for (int f = 1; f < kFrames; ++f) {
      const FitResult result = tracker.track (s.frames[static_cast<std::size_t> (f)], LandmarkSet ());
      surface_seconds += result.report.solve_seconds;
      frames += 1.0;
    }
  }
  state.counters["frames"] = frames;
  state.counters["s_per_frame"] = benchmark::Counter (frames, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["solve_s_per_frame"] = frames > 0 ? surface_seconds / frames : 0.0;
}

void BM_TrackLevel (benchmark::State& state) { trackFrames (state, FittingSolver::LevelProblem); }
void BM_TrackPaper (benchmark::State& state) { trackFrames (state, FittingSolver::PerCoefficient); }
void BM_TrackLevelFixedIdentity (benchmark::State& state) { trackFrames (state, FittingSolver::LevelProblem, 1); }

} // namespace

BENCHMARK (BM_TrackLevel)->Arg (2)->Unit (benchmark::kSecond)->Iterations (1)->UseRealTime ();
BENCHMARK (BM_TrackPaper)->Arg (2)->Unit (benchmark::kSecond)->Iterations (1)->UseRealTime ();
BENCHMARK (BM_TrackLevelFixedIdentity)->Arg (2)->Unit (benchmark::kSecond)->Iterations (1)->UseRealTime ();
BENCHMARK_MAIN ();
