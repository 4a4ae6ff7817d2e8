#pragma once
/// @file impedance.h
/// Impedance of a position loop (thesis section 5.4): the response of the joint velocity to a
/// disturbance torque tau_d acting on the arm, s gamma / tau_d = s G / (1 + C G).

#include "core/lti/transferFunction.h"

namespace rigbench {

/// s G / (1 + L): joint velocity per disturbance torque [rad/s per N m], for the loop L = C G
/// (the controllers alone may be improper, the loop never is). Common factors of s are cancelled.
/// @throws std::invalid_argument if L and G are not both continuous.
lti::TransferFunction disturbanceAdmittance(const lti::TransferFunction& loop,
                                            const lti::TransferFunction& plant);

/// Static compliance lim_{s->0} gamma / tau_d [rad/(N m)]; 0 when the loop has integral action.
double staticCompliance(const lti::TransferFunction& loop, const lti::TransferFunction& plant);

/// The second-order approximation a2 s^2 + a1 s + a0 of a polynomial given by its three lowest
/// coefficients (higher terms neglected), as the thesis does for the lead impedance (eq. 5.78).
struct SecondOrderApproximation {
  double omegaNRadPerS = 0.0;
  double zeta = 0.0;
};

/// @throws std::invalid_argument when a0, a2 do not have the same strictly positive sign.
SecondOrderApproximation lowOrderApproximation(const lti::Polynomial& denominator);

}  // namespace rigbench
