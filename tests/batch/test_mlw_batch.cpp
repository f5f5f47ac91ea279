// mlw_batch without a cluster: plan in each native layout and from a user manifest, sharded runs equal to a serial
// run, a killed run resumed without redoing or double-counting items, failures recorded with their reasons, shards
// taken from the Slurm environment, and sequences tracked as items. The scans are of the small fitting-test model,
// so each fit costs milliseconds; one test fits the shipped sample with the default model, without landmarks.
#include "batch/batch_test_data.h"
#include "batch/batch_test_support.h"
#include "sample_under_a_hand.h"
#include "test_support.h"

#include <pcl/mlwave/io/fit_result_io.h>
#include <pcl/mlwave/io/mesh_io.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

using namespace batch_test;
namespace fs = std::filesystem;
using pcl::mlwave::test::ScratchDir;

const std::vector<std::string> kExpressions = {"NE00", "HA04", "SU02"};

/** One small-model data set (4 subjects x 3 expressions = 12 scans) and its serial run, shared by the tests. */
class MlwBatchTest : public ::testing::Test
{
protected:
  static void
  SetUpTestSuite ()
  {
    scratch_ = new ScratchDir ();
    const fs::path root = scratch_->path ();
    writeModel ((root / "small.mlw").string ());
    writeText (root / "fit.yaml", kFitConfig);
    writeText (root / "track.yaml", kTrackConfig);
    const auto model = pcl::mlwave::loadModel ((root / "small.mlw").string ());
    writeBu3dfe (root / "bu3dfe", model, 4, kExpressions);
  }

  static void
  TearDownTestSuite ()
  {
    delete scratch_;
    scratch_ = nullptr;
  }

  static fs::path root () { return scratch_->path (); }

  static std::string
  planFlags (const fs::path& data, const fs::path& batch)
  {
    return "plan --input " + quoted (data) + " --batch " + quoted (batch) + " --model " + quoted (root () / "small.mlw") +
           " --config " + quoted (root () / "fit.yaml") + " --threads 1";
  }

  /** A fresh batch of the shared scans, planned. */
  static fs::path
  planned (const std::string& name)
  {
    const fs::path batch = root () / name;
    EXPECT_EQ (runBatchTool (planFlags (root () / "bu3dfe", batch), root () / (name + ".plan.log")), 0)
      << readText (root () / (name + ".plan.log"));
    return batch;
  }

  static inline ScratchDir* scratch_ = nullptr;
};

TEST_F (MlwBatchTest, PlanFindsOneItemPerScanInTheBu3dfeLayoutWithLandmarksAndGroundTruth)
{
  const fs::path batch = planned ("plan_bu3dfe");
  const auto items = readCsv (batch / "manifest.csv");
  ASSERT_EQ (items.size (), 12u);
  EXPECT_EQ (items[0].at ("item"), "F0001/F0001_HA04WH_F3D");  // sorted by id
  EXPECT_EQ (items[0].at ("subject"), "F0001");
  EXPECT_EQ (items[0].at ("expression"), "HA04");
  EXPECT_EQ (items[0].at ("input"), (fs::canonical (root () / "bu3dfe/F0001/F0001_HA04WH_F3D.wrl")).string ());
  EXPECT_EQ (fs::path (items[0].at ("landmarks")).filename (), "F0001_HA04WH_F3D.bnd");
  EXPECT_EQ (fs::path (items[0].at ("ground_truth")).filename (), "F0001_HA04WH_F3D_gt.obj");
  const std::string settings = readText (batch / "batch.yaml");
  EXPECT_NE (settings.find ("kind: fit"), std::string::npos) << settings;
  EXPECT_NE (settings.find ("layout: bu3dfe"), std::string::npos) << settings;
  EXPECT_NE (settings.find ("threads: 1"), std::string::npos) << settings;

  // Planning the same again is allowed; another plan into the same folder is refused.
  EXPECT_EQ (runBatchTool (planFlags (root () / "bu3dfe", batch), root () / "again.log"), 0);
  writeText (root () / "other/F0009/F0009_AN01WH_F3D.wrl", "");
  EXPECT_EQ (runBatchTool (planFlags (root () / "other", batch), root () / "other.log"), 3);
  EXPECT_NE (readText (root () / "other.log").find ("holds another plan"), std::string::npos)
    << readText (root () / "other.log");
}

