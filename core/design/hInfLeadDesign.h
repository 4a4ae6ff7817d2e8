#pragma once
/// @file hInfLeadDesign.h
/// H-infinity lead design (thesis section 5.2.3, eq. 5.53-5.64). With the weighting
/// W(s) = (s/wa + 1)^3 / (s^2 (s/b + 1)), b = 3 wa, the optimal sensitivity is
/// S(s) = 3 s^2 (s/(3 wa) + 1) / (wa^2 (s/wa + 1)^3), so that W S = 3 / wa^2 is flat (the
/// equalising optimum), and the controller for G = 1/(I s^2) is the lead
/// C(s) = I^ wa^2 (3 s/wa + 1) / (3 (s/(3 wa) + 1)). The closed loop H = T = (3 s/wa + 1)/(s/wa +
/// 1)^3.

#include <string>

#include "core/lti/transferFunction.h"

namespace rigbench {

/// Design input of the lead controller.
struct HInfLeadSpec {
  double omegaA = 15.0;  ///< weighting corner wa [rad/s], > 0 (thesis: 15; higher limit-cycled)

  bool isValid(std::string* error) const;
};

/// First-order discrete section C(z) = (b0 + b1 z^-1) / (1 + a1 z^-1), torque per radian.
struct FirstOrderSection {
  double b0 = 0.0;
  double b1 = 0.0;
  double a1 = 0.0;
};

/// The transfer functions of the design. All continuous except cz.
struct HInfLeadDesign {
  lti::TransferFunction weighting;      ///< W(s)
  lti::TransferFunction sensitivity;    ///< S(s)
  lti::TransferFunction complementary;  ///< H(s) = T(s)
  lti::TransferFunction controller;     ///< C(s), includes I^
};

/// @throws std::invalid_argument for omegaA <= 0 or inertiaEstimate <= 0.
/// The sensitivity and complementary functions are those of the nominal loop (I = I^).
HInfLeadDesign designHInfLead(const HInfLeadSpec& spec, double inertiaEstimate);

/// The controller discretised by the bilinear transform, closed form of eq. 5.64.
/// @throws std::invalid_argument for a bad spec, inertiaEstimate <= 0 or sampleTime <= 0.
FirstOrderSection hInfLeadTustin(const HInfLeadSpec& spec, double inertiaEstimate,
                                 double sampleTime);

/// The closed form of hInfLeadTustin() without the checks, for the control thread retuning a
/// running controller. @pre omegaA, inertiaEstimate and sampleTime finite and > 0.
/// @note real-time safe.
FirstOrderSection hInfLeadTustinSection(double omegaA, double inertiaEstimate,
                                        double sampleTime) noexcept;

}  // namespace rigbench
