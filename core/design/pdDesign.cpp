#include "core/design/pdDesign.h"

#include "core/common/validation.h"

namespace rigbench {

bool PdGains::isValid(std::string* error) const {
  return Validator("PdGains").positive("kp", kp).positive("kd", kd).report(error);
}

PdGains designPd(double omegaNRadPerS, double zeta) {
  Validator("designPd").positive("omegaN", omegaNRadPerS).positive("zeta", zeta).throwIfInvalid();
  return PdGains{omegaNRadPerS * omegaNRadPerS, 2.0 * zeta * omegaNRadPerS};
}

lti::Polynomial pdControllerPolynomial(const PdGains& gains, double inertiaEstimate) {
  std::string error;
  if (!gains.isValid(&error)) throw std::invalid_argument(error);
  Validator("pdController").positive("inertiaEstimate", inertiaEstimate).throwIfInvalid();
  return lti::Polynomial({inertiaEstimate * gains.kp, inertiaEstimate * gains.kd});
}

lti::TransferFunction pdLoop(const PdGains& gains, double inertiaEstimate, double inertia) {
  Validator("pdLoop").positive("inertia", inertia).throwIfInvalid();
  return lti::TransferFunction(pdControllerPolynomial(gains, inertiaEstimate),
                               lti::Polynomial({0.0, 0.0, inertia}));
}

lti::TransferFunction pdDiscreteEquivalent(const PdGains& gains, double inertiaEstimate,
                                           double sampleTime) {
  Validator("pdDiscreteEquivalent").positive("sampleTime", sampleTime).throwIfInvalid();
  const lti::Polynomial c = pdControllerPolynomial(gains, inertiaEstimate);
  const double kp = c.coefficient(0), kd = c.coefficient(1) / sampleTime;
  // (kp + kd) z - kd over z.
  return lti::TransferFunction::discrete(lti::Polynomial({-kd, kp + kd}),
                                         lti::Polynomial({0.0, 1.0}), sampleTime);
}

lti::TransferFunction jointPlant(double inertia) {
  Validator("jointPlant").positive("inertia", inertia).throwIfInvalid();
  return lti::TransferFunction(lti::Polynomial({1.0}), lti::Polynomial({0.0, 0.0, inertia}));
}

}  // namespace rigbench