TEST_F (MlwBatchTest, PlanReadsBosphorusAndBu4dfeLayoutsAndUserManifests)
{
  // Bosphorus: bs000/bs000_E_HAPPY_0.bnt with .lm3 beside it; other files are ignored.
  writeText (root () / "bos/bs001/bs001_E_HAPPY_0.bnt", "x");
  writeText (root () / "bos/bs001/bs001_E_HAPPY_0.lm3", "x");
  writeText (root () / "bos/bs000/bs000_N_N_1.bnt.gz", "x");
  writeText (root () / "bos/bs000/notes.txt", "x");
  ASSERT_EQ (runBatchTool (planFlags (root () / "bos", root () / "b_bos"), root () / "bos.log"), 0)
    << readText (root () / "bos.log");
  auto items = readCsv (root () / "b_bos/manifest.csv");
  ASSERT_EQ (items.size (), 2u);
  EXPECT_EQ (items[0].at ("item"), "bs000/bs000_N_N_1");
  EXPECT_EQ (items[0].at ("landmarks"), "");  // none: the run records the failure
  EXPECT_EQ (items[1].at ("subject"), "bs001");
  EXPECT_EQ (items[1].at ("expression"), "E_HAPPY");
  EXPECT_EQ (fs::path (items[1].at ("landmarks")).filename (), "bs001_E_HAPPY_0.lm3");
  EXPECT_NE (readText (root () / "bos.log").find ("1 scan(s) without a landmark file"), std::string::npos);

  // BU-4DFE: one item per sequence folder, with the parallel landmark and ground-truth trees.
  writeText (root () / "b4/F001/Happy/000.wrl", "x");
  writeText (root () / "b4/F001/Happy/001.wrl", "x");
  writeText (root () / "b4/F001/Angry/000.wrl", "x");
  writeText (root () / "b4/landmarks/F001/Happy/000.bnd", "x");
  writeText (root () / "b4/ground_truth/F001/Happy/000.obj", "x");
  ASSERT_EQ (runBatchTool ("plan --input " + quoted (root () / "b4") + " --batch " + quoted (root () / "b_b4"), root () / "b4.log"), 0)
    << readText (root () / "b4.log");
  items = readCsv (root () / "b_b4/manifest.csv");
  ASSERT_EQ (items.size (), 2u);
  EXPECT_EQ (items[0].at ("item"), "F001/Angry");
  EXPECT_EQ (items[0].at ("landmarks"), "");
  EXPECT_EQ (items[1].at ("item"), "F001/Happy");
  EXPECT_EQ (items[1].at ("landmarks"), fs::canonical (root () / "b4/landmarks/F001/Happy").string ());
  EXPECT_EQ (items[1].at ("ground_truth"), fs::canonical (root () / "b4/ground_truth/F001/Happy").string ());
  EXPECT_EQ (items[1].at ("expression"), "Happy");
  EXPECT_NE (readText (root () / "b_b4/batch.yaml").find ("kind: track"), std::string::npos);

  // A user manifest: paths relative to its folder, ids from the paths unless given.
  writeText (root () / "own/manifest.csv", "input,landmarks,subject\nscans/a.obj,scans/a.txt,S1\n/abs/b.ply,,S2\n");
  ASSERT_EQ (runBatchTool ("plan --manifest " + quoted (root () / "own/manifest.csv") + " --batch " + quoted (root () / "b_own"),
                           root () / "own.log"), 0)
    << readText (root () / "own.log");
  items = readCsv (root () / "b_own/manifest.csv");
  ASSERT_EQ (items.size (), 2u);
  EXPECT_EQ (items[0].at ("item"), "scans/a");
  EXPECT_EQ (items[0].at ("input"), (fs::weakly_canonical (root () / "own/scans/a.obj")).string ());
  EXPECT_EQ (items[0].at ("subject"), "S1");
  EXPECT_EQ (items[1].at ("item"), "abs/b");
  EXPECT_EQ (items[1].at ("input"), "/abs/b.ply");
  EXPECT_NE (readText (root () / "own.log").find ("2 input(s) do not exist"), std::string::npos) << readText (root () / "own.log");
}

