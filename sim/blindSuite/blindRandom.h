#pragma once
/// @file blindRandom.h
/// The blind suite's random numbers: a 64-bit generator with its own uniform and normal draws,
/// so that a seed gives the same suite with every standard library.

#include <cmath>
#include <cstdint>
#include <random>

namespace rigbench::diagnosis {

class BlindRandom {
 public:
  explicit BlindRandom(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lower, double upper) { return lower + (upper - lower) * uniform(); }
  /// Log-uniform in [lower, upper], both > 0.
  double logUniform(double lower, double upper) {
    return std::exp(uniform(std::log(lower), std::log(upper)));
  }
  /// Integer in [0, n), n > 0.
  std::uint64_t below(std::uint64_t n) { return engine_() % n; }
  /// Standard normal (Box-Muller).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.141592653589793 * u2);
  }
  double sign() { return uniform() < 0.5 ? -1.0 : 1.0; }
  std::uint64_t next() { return engine_(); }

 private:
  std::mt19937_64 engine_;
};

/// A seed for part `part` of item `index` of a suite seeded `seed` (splitmix64 of the three).
inline std::uint64_t blindSeed(std::uint64_t seed, std::uint64_t index, std::uint64_t part = 0) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + index * 0xBF58476D1CE4E5B9ULL + part + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace rigbench::diagnosis
