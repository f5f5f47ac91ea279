// mlw_track end to end on a short synthetic BU-4DFE-style sequence (mlw_synth sequences): the error against the
// ground truth, a restart after a kill equal to an uninterrupted run, and a corrupt frame that is skipped.
#include "test_support.h"

#include <pcl/mlwave/io/fit_result_io.h>
#include <pcl/mlwave/io/mesh_io.h>
#include <pcl/mlwave/template/landmark_mapping.h>

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace pcl::mlwave;
namespace fs = std::filesystem;

namespace {

/** A fast schedule: accuracy of a few mm is all the tests need, and every fit is a few seconds. */
const char* kFastConfig = R"(fit:
  landmark_passes: 1
  surface_passes: [1, 1, 1, 1, 1, 1]
  vertex_sampling_levels: 2
  temporal_weight: 1
  threads: 1
track:
  identity_frames: 1
)";

// The same with the pose refined from the surface on every pass, as the shipped track_bu4dfe.yaml does: frames
// without landmarks then follow the head.
const char* kFastSurfacePoseConfig = R"(fit:
  landmark_passes: 1
  surface_passes: [1, 1, 1, 1, 1, 1]
  vertex_sampling_levels: 2
  temporal_weight: 1
  similarity_refinement_last_level: 5
  threads: 1
track:
  identity_frames: 1
)";

// The surface pose with the pose prior of the shipped track_bu4dfe.yaml (the track section ends the config above): a
// resumed run must rebuild the last two poses.
const std::string kFastPosePriorConfig = std::string (kFastSurfacePoseConfig) + "  pose_prior_weight: 0.003\n";

const int kFrames = 3;

int
runCommand (const std::string& command)
{
  const int status = std::system (command.c_str ());
  if (WIFSIGNALED (status))
    return 128 + WTERMSIG (status);
  return WIFEXITED (status) ? WEXITSTATUS (status) : -1;
}

/** A frames.csv row whose status (third field, quoted or not) says the frame was skipped. */
bool
isSkipped (const std::string& row)
{
  return row.find (",skipped: ") != std::string::npos || row.find (",\"skipped: ") != std::string::npos;
}

/** The number after the first "key: " in \a yaml (NaN when absent). */
double
yamlNumber (const std::string& yaml, const std::string& key)
{
  const std::size_t at = yaml.find (key + ": ");
  return at == std::string::npos ? std::nan ("") : std::stod (yaml.substr (at + key.size () + 2));
}

std::string
shellQuoted (const fs::path& path)
{
  return "'" + path.string () + "'";
}

std::vector<std::string>
lines (const std::string& text)
{
  std::vector<std::string> result;
  std::istringstream in (text);
  for (std::string line; std::getline (in, line);)
    result.push_back (line);
  return result;
}

std::string
field (const std::string& row, int column)
{
  std::istringstream in (row);
  std::string value;
  for (int c = 0; c <= column; ++c)
    std::getline (in, value, ',');
  return value;
}

