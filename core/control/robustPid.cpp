#include "core/control/robustPid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench {

bool RobustPidConfig::isValid(std::string* error) const {
  std::string gain_error;
  Validator v("RobustPidConfig");
  if (!gains.isValid(&gain_error)) v.require(false, "gains.kp", gains.kp, gain_error);
  v.positive("inertiaEstimate", inertiaEstimate)
      .positive("sampleTime", sampleTime)
      .positive("integralTorqueLimit", integralTorqueLimit)
      .require(torqueLimit > 0.0, "torqueLimit", torqueLimit, "must be > 0 (or +inf)");
  return v.report(error);
}

RobustPid::RobustPid(const RobustPidConfig& config) : config_(config) {
  std::string error;
  if (!config_.isValid(&error)) throw std::invalid_argument(error);
}

void RobustPid::retune(const RobustPidConfig& config) noexcept {
  const double before = config_.inertiaEstimate * config_.gains.ki;
  const double after = config.inertiaEstimate * config.gains.ki;
  const double integral = state_.integral * before / after;
  const double limit = config.integralTorqueLimit / after;  // largest |int e| allowed
  state_.integral = std::clamp(integral, -limit, limit);
  config_ = config;
}

Status RobustPid::doUpdate(const PositionControllerInput& in, double* torque) noexcept {
  const RobustPidConfig& c = config_;
  const double e = in.desiredAngle - in.angle;
  const double ed = in.desiredVelocity - in.velocity;
  const double ff = c.feedforward ? in.desiredAcceleration : 0.0;

  // Candidate integral (rectangular rule, as a 1 kHz DSP loop would), clamped.
  double integral = state_.integral;
  if (!state_.frozen) {
    const double limit = c.integralTorqueLimit / (c.inertiaEstimate * c.gains.ki);
    integral = std::clamp(integral + e * c.sampleTime, -limit, limit);
  }
  double tau = c.inertiaEstimate * (ff + c.gains.kp * e + c.gains.kd * ed + c.gains.ki * integral);

  Status status = Status::Ok;
  if (std::abs(tau) > c.torqueLimit) {
    // Saturated: keep the old integral if integrating would push further into the limit.
    if (!state_.frozen && e * tau > 0.0) {
      tau -= c.inertiaEstimate * c.gains.ki * (integral - state_.integral);
      integral = state_.integral;
    }
    tau = std::clamp(tau, -c.torqueLimit, c.torqueLimit);
    status = Status::Saturated;
  }
  state_.integral = integral;
  *torque = tau;
  return status;
}

}  // namespace rigbench
