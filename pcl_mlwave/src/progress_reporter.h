#pragma once
// Internal: a run's side of ProgressCallback (pcl/mlwave/common/progress.h), safe to advance from worker threads.

#include <pcl/mlwave/common/progress.h>

#include <mutex>
#include <string>
#include <utility>

namespace pcl {
namespace mlwave {
namespace detail {

class ProgressReporter
{
public:
  /** Reports 0 of \a total at once (when \a callback is set). */
  ProgressReporter (ProgressCallback callback, std::string label, std::size_t total, std::string unit)
  : callback_ (std::move (callback)), event_ {std::move (label), std::move (unit), 0, total}
  {
    if (callback_)
      callback_ (event_);
  }

  /** One more item done; calls the callback under a lock, so that calls are serial and done increases. */
  void
  advance ()
  {
    if (!callback_)
      return;
    std::lock_guard<std::mutex> lock (mutex_);
    ++event_.done;
    callback_ (event_);
  }

private:
  ProgressCallback callback_;
  ProgressEvent event_;
  std::mutex mutex_;
};

} // namespace detail
} // namespace mlwave
} // namespace pcl
