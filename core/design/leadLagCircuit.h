#pragma once
/// @file leadLagCircuit.h
/// The analog lead-lag force compensator of the actuator force loop (thesis Fig. 2.17, eq. 2.17):
/// C(s) = Kf (R2 + R3)/(R0 + R1) (R0 C1 s + 1)(R2 R3 C2/(R2 + R3) s + 1)
///        / ((R0 R1 C1/(R0 + R1) s + 1)(R3 C2 s + 1)).

#include <string>

#include "core/lti/transferFunction.h"

namespace rigbench {

/// Component values of the active circuit, in ohm and farad, and the loop gain Kf.
struct LeadLagCircuit {
  double r0 = 90e3;
  double r1 = 10e3;
  double r2 = 10e3;
  double r3 = 100e3;
  double c1 = 0.09e-6;
  double c2 = 3e-6;
  double kf = 6.84;  ///< proportional gain the compensator replaces (dimensionless)

  bool isValid(std::string* error) const;
};

/// Time constants [s] and gain of the compensator, as printed in eq. 2.18.
struct LeadLagTimeConstants {
  double gain = 0.0;      ///< DC gain Kf (R2 + R3)/(R0 + R1)
  double leadZero = 0.0;  ///< R0 C1
  double lagZero = 0.0;   ///< R2 R3 C2 / (R2 + R3)
  double leadPole = 0.0;  ///< R0 R1 C1 / (R0 + R1)
  double lagPole = 0.0;   ///< R3 C2
};

/// @throws std::invalid_argument if the circuit is invalid (non-positive component).
LeadLagTimeConstants leadLagTimeConstants(const LeadLagCircuit& circuit);

/// The compensator as a continuous transfer function (force error in N -> equivalent force
/// command in N, to be multiplied by K_a to give valve current).
/// @throws std::invalid_argument if the circuit is invalid.
lti::TransferFunction leadLagCompensator(const LeadLagCircuit& circuit);

}  // namespace rigbench
