// Private: the one seeded generator of the core. splitmix64 is tiny and fully specified, so a
// seed draws the same numbers on every platform and standard library (std::*_distribution are
// implementation-defined, and even std::mt19937_64 would need our own distributions).
#pragma once

#include <cstdint>

namespace taskwrench::detail {

class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1): 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in (0, 1), never 0 or 1 (safe under a logarithm): 53 random bits, centred.
  double uniform_open() {
    return (static_cast<double>(next() >> 11) + 0.5) * (1.0 / 9007199254740992.0);
  }

 private:
  std::uint64_t state_;
};

}  // namespace taskwrench::detail
