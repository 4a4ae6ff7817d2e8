#pragma once
/// @file discretisation.h
/// Continuous-to-discrete conversions of transfer functions.

#include "core/lti/transferFunction.h"

namespace rigbench::lti {

/// Bilinear (Tustin) transform s = c (z - 1)/(z + 1), c = 2/Ts, or with prewarping at
/// prewarpRadPerS > 0, c = w / tan(w Ts / 2) so that the responses agree exactly at w.
/// @param sampleTime [s] > 0. @param prewarpRadPerS [rad/s], 0 for none, else 0 < w < pi/Ts.
/// @throws std::invalid_argument for a discrete input or bad sampleTime/prewarp.
TransferFunction tustin(const TransferFunction& continuous, double sampleTime,
                        double prewarpRadPerS = 0.0);

/// Exact zero-order-hold discretisation (step invariant): via the matrix exponential of the
/// augmented state-space matrix [[A, B], [0, 0]] Ts.
/// @throws std::invalid_argument for a discrete input or sampleTime <= 0.
TransferFunction zeroOrderHold(const TransferFunction& continuous, double sampleTime);

}  // namespace rigbench::lti
