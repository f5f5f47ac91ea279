// mlw_batch on a real Slurm cluster (tests/slurm/with_slurm.sh starts a private single-node one): 48 scans of the
// small fitting-test model as a job array of 4 shards submitted with the shipped scripts/slurm/mlw_batch.sbatch;
// one task is killed with scancel inside an item and the array resubmitted. The killed task's unfinished items are
// redone, nothing is done or counted twice, and the collected per-item results equal a serial run's.
#include "batch/batch_test_data.h"
#include "batch/batch_test_support.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <set>
#include <thread>

namespace {

using namespace batch_test;
namespace fs = std::filesystem;

const int kShards = 4;
const int kSeconds = 240;  // the longest any wait may take: a hang fails, never blocks CI

/** The output of a shell command (stdout), trailing newline removed. */
std::string
shellOutput (const std::string& command)
{
  std::string text;
  if (FILE* pipe = popen (command.c_str (), "r")) {
    char buffer[4096];
    for (std::size_t n; (n = std::fread (buffer, 1, sizeof buffer, pipe)) > 0;)
      text.append (buffer, n);
    pclose (pipe);
  }
  while (!text.empty () && (text.back () == '\n' || text.back () == '\r'))
    text.pop_back ();
  return text;
}

/** The array tasks of \a job still queued or running ("12_0", "12_1" ...). */
std::set<std::string>
queuedTasks (const std::string& job)
{
  std::set<std::string> tasks;
  std::istringstream in (shellOutput ("squeue -h -r -j " + job + " -o %i 2>/dev/null"));
  for (std::string line; std::getline (in, line);)
    if (!line.empty ())
      tasks.insert (line);
  return tasks;
}

/** Waits until \a done () holds; false after kSeconds. */
template <typename Condition> bool
waitFor (Condition done)
{
  const auto until = std::chrono::steady_clock::now () + std::chrono::seconds (kSeconds);
  while (!done ()) {
    if (std::chrono::steady_clock::now () > until)
      return false;
    std::this_thread::sleep_for (std::chrono::milliseconds (200));
  }
  return true;
}

/** Submits the shipped job script as an array of kShards tasks, 1 CPU each; the job id. */
std::string
submit (const fs::path& batch, const fs::path& logs, const std::string& name, const std::string& extra)
{
  const std::string command = "MLW_BATCH=" + quoted (MLW_BATCH_EXECUTABLE) + " sbatch --parsable --array=0-" +
                              std::to_string (kShards - 1) + " --cpus-per-task=1 --mem=500M --time=00:10:00 -o " +
                              quoted (logs / (name + "_%a.out")) + " " +
                              quoted (fs::path (MLW_SOURCE_DIR) / "scripts/slurm/mlw_batch.sbatch") + " " +
                              quoted (batch) + " " + std::to_string (kShards) + " " + extra + " 2>&1";
  const std::string job = shellOutput (command);
  return job.find_first_not_of ("0123456789") == std::string::npos && !job.empty () ? job : std::string ();
}

std::string
logsOf (const fs::path& logs, const std::string& name)
{
  std::string text;
  for (int task = 0; task < kShards; ++task)
    text += readText (logs / (name + "_" + std::to_string (task) + ".out"));
  return text;
}

TEST (SlurmBatch, AShardedJobArrayWithAKilledTaskResubmittedEqualsASerialRun)
{
  if (const char* why = std::getenv ("MLW_SLURM_UNAVAILABLE"))
    GTEST_SKIP () << "no Slurm cluster: " << why;
  ASSERT_NE (std::getenv ("SLURM_CONF"), nullptr) << "run under tests/slurm/with_slurm.sh";

  // Under the cluster's temp dir: slurmd (root) and the tasks read and write it.
  const fs::path root = fs::path (std::getenv ("MLW_SLURM_DIR")) / "work";
  const fs::path logs = root / "logs";
  fs::create_directories (logs);
  writeModel ((root / "small.mlw").string ());
  writeText (root / "fit.yaml", kFitConfig);
  const auto model = pcl::mlwave::loadModel ((root / "small.mlw").string ());
  ASSERT_EQ (writeBu3dfe (root / "bu3dfe", model, 12, {"NE00", "AN03", "HA04", "SU02"}), 48);
  const auto plan = [&] (const std::string& name) {
    const fs::path batch = root / name;
    EXPECT_EQ (runBatchTool ("plan --input " + quoted (root / "bu3dfe") + " --batch " + quoted (batch) + " --model " +
                               quoted (root / "small.mlw") + " --config " + quoted (root / "fit.yaml") + " --threads 1",
                             logs / (name + ".plan.log")),
               0)
      << readText (logs / (name + ".plan.log"));
    return batch;
  };

  // The serial reference, one process.
  const fs::path serial = plan ("serial");
  ASSERT_EQ (runBatchTool ("run --batch " + quoted (serial), logs / "serial.log"), 0) << readText (logs / "serial.log");
  ASSERT_EQ (runBatchTool ("collect --batch " + quoted (serial) + " --no-plots", logs / "serial.collect.log"), 0);

  // The first array: task 1 stops inside its third item (outputs written, no record) and is cancelled there.
  const fs::path cluster = plan ("cluster");
  const std::string first = submit (cluster, logs, "first", "--hold 1:3");
  ASSERT_FALSE (first.empty ()) << "sbatch failed";
  const bool held = waitFor ([&] { return fs::exists (cluster / ".hold.1"); });
  const bool others_done = held && waitFor ([&] { return queuedTasks (first) == std::set<std::string> {first + "_1"}; });
  if (!held || !others_done) {
    shellOutput ("scancel " + first);
    FAIL () << "the first array did not reach the kill point in " << kSeconds << " s; queue: "
            << shellOutput ("squeue -r -j " + first) << "\n" << logsOf (logs, "first");
  }
  ASSERT_EQ (runShell ("scancel " + first + "_1"), 0);
  ASSERT_TRUE (waitFor ([&] { return queuedTasks (first).empty (); })) << shellOutput ("squeue -r");

  const auto items = readCsv (cluster / "manifest.csv");
  ASSERT_EQ (items.size (), 48u);
  // Shard 1 owns items 1, 5, 9, ...: two recorded, the third (item 9) cut off after its outputs, the rest untouched.
  const fs::path cut = cluster / "items" / items[9].at ("item");
  EXPECT_TRUE (fs::exists (cut / "fit.obj"));
  EXPECT_FALSE (fs::exists (cut / "item.yaml"));
  int recorded = 0;
  for (const auto& item : items)
    recorded += fs::exists (cluster / "items" / item.at ("item") / "item.yaml") ? 1 : 0;
  EXPECT_EQ (recorded, 48 - 10);
  EXPECT_EQ (runBatchTool ("collect --batch " + quoted (cluster) + " --no-plots", logs / "partial.log"), 3);
  EXPECT_NE (readText (cluster / "results.yaml").find ("ok: 38\nfailed: 0\nmissing: 10\n"), std::string::npos)
    << readText (cluster / "results.yaml");

  // The same array again: only the killed task's unrecorded items run.
  fs::remove (cluster / ".hold.1");
  const std::string second = submit (cluster, logs, "second", "");
  ASSERT_FALSE (second.empty ()) << "sbatch failed";
  if (!waitFor ([&] { return queuedTasks (second).empty (); })) {
    shellOutput ("scancel " + second);
    FAIL () << "the second array did not finish in " << kSeconds << " s\n" << logsOf (logs, "second");
  }
  const std::string first_logs = logsOf (logs, "first"), second_logs = logsOf (logs, "second");
  for (int task : {0, 2, 3})
    EXPECT_NE (readText (logs / ("second_" + std::to_string (task) + ".out")).find ("12 items, 12 already recorded, 0 done now"),
               std::string::npos)
      << task << ": " << second_logs;
  EXPECT_NE (readText (logs / "second_1.out").find ("12 items, 2 already recorded, 10 done now, 0 failed"), std::string::npos)
    << second_logs;
  // Every item done exactly once over both arrays; each record names the task that did it.
  EXPECT_EQ (countOf (first_logs + second_logs, ": done ("), 48) << first_logs << second_logs;
  for (std::size_t k = 0; k < items.size (); ++k) {
    const std::string& id = items[k].at ("item");
    EXPECT_EQ (countOf (first_logs + second_logs, "item " + id + ": done"), 1) << id;
    const std::string record = readText (cluster / "items" / id / "item.yaml");
    const std::string job = k % kShards == 1 && k >= 9 ? second + "_1" : first + "_" + std::to_string (k % kShards);
    EXPECT_NE (record.find ("job: \"" + job + "\""), std::string::npos) << id << ": " << record;
  }

  ASSERT_EQ (runBatchTool ("collect --batch " + quoted (cluster) + " --no-plots", logs / "cluster.collect.log"), 0)
    << readText (logs / "cluster.collect.log");
  const auto reference = resultsWithoutRunColumns (serial / "results.csv");
  ASSERT_EQ (reference.size (), 48u);
  EXPECT_EQ (resultsWithoutRunColumns (cluster / "results.csv"), reference);
  for (const auto& row : reference) {
    EXPECT_EQ (row.at ("status"), "ok") << row.at ("item");
    const fs::path weights = fs::path ("items") / row.at ("item") / "fit.weights.txt";
    EXPECT_EQ (readText (cluster / weights), readText (serial / weights)) << weights;
  }
  EXPECT_NE (readText (cluster / "results.yaml").find ("items: 48\nok: 48\nfailed: 0\nmissing: 0\n"), std::string::npos);
}

} // namespace
