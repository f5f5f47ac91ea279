// The library's one thread pool (src/parallel_for.h): every item once, worker indices in range, and an exception
// in a worker reaching the caller instead of std::terminate.
#include "parallel_for.h"

#include <pcl/mlwave/common/exceptions.h>

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

using namespace pcl::mlwave;

TEST (ParallelFor, RunsEveryItemOnceOnTheWorkersItSays)
{
  for (unsigned threads : {0u, 1u, 2u, 7u}) {
    std::vector<std::atomic<int>> runs (1000);
    std::atomic<unsigned> largest_worker (0);
    detail::parallelForWorkers (1000, threads, [&] (int k, unsigned worker) {
      ++runs[static_cast<std::size_t> (k)];
      unsigned seen = largest_worker.load ();
      while (worker > seen && !largest_worker.compare_exchange_weak (seen, worker)) {
      }
    });
    for (const std::atomic<int>& count : runs)
      ASSERT_EQ (count.load (), 1) << threads << " threads";
    EXPECT_LT (largest_worker.load (), detail::workersFor (1000, threads));
  }
  EXPECT_EQ (detail::workersFor (3, 8), 3u);
  EXPECT_EQ (detail::workersFor (0, 8), 1u);
  EXPECT_EQ (detail::workersFor (100, 2), 2u);
  int calls = 0;
  detail::parallelFor (0, 4, [&] (int) { ++calls; });
  EXPECT_EQ (calls, 0);
}

TEST (ParallelFor, AnExceptionInAWorkerIsRethrownOnTheCallingThread)
{
  for (unsigned threads : {1u, 4u}) {
    std::atomic<int> started (0);
    try {
      detail::parallelFor (100000, threads, [&] (int k) {
        ++started;
        if (k == 10)
          throw InvalidInputError ("item 10 failed");
      });
      ADD_FAILURE () << "no exception";
    }
    catch (const InvalidInputError& error) {
      EXPECT_STREQ (error.what (), "item 10 failed");
    }
    // Items still running finish, none is started after the failure is seen.
    EXPECT_LT (started.load (), 100000) << threads << " threads";
  }
}
