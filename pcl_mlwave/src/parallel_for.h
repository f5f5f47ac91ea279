#pragma once
// Internal: the one thread pool pattern of the library (work dealt one item at a time, so uneven items
// balance themselves).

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

/** \brief Runs work (k) for k in [0, count) on up to \a threads threads (0: all cores). The first exception
  * thrown by any item is rethrown on the calling thread after every worker stopped. */
template <typename Index, typename Work> void
parallelFor (Index count, unsigned threads, const Work& work)
{
  std::atomic<Index> next (0);
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto run = [&] {
    try {
      for (Index k = next++; k < count; k = next++)
        work (k);
    }
    catch (...) {
      std::lock_guard<std::mutex> lock (failure_mutex);
      if (!failure)
        failure = std::current_exception ();
      next = count;
    }
  };
  const Index workers = std::min<Index> (static_cast<Index> (workerCount (threads)), std::max<Index> (count, 1));
  std::vector<std::thread> pool;
  for (Index t = 1; t < workers; ++t)
    pool.emplace_back (run);
  run ();
  for (std::thread& thread : pool)
    thread.join ();
  if (failure)
    std::rethrow_exception (failure);
}

} // namespace detail
} // namespace mlwave
} // namespace pcl