TEST_F (MlwBatchTest, PlanErrorsNameTheFileAndTheProblem)
{
  fs::create_directories (root () / "empty");
  EXPECT_EQ (runBatchTool (planFlags (root () / "empty", root () / "b_empty"), root () / "e1.log"), 3);
  EXPECT_NE (readText (root () / "e1.log").find ("empty: no BU-3DFE, Bosphorus or BU-4DFE data"), std::string::npos)
    << readText (root () / "e1.log");
  EXPECT_FALSE (fs::exists (root () / "b_empty/manifest.csv"));

  writeText (root () / "m1.csv", "input,colour\na.obj,red\n");
  EXPECT_EQ (runBatchTool ("plan --manifest " + quoted (root () / "m1.csv") + " --batch " + quoted (root () / "b_m1"), root () / "e2.log"), 2);
  EXPECT_NE (readText (root () / "e2.log").find ("m1.csv:1: unknown column 'colour'"), std::string::npos)
    << readText (root () / "e2.log");
  writeText (root () / "m2.csv", "item,input\nx,a.obj\nx,b.obj\n");
  EXPECT_EQ (runBatchTool ("plan --manifest " + quoted (root () / "m2.csv") + " --batch " + quoted (root () / "b_m2"), root () / "e3.log"), 3);
  EXPECT_NE (readText (root () / "e3.log").find ("item 'x' appears twice"), std::string::npos) << readText (root () / "e3.log");
  writeText (root () / "m3.csv", "item,input\n../up,a.obj\n");
  EXPECT_EQ (runBatchTool ("plan --manifest " + quoted (root () / "m3.csv") + " --batch " + quoted (root () / "b_m3"), root () / "e4.log"), 3);
  EXPECT_NE (readText (root () / "e4.log").find ("'../up' is not a clean relative path"), std::string::npos)
    << readText (root () / "e4.log");
  writeText (root () / "m5.csv", "item,input\nF0001,a.obj\nF0001/x,b.obj\n");
  EXPECT_EQ (runBatchTool ("plan --manifest " + quoted (root () / "m5.csv") + " --batch " + quoted (root () / "b_m5"), root () / "e7.log"), 3);
  EXPECT_NE (readText (root () / "e7.log").find ("item 'F0001/x' lies inside item 'F0001'"), std::string::npos)
    << readText (root () / "e7.log");
  writeText (root () / "m4.csv", "input,landmarks\na.obj\n");
  EXPECT_EQ (runBatchTool ("plan --manifest " + quoted (root () / "m4.csv") + " --batch " + quoted (root () / "b_m4"), root () / "e5.log"), 2);
  EXPECT_NE (readText (root () / "e5.log").find ("m4.csv:2: 1 fields where the header has 2"), std::string::npos)
    << readText (root () / "e5.log");
  EXPECT_EQ (runBatchTool ("run --batch " + quoted (root () / "nowhere"), root () / "e6.log"), 2);
  EXPECT_NE (readText (root () / "e6.log").find ("nowhere/batch.yaml: no batch plan here"), std::string::npos)
    << readText (root () / "e6.log");
}

