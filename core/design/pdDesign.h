#pragma once
/// @file pdDesign.h
/// PD computed-torque design (thesis section 5.2.1, eq. 5.5): with the inertia cancelled by
/// tau = I^ (gamma_des'' + Kp e + Kd e'), the error obeys e'' + Kd e' + Kp e = 0.

#include <string>

#include "core/lti/transferFunction.h"

namespace rigbench {

/// Gains of the PD computed-torque law. Kp in 1/s^2, Kd in 1/s (they multiply I^).
struct PdGains {
  double kp = 632.0;  ///< proportional gain [1/s^2], > 0 (thesis: 632)
  double kd = 35.7;   ///< derivative gain [1/s], > 0 (thesis: 35.7)

  /// @return true when both gains are finite and positive; otherwise `error` names the field.
  bool isValid(std::string* error) const;
};

/// Gains that place the error dynamics at natural frequency omegaN [rad/s] and damping zeta:
/// Kp = omegaN^2, Kd = 2 zeta omegaN.
/// @throws std::invalid_argument when omegaN <= 0 or zeta <= 0 (or either is not finite).
PdGains designPd(double omegaNRadPerS, double zeta);

/// Numerator of C(s) = I^ (Kd s + Kp), the controller acting on the angle error [N m/rad]. The
/// controller alone is improper, so it is kept as a polynomial; loops are proper transfer
/// functions.
/// @throws std::invalid_argument for invalid gains or inertiaEstimate <= 0.
lti::Polynomial pdControllerPolynomial(const PdGains& gains, double inertiaEstimate);

/// Loop L(s) = C(s) G(s) = I^ (Kd s + Kp) / (I s^2) for the true inertia I.
/// @throws std::invalid_argument for invalid gains or non-positive inertias.
lti::TransferFunction pdLoop(const PdGains& gains, double inertiaEstimate, double inertia);

/// The PD law as the control thread runs it, with the velocity a backward difference:
/// C(z) = I^ (Kp + Kd (1 - z^-1) / Ts). @throws std::invalid_argument for bad inputs.
lti::TransferFunction pdDiscreteEquivalent(const PdGains& gains, double inertiaEstimate,
                                           double sampleTime);

/// Joint plant G(s) = 1 / (I s^2), angle per torque. @throws std::invalid_argument if inertia <= 0.
lti::TransferFunction jointPlant(double inertia);

}  // namespace rigbench
