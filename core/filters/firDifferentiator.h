#pragma once
/// @file firDifferentiator.h
/// Causal 7-tap (sixth-order) FIR derivative estimator.
///
/// Estimate = least-squares slope of a straight line fitted to the last 7 samples:
///   y[k] = sum_i h_i x[k - i],  h = (3, 2, 1, 0, -1, -2, -3) / (28 Ts),  i = 0 (newest) .. 6.
/// Why this choice: it is exact for ramps (a line fits itself), its DC gain is zero (the taps sum
/// to 0), its delay is exactly 3 samples (the taps are antisymmetric, so the phase is linear),
/// and among 7-tap estimators exact for ramps it has the least white-noise gain
/// (sum h^2 = 1/(28 Ts^2)), unlike a backward difference (2/Ts^2 noise gain).

#include <array>
#include <string>

#include "core/common/status.h"

namespace rigbench {

struct FirDifferentiatorConfig {
  double sampleTime = 1e-3;  ///< [s], > 0

  bool isValid(std::string* error) const;
};

class FirDifferentiator {
 public:
  static constexpr int kTaps = 7;

  FirDifferentiator() : FirDifferentiator(FirDifferentiatorConfig{}) {}
  /// @throws std::invalid_argument if !config.isValid().
  explicit FirDifferentiator(const FirDifferentiatorConfig& config);

  /// Taps h_i [1/s], newest sample first: H(z) = sum_i h_i z^-i.
  const std::array<double, kTaps>& taps() const { return taps_; }
  /// Group delay in samples (3).
  static constexpr int delaySamples() { return (kTaps - 1) / 2; }

  /// Push one sample, return the derivative estimate [unit of x per s]. A non-finite x leaves
  /// the history untouched and returns NaN.
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  double step(double x) noexcept;
  /// As step(x); Status::InvalidInput (history and dxdt untouched) for a non-finite x.
  /// @note real-time safe.
  Status step(double x, double& dxdt) noexcept;
  /// Fill the history with x (a constant signal: estimate 0, no start-up spike).
  /// @note real-time safe.
  void reset(double x = 0.0) noexcept;

  const FirDifferentiatorConfig& config() const { return config_; }

 private:
  FirDifferentiatorConfig config_;
  std::array<double, kTaps> taps_{};
  std::array<double, kTaps> history_{};  // ring buffer, history_[head_] is the newest sample
  int head_ = 0;
};

}  // namespace rigbench