TEST_F (MlwBatchTest, ShardedRunsAfterAKillEqualTheSerialRunAndCountEveryItemOnce)
{
  const fs::path serial = planned ("serial");
  ASSERT_EQ (runBatchTool ("run --batch " + quoted (serial), root () / "serial.log"), 0) << readText (root () / "serial.log");
  ASSERT_EQ (runBatchTool ("collect --batch " + quoted (serial) + " --no-plots", root () / "serial.collect.log"), 0)
    << readText (root () / "serial.collect.log");
  const auto reference = readCsv (serial / "results.csv");
  ASSERT_EQ (reference.size (), 12u);
  for (const auto& row : reference) {
    EXPECT_EQ (row.at ("status"), "ok") << row.at ("item") << ": " << row.at ("reason");
    // Clean scans of the model itself: the fit lies on the true surface within a fraction of a millimetre.
    EXPECT_LT (std::stod (row.at ("gt_median_mm")), 0.5) << row.at ("item");
    EXPECT_EQ (row.at ("landmarks_used"), "7") << row.at ("item");
  }

  // Three shards; shard 1 dies (SIGKILL) after its second item and is run again.
  const fs::path sharded = planned ("sharded");
  std::string logs;
  for (int shard = 0; shard < 3; ++shard) {
    const fs::path log = root () / ("shard" + std::to_string (shard) + ".log");
    const int status = runBatchTool ("run --batch " + quoted (sharded) + " --shard " + std::to_string (shard) + "/3" +
                                       (shard == 1 ? " --stop-after 2" : ""),
                                     log);
    EXPECT_EQ (status, shard == 1 ? 128 + SIGKILL : 0) << readText (log);
    logs += readText (log);
  }
  EXPECT_EQ (runBatchTool ("collect --batch " + quoted (sharded) + " --no-plots", root () / "partial.log"), 3);
  EXPECT_NE (readText (sharded / "results.yaml").find ("missing: 2"), std::string::npos) << readText (sharded / "results.yaml");
  for (int shard = 0; shard < 3; ++shard) {
    const fs::path log = root () / ("rerun" + std::to_string (shard) + ".log");
    EXPECT_EQ (runBatchTool ("run --batch " + quoted (sharded) + " --shard " + std::to_string (shard) + "/3", log), 0)
      << readText (log);
    logs += readText (log);
  }
  // Each item done exactly once over all runs; the rerun of shard 1 did only the two the kill left.
  EXPECT_EQ (countOf (logs, ": done ("), 12) << logs;
  for (const auto& row : reference)
    EXPECT_EQ (countOf (logs, "item " + row.at ("item") + ": done"), 1) << row.at ("item");
  EXPECT_NE (readText (root () / "rerun1.log").find ("4 items, 2 already recorded, 2 done now"), std::string::npos)
    << readText (root () / "rerun1.log");
  EXPECT_NE (readText (root () / "rerun0.log").find ("4 items, 4 already recorded, 0 done now"), std::string::npos)
    << readText (root () / "rerun0.log");

  // Records are per item, not per shard: another shard count later finds everything done.
  EXPECT_EQ (runBatchTool ("run --batch " + quoted (sharded) + " --shard 4/5", root () / "reshard.log"), 0);
  EXPECT_NE (readText (root () / "reshard.log").find ("2 items, 2 already recorded, 0 done now"), std::string::npos)
    << readText (root () / "reshard.log");

  ASSERT_EQ (runBatchTool ("collect --batch " + quoted (sharded) + " --no-plots", root () / "sharded.collect.log"), 0)
    << readText (root () / "sharded.collect.log");
  EXPECT_EQ (resultsWithoutRunColumns (sharded / "results.csv"), resultsWithoutRunColumns (serial / "results.csv"));
  for (const auto& row : reference) {
    const fs::path relative = fs::path ("items") / row.at ("item") / "fit.weights.txt";
    EXPECT_EQ (readText (sharded / relative), readText (serial / relative)) << relative;
  }
  const std::string summary = readText (sharded / "results.yaml");
  EXPECT_NE (summary.find ("items: 12\nok: 12\nfailed: 0\nmissing: 0\n"), std::string::npos) << summary;
  EXPECT_NE (summary.find ("gt_median_mm: {count: 12, mean: "), std::string::npos) << summary;
  // The pooled curve: nearly every vertex within 1 mm of the truth, all within 5 mm.
  const auto curves = readCsv (sharded / "results_curves.csv");
  ASSERT_EQ (curves.size (), 50u);
  EXPECT_GT (std::stod (curves[9].at ("ground_truth_fraction")), 0.9) << "under 1 mm";
  EXPECT_DOUBLE_EQ (std::stod (curves[49].at ("ground_truth_fraction")), 1.0);
}

