#pragma once
// The five loops of the thesis joint designs, built here from their formulas (not from
// core/design): L = C(s) G(s), G = 1/(I s^2), I = 0.71, with inertia estimate iHat in C.

#include "core/lti/transferFunction.h"

namespace rigbench::lti::testing {

constexpr double kInertia = 0.71;

inline TransferFunction plant() { return TransferFunction({1.0}, {0.0, 0.0, kInertia}); }

// The PD and PID controllers alone are not proper, so their loops are written out.

/// C = iHat (Kd s + Kp): L = iHat (Kd s + Kp) / (I s^2).
inline TransferFunction pdLoop(double kp = 632.0, double kd = 35.7, double iHat = kInertia) {
  return TransferFunction({iHat * kp, iHat * kd}, {0.0, 0.0, kInertia});
}

/// C = iHat (Kd s^2 + Kp s + Ki) / s: L = iHat (Kd s^2 + Kp s + Ki) / (I s^3).
inline TransferFunction pidLoop(double iHat = kInertia, double kp = 118.4, double kd = 18.85,
                                double ki = 248.1) {
  return TransferFunction({iHat * ki, iHat * kp, iHat * kd}, {0.0, 0.0, 0.0, kInertia});
}

/// C = iHat wa^2 (3 s/wa + 1) / (3 (s/(3 wa) + 1)).
inline TransferFunction hInfController(double wa = 15.0, double iHat = kInertia) {
  return TransferFunction({iHat * wa * wa, iHat * wa * wa * 3.0 / wa}, {3.0, 1.0 / wa});
}
inline TransferFunction hInfLoop(double wa = 15.0) { return hInfController(wa) * plant(); }

}  // namespace rigbench::lti::testing