/** One synthetic sequence of kFrames frames and one uninterrupted tracking run of it, shared by the tests. */
class MlwTrackTest : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite ()
  {
    scratch_ = new test::ScratchDir ();
    config_ = scratch_->write ("fast.yaml", kFastConfig);
    surface_pose_config_ = scratch_->write ("fast_surface_pose.yaml", kFastSurfacePoseConfig);
  }

  /** Generates the sequence once per process (ctest runs each test in a process of its own). */
  static void
  ensureData ()
  {
    if (!fs::is_directory (MLW_ICT_DIR))
      GTEST_SKIP () << "ICT-FaceKit not found at " << MLW_ICT_DIR;
    if (!data_.empty ())
      return;
    const fs::path data = scratch_->path () / "sequences";
    const std::string synth = std::string (MLW_SYNTH_EXECUTABLE) + " sequences --out " + shellQuoted (data) +
                              " --count 1 --frames 8 --expressions HA --threads 2 --ict " + shellQuoted (MLW_ICT_DIR) +
                              " > /dev/null";
    ASSERT_EQ (runCommand (synth), 0) << synth;
    // Keep the first kFrames frames of the sequence, landmarks and ground truth.
    for (const char* tree : {"F001/Happy", "landmarks/F001/Happy", "ground_truth/F001/Happy"})
      for (const fs::directory_entry& entry : fs::directory_iterator (data / tree)) {
        const std::string name = entry.path ().filename ().string ();
        if (std::isdigit (static_cast<unsigned char> (name[0])) && std::stoi (name) >= kFrames)
          fs::remove (entry.path ());
      }
    data_ = data;
  }

  /** One uninterrupted run over the sequence, once per process. */
  static void
  ensureReference ()
  {
    ensureData ();
    if (data_.empty () || !reference_.empty ())
      return;
    const fs::path reference = scratch_->path () / "reference";
    ASSERT_EQ (track (data_, reference), 0);
    reference_ = reference;
  }

  static void
  TearDownTestSuite ()
  {
    delete scratch_;
    scratch_ = nullptr;
  }

  static int
  track (const fs::path& input, const fs::path& output, const std::string& extra = "", const std::string& config = {})
  {
    const std::string command = std::string (MLW_TRACK_EXECUTABLE) + " --input " + shellQuoted (input) + " --output " +
                                shellQuoted (output) + " --config " + shellQuoted (config.empty () ? config_ : config) + " --quiet " + extra + " 2> " +
                                shellQuoted (output.string () + ".stderr");
    fs::create_directories (output.parent_path ());
    return runCommand (command);
  }

  static inline test::ScratchDir* scratch_ = nullptr;
  static inline fs::path data_;
  static inline fs::path reference_;
  static inline std::string config_;
  static inline std::string surface_pose_config_;
};

TEST_F (MlwTrackTest, RestartAfterTwoFramesWithThePosePriorEqualsAnUninterruptedRun)
{
  ensureData ();
  if (IsSkipped () || HasFatalFailure ())
    return;
  // Frame 2's pose prior is predicted from frames 0 and 1: after a kill there, both poses come back from the files.
  const std::string config = scratch_->write ("fast_pose_prior.yaml", kFastPosePriorConfig);
  const fs::path whole = scratch_->path () / "prior_whole", resumed = scratch_->path () / "prior_resumed";
  ASSERT_EQ (track (data_, whole, "", config), 0) << test::readAll (whole.string () + ".stderr");
  EXPECT_EQ (track (data_, resumed, "--stop-after 2", config), 128 + SIGKILL);
  ASSERT_EQ (track (data_, resumed, "", config), 0) << test::readAll (resumed.string () + ".stderr");
  for (const char* name : {"002.obj", "002.weights.txt.gz", "002.transform.txt"}) {
    const std::string expected = test::readAll ((whole / "F001" / "Happy" / name).string ());
    ASSERT_FALSE (expected.empty ()) << name;
    EXPECT_TRUE (test::readAll ((resumed / "F001" / "Happy" / name).string ()) == expected)
      << name << " differs after the restart";
  }
  // (That the prior acts on a fit: SequenceTrackerTest.ThePosePriorIsTheConstantMotionPrediction.)
}

