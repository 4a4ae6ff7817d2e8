#include "core/control/jointControlLaw.h"

#include <algorithm>
#include <cmath>
#include <sstream>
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

namespace {

bool sameGeometry(const JointGeometry& a, const JointGeometry& b) {
  return a.k1 == b.k1 && a.k2 == b.k2 && a.r == b.r && a.rho10 == b.rho10 && a.rho20 == b.rho20 &&
         a.psi == b.psi;
}

bool sameVelocityEstimator(const VelocityEstimatorConfig& a, const VelocityEstimatorConfig& b) {
  return a.sampleTime == b.sampleTime && a.lowPassPole == b.lowPassPole &&
         a.loadCellStiffness == b.loadCellStiffness;
}

}  // namespace

bool isRetunable(const JointControlLawConfig& running, const JointControlLawConfig& next,
                 std::string* error) {
  std::string invalid;
  if (!next.isValid(&invalid)) {
    if (error) *error = invalid;
    return false;
  }
  Validator v("JointControlLawConfig (retune while armed)");
  const char* fixed = "is fixed for a run: disarm to change it";
  v.require(next.controller == running.controller, "controller",
            std::string(toString(running.controller)) + " -> " + toString(next.controller), fixed)
      .require(sameGeometry(next.geometry, running.geometry), "geometry", std::string("changed"),
               fixed)
      .require(sameVelocityEstimator(next.velocity, running.velocity), "velocity",
               std::string("changed"), fixed)
      .require(next.contact.forceStepThreshold == running.contact.forceStepThreshold &&
                   next.contact.actuator == running.contact.actuator,
               "contact", std::string("changed"), fixed)
      .require(next.pid.sampleTime == running.pid.sampleTime, "pid.sampleTime", next.pid.sampleTime,
               fixed)
      .require(next.hinf.sampleTime == running.hinf.sampleTime, "hinf.sampleTime",
               next.hinf.sampleTime, fixed);
  return v.report(error);
}

std::string describeRetune(const JointControlLawConfig& a, const JointControlLawConfig& b) {
  std::ostringstream out;
  out.precision(6);
  auto field = [&out](const char* name, auto before, auto after) {
    if (before == after) return;
    if (out.tellp() > 0) out << ", ";
    out << name << ' ' << before << " -> " << after;
  };
  field("pd.kp", a.pd.gains.kp, b.pd.gains.kp);
  field("pd.kd", a.pd.gains.kd, b.pd.gains.kd);
  field("pd.inertiaEstimate", a.pd.inertiaEstimate, b.pd.inertiaEstimate);
  field("pd.feedforward", a.pd.feedforward, b.pd.feedforward);
  field("pid.kp", a.pid.gains.kp, b.pid.gains.kp);
  field("pid.kd", a.pid.gains.kd, b.pid.gains.kd);
  field("pid.ki", a.pid.gains.ki, b.pid.gains.ki);
  field("pid.inertiaEstimate", a.pid.inertiaEstimate, b.pid.inertiaEstimate);
  field("pid.feedforward", a.pid.feedforward, b.pid.feedforward);
  field("pid.integralTorqueLimit", a.pid.integralTorqueLimit, b.pid.integralTorqueLimit);
  field("pid.torqueLimit", a.pid.torqueLimit, b.pid.torqueLimit);
  field("hinf.omegaA", a.hinf.spec.omegaA, b.hinf.spec.omegaA);
  field("hinf.inertiaEstimate", a.hinf.inertiaEstimate, b.hinf.inertiaEstimate);
  field("hinf.feedforward", a.hinf.feedforward, b.hinf.feedforward);
  field("allocation", std::string(toString(a.allocation)), std::string(toString(b.allocation)));
  field("preloadN", a.preloadN, b.preloadN);
  field("variableBandwidthFaN", a.variableBandwidthFaN, b.variableBandwidthFaN);
  field("contactRegulation", a.contactRegulation, b.contactRegulation);
  field("contactTorque", a.contactTorque, b.contactTorque);
  field("maxPushForce", a.maxPushForce, b.maxPushForce);
  field("maxPullForce", a.maxPullForce, b.maxPullForce);
  return out.str();
}

void JointControlLaw::retune(const JointControlLawConfig& next) noexcept {
  pd_.retune(next.pd);
  pid_.retune(next.pid);
  hinf_.retune(next.hinf);
  config_.pd = next.pd;
  config_.pid = next.pid;
  config_.hinf = next.hinf;
  config_.allocation = next.allocation;
  config_.preloadN = next.preloadN;
  config_.variableBandwidthFaN = next.variableBandwidthFaN;
  config_.contactRegulation = next.contactRegulation;
  config_.contactTorque = next.contactTorque;
  config_.maxPushForce = next.maxPushForce;
  config_.maxPullForce = next.maxPullForce;
}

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
  if (hold_) {
    out->desired.velocity = 0.0;
    out->desired.acceleration = 0.0;
  }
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
