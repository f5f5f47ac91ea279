#pragma once
// Internal: the one thread pool of the library (work dealt one item at a time, so uneven items balance
// themselves); every multi-threaded loop goes through it, so exceptions in workers reach the caller and a thread
// count of 0 means all cores everywhere.

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace pcl {
namespace mlwave {
namespace detail {

/** \brief \a threads, or every core when it is 0. */
inline unsigned
workerCount (unsigned threads)
{
  return threads > 0 ? threads : std::max (1u, std::thread::hardware_concurrency ());
}

/** \brief The number of workers parallelFor uses for \a count items: workerCount (threads), at most count, at least 1. */
template <typename Index> unsigned
workersFor (Index count, unsigned threads)
{
  return static_cast<unsigned> (std::max<Index> (1, std::min<Index> (static_cast<Index> (workerCount (threads)), count)));
}

/** \brief Runs work (k, worker) for k in [0, count) on workersFor (count, threads) threads, \a worker being the
  * index (0 ..) of the thread running item k, for per-thread scratch space or partial sums. The first exception
  * thrown by any item is rethrown on the calling thread after every worker stopped; no item starts after it. */
template <typename Index, typename Work> void
parallelForWorkers (Index count, unsigned threads, const Work& work)
{
  std::atomic<Index> next (0);
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto run = [&] (unsigned worker) {
    try {
      for (Index k = next++; k < count; k = next++)
        work (k, worker);
    }
    catch (...) {
      std::lock_guard<std::mutex> lock (failure_mutex);
      if (!failure)
        failure = std::current_exception ();
      next = count;
    }
  };
  const unsigned workers = workersFor (count, threads);
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < workers; ++t)
    pool.emplace_back (run, t);
  run (0);
  for (std::thread& thread : pool)
    thread.join ();
  if (failure)
    std::rethrow_exception (failure);
}

/** \brief Runs work (k) for k in [0, count) on up to \a threads threads (0: all cores). The first exception
  * thrown by any item is rethrown on the calling thread after every worker stopped. */
template <typename Index, typename Work> void
parallelFor (Index count, unsigned threads, const Work& work)
{
  parallelForWorkers (count, threads, [&] (Index k, unsigned) { work (k); });
}

} // namespace detail
} // namespace mlwave
} // namespace pcl