TEST_F (MlwTrackTest, TracksEveryFrameWithinAFewMillimetresOfTheGroundTruth)
{
  ensureReference ();
  if (IsSkipped () || HasFatalFailure ())
    return;
  const fs::path sequence = reference_ / "F001" / "Happy";
  const std::vector<std::string> rows = lines (test::readAll ((sequence / "frames.csv").string ()));
  ASSERT_EQ (rows.size (), kFrames + 1u);
  EXPECT_EQ (rows[0], "frame,file,status,rms_mm,median_mm,below_1mm,landmarks,seconds,converged,coverage,tracking");
  for (int f = 0; f < kFrames; ++f) {
    const std::string row = rows[static_cast<std::size_t> (f + 1)];
    EXPECT_EQ (field (row, 0), std::to_string (f));
    EXPECT_EQ (field (row, 2), "ok") << row;
    // Frame 0 is the static fit; the later ones are tracked from it (with their own landmarks here).
    EXPECT_EQ (field (row, 10), f == 0 ? "first" : "landmarks") << row;
    // Coverage: the template reaches beyond the scanned face (ears, neck) on about a third of its vertices.
    EXPECT_GT (std::stod (field (row, 9)), 0.5) << row;
    // Median distance of the fitted surface to the scan: the fast schedule leaves 1.5 to 2.5 mm near the apex.
    EXPECT_LT (std::stod (field (row, 4)), 3.0) << row;
    char stem[8];
    std::snprintf (stem, sizeof stem, "%03d", f);
    const Mesh fitted = loadMesh ((sequence / (std::string (stem) + ".obj")).string ());
    EXPECT_GT (fitted.faces.size (), 1000u);
    const FitWeights weights = loadFitWeights ((sequence / (std::string (stem) + ".weights.txt.gz")).string ());
    EXPECT_GT (weights.identity.cols (), 0);
    EXPECT_NO_THROW (loadSimilarity ((sequence / (std::string (stem) + ".transform.txt")).string ()));
  }
  // Identity is fitted on frame 0 only: every later frame keeps exactly its weights.
  const FitWeights first = loadFitWeights ((sequence / "000.weights.txt.gz").string ());
  const FitWeights last = loadFitWeights ((sequence / "002.weights.txt.gz").string ());
  EXPECT_EQ (first.identity, last.identity);
  EXPECT_NE (first.expression, last.expression);

  // The summary measures against ground_truth/ (found beside the input): the fitted vertices to the true surface.
  const std::string summary = test::readAll ((reference_ / "summary.yaml").string ());
  const double gt_rms = yamlNumber (summary, "rms_mm_mean");
  EXPECT_GT (gt_rms, 0.0) << summary;
  EXPECT_LT (gt_rms, 3.0) << summary;  // about 2 mm; a lost track is centimetres off
  EXPECT_LT (yamlNumber (summary, "median_mm_mean"), 2.0) << summary;
  EXPECT_NE (summary.find ("fitted: 3"), std::string::npos) << summary;
  EXPECT_LT (yamlNumber (summary, "identity_drift_rms_mm"), 1e-9) << summary;
  EXPECT_GT (yamlNumber (summary, "jitter_mm"), 0.0) << summary;
}

TEST_F (MlwTrackTest, RestartAfterAKillEqualsAnUninterruptedRun)
{
  ensureReference ();
  if (IsSkipped () || HasFatalFailure ())
    return;
  const fs::path output = scratch_->path () / "resumed";
  // Killed (SIGKILL) after its first frame.
  EXPECT_EQ (track (data_, output, "--stop-after 1"), 128 + SIGKILL);
  const fs::path sequence = output / "F001" / "Happy";
  EXPECT_EQ (lines (test::readAll ((sequence / "frames.csv").string ())).size (), 2u);
  EXPECT_FALSE (fs::exists (sequence / "001.obj"));
  ASSERT_EQ (track (data_, output), 0);

  const fs::path reference = reference_ / "F001" / "Happy";
  for (const char* name : {"000.obj", "001.obj", "002.obj", "001.weights.txt.gz", "002.weights.txt.gz",
                           "001.transform.txt", "002.transform.txt", "002.landmarks.txt"}) {
    const std::string expected = test::readAll ((reference / name).string ());
    ASSERT_FALSE (expected.empty ()) << name;
    EXPECT_TRUE (test::readAll ((sequence / name).string ()) == expected) << name << " differs after the restart";
  }
  // Rows equal but for the fit time.
  const std::vector<std::string> resumed = lines (test::readAll ((sequence / "frames.csv").string ()));
  const std::vector<std::string> uninterrupted = lines (test::readAll ((reference / "frames.csv").string ()));
  ASSERT_EQ (resumed.size (), uninterrupted.size ());
  for (std::size_t r = 1; r < resumed.size (); ++r)
    for (int column : {0, 1, 2, 3, 4, 5, 6, 8})
      EXPECT_EQ (field (resumed[r], column), field (uninterrupted[r], column)) << "row " << r << " column " << column;
}

