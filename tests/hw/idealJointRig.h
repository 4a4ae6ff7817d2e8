#pragma once
/// @file idealJointRig.h
/// Test-only rig backend: an ideal rigid joint, I gamma'' = J^T f, driven by ideal force actuators
/// (the sensed force is the commanded force), exact kinematics, and sensors computed from the
/// inverse kinematics, with fault injection. Lockstep by default: each write advances one period.

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <thread>

#include <Eigen/Core>

#include "core/control/rigInterface.h"
#include "core/kinematics/jointGeometry.h"
#include "core/kinematics/jointKinematics.h"

namespace rigbench::hw::test {

/// A fault injected from a given tick (backend sequence number) on.
enum class Fault : std::uint8_t {
  None,
  NotFinite,  ///< the channel reads NaN
  Frozen,     ///< the channel holds the value it had when the fault began
  Value,      ///< the channel reads `value` (out of range, or above a limit)
  Vanished,   ///< read() returns Error (the rig is gone)
};

/// Sensor channels a fault can hit.
enum class Channel : std::uint8_t { Lvdt1, Lvdt2, Force1, Force2 };

struct IdealJointRigConfig {
  JointGeometry geometry = JointGeometry::thesisTable31();
  double inertia = 0.71;               ///< I [kg m^2] (eq. 5.1)
  double period = 1e-3;                ///< [s] advanced per write
  double loadCellStiffness = 3759200;  ///< k_s [N/m]: LVDT = rho - rho0 + F / k_s
  double initialAngle = 0.0;           ///< [rad]
  bool lockstep = true;
  /// Valve current reported as this times the force [A/N]; 0: valve current not measured.
  double valveCurrentPerNewton = 0.0;
  double lvdtResolution = 0.0;   ///< [m] LVDT quantisation step (12-bit: 1.78e-5); 0: exact
  double forceResolution = 0.0;  ///< [N] load-cell quantisation step (12-bit: 0.37); 0: exact
};

class IdealJointRig final : public RigInterface {
 public:
  explicit IdealJointRig(const IdealJointRigConfig& config = {})
      : config_(config), angle_(config.initialAngle) {}

  /// Injects `fault` on `channel` from backend tick `fromTick` on (value: for Fault::Value).
  void inject(Fault fault, Channel channel, std::uint64_t fromTick, double value = 0.0) {
    fault_ = fault;
    channel_ = channel;
    faultTick_ = fromTick;
    faultValue_ = value;
    frozenCaptured_ = false;
  }
  void clearFault() { fault_ = Fault::None; }

  /// The read() of backend tick `atTick` sleeps for `duration` (a stalled device), once.
  void stallOnce(std::uint64_t atTick, std::chrono::microseconds duration) {
    stallTick_ = atTick;
    stall_ = duration;
  }

  Status read(SensorFrame* out) noexcept override {
    if (out == nullptr) return Status::InvalidInput;
    if (stall_.count() > 0 && sequence_ == stallTick_) {
      std::this_thread::sleep_for(stall_);  // test-only: a device that hangs once
      stall_ = std::chrono::microseconds(0);
    }
    const bool faulty = fault_ != Fault::None && sequence_ >= faultTick_;
    if (faulty && fault_ == Fault::Vanished) return Status::Error;
    SensorFrame f;
    f.sequence = sequence_;
    f.time = static_cast<double>(sequence_) * config_.period;
    const Eigen::Vector2d rho = inverseKinematics(config_.geometry, angle_);
    const Eigen::Vector2d j = jacobian(config_.geometry, angle_);
    const double rho0[2] = {config_.geometry.rho10, config_.geometry.rho20};
    for (std::size_t i = 0; i < 2; ++i) {
      const auto k = static_cast<Eigen::Index>(i);
      f.force[i] = force_[i];
      f.lvdt[i] = rho(k) - rho0[i] + force_[i] / config_.loadCellStiffness;
      f.lvdtVelocity[i] = j(k) * velocity_ + (force_[i] - previousForce_[i]) /
                                                 (config_.loadCellStiffness * config_.period);
      if (config_.valveCurrentPerNewton > 0.0) {
        f.valveCurrent[i] = config_.valveCurrentPerNewton * force_[i];
      }
    }
    for (std::size_t i = 0; i < 2; ++i) {
      f.lvdt[i] = quantised(f.lvdt[i], config_.lvdtResolution);
      f.force[i] = quantised(f.force[i], config_.forceResolution);
    }
    if (faulty) applyFault(&f);
    last_ = f;
    *out = f;
    return Status::Ok;
  }