TEST_F (MlwBatchTest, FailuresAreRecordedWithTheirReasonAndRetriedOnlyWhenAsked)
{
  fs::create_directories (root () / "broken/F0001");
  fs::copy (root () / "bu3dfe/F0001", root () / "broken/F0001", fs::copy_options::recursive);
  writeText (root () / "broken/F0001/F0001_HA04WH_F3D.wrl", "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord");
  fs::remove (root () / "broken/F0001/F0001_SU02WH_F3D.bnd");
  const fs::path batch = root () / "b_broken";
  ASSERT_EQ (runBatchTool (planFlags (root () / "broken", batch), root () / "broken.plan.log"), 0);
  EXPECT_EQ (runBatchTool ("run --batch " + quoted (batch), root () / "broken.run.log"), 3);
  const std::string log = readText (root () / "broken.run.log");
  EXPECT_NE (log.find ("item F0001/F0001_HA04WH_F3D: failed: "), std::string::npos) << log;
  EXPECT_NE (log.find ("1 done now, 2 failed"), std::string::npos) << log;

  EXPECT_EQ (runBatchTool ("collect --batch " + quoted (batch) + " --no-plots", root () / "broken.collect.log"), 3);
  const std::string summary = readText (batch / "results.yaml");
  EXPECT_NE (summary.find ("ok: 1\nfailed: 2\nmissing: 0"), std::string::npos) << summary;
  EXPECT_NE (summary.find ("F0001_HA04WH_F3D.wrl"), std::string::npos) << "the reason names the file: " << summary;
  // Without its landmark file the scan is fitted as mlw_fit without --landmarks; the small test model's mean face is
  // no face the pose search accepts, so the item fails with the search's reason (mlw_fit's exit 5).
  EXPECT_NE (summary.find ("no face found"), std::string::npos) << summary;
  const auto rows = readCsv (batch / "results.csv");
  ASSERT_EQ (rows.size (), 3u);
  EXPECT_EQ (rows[0].at ("status"), "failed");
  EXPECT_EQ (rows[1].at ("status"), "ok");
  EXPECT_EQ (rows[0].at ("gt_median_mm"), "");

  // Recorded failures are not retried by a plain rerun; --retry-failed redoes them (here: fixed in between).
  EXPECT_EQ (runBatchTool ("run --batch " + quoted (batch), root () / "broken.rerun.log"), 0);
  EXPECT_NE (readText (root () / "broken.rerun.log").find ("3 already recorded, 0 done now"), std::string::npos);
  fs::copy_file (root () / "bu3dfe/F0001/F0001_HA04WH_F3D.wrl", root () / "broken/F0001/F0001_HA04WH_F3D.wrl",
                 fs::copy_options::overwrite_existing);
  EXPECT_EQ (runBatchTool ("run --batch " + quoted (batch) + " --retry-failed", root () / "broken.retry.log"), 3);
  EXPECT_NE (readText (root () / "broken.retry.log").find ("1 done now, 1 failed"), std::string::npos)
    << readText (root () / "broken.retry.log");
}

TEST_F (MlwBatchTest, TheShardComesFromTheSlurmArrayEnvironment)
{
  const fs::path batch = planned ("b_env");
  const fs::path log = root () / "env.log";
  ASSERT_EQ (runBatchTool ("run --batch " + quoted (batch), log, "SLURM_ARRAY_TASK_ID=2 SLURM_ARRAY_TASK_COUNT=5"), 0)
    << readText (log);
  // Items 2 and 7 of 12 (k mod 5 = 2).
  EXPECT_NE (readText (log).find ("shard 2/5 ($SLURM_ARRAY_TASK_ID = 2 of $SLURM_ARRAY_TASK_COUNT = 5): 2 items"),
             std::string::npos)
    << readText (log);
  const auto items = readCsv (batch / "manifest.csv");
  for (std::size_t k = 0; k < items.size (); ++k)
    EXPECT_EQ (fs::exists (batch / "items" / items[k].at ("item") / "item.yaml"), k % 5 == 2) << k;
  // --shards N (the job script's) with a one-based array: task 1 of --shards 2 is shard 1/2.
  ASSERT_EQ (runBatchTool ("run --batch " + quoted (batch) + " --shards 4", log, "SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_COUNT=1"), 0);
  EXPECT_NE (readText (log).find ("shard 3/4 ($SLURM_ARRAY_TASK_ID = 3 of --shards 4): 3 items"), std::string::npos)
    << readText (log);
  EXPECT_EQ (runBatchTool ("run --batch " + quoted (batch) + " --shards 4", log, "SLURM_ARRAY_TASK_ID=4"), 3);
  EXPECT_NE (readText (log).find ("shard '4/4': needs 0 <= I < N"), std::string::npos) << readText (log);
  EXPECT_EQ (runBatchTool ("run --batch " + quoted (batch), log, "SLURM_ARRAY_TASK_ID=x SLURM_ARRAY_TASK_COUNT=2"), 3);
  EXPECT_NE (readText (log).find ("$SLURM_ARRAY_TASK_ID = 'x' is not a task number"), std::string::npos) << readText (log);
  EXPECT_EQ (runBatchTool ("run --batch " + quoted (batch) + " --shard 2/2", log), 3);
}

