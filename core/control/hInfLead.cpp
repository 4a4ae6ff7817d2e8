#include "core/control/hInfLead.h"

#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench {

bool HInfLeadConfig::isValid(std::string* error) const {
  std::string spec_error;
  Validator v("HInfLeadConfig");
  if (!spec.isValid(&spec_error)) v.require(false, "spec.omegaA", spec.omegaA, spec_error);
  v.positive("inertiaEstimate", inertiaEstimate).positive("sampleTime", sampleTime);
  // The bilinear transform keeps the pole inside the unit circle for any wa Ts > 0, but a
  // controller corner near Nyquist is meaningless: require 3 wa below the Nyquist frequency.
  v.require(3.0 * spec.omegaA * sampleTime < 3.141592653589793, "spec.omegaA", spec.omegaA,
            "3 * omegaA must lie below the Nyquist frequency pi / sampleTime");
  return v.report(error);
}

HInfLead::HInfLead(const HInfLeadConfig& config) : config_(config) {
  std::string error;
  if (!config_.isValid(&error)) throw std::invalid_argument(error);
  section_ = hInfLeadTustin(config_.spec, config_.inertiaEstimate, config_.sampleTime);
}

void HInfLead::retune(const HInfLeadConfig& config) noexcept {
  config_ = config;
  section_ =
      hInfLeadTustinSection(config_.spec.omegaA, config_.inertiaEstimate, config_.sampleTime);
}

Status HInfLead::doUpdate(const PositionControllerInput& in, double* torque) noexcept {
  const double e = in.desiredAngle - in.angle;
  const double u =
      section_.b0 * e + section_.b1 * state_.previousError - section_.a1 * state_.previousOutput;
  state_.previousError = e;
  state_.previousOutput = u;
  const double ff = config_.feedforward ? config_.inertiaEstimate * in.desiredAcceleration : 0.0;
  *torque = ff + u;
  return Status::Ok;
}

}  // namespace rigbench
