#pragma once
/// @file biquad.h
/// Second-order IIR section, direct form II transposed, for one scalar signal.

#include <string>

#include "core/common/status.h"

namespace rigbench {

/// H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2).
struct BiquadCoefficients {
  double b0 = 1.0;
  double b1 = 0.0;
  double b2 = 0.0;
  double a1 = 0.0;
  double a2 = 0.0;

  /// All finite and both poles strictly inside the unit circle (|a2| < 1, |a1| < 1 + a2).
  bool isValid(std::string* error) const;
};

/// Running memory of a Biquad (the two DF-II-T delay registers).
struct BiquadState {
  double s1 = 0.0;
  double s2 = 0.0;
};

class Biquad {
 public:
  /// Identity filter.
  Biquad() = default;
  /// @throws std::invalid_argument if !coefficients.isValid().
  explicit Biquad(const BiquadCoefficients& coefficients);

  /// One sample. A non-finite x leaves the state untouched and returns NaN.
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  double step(double x) noexcept;
  /// One sample; Status::InvalidInput (state and y untouched) for a non-finite x.
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  Status step(double x, double& y) noexcept;
  /// Zero state. @note real-time safe.
  void reset() noexcept { state_ = {}; }
  /// State of a filter that has seen the constant input x forever (output = DC gain x).
  /// @note real-time safe.
  void resetTo(double x) noexcept;

  /// H(1) = (b0 + b1 + b2)/(1 + a1 + a2).
  double dcGain() const;
  const BiquadCoefficients& coefficients() const { return k_; }
  const BiquadState& state() const { return state_; }

 private:
  BiquadCoefficients k_;
  BiquadState state_;
};

}  // namespace rigbench
