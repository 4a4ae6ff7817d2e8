#pragma once
/// @file prbs.h
/// Pseudo-random binary sequence from a maximal-length linear feedback shift register.

#include <cstdint>
#include <vector>

#include "core/trajectory/trajectory.h"

namespace rigbench {

/// position = offset +- amplitude, switching at multiples of bitPeriod following a maximal-length
/// sequence (period 2^n - 1 bits) of an n-bit Fibonacci LFSR. The same seed gives the same
/// sequence on every run and platform. Velocity and acceleration are reported as 0 (the signal is
/// piecewise constant; its derivative is a train of impulses at the switches). Before 0 and after
/// duration the value is offset (excitation off).
class Prbs final : public Trajectory {
 public:
  /// @param amplitude rad; @param bitPeriod s (> 0); @param registerLength n in [2, 20];
  /// @param seed initial register state, its low n bits must not all be 0;
  /// @param duration s (> 0).
  /// @throws std::invalid_argument naming the value when out of range.
  Prbs(double offset, double amplitude, double bitPeriod, int registerLength, std::uint32_t seed,
       double duration);

  TrajectorySample sample(double t) const noexcept override;
  double duration() const override { return duration_; }

  /// Bit k of the sequence (+1 or -1), k >= 0; periodic with period 2^n - 1.
  int bit(std::uint64_t k) const noexcept;
  /// 2^n - 1.
  std::uint64_t sequenceLength() const { return bits_.size(); }

 private:
  double offset_, amplitude_, bitPeriod_, duration_;
  std::vector<std::int8_t> bits_;  // one period, computed at construction
};

}  // namespace rigbench
