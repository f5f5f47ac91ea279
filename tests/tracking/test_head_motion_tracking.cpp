// mlw_track on a head-motion sequence (issue 14): +-15 deg yaw, +-8 deg pitch, +-10 mm sway sampled at 6 fps (5-6 deg
// between frames), an expression no training saw with blinks and speech-like mouth motion, landmarks for frame 0
// only. Every frame is scored against the ground truth on its own: the pose must follow the head from the surface.
#include "test_support.h"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

using namespace pcl::mlwave;
namespace fs = std::filesystem;

namespace {

// launch_configs/synth/sequences_head_motion.yaml, one unseen kind.
const char* kSynthConfig = R"(format: pcl_mlwave_synth_config
version: 1
set: sequences
seed: 2014
count: 1
first_identity: 200000
expressions: [MIX]
frames: 12
fps: 6
head_motion: {yaw_deg: 15, pitch_deg: 8, roll_deg: 3, translation: 10}
blinks_per_minute: 15
speech: true
landmark_frames: first
)";

// track_bu4dfe.yaml's pose and prior settings with fewer passes per level (the test's cost; the shipped schedule
// gives the same accuracy within a few per cent on this sequence), the shipped temporal term and identity setting,
// and tracked frames that leave level 5 as the previous frame had it and sample levels 3 and 4 more sparsely, as the
// shipped ones do.
const char* kTrackConfig = R"(fit:
  landmark_passes: 2
  surface_passes: [2, 2, 2, 1, 1, 1]
  surface_box_half_width: 3
  surface_landmark_weight: 0.03
  similarity_refinement_last_level: 5
  similarity_refinement_iterations: 5
  scale_prior_sigma: 0.02
  initial_trust_region_radius: 0.1
  temporal_weight: 0.2
  temporal_term: coefficients
  threads: 2
track:
  identity_frames: 0
  surface_passes: [2, 2, 1, 1, 1, 0]
  vertex_sampling_levels_per_level: [2, 2, 2, 1, 0]
  pose_prior_weight: 0.003
)";

const int kFrames = 3;

int
runCommand (const std::string& command)
{
  const int status = std::system (command.c_str ());
  return WIFEXITED (status) ? WEXITSTATUS (status) : -1;
}

std::string
shellQuoted (const fs::path& path)
{
  return "'" + path.string () + "'";
}

/** The number after "key: " in \a text from \a from on (NaN when absent). */
double
numberAfter (const std::string& text, const std::string& key, std::size_t from = 0)
{
  const std::size_t at = text.find (key + ": ", from);
  return at == std::string::npos ? std::nan ("") : std::stod (text.substr (at + key.size () + 2));
}

TEST (HeadMotionTracking, EveryFrameFollowsTheHeadWithoutLandmarksAfterFrameZero)
{
  if (!fs::is_directory (MLW_ICT_DIR))
    GTEST_SKIP () << "ICT-FaceKit not found at " << MLW_ICT_DIR;
  test::ScratchDir scratch;
  const fs::path data = scratch.path () / "head_motion";
  const std::string synth = std::string (MLW_SYNTH_EXECUTABLE) + " sequences --config " +
                            shellQuoted (fs::path (scratch.write ("synth.yaml", kSynthConfig))) + " --out " + shellQuoted (data) +
                            " --threads 2 --ict " + shellQuoted (MLW_ICT_DIR) + " > /dev/null 2>&1";
  ASSERT_EQ (runCommand (synth), 0) << synth;
  ASSERT_TRUE (fs::exists (data / "landmarks" / "F001" / "Mix" / "000.bnd"));
  ASSERT_FALSE (fs::exists (data / "landmarks" / "F001" / "Mix" / "001.bnd")) << "landmarks for frame 0 only";
  for (const char* tree : {"F001/Mix", "ground_truth/F001/Mix"})
    for (const fs::directory_entry& entry : fs::directory_iterator (data / tree)) {
      const std::string name = entry.path ().filename ().string ();
      if (std::isdigit (static_cast<unsigned char> (name[0])) && std::stoi (name) >= kFrames)
        fs::remove (entry.path ());
    }

  const fs::path output = scratch.path () / "tracked";
  const std::string track = std::string (MLW_TRACK_EXECUTABLE) + " --input " + shellQuoted (data) + " --output " +
                            shellQuoted (output) + " --config " + shellQuoted (fs::path (scratch.write ("track.yaml", kTrackConfig))) +
                            " --quiet 2> " + shellQuoted (scratch.path () / "track.stderr");
  ASSERT_EQ (runCommand (track), 0) << test::readAll ((scratch.path () / "track.stderr").string ());

  const std::string summary = test::readAll ((output / "summary.yaml").string ());
  const std::size_t truth = summary.find ("    ground_truth:");
  ASSERT_NE (truth, std::string::npos) << summary;
  EXPECT_NE (summary.find ("fitted: 3"), std::string::npos) << summary;
  EXPECT_NE (summary.find ("degraded_frames: 0"), std::string::npos) << summary;
  // Every frame on its own, against the ground truth, over the vertices with a correspondence (mlw_eval fit's
  // definition) and over every unmasked vertex: measured 95.8, 93.6, 94.9 % (every unmasked vertex: 82.4, 83.3,
  // 82.1 %; tracked frames with level 5 and every level-3/4 vertex: 95.8, 93.8, 95.2 and 82.4, 83.5, 82.4 %), medians 0.17-0.20 mm, identity drift 0.63 mm RMS (v1, the pose kept on frames without landmarks:
  // 7-13 % after the head turned; the identity fixed after frame 0: 82.4, 81.7, 79.6 % of every unmasked vertex).
  double sum = 0.0;
  for (int f = 0; f < kFrames; ++f) {
    const std::size_t row = summary.find ("- {frame: " + std::to_string (f) + ", rms_mm: ", truth);
    ASSERT_NE (row, std::string::npos) << summary;
    const double below = numberAfter (summary, "below_1mm", row);
    sum += below;
    EXPECT_GE (below, 0.85) << "frame " << f << "\n" << summary;
    EXPECT_GE (numberAfter (summary, "below_1mm_all", row), 0.75) << "frame " << f << "\n" << summary;
    EXPECT_LT (numberAfter (summary, "median_mm", row), 0.4) << "frame " << f << "\n" << summary;
    EXPECT_NE (summary.find ("- {frame: " + std::to_string (f) + ", tracking: \"" + (f == 0 ? "first" : "tracked")),
               std::string::npos)
      << "frame " << f << " tracked from the surface\n" << summary;
  }
  EXPECT_GE (sum / kFrames, 0.90) << summary;
  EXPECT_NEAR (numberAfter (summary, "below_1mm_mean", truth), sum / kFrames, 1e-5) << summary;
  // Smoothness against the truth's own motion at the same surface points (measured 0.64x with the pose prior, 0.82x
  // without); the identity, free on every frame, drifts by a measured amount.
  const double ratio = numberAfter (summary, "jitter_ratio", truth);
  EXPECT_GT (numberAfter (summary, "jitter_vertices", truth), 10000.0) << summary;
  EXPECT_GT (ratio, 0.0) << summary;
  EXPECT_LE (ratio, 1.2) << summary;
  const double drift = numberAfter (summary, "identity_drift_rms_mm");
  EXPECT_GT (drift, 0.0) << summary;
  EXPECT_LT (drift, 2.0) << summary;
}

} // namespace
