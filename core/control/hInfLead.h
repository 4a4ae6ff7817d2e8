#pragma once
/// @file hInfLead.h
/// Discrete H-infinity lead controller (eq. 5.64), run at the control rate:
/// tau = ff I^ gamma_des'' + u, u = C(z) e, C(z) = (b0 + b1 z^-1)/(1 + a1 z^-1).

#include <string>

#include "core/control/positionController.h"
#include "core/design/hInfLeadDesign.h"

namespace rigbench {

struct HInfLeadConfig {
  HInfLeadSpec spec;              ///< wa = 15 rad/s
  double inertiaEstimate = 0.71;  ///< I^ [kg m^2], > 0
  double sampleTime = 1e-3;       ///< [s], > 0; the bilinear transform is taken at this rate
  bool feedforward = true;

  bool isValid(std::string* error) const;
};

struct HInfLeadState {
  double previousError = 0.0;   ///< e[k-1]
  double previousOutput = 0.0;  ///< u[k-1], N m
};

class HInfLead final : public PositionController {
 public:
  /// @throws std::invalid_argument for an invalid configuration (message names the field).
  explicit HInfLead(const HInfLeadConfig& config);
  void reset() noexcept override { state_ = HInfLeadState{}; }

  /// New weighting corner, I^ or feedforward from the next update() on: the section is
  /// re-discretised (Tustin, closed form) and its memory kept, so the output continues from u[k-1].
  /// @pre `config` is valid and has the running sample time (checked on the setup side).
  /// @note real-time safe.
  void retune(const HInfLeadConfig& config) noexcept;
  const FirstOrderSection& coefficients() const { return section_; }
  const HInfLeadConfig& config() const { return config_; }

 private:
  Status doUpdate(const PositionControllerInput& input, double* torque) noexcept override;
  HInfLeadConfig config_;
  FirstOrderSection section_;
  HInfLeadState state_;
};

}  // namespace rigbench
