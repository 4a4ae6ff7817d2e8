#pragma once
/// @file allPoleLowPass2.h
/// Discrete second-order all-pole low-pass with a double real pole and unity DC gain.

#include <string>

#include "core/common/status.h"
#include "core/filters/biquad.h"

namespace rigbench {

/// H(z) = (1 - p)^2 / (1 - p z^-1)^2.
struct AllPoleLowPass2Config {
  /// Double pole at z = p, 0 <= p < 1. At 1 kHz the default 0.9391 is a corner of
  /// -ln(p)/Ts = 62.8 rad/s (10 Hz) per pole; the -3 dB frequency of the pair is 6.4 Hz.
  double pole = 0.9391;

  bool isValid(std::string* error) const;
};

/// The biquad coefficients of the filter: b0 = (1-p)^2, a1 = -2p, a2 = p^2.
BiquadCoefficients allPoleLowPass2Coefficients(double pole);

/// -3 dB frequency in rad/sample: cos w = (1 + p^2 - sqrt(2) (1 - p)^2) / (2 p) (closed form of
/// |H(e^jw)|^2 = 1/2). Divide by the sample time for rad/s.
/// @throws std::invalid_argument unless 0 < p < 1.
double allPoleLowPass2CutoffRadPerSample(double pole);

class AllPoleLowPass2 {
 public:
  AllPoleLowPass2() : AllPoleLowPass2(AllPoleLowPass2Config{}) {}
  /// @throws std::invalid_argument if !config.isValid().
  explicit AllPoleLowPass2(const AllPoleLowPass2Config& config);

  /// @note real-time safe: no allocation, no locks, no I/O; never throws. NaN in -> NaN out,
  /// state untouched.
  double step(double x) noexcept { return biquad_.step(x); }
  /// @note real-time safe; Status::InvalidInput for a non-finite x (state, y untouched).
  Status step(double x, double& y) noexcept { return biquad_.step(x, y); }
  /// @note real-time safe.
  void reset() noexcept { biquad_.reset(); }
  /// Start as if x had been applied forever (no start-up transient). @note real-time safe.
  void resetTo(double x) noexcept { biquad_.resetTo(x); }

  const AllPoleLowPass2Config& config() const { return config_; }
  const BiquadCoefficients& coefficients() const { return biquad_.coefficients(); }

 private:
  AllPoleLowPass2Config config_;
  Biquad biquad_;
};

}  // namespace rigbench
