#include "hw/designCheck.h"

#include <sstream>
#include <stdexcept>

#include "core/common/validation.h"
#include "core/design/hInfLeadDesign.h"
#include "core/design/pdDesign.h"
#include "core/design/robustPidDesign.h"
#include "core/lti/discretisation.h"

namespace rigbench::hw {

bool RunChecks::isValid(std::string* error) const {
  Validator v("RunChecks");
  v.positive("plantInertia", plantInertia)
      .require(maxCrossoverFraction > 0.0 && maxCrossoverFraction <= 1.0, "maxCrossoverFraction",
               maxCrossoverFraction, "must lie in (0, 1]")
      .nonNegative("settleMargin", settleMargin);
  return v.report(error);
}

SampledLoopCheck checkDesign(const JointControlLawConfig& law, double rateHz,
                             const RunChecks& checks) {
  std::string error;
  if (!checks.isValid(&error)) throw std::invalid_argument(error);
  Validator("checkDesign").positive("rateHz", rateHz).throwIfInvalid();
  const double T = 1.0 / rateHz;
  const double I = checks.plantInertia;
  double estimate = 0.0;
  std::ostringstream what;
  what.precision(4);
  SampledLoopRules rules;
  rules.maxCrossoverFraction = checks.maxCrossoverFraction;
  SampledLoopCheck c;
  switch (law.controller) {
    case ControllerKind::Pd: {
      estimate = law.pd.inertiaEstimate;
      what << "PD (Kp = " << law.pd.gains.kp << " 1/s^2, Kd = " << law.pd.gains.kd << " 1/s";
      c = checkSampledLoop(pdDiscreteEquivalent(law.pd.gains, estimate, T),
                           pdLoop(law.pd.gains, estimate, I), I, rules);
      break;
    }
    case ControllerKind::RobustPid: {
      estimate = law.pid.inertiaEstimate;
      what << "robust PID (Kp = " << law.pid.gains.kp << " 1/s^2, Kd = " << law.pid.gains.kd
           << " 1/s, Ki = " << law.pid.gains.ki << " 1/s^3";
      c = checkSampledLoop(pidDiscreteEquivalent(law.pid.gains, estimate, T),
                           pidLoop(law.pid.gains, estimate, I), I, rules);
      break;
    }
    case ControllerKind::HInfLead: {
      estimate = law.hinf.inertiaEstimate;
      what << "H-infinity lead (wa = " << law.hinf.spec.omegaA << " rad/s";
      const HInfLeadDesign d = designHInfLead(law.hinf.spec, estimate);
      c = checkSampledLoop(lti::tustin(d.controller, T), d.controller * jointPlant(I), I, rules);
      break;
    }
  }
  what << ", I^ = " << estimate << " kg m^2) on the joint I = " << I << " kg m^2: ";
  c.reason = what.str() + c.reason;
  return c;
}

}  // namespace rigbench::hw
