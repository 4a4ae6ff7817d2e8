#pragma once
/// @file sampledLoop.h
/// Is a joint design fit to run at a given sample rate? The sampled loop is the controller as the
/// control thread runs it, C(z), in series with the joint G(s) = 1 / (I s^2) seen through a
/// zero-order hold, G(z) = ZOH{G}(z) = T^2 (z + 1) / (2 I (z - 1)^2). It passes when
/// (1) the sampled closed loop is stable: every root of the characteristic polynomial of
///     1 + C(z) G(z) strictly inside the unit circle, and
/// (2) the design's crossover (the gain crossover of the continuous loop C(s) G(s)) lies below
///     maxCrossoverFraction x pi/T. The default fraction 0.2 asks for a sample rate at least ten
///     times the crossover frequency (w_s = 2 pi / T >= 10 w_c), where the hold's lag w T / 2 is
///     at most 18 deg; above it the continuous margins the design was made with no longer hold.
/// The margins of the sampled loop are reported with the verdict.

#include <complex>
#include <string>
#include <vector>

#include "core/lti/frequencyAnalysis.h"
#include "core/lti/transferFunction.h"

namespace rigbench {

/// The rule on the crossover.
struct SampledLoopRules {
  /// In (0, 1]: the design crossover must lie below this fraction of pi/T.
  double maxCrossoverFraction = 0.2;
  bool isValid(std::string* error) const;
};

/// The verdict on one design.
struct SampledLoopCheck {
  bool stable = false;                ///< every sampled closed-loop pole strictly inside |z| = 1
  double largestPoleMagnitude = 0.0;  ///< max |z| over the sampled closed-loop poles
  std::vector<std::complex<double>> closedLoopPoles;  ///< of the sampled loop, in z
  lti::Margins sampledMargins{};                      ///< of L(z) = C(z) G(z), searched up to pi/T
  double designCrossoverRadPerS = 0.0;  ///< [rad/s] gain crossover of C(s) G(s); NaN if none
  double nyquistRadPerS = 0.0;          ///< [rad/s] pi/T
  double crossoverLimitRadPerS = 0.0;   ///< [rad/s] maxCrossoverFraction x pi/T
  bool crossoverOk = false;             ///< the design crossover is below the limit (or none)
  bool passed() const { return stable && crossoverOk; }
  /// One or two sentences with the numbers: why it fails, or that it passes with its margins.
  std::string reason;
};

/// Checks a design.
/// @param controllerZ C(z) as the control thread runs it [N m/rad], discrete with sample time T.
/// @param designLoop the continuous loop C(s) G(s) the design was made with (for its crossover).
/// @param inertia true joint inertia I [kg m^2] > 0 of the plant 1 / (I s^2).
/// @throws std::invalid_argument for a continuous controllerZ, a discrete designLoop, inertia
///   <= 0 or invalid rules.
SampledLoopCheck checkSampledLoop(const lti::TransferFunction& controllerZ,
                                  const lti::TransferFunction& designLoop, double inertia,
                                  const SampledLoopRules& rules = {});

}  // namespace rigbench
