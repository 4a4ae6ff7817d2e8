#include "core/control/jointControlLaw.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/allocation/forceAllocation.h"
#include "core/common/validation.h"
#include "core/kinematics/jointKinematics.h"

namespace rigbench {

const char* toString(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::Pd:
      return "pd";
    case ControllerKind::RobustPid:
      return "pid";
    case ControllerKind::HInfLead:
      return "hinf";
  }
  return "unknown";
}

const char* toString(AllocationKind kind) {
  switch (kind) {
    case AllocationKind::MinimumTwoNorm:
      return "min_2norm";
    case AllocationKind::MinimumInfinityNorm:
      return "min_infnorm";
  }
  return "unknown";
}

bool JointControlLawConfig::isValid(std::string* error) const {
  Validator v("JointControlLawConfig");
  std::string part;
  auto check = [&](bool ok, const char* field) {
    if (!ok) v.require(false, field, 0.0, part);
  };
  check(geometry.isValid(&part), "geometry");
  check(velocity.isValid(&part), "velocity");
  check(pd.isValid(&part), "pd");
  check(pid.isValid(&part), "pid");
  check(hinf.isValid(&part), "hinf");
  check(contact.isValid(&part), "contact");
  v.finite("preloadN", preloadN)
      .nonNegative("variableBandwidthFaN", variableBandwidthFaN)
      .finite("contactTorque", contactTorque)
      .positive("maxPushForce", maxPushForce)
      .require(maxPullForce < 0.0 && std::isfinite(maxPullForce), "maxPullForce", maxPullForce,
               "must be finite and < 0")
      .require(!(allocation == AllocationKind::MinimumInfinityNorm && preloadN != 0.0), "preloadN",
               preloadN,
               "must be 0 with the infinity-norm allocation (eq. 4.30 "
               "has no null-space freedom left)")
      .require(!(allocation == AllocationKind::MinimumInfinityNorm && variableBandwidthFaN > 0.0),
               "variableBandwidthFaN", variableBandwidthFaN,
               "must be 0 with the infinity-norm allocation")
      .require(variableBandwidthFaN < std::min(maxPushForce, -maxPullForce), "variableBandwidthFaN",
               variableBandwidthFaN, "must be below both force limits");
  return v.report(error);
}

namespace {
const JointControlLawConfig& validated(const JointControlLawConfig& c) {
  std::string error;
  if (!c.isValid(&error)) throw std::invalid_argument(error);
  return c;
}
}  // namespace

JointControlLaw::JointControlLaw(const JointControlLawConfig& config, const Trajectory& trajectory)
    : config_(validated(config)),
      trajectory_(trajectory),
      velocity_(config.velocity),
      pd_(config.pd),
      pid_(config.pid),
      hinf_(config.hinf),
      contact_(config.contact) {}

PositionController& JointControlLaw::activeController() noexcept {
  switch (config_.controller) {
    case ControllerKind::RobustPid:
      return pid_;
    case ControllerKind::HInfLead:
      return hinf_;
    case ControllerKind::Pd:
      break;
  }
  return pd_;
}

void JointControlLaw::reset(const SensorFrame& first) noexcept {
  velocity_.reset(first.lvdt, first.force);
  pd_.reset();
  pid_.reset();
  hinf_.reset();
  contact_.reset();
}

Status JointControlLaw::allocate(const Eigen::Vector2d& jacobian, double torque,
                                 Eigen::Vector2d* f) noexcept {
  if (config_.allocation == AllocationKind::MinimumInfinityNorm) {
    return minimumInfinityNorm(jacobian, torque, f);
  }
  Status s = minimumTwoNorm(jacobian, torque, f);
  if (s != Status::Ok) return s;
  if (config_.preloadN != 0.0) {
    s = addPreload(jacobian, config_.preloadN, f);
    if (s != Status::Ok) return s;
  }
  if (config_.variableBandwidthFaN > 0.0) {
    VariableBandwidthResult vb;
    s = variableBandwidth(jacobian, *f, config_.variableBandwidthFaN, &vb);
    if (s != Status::Ok) return s;
    *f = vb.force;
  }
  return Status::Ok;
}

Status JointControlLaw::step(const SensorFrame& frame, JointControlOutput* out) noexcept {
  if (out == nullptr) return Status::InvalidInput;
  out->command.sequence = frame.sequence;
  out->command.force = {0.0, 0.0};  // the safe command until a full tick succeeds
  out->saturated = false;

  const Eigen::Vector2d lvdt(frame.lvdt[0], frame.lvdt[1]);
  const Eigen::Vector2d force(frame.force[0], frame.force[1]);
  if (!lvdt.allFinite() || !force.allFinite() || !std::isfinite(frame.time)) {
    return Status::InvalidInput;
  }
  out->length = measuredLengths(config_.geometry, lvdt, force, config_.velocity.loadCellStiffness);
  DirectKinematicsResult dk;
  Status s = directKinematics(config_.geometry, out->length, &dk);
  if (s != Status::Ok) return s;
  out->angle = dk.gamma;
  out->sensorUsed = dk.sensorUsed;
  out->jacobian = jacobian(config_.geometry, dk.gamma);

  Eigen::Vector2d rhoDot;
  s = velocity_.update(frame.lvdt, frame.lvdtVelocity, frame.force, &rhoDot);
  if (s != Status::Ok) return s;
  out->velocity = jointVelocity(out->jacobian, rhoDot);

  out->desired = trajectory_.sample(frame.time);
  const int watched = config_.contact.actuator - 1;
  out->contact = config_.contactRegulation && contact_.update(frame.force[watched], frame.time);

  double torque = 0.0;
  if (out->contact) {
    pid_.freezeIntegrator(true);
    torque = config_.contactTorque;
  } else {
    const PositionControllerInput in{out->desired.position, out->desired.velocity,
                                     out->desired.acceleration, out->angle, out->velocity};
    s = activeController().update(in, &torque);
    if (s != Status::Ok && s != Status::Saturated) return s;
  }
  out->torque = torque;

  Eigen::Vector2d f;
  s = allocate(out->jacobian, torque, &f);
  if (s != Status::Ok) return s;
  for (int i = 0; i < 2; ++i) {
    const double clipped = std::clamp(f(i), config_.maxPullForce, config_.maxPushForce);
    out->saturated = out->saturated || clipped != f(i);
    out->command.force[static_cast<std::size_t>(i)] = clipped;
  }
  return out->saturated ? Status::Saturated : Status::Ok;
}

}  // namespace rigbench
