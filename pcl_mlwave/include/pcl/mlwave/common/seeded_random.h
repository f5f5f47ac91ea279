#pragma once

#include <cmath>
#include <cstdint>

namespace pcl {
namespace mlwave {

/** \brief A small, fully specified random generator (xoshiro256** seeded by splitmix64, Box-Muller
  * normals), so that the same seed gives byte-identical synthetic data on every platform and standard
  * library: std::normal_distribution's algorithm is implementation-defined. */
class SeededRandom
{
public:
  explicit SeededRandom (std::uint64_t seed)
  {
    for (std::uint64_t& word : state_) {
      seed += 0x9e3779b97f4a7c15ULL;
      std::uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      word = z ^ (z >> 31);
    }
  }

  /** \brief A generator for sub-stream \a stream of this seed (e.g. one per identity), independent of the
    * order in which streams are used: parallel generation stays reproducible. */
  static SeededRandom
  stream (std::uint64_t seed, std::uint64_t stream)
  {
    return SeededRandom (seed * 0x2545f4914f6cdd1dULL + stream * 0x9e3779b97f4a7c15ULL + 1);
  }

  std::uint64_t
  next ()
  {
    const std::uint64_t result = rotl (state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl (state_[3], 45);
    return result;
  }

  /** \brief Uniform in [0, 1). */
  double uniform () { return static_cast<double> (next () >> 11) * 0x1.0p-53; }
  double uniform (double lo, double hi) { return lo + (hi - lo) * uniform (); }

  /** \brief Standard normal (Box-Muller; the second value is kept for the next call). */
  double
  normal ()
  {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    double u = 0.0;
    while (u <= 0.0)
      u = uniform ();
    const double v = uniform ();
    const double radius = std::sqrt (-2.0 * std::log (u));
    spare_ = radius * std::sin (6.283185307179586 * v);
    has_spare_ = true;
    return radius * std::cos (6.283185307179586 * v);
  }

  double normal (double mean, double sigma) { return mean + sigma * normal (); }

private:
  static std::uint64_t rotl (std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t state_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

} // namespace mlwave
} // namespace pcl
