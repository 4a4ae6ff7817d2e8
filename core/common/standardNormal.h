#pragma once
/// @file standardNormal.h
/// Seeded standard normal draws whose sequence is defined, so that a seed means the same run with
/// every standard library (std::normal_distribution's algorithm is left to the implementation:
/// libstdc++, libc++ and MSVC give different sequences for the same engine and seed).
///
/// Definition of the sequence for seed s:
///   - the engine is std::mt19937_64 seeded with s, whose outputs x_1, x_2, ... the standard
///     defines ([rand.eng.mers], [rand.predef]);
///   - u_k = (x_k >> 11) * 2^-53, uniform in [0, 1) with 53 significant bits;
///   - draws 2j-1 and 2j (j = 1, 2, ...) are the Box-Muller pair of u_{2j-1}, u_{2j}:
///       r = sqrt(-2 ln(1 - u_{2j-1})),  theta = 2 pi u_{2j},
///       z_{2j-1} = r cos(theta),  z_{2j} = r sin(theta).
/// The only platform dependence left is the last bit of std::log, std::cos and std::sin (glibc's
/// are within 1 ulp). Reference values: tests/core/common/standardNormalTest.cpp.

#include <cmath>
#include <cstdint>
#include <random>

namespace rigbench {

class StandardNormal {
 public:
  explicit StandardNormal(std::uint64_t seed = 1) : engine_(seed) {}

  /// Restarts the sequence of `seed`.
  /// @note real-time safe: no allocation, no locks.
  void seed(std::uint64_t seed) {
    engine_.seed(seed);
    hasSpare_ = false;
  }

  /// The next draw of N(0, 1).
  /// @note real-time safe: no allocation, no locks; a few hundred ns every 312 pairs (the
  /// engine's twist).
  double operator()() {
    if (hasSpare_) {
      hasSpare_ = false;
      return spare_;
    }
    constexpr double kTwoPi = 6.283185307179586;  // 2 pi rounded to double
    const double u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(1.0 - u1));  // 1 - u1 in (0, 1]: finite
    const double theta = kTwoPi * u2;
    spare_ = r * std::sin(theta);
    hasSpare_ = true;
    return r * std::cos(theta);
  }

 private:
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool hasSpare_ = false;
};

}  // namespace rigbench