TEST_F (MlwBatchTest, SequencesAreTrackedAsOneItemEachShardedAsSerially)
{
  const auto model = pcl::mlwave::loadModel ((root () / "small.mlw").string ());
  writeBu4dfe (root () / "bu4dfe", model, 2, {"Happy", "Sad"}, 3);
  const auto plan = [&] (const std::string& name) {
    const fs::path batch = root () / name;
    EXPECT_EQ (runBatchTool ("plan --input " + quoted (root () / "bu4dfe") + " --batch " + quoted (batch) + " --model " +
                               quoted (root () / "small.mlw") + " --config " + quoted (root () / "track.yaml"),
                             root () / (name + ".log")),
               0)
      << readText (root () / (name + ".log"));
    return batch;
  };
  const fs::path serial = plan ("t_serial"), sharded = plan ("t_sharded");
  ASSERT_EQ (runBatchTool ("run --batch " + quoted (serial), root () / "t1.log"), 0) << readText (root () / "t1.log");
  for (int shard = 0; shard < 2; ++shard)
    ASSERT_EQ (runBatchTool ("run --batch " + quoted (sharded) + " --shard " + std::to_string (shard) + "/2", root () / "t2.log"), 0)
      << readText (root () / "t2.log");
  for (const fs::path& batch : {serial, sharded})
    ASSERT_EQ (runBatchTool ("collect --batch " + quoted (batch), root () / "t3.log"), 0) << readText (root () / "t3.log");
  const auto rows = readCsv (serial / "results.csv");
  ASSERT_EQ (rows.size (), 4u);
  EXPECT_EQ (rows[0].at ("item"), "F001/Happy");
  for (const auto& row : rows) {
    EXPECT_EQ (row.at ("status"), "ok") << row.at ("reason");
    EXPECT_EQ (row.at ("frames"), "3");
    EXPECT_EQ (row.at ("fitted"), "3");
    // The cheap schedule leaves about 2 mm RMS on the 10 mm grid; a lost track is centimetres off.
    EXPECT_LT (std::stod (row.at ("gt_rms_mm_mean")), 3.0) << row.at ("item");
  }
  EXPECT_EQ (resultsWithoutRunColumns (sharded / "results.csv"), resultsWithoutRunColumns (serial / "results.csv"));
  for (const char* frame : {"000", "002"})
    EXPECT_EQ (readText (sharded / "items/F002/Sad" / (std::string (frame) + ".weights.txt.gz")),
               readText (serial / "items/F002/Sad" / (std::string (frame) + ".weights.txt.gz")));
  const std::string frames = readText (serial / "items/F001/Happy/frames.csv");
  EXPECT_EQ (countOf (frames, ",ok,"), 3) << frames;
  EXPECT_FALSE (fs::exists (serial / "results_curves.csv"));  // tracking has no pooled vertex curves
}

} // namespace