TEST_F (MlwTrackTest, CorruptFrameIsSkippedAndListedAndTheOthersAreFitted)
{
  ensureData ();
  if (IsSkipped () || HasFatalFailure ())
    return;
  const fs::path copy = scratch_->path () / "corrupt_input";
  fs::copy (data_, copy, fs::copy_options::recursive);
  const fs::path broken = copy / "F001" / "Happy" / "001.wrl";
  const std::string bytes = test::readAll (broken.string ());
  fs::resize_file (broken, bytes.size () / 3);
  // A fourth frame (frame 2 again), so that frames 0, 2, 3 around the skipped one still measure a jitter.
  fs::copy_file (copy / "F001" / "Happy" / "002.wrl", copy / "F001" / "Happy" / "003.wrl");
  fs::copy_file (copy / "ground_truth" / "F001" / "Happy" / "002.obj", copy / "ground_truth" / "F001" / "Happy" / "003.obj");

  const fs::path output = scratch_->path () / "corrupt_output";
  ASSERT_EQ (track (copy, output), 0);
  const std::vector<std::string> rows = lines (test::readAll ((output / "F001" / "Happy" / "frames.csv").string ()));
  ASSERT_EQ (rows.size (), kFrames + 2u);
  EXPECT_EQ (field (rows[1], 2), "ok");
  EXPECT_EQ (field (rows[4], 2), "ok");
  EXPECT_EQ (rows[2].rfind ("1,001.wrl,", 0), 0u) << rows[2];
  EXPECT_TRUE (isSkipped (rows[2])) << rows[2];
  EXPECT_EQ (field (rows[3], 2), "ok");
  EXPECT_FALSE (fs::exists (output / "F001" / "Happy" / "001.obj"));
  EXPECT_TRUE (fs::exists (output / "F001" / "Happy" / "002.obj"));
  const std::string stderr_text = test::readAll (output.string () + ".stderr");
  EXPECT_NE (stderr_text.find ("001.wrl: frame skipped"), std::string::npos) << stderr_text;
  const std::string summary = test::readAll ((output / "summary.yaml").string ());
  EXPECT_NE (summary.find ("fitted: 3"), std::string::npos) << summary;
  EXPECT_NE (summary.find ("- {frame: 1, status: \"skipped: "), std::string::npos) << summary;
  // Frames 0, 2 and 3 still give one triple for the jitter (scaled by their spacing), of the fit and of the truth.
  EXPECT_GT (yamlNumber (summary, "jitter_mm"), 0.0) << summary;
  EXPECT_LT (yamlNumber (summary, "jitter_mm"), 50.0) << summary;
  EXPECT_GT (yamlNumber (summary, "      jitter_mm"), 0.0) << summary;
  EXPECT_NE (summary.find ("- {frame: 2, tracking: \"landmarks\", seconds: "), std::string::npos) << summary;
}

TEST_F (MlwTrackTest, AFrameTheTrackLosesIsFlaggedAndTheNextStartsFromTheLastGoodOne)
{
  ensureData ();
  if (IsSkipped () || HasFatalFailure ())
    return;
  const fs::path copy = scratch_->path () / "jump_input";
  fs::copy (data_, copy, fs::copy_options::recursive);
  const fs::path frames = copy / "F001" / "Happy";
  // Frame 2 jumps 30 mm sideways (three times tau) without landmarks: no pose refinement reaches it.
  Mesh jumped = loadMesh ((frames / "002.wrl").string ());
  jumped.vertices.row (0).array () += 30.0;
  saveMesh ((frames / "002.obj").string (), jumped);
  fs::remove (frames / "002.wrl");
  fs::remove (copy / "landmarks" / "F001" / "Happy" / "002.bnd");
  // Frame 3 is frame 1 again, without landmarks: tracked from frame 1, the last good one.
  fs::copy_file (frames / "001.wrl", frames / "003.wrl");

  const fs::path output = scratch_->path () / "jump_output";
  ASSERT_EQ (track (copy, output), 0);
  const std::vector<std::string> rows = lines (test::readAll ((output / "F001" / "Happy" / "frames.csv").string ()));
  ASSERT_EQ (rows.size (), 5u);
  EXPECT_EQ (field (rows[3], 2), "ok") << rows[3];  // kept, with its files, but flagged
  EXPECT_EQ (field (rows[3], 10), "degraded") << rows[3];
  EXPECT_TRUE (fs::exists (output / "F001" / "Happy" / "002.obj"));
  EXPECT_EQ (field (rows[4], 10), "tracked") << rows[4];
  EXPECT_LT (std::stod (field (rows[4], 4)), 3.0) << rows[4];  // frame 3 found the face again
  const std::string stderr_text = test::readAll (output.string () + ".stderr");
  EXPECT_NE (stderr_text.find ("002.obj: fit degraded ("), std::string::npos) << stderr_text;
  EXPECT_NE (stderr_text.find ("still after a refit from the last good frame"), std::string::npos) << stderr_text;
  const std::string summary = test::readAll ((output / "summary.yaml").string ());
  EXPECT_NE (summary.find ("degraded_frames: 1"), std::string::npos) << summary;
  EXPECT_NE (summary.find ("- {frame: 2, tracking: \"degraded\""), std::string::npos) << summary;
}

