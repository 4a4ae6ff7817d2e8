#pragma once
/// @file velocityEstimator.h
/// Actuator and joint velocity estimation of section 5.5.1: rho_i' = LVDT_i' - (F_s,i / k_s,i)'
/// (analog LVDT derivative when the rig has one, else the FIR derivative of the LVDT), the
/// deflection differentiated by the sixth-order FIR, the sum low-pass filtered by the all-pole
/// filter (double pole at z = 0.9391, about 10 Hz at 1 kHz), and gamma' from the Jacobian.

#include <array>
#include <string>

#include <Eigen/Core>

#include "core/common/status.h"
#include "core/filters/allPoleLowPass2.h"
#include "core/filters/firDifferentiator.h"

namespace rigbench {

struct VelocityEstimatorConfig {
  double sampleTime = 1e-3;                                 ///< [s], > 0
  double lowPassPole = 0.9391;                              ///< z-plane double pole, in (0, 1)
  Eigen::Vector2d loadCellStiffness{3759200.0, 3759200.0};  ///< k_s [N/m], > 0 (37592 N/cm)

  bool isValid(std::string* error) const;
};

class VelocityEstimator {
 public:
  /// @throws std::invalid_argument for an invalid configuration.
  explicit VelocityEstimator(const VelocityEstimatorConfig& config = {});

  /// One sample. lvdtVelocity entries may be NaN (not measured).
  /// @param rhoDot receives the filtered actuator velocities [m/s].
  /// @return InvalidInput for non-finite LVDT or force values (state left unchanged).
  /// @note real-time safe: no allocation, no locks, no I/O.
  Status update(const std::array<double, 2>& lvdt, const std::array<double, 2>& lvdtVelocity,
                const std::array<double, 2>& force, Eigen::Vector2d* rhoDot) noexcept;

  /// Starts the filters from rest at the given readings (no start-up transient).
  /// @note real-time safe.
  void reset(const std::array<double, 2>& lvdt, const std::array<double, 2>& force) noexcept;

 private:
  VelocityEstimatorConfig config_;
  std::array<FirDifferentiator, 2> lvdtDerivative_;
  std::array<FirDifferentiator, 2> deflectionDerivative_;
  std::array<AllPoleLowPass2, 2> lowPass_;
};

}  // namespace rigbench
