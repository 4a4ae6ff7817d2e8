#pragma once
/// @file robustPid.h
/// Robust PID computed-torque controller (eq. 5.34/5.39):
/// tau = I^ [ff gamma_des'' + Kp e + Kd e' + Ki int e], e = gamma_des - gamma,
/// with anti-windup (clamped integral, no integration while the torque is saturated in the
/// direction of the error) and an integrator that can be frozen, e.g. on contact.

#include <limits>
#include <string>

#include "core/control/positionController.h"
#include "core/design/robustPidDesign.h"

namespace rigbench {

struct RobustPidConfig {
  PidGains gains;                 ///< thesis: 118.4, 18.85, 248.1
  double inertiaEstimate = 0.71;  ///< I^ [kg m^2], > 0
  double sampleTime = 1e-3;       ///< [s], > 0
  bool feedforward = true;
  /// Largest |I^ Ki int e| [N m] the integrator may hold, > 0.
  double integralTorqueLimit = 20.0;
  /// Torque limit [N m] used for anti-windup: the output is clipped to it and the integrator
  /// stops while clipped in the error's direction. +inf disables.
  double torqueLimit = std::numeric_limits<double>::infinity();

  bool isValid(std::string* error) const;
};

/// Running state, separate from the configuration.
struct RobustPidState {
  double integral = 0.0;  ///< int e dt [rad s]
  bool frozen = false;    ///< integrator held at its value
};

class RobustPid final : public PositionController {
 public:
  /// @throws std::invalid_argument for an invalid configuration (message names the field).
  explicit RobustPid(const RobustPidConfig& config);

  /// Holds (true) or releases (false) the integrator. @note real-time safe.
  void freezeIntegrator(bool frozen) noexcept { state_.frozen = frozen; }
  void reset() noexcept override { state_ = RobustPidState{}; }

  /// New gains, I^, limits or feedforward from the next update() on, bumplessly: the integral is
  /// rescaled so that the integral torque I^ Ki int e is the same before and after (then clamped
  /// to the new integralTorqueLimit), so a change of Ki or I^ does not kick the joint.
  /// @pre `config` is valid and has the running sample time (checked on the setup side).
  /// @note real-time safe.
  void retune(const RobustPidConfig& config) noexcept;
  const RobustPidState& state() const { return state_; }
  const RobustPidConfig& config() const { return config_; }

 private:
  Status doUpdate(const PositionControllerInput& input, double* torque) noexcept override;
  RobustPidConfig config_;
  RobustPidState state_;
};

}  // namespace rigbench