TEST_F (MlwTrackTest, ASecondRunOnALockedOutputFolderFailsNamingIt)
{
  ensureData ();
  if (IsSkipped () || HasFatalFailure ())
    return;
  const fs::path output = scratch_->path () / "locked";
  const fs::path folder = output / "F001" / "Happy";
  fs::create_directories (folder);
  // This process holds the lock as a running mlw_track would.
  const int fd = ::open ((folder / ".mlw_track.lock").c_str (), O_RDWR | O_CREAT, 0644);
  ASSERT_GE (fd, 0);
  ASSERT_EQ (::flock (fd, LOCK_EX | LOCK_NB), 0);
  EXPECT_EQ (track (data_, output), 3);
  const std::string stderr_text = test::readAll (output.string () + ".stderr");
  EXPECT_NE (stderr_text.find (folder.string () + ": another mlw_track run is writing this output folder"),
             std::string::npos)
    << stderr_text;
  EXPECT_FALSE (fs::exists (folder / "frames.csv"));
  EXPECT_FALSE (fs::exists (folder / "tracking.yaml"));
  ::close (fd);
}

TEST_F (MlwTrackTest, ResumingWithOtherSettingsIsRefusedAndForceRefits)
{
  ensureReference ();
  if (IsSkipped () || HasFatalFailure ())
    return;
  const fs::path output = scratch_->path () / "other_settings";
  fs::copy (reference_, output, fs::copy_options::recursive);
  const fs::path folder = output / "F001" / "Happy";
  fs::remove (folder / "002.obj");  // as if cut off after frame 1
  const std::vector<std::string> all = lines (test::readAll ((folder / "frames.csv").string ()));
  std::string two_rows = all[0] + "\n" + all[1] + "\n" + all[2] + "\n";
  std::ofstream (folder / "frames.csv") << two_rows;
  const std::string record = test::readAll ((folder / "tracking.yaml").string ());
  EXPECT_NE (record.find ("temporal_weight: 1\n"), std::string::npos) << record;

  EXPECT_EQ (track (data_, output, "--temporal-weight 0"), 3);
  const std::string stderr_text = test::readAll (output.string () + ".stderr");
  EXPECT_NE (stderr_text.find ("were fitted with other settings (recorded 'temporal_weight: 1', now 'temporal_weight: 0')"),
             std::string::npos)
    << stderr_text;
  EXPECT_NE (stderr_text.find ("--force"), std::string::npos) << stderr_text;
  // Nothing of the old record was rewritten.
  EXPECT_EQ (test::readAll ((folder / "tracking.yaml").string ()), record);
  EXPECT_EQ (test::readAll ((folder / "frames.csv").string ()), two_rows);
  EXPECT_FALSE (fs::exists (folder / "002.obj"));

  // --force refits from frame 0 with the new settings (killed after its first frame to keep the test short).
  EXPECT_EQ (track (data_, output, "--temporal-weight 0 --force --stop-after 1"), 128 + SIGKILL);
  EXPECT_NE (test::readAll ((folder / "tracking.yaml").string ()).find ("temporal_weight: 0\n"), std::string::npos);
  const std::vector<std::string> refitted = lines (test::readAll ((folder / "frames.csv").string ()));
  ASSERT_EQ (refitted.size (), 2u);
  EXPECT_EQ (field (refitted[1], 0), "0");
}