  Status write(const CommandFrame& command) noexcept override {
    if (!armed_) return Status::Error;
    if (!std::isfinite(command.force[0]) || !std::isfinite(command.force[1])) {
      return Status::InvalidInput;
    }
    if (safe_) ++writesAfterSafeState_;
    previousForce_ = force_;
    force_ = command.force;
    const Eigen::Vector2d f(force_[0], force_[1]);
    const double accel = jointTorque(jacobian(config_.geometry, angle_), f) / config_.inertia;
    const double dt = config_.period;
    angle_ += velocity_ * dt + 0.5 * accel * dt * dt;  // exact for a force held over the period
    velocity_ += accel * dt;
    ++sequence_;
    ++writes_;
    return Status::Ok;
  }

  Status arm() override {
    ++armCalls_;
    if (refuseArm_) return Status::Error;
    armed_ = true;
    safe_ = false;
    return Status::Ok;
  }
  Status disarm() noexcept override {
    armed_ = false;
    return Status::Ok;
  }
  void safeState() noexcept override {
    previousForce_ = force_;
    force_ = {0.0, 0.0};
    safe_ = true;
    ++safeStateCalls_;
  }
  const char* name() const override { return "ideal"; }
  bool lockstep() const override { return config_.lockstep; }

  void refuseArm(bool refuse) { refuseArm_ = refuse; }
  /// Back to rest at `angle`, no fault, counters kept.
  void restart(double angle) {
    angle_ = angle;
    velocity_ = 0.0;
    force_ = previousForce_ = {0.0, 0.0};
    fault_ = Fault::None;
  }

  double angle() const { return angle_; }
  double velocity() const { return velocity_; }
  bool armed() const { return armed_; }
  int safeStateCalls() const { return safeStateCalls_; }
  int armCalls() const { return armCalls_; }
  std::uint64_t writesAfterSafeState() const { return writesAfterSafeState_; }
  std::uint64_t writes() const { return writes_; }
  const SensorFrame& lastFrame() const { return last_; }
  const IdealJointRigConfig& config() const { return config_; }

 private:
  static double quantised(double x, double step) noexcept {
    return step > 0.0 ? step * std::round(x / step) : x;
  }

  void applyFault(SensorFrame* f) noexcept {
    double* target = channel_ == Channel::Lvdt1    ? &f->lvdt[0]
                     : channel_ == Channel::Lvdt2  ? &f->lvdt[1]
                     : channel_ == Channel::Force1 ? &f->force[0]
                                                   : &f->force[1];
    switch (fault_) {
      case Fault::NotFinite:
        *target = std::numeric_limits<double>::quiet_NaN();
        break;
      case Fault::Value:
        *target = faultValue_;
        break;
      case Fault::Frozen:
        if (!frozenCaptured_) {
          frozenValue_ = *target;
          frozenCaptured_ = true;
        }
        *target = frozenValue_;
        break;
      case Fault::None:
      case Fault::Vanished:
        break;
    }
  }

  IdealJointRigConfig config_;
  double angle_;
  double velocity_ = 0.0;
  std::array<double, 2> force_{};
  std::array<double, 2> previousForce_{};
  std::uint64_t sequence_ = 0;
  bool armed_ = false;
  bool safe_ = false;
  bool refuseArm_ = false;
  int safeStateCalls_ = 0;
  int armCalls_ = 0;
  std::uint64_t writesAfterSafeState_ = 0;
  std::uint64_t writes_ = 0;
  SensorFrame last_;
  Fault fault_ = Fault::None;
  Channel channel_ = Channel::Lvdt1;
  std::uint64_t faultTick_ = 0;
  double faultValue_ = 0.0;
  double frozenValue_ = 0.0;
  bool frozenCaptured_ = false;
  std::uint64_t stallTick_ = 0;
  std::chrono::microseconds stall_{0};
};

}  // namespace rigbench::hw::test
