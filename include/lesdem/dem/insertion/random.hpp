// SPDX-License-Identifier: MIT
// A small portable random generator (splitmix64) for insertion: the same seed gives the same
// grains on every platform and standard library (std:: distributions are not specified
// bit-for-bit).
// IWYU pragma: private, include <lesdem/dem.hpp>
#pragma once
#include <cstdint>

namespace lesdem::dem::insertion {
/// splitmix64 generator: deterministic for a given seed on every platform.
class Random {
 public:
  /// A generator with this seed (any value).
  explicit Random(std::uint64_t seed) : s_(seed) {}
  /// Next 64-bit value.
  std::uint64_t next() {
    std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }

 private:
  std::uint64_t s_;
};
}  // namespace lesdem::dem::insertion
