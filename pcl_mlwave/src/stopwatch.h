#pragma once
// Internal: the one way the library times its stages.

#include <chrono>

namespace pcl {
namespace mlwave {
namespace detail {

using Clock = std::chrono::steady_clock;

/** \brief Seconds since \a start. */
inline double
secondsSince (Clock::time_point start)
{
  return std::chrono::duration<double> (Clock::now () - start).count ();
}

} // namespace detail
} // namespace mlwave
} // namespace pcl