TEST_F (MlwTrackTest, SequenceWithoutAnyLandmarksStartsFromTheAutomaticPoseAndFollowsTheSurface)
{
  // BU-4DFE ships no landmark file: the first frame is placed by the automatic initialisation, every later frame's
  // pose is refined from the surface (kFastSurfacePoseConfig, as track_bu4dfe.yaml), and the fit is measured against
  // the ground truth. With this one-pass schedule a landmarked run of the same frames reaches 56 % of the vertices
  // within 1 mm of the truth and a 0.99 mm mean median; this one 70 % and 0.61 mm (71 % and 0.64 mm without the
  // symmetry stage, which the config's missing `initialisation:` section leaves on and track_bu4dfe.yaml turns off).
  ensureData ();
  if (IsSkipped () || HasFatalFailure ())
    return;
  const fs::path copy = scratch_->path () / "no_landmarks_input";
  fs::copy (data_, copy, fs::copy_options::recursive);
  fs::remove_all (copy / "landmarks");
  const fs::path output = scratch_->path () / "no_landmarks_output";
  ASSERT_EQ (track (copy, output, "", surface_pose_config_), 0) << test::readAll (output.string () + ".stderr");
  const std::vector<std::string> rows = lines (test::readAll ((output / "F001" / "Happy" / "frames.csv").string ()));
  ASSERT_EQ (rows.size (), kFrames + 1u);
  for (int f = 0; f < kFrames; ++f) {
    const std::string row = rows[static_cast<std::size_t> (f + 1)];
    EXPECT_EQ (field (row, 2), "ok") << row;
    // Frame 0 is fitted from the symmetry stage's 15 upper-face landmarks (the scan's mirror plane is trusted on this
    // unoccluded face, so the stage redid the fit), every later frame without any.
    EXPECT_EQ (field (row, 6), f == 0 ? "15" : "0") << row;
    EXPECT_EQ (field (row, 10), f == 0 ? "first" : "tracked") << row;
    EXPECT_LT (std::stod (field (row, 4)), 2.0) << row;
  }
  // Every frame's NNN.landmarks.txt holds the detected landmarks: every template landmark of the fitted face, near
  // the sequence's own annotation (the removed landmark files; 12 of their BU-3DFE names map to template ones). The
  // median is 2.5-3.2 mm per frame; this one-pass schedule's tracked smile leaves the mouth corners 19 mm off on
  // frame 2, so the median is what is bounded.
  const LandmarkMapping mapping = loadLandmarkMapping (MLW_SOURCE_DIR "/launch_configs/landmarks/bu3dfe_bnd.yaml");
  for (int f = 0; f < kFrames; ++f) {
    char stem[8];
    std::snprintf (stem, sizeof stem, "%03d", f);
    const LandmarkSet detected = loadLandmarks ((output / "F001" / "Happy" / (std::string (stem) + ".landmarks.txt")).string ());
    EXPECT_GE (detected.size (), 22u) << stem;
    EXPECT_NE (detected.find ("nose_tip"), nullptr) << stem;
    const LandmarkSet annotated = mapping.apply (
      loadLandmarks ((data_ / "landmarks" / "F001" / "Happy" / (std::string (stem) + ".bnd")).string ()), UnmappedLandmarks::Skip);
    ASSERT_GE (annotated.size (), 10u) << stem;
    std::vector<double> errors;
    for (const Landmark& landmark : annotated) {
      const Landmark* found = detected.find (landmark.name);
      ASSERT_NE (found, nullptr) << stem << " " << landmark.name;
      errors.push_back ((found->position - landmark.position).norm ());
    }
    std::nth_element (errors.begin (), errors.begin () + errors.size () / 2, errors.end ());
    EXPECT_LT (errors[errors.size () / 2], 4.5) << stem << ": median detected landmark error, mm";
  }
  const std::string summary = test::readAll ((output / "summary.yaml").string ());
  EXPECT_GT (yamlNumber (summary, "below_1mm_mean"), 0.55) << summary;
  EXPECT_LT (yamlNumber (summary, "median_mm_mean"), 1.0) << summary;
  EXPECT_LT (yamlNumber (summary, "rms_mm_mean"), 2.0) << summary;
  const std::string stderr_text = test::readAll (output.string () + ".stderr");
  EXPECT_EQ (stderr_text.find ("error"), std::string::npos) << stderr_text;
}

