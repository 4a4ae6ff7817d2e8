#pragma once
/// @file stepResponse.h
/// Unit-step responses of transfer functions and the usual metrics of any step record.

#include <vector>

#include "core/lti/transferFunction.h"

namespace rigbench::lti {

struct StepResponse {
  std::vector<double> t;  ///< [s]
  std::vector<double> y;
};

/// Response to a unit step applied at t = 0, zero initial state, for t = 0, dt, ..., <= tEnd.
/// Continuous: exact at the samples (state space, zero-order-hold discretised at dt).
/// Discrete: the difference equation at the transfer function's sample time; dt must equal it.
/// @throws std::invalid_argument unless dt > 0, tEnd >= 0 (finite), and for discrete systems
///         dt equals sampleTime() (1e-9 relative).
StepResponse stepResponse(const TransferFunction& tf, double tEnd, double dt);

/// Metrics relative to the step from y0 = y[0] to target (as MATLAB stepinfo(y, t, target)).
struct StepMetrics {
  double riseTime;          ///< [s] from 10 % to 90 % of the step (interpolated); NaN if never
  double overshootPercent;  ///< 100 (peak - target)/(target - y0), >= 0
  double
      settlingTime;  ///< [s] from t[0] until the last exit from the band; NaN if outside at the end
  double steadyStateError;  ///< target - finalValue
  double peak;              ///< extreme value in the direction of the step
  double peakTime;          ///< [s]
  double finalValue;        ///< mean of the samples in the last 5 % of the record (>= 1 sample)
};

/// @param t increasing sample times [s]; @param y samples (same size, >= 2, finite).
/// @param settlingBand half-width of the settling band as a fraction of |target - y0|, in (0, 1).
/// @throws std::invalid_argument for mismatched/short/non-finite data, non-increasing t,
///         target == y[0], or a bad band.
StepMetrics stepMetrics(const std::vector<double>& t, const std::vector<double>& y, double target,
                        double settlingBand = 0.02);

}  // namespace rigbench::lti
