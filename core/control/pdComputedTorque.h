#pragma once
/// @file pdComputedTorque.h
/// PD computed-torque controller (eq. 5.5):
/// tau = I^ (ff gamma_des'' + Kp (gamma_des - gamma) + Kd (gamma_des' - gamma')).

#include <string>

#include "core/control/positionController.h"
#include "core/design/pdDesign.h"

namespace rigbench {

struct PdComputedTorqueConfig {
  PdGains gains;                  ///< thesis: Kp 632, Kd 35.7
  double inertiaEstimate = 0.71;  ///< I^ [kg m^2], > 0
  bool feedforward = true;        ///< feed gamma_des'' forward

  bool isValid(std::string* error) const;
};

class PdComputedTorque final : public PositionController {
 public:
  /// @throws std::invalid_argument for an invalid configuration (message names the field).
  explicit PdComputedTorque(const PdComputedTorqueConfig& config);
  const PdComputedTorqueConfig& config() const { return config_; }
  void reset() noexcept override {}

  /// New gains, I^ or feedforward from the next update() on (the controller holds no state).
  /// @pre `config` is valid (checked by the caller on the setup side: retuning must not throw).
  /// @note real-time safe.
  void retune(const PdComputedTorqueConfig& config) noexcept { config_ = config; }

 private:
  Status doUpdate(const PositionControllerInput& input, double* torque) noexcept override;
  PdComputedTorqueConfig config_;
};

}  // namespace rigbench