TEST_F (MlwTrackTest, TheFirstFramesPoseSearchFollowsTheConfigsInitialisationSectionAndOccluded)
{
  // The config's `initialisation:` section reaches the first frame's pose search: demanding 99 % of the mean face
  // within 3 mm of the scan (a face covers 60 to 90 %), no frame of the sequence without landmarks is accepted, each
  // is listed with the search's reason, and the run exits 3. With --occluded both searches run and both reasons are
  // given; tracking.yaml records the flag.
  ensureData ();
  if (IsSkipped () || HasFatalFailure ())
    return;
  const fs::path copy = scratch_->path () / "strict_input";
  fs::copy (data_, copy, fs::copy_options::recursive);
  fs::remove_all (copy / "landmarks");
  const std::string strict =
    scratch_->write ("strict.yaml", test::readAll (surface_pose_config_) + "initialisation:\n  min_coverage: 0.99\n");
  const fs::path output = scratch_->path () / "strict_output";
  ASSERT_EQ (track (copy, output, "--occluded", strict), 3) << test::readAll (output.string () + ".stderr");
  const fs::path folder = output / "F001" / "Happy";
  const std::vector<std::string> rows = lines (test::readAll ((folder / "frames.csv").string ()));
  ASSERT_EQ (rows.size (), kFrames + 1u);
  for (int f = 0; f < kFrames; ++f) {
    const std::string& row = rows[static_cast<std::size_t> (f + 1)];
    EXPECT_TRUE (isSkipped (row)) << row;
    EXPECT_NE (row.find ("(a face: at least 99 %"), std::string::npos) << row;
    EXPECT_NE (row.find ("; occlusion-aware: no face found"), std::string::npos) << row;
  }
  EXPECT_NE (test::readAll ((folder / "tracking.yaml").string ()).find ("\noccluded: true\n"), std::string::npos);
  // An unknown key of the section is an error naming the file and the key, before any frame.
  const std::string typo = scratch_->write ("typo.yaml", test::readAll (surface_pose_config_) + "initialisation:\n  min_coverag: 0.9\n");
  const fs::path typo_output = scratch_->path () / "typo_output";
  EXPECT_EQ (track (copy, typo_output, "", typo), 2);
  EXPECT_NE (test::readAll (typo_output.string () + ".stderr").find (typo + ": unknown initialisation parameter 'initialisation.min_coverag'"),
             std::string::npos)
    << test::readAll (typo_output.string () + ".stderr");
  EXPECT_FALSE (fs::exists (typo_output / "F001"));
}

TEST_F (MlwTrackTest, SequenceWithoutAFittedFrameExitsWithThree)
{
  const fs::path copy = scratch_->path () / "empty_input" / "S1";
  fs::create_directories (copy);
  std::ofstream (copy / "000.wrl") << "#VRML V2.0 utf8\nShape {";
  std::ofstream (copy / "001.wrl") << "";
  std::ofstream (copy / "000.txt") << "";  // landmarks are read only for a frame that loads
  const fs::path output = scratch_->path () / "empty_output";
  EXPECT_EQ (track (copy, output), 3);
  const std::vector<std::string> rows = lines (test::readAll ((output / "frames.csv").string ()));
  ASSERT_EQ (rows.size (), 3u);
  EXPECT_TRUE (isSkipped (rows[1])) << rows[1];
  EXPECT_EQ (rows[2].rfind ("1,001.wrl,", 0), 0u) << rows[2];
  EXPECT_TRUE (isSkipped (rows[2])) << rows[2];
}

} // namespace