namespace {

// The shipped default model and sample scan, as a user's Bosphorus folder without its .lm3: the item is fitted from
// the face found on the scan, as mlw_fit without --landmarks (one real fit, a few seconds).
TEST (MlwBatchDefaultModel, ABosphorusScanWithoutLandmarksIsFittedFromTheFaceFoundOnIt)
{
  ScratchDir dir;
  const fs::path data = dir.path () / "bosphorus";
  fs::create_directories (data / "bs000");
  fs::copy_file (fs::path (MLW_SOURCE_DIR) / "data/sample/bs000_E_HAPPY_0.bnt.gz", data / "bs000/bs000_E_HAPPY_0.bnt.gz");
  const fs::path batch = dir.path () / "batch";
  ASSERT_EQ (runBatchTool ("plan --input " + quoted (data) + " --batch " + quoted (batch) + " --threads 2",
                           dir.path () / "plan.log"),
             0)
    << readText (dir.path () / "plan.log");
  EXPECT_NE (readText (dir.path () / "plan.log").find ("1 scan(s) without a landmark file"), std::string::npos)
    << readText (dir.path () / "plan.log");
  ASSERT_EQ (runBatchTool ("run --batch " + quoted (batch), dir.path () / "run.log"), 0) << readText (dir.path () / "run.log");
  ASSERT_EQ (runBatchTool ("collect --batch " + quoted (batch) + " --no-plots", dir.path () / "collect.log"), 0)
    << readText (dir.path () / "collect.log");
  const auto rows = readCsv (batch / "results.csv");
  ASSERT_EQ (rows.size (), 1u);
  EXPECT_EQ (rows[0].at ("status"), "ok") << rows[0].at ("reason");
  // The fit redone from the 15 upper-face landmarks made symmetric about the scan's symmetry plane (the sample's
  // mirror image matches the scan almost everywhere).
  EXPECT_EQ (rows[0].at ("landmarks_used"), "15");
  EXPECT_NEAR (std::stod (rows[0].at ("scale")), 1.0, 0.05);
  EXPECT_LT (std::stod (rows[0].at ("scan_median_mm")), 1.5);
  const fs::path item = batch / "items/bs000/bs000_E_HAPPY_0";
  const std::string report = readText (item / "fit.report.yaml");
  EXPECT_NE (report.find ("pose:\n  found_by: automatic\n"), std::string::npos) << report;
  EXPECT_NE (report.find ("  close_residual_mm2: "), std::string::npos) << report;
  EXPECT_NE (report.find ("  symmetry:\n    refit: true\n"), std::string::npos) << report;
  // Every template landmark of the fitted face, as mlw_fit writes them without --landmarks.
  EXPECT_GE (pcl::mlwave::loadLandmarks ((item / "fit.landmarks.txt").string ()).size (), 22u);
}

// The sample under a hand (tests/sample_under_a_hand.h) in a user manifest without landmarks: the plain pose search
// refuses it and the item fails with its reason; planned with --occluded, the item is fitted, found occlusion-aware.
TEST (MlwBatchDefaultModel, AScanUnderAHandIsFittedWhenThePlanSaysOccluded)
{
  ScratchDir dir;
  fs::create_directories (dir.path () / "scans");
  pcl::mlwave::saveMesh ((dir.path () / "scans/hand.ply").string (), pcl::mlwave::test::sampleUnderAHand ());
  writeText (dir.path () / "manifest.csv", "input,landmarks\nscans/hand.ply,\n");
  const std::string quick = (dir.path () / "quick.yaml").string ();
  writeText (quick, "fit:\n  surface_passes: [1, 1, 1, 1, 1, 1]\n  threads: 2\n");
  for (const bool occluded : {false, true}) {
    const fs::path batch = dir.path () / (occluded ? "occluded" : "plain");
    ASSERT_EQ (runBatchTool ("plan --manifest " + quoted (dir.path () / "manifest.csv") + " --batch " + quoted (batch) +
                               " --config " + quick + (occluded ? " --occluded" : ""),
                             dir.path () / "plan.log"),
               0)
      << readText (dir.path () / "plan.log");
    EXPECT_EQ (readText (batch / "batch.yaml").find ("\noccluded: true\n") != std::string::npos, occluded);
    runBatchTool ("run --batch " + quoted (batch), dir.path () / "run.log");
    // collect exits 3 when an item failed
    EXPECT_EQ (runBatchTool ("collect --batch " + quoted (batch) + " --no-plots", dir.path () / "collect.log"), occluded ? 0 : 3)
      << readText (dir.path () / "collect.log");
    const auto rows = readCsv (batch / "results.csv");
    ASSERT_EQ (rows.size (), 1u);
    if (!occluded) {
      EXPECT_EQ (rows[0].at ("status"), "failed");
      EXPECT_NE (rows[0].at ("reason").find ("no face found"), std::string::npos) << rows[0].at ("reason");
      continue;
    }
    EXPECT_EQ (rows[0].at ("status"), "ok") << rows[0].at ("reason");
    EXPECT_NEAR (std::stod (rows[0].at ("scale")), 1.0, 0.05);
    const std::string report = readText (batch / "items/scans/hand/fit.report.yaml");
    EXPECT_NE (report.find ("\n  occlusion_aware: true\n"), std::string::npos) << report;
  }
  // A track batch takes it too, for a sequence's first frame (as mlw_track --occluded), and records it.
  writeText (dir.path () / "seq/F001/Happy/000.wrl", "x");
  EXPECT_EQ (runBatchTool ("plan --input " + quoted (dir.path () / "seq") + " --batch " + quoted (dir.path () / "b_seq") +
                             " --occluded",
                           dir.path () / "seq.log"),
             0)
    << readText (dir.path () / "seq.log");
  EXPECT_NE (readText (dir.path () / "b_seq" / "batch.yaml").find ("\noccluded: true\n"), std::string::npos)
    << readText (dir.path () / "seq.log");
}

} // namespace
