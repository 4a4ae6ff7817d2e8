#include "core/trajectory/feasibility.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/allocation/forceAllocation.h"
#include "core/common/validation.h"
#include "core/kinematics/jointKinematics.h"

namespace rigbench {

bool ActuatorLimits::isValid(std::string* error) const {
  Validator v("ActuatorLimits");
  v.positive("maxVelocity", maxVelocity).positive("maxPushForce", maxPushForce);
  v.require(std::isfinite(maxPullForce) && maxPullForce < 0.0, "maxPullForce", maxPullForce,
            "must be finite and < 0 (pulling is negative)");
  v.positive("minLength[0]", minLength(0)).positive("minLength[1]", minLength(1));
  v.require(std::isfinite(maxLength(0)) && maxLength(0) > minLength(0), "maxLength[0]",
            maxLength(0), "must be finite and > minLength[0]");
  v.require(std::isfinite(maxLength(1)) && maxLength(1) > minLength(1), "maxLength[1]",
            maxLength(1), "must be finite and > minLength[1]");
  return v.report(error);
}

namespace {

FeasibilityReport violation(double t, const std::string& what) {
  std::ostringstream m;
  m << "t = " << t << " s: " << what;
  return {false, t, m.str()};
}

}  // namespace

FeasibilityReport checkFeasibility(const Trajectory& trajectory, const JointGeometry& geometry,
                                   const ActuatorLimits& limits, double inertia, double sampleTime,
                                   double minJacobianNorm) {
  std::string error;
  if (!geometry.isValid(&error)) throw std::invalid_argument("checkFeasibility: " + error);
  if (!limits.isValid(&error)) throw std::invalid_argument("checkFeasibility: " + error);
  Validator v("checkFeasibility");
  v.positive("inertia", inertia).positive("sampleTime", sampleTime);
  v.nonNegative("minJacobianNorm", minJacobianNorm);
  v.positive("trajectory.duration()", trajectory.duration());
  v.throwIfInvalid();

  const double duration = trajectory.duration();
  const auto steps = static_cast<long long>(std::ceil(duration / sampleTime - 1e-9));
  for (long long k = 0; k <= steps; ++k) {
    const double t = std::fmin(static_cast<double>(k) * sampleTime, duration);
    const TrajectorySample s = trajectory.sample(t);
    const Eigen::Vector2d rho = inverseKinematics(geometry, s.position);
    const Eigen::Vector2d J = jacobian(geometry, s.position);
    if (!(J.norm() >= minJacobianNorm)) {
      std::ostringstream m;
      m << "near-singular configuration at gamma = " << s.position << " rad: |J| = " << J.norm()
        << " m/rad is below " << minJacobianNorm << " m/rad";
      return violation(t, m.str());
    }
    Eigen::Vector2d f;
    const double torque = inertia * s.acceleration;
    if (minimumTwoNorm(J, torque, &f) != Status::Ok) {
      std::ostringstream m;
      m << "no force allocation for torque " << torque << " N m at gamma = " << s.position
        << " rad";
      return violation(t, m.str());
    }
    const Eigen::Vector2d rhoDot = J * s.velocity;
    for (int i = 0; i < 2; ++i) {
      std::ostringstream m;
      m << "actuator " << i + 1 << ' ';
      if (rho(i) < limits.minLength(i)) {
        m << "length " << rho(i) << " m is below the stroke limit " << limits.minLength(i) << " m";
      } else if (rho(i) > limits.maxLength(i)) {
        m << "length " << rho(i) << " m exceeds the stroke limit " << limits.maxLength(i) << " m";
      } else if (std::fabs(rhoDot(i)) > limits.maxVelocity) {
        m << "velocity " << rhoDot(i) << " m/s exceeds the limit +-" << limits.maxVelocity
          << " m/s";
      } else if (f(i) > limits.maxPushForce) {
        m << "force " << f(i) << " N exceeds the push limit " << limits.maxPushForce << " N";
      } else if (f(i) < limits.maxPullForce) {
        m << "force " << f(i) << " N exceeds the pull limit " << limits.maxPullForce << " N";
      } else {
        continue;
      }
      m << " (gamma = " << s.position << " rad)";
      return violation(t, m.str());
    }
  }
  return {true, 0.0, {}};
}

}  // namespace rigbench
