#pragma once

#include <pcl/mlwave/common/progress.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

namespace pcl {
namespace mlwave {

/** \brief A progress bar for long runs, on stderr: redrawn in place on a terminal, one line per 10%
  * otherwise (CI logs), with the rate and the time left. advance() is thread-safe and cheap. */
class ProgressBar
{
public:
  /** \param[in] unit names what is counted ("shapes", "frames"); \a enabled = false prints nothing. */
  ProgressBar (std::string label, std::size_t total, std::string unit = "items", bool enabled = true);
  ~ProgressBar ();
  ProgressBar (const ProgressBar&) = delete;
  ProgressBar& operator= (const ProgressBar&) = delete;

  void advance (std::size_t count = 1);
  /** \brief Prints the final state (also done by the destructor). */
  void finish ();

  std::size_t done () const { return done_.load (); }
  /** \brief Items per second so far. */
  double rate () const;

private:
  void draw (bool final);

  std::string label_;
  std::string unit_;
  std::size_t total_;
  bool enabled_;
  bool interactive_;
  std::atomic<std::size_t> done_ {0};
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  int last_decile_ = -1;
  bool finished_ = false;
  std::mutex mutex_;
};

/** \brief A ProgressCallback that draws the runs it is told of as ProgressBars on stderr, one after the other (each
  * from its first event to done == total). The library's runs never draw themselves: the tools pass this. */
ProgressCallback
progressBars ();

} // namespace mlwave
} // namespace pcl
