#pragma once
/// @file robustPidDesign.h
/// Robust PID by the internal model principle (thesis section 5.2.2, eq. 5.11-5.39, after Kuo and
/// Wang): an inner PD loop (Kp, Kd) makes the error dynamics y'' + Kd y' + Kp y = Kp v - e; a
/// constant uncertainty e is rejected by augmenting the state with the integral of y and placing
/// the poles of xi' = G xi + H s, xi = [int y, y, y'], by state feedback s = -[K1 K2 K3] xi.
/// Collecting gains gives tau = I^ [gamma_des'' + Kp~ e + Kd~ e' + Ki~ int e] (eq. 5.34) with
/// Kp~ = Kp + Kp K2, Kd~ = Kd + Kp K3, Ki~ = Kp K1.

#include <array>
#include <complex>
#include <string>

#include "core/design/pdDesign.h"
#include "core/lti/transferFunction.h"

namespace rigbench {

/// Gains of the PID computed-torque law (they multiply I^).
struct PidGains {
  double kp = 118.4;  ///< proportional gain Kp~ [1/s^2]
  double kd = 18.85;  ///< derivative gain Kd~ [1/s]
  double ki = 248.1;  ///< integral gain Ki~ [1/s^3]

  /// @return true when all gains are finite and positive and the closed loop
  ///         s^3 + Kd s^2 + Kp s + Ki is Hurwitz (Kd Kp > Ki); otherwise `error` says which rule.
  bool isValid(std::string* error) const;
};

/// Design inputs: the inner PD loop and the three poles of the robust part.
struct RobustPidSpec {
  PdGains inner{25.3, 7.14};  ///< 0.8 Hz, zeta 0.71 (thesis)
  /// Closed-loop poles of the robust part [rad/s]; complex poles must come in conjugate pairs and
  /// all must lie in the open left half-plane. Thesis: a triple pole at -2 pi (1 Hz).
  std::array<std::complex<double>, 3> robustPoles{
      {{-6.283185307179586, 0.0}, {-6.283185307179586, 0.0}, {-6.283185307179586, 0.0}}};

  bool isValid(std::string* error) const;
};

/// Result of the design: the state-feedback gains and the collected PID gains.
struct RobustPidDesign {
  double k1 = 0.0, k2 = 0.0, k3 = 0.0;  ///< state feedback on [int y, y, y']
  PidGains gains;
};

/// Places the poles by Ackermann's formula on (G, H) of eq. 5.26.
/// @throws std::invalid_argument for an invalid spec (the message names the field and value).
RobustPidDesign designRobustPid(const RobustPidSpec& spec);

/// Numerator of C(s) = I^ (Kd s^2 + Kp s + Ki) / s [N m/rad]; the controller alone is improper.
/// @throws std::invalid_argument for invalid gains or inertiaEstimate <= 0.
lti::Polynomial pidControllerNumerator(const PidGains& gains, double inertiaEstimate);

/// Loop L(s) = I^ (Kd s^2 + Kp s + Ki) / (I s^3) for the true inertia I.
/// @throws std::invalid_argument for invalid gains or non-positive inertias.
lti::TransferFunction pidLoop(const PidGains& gains, double inertiaEstimate, double inertia);

/// The PID law as the control thread runs it (backward-difference velocity, integral
/// accumulated with the current error): C(z) = I^ (Kp + Kd (1 - z^-1)/Ts + Ki Ts / (1 - z^-1)).
/// @throws std::invalid_argument for bad inputs.
lti::TransferFunction pidDiscreteEquivalent(const PidGains& gains, double inertiaEstimate,
                                            double sampleTime);

}  // namespace rigbench
