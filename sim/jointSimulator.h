#pragma once
/// @file jointSimulator.h
/// The simulated joint (issue 3): two actuators (sim::Actuator, every block of Fig. 2.4) in the
/// calibrated geometry of Table 3.1 driving the arm inertia; piston motion coupled through
/// rho_i(gamma) (x_p,i = rho_i(gamma) - rho_i0, v_p,i = J_i gamma'); arm dynamics
/// I gamma'' = sum_i J_i F_load,i - tau_friction - tau_contact integrated by Boost.Odeint's
/// runge_kutta4 over each plant period with the actuator forces held; the contact beam; the
/// sensors as the rig has them; the switchable unmodelled effects. The plant runs at the
/// actuator sample period (5 kHz); the digital controller samples and holds at controlPeriod
/// (1 kHz): stepControlPeriod() holds one command over plantStepsPerControl() plant steps.
/// Runs are deterministic for a given configuration (seeds included). docs/model.md section 5.

#include <array>
#include <cstdint>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "core/common/status.h"
#include "core/control/rigFrames.h"
#include "sim/actuator.h"
#include "sim/contactBeam.h"
#include "sim/jointConfig.h"
#include "sim/unmodelledEffects.h"

namespace rigbench::sim {

/// Arm state: [gamma, gamma', hub angle, hub rate] (rad, rad/s), then the contact beam's modal
/// mass [deflection, rate] (m, m/s; 0 unless the beam has a modal mass, ContactConfig). Without
/// backlash or resonance the hub is the arm (entries 2-3 equal 0-1).
using JointMechanicalState = std::array<double, 6>;

/// Physical signals after a plant step (values at its end unless stated).
struct JointSignals {
  double time = 0.0;      ///< s
  double angle = 0.0;     ///< rad, arm angle gamma
  double velocity = 0.0;  ///< rad/s, gamma'
  double hubAngle = 0.0;  ///< rad, angle of the hub the actuators drive (= gamma when rigid)
  std::array<double, 2> forceCommand{};    ///< N, F_des reaching the force loops (after delay)
  std::array<double, 2> sensedForce{};     ///< N, F_s = k_s x_s (exact)
  std::array<double, 2> loadForce{};       ///< N, force each piston applies to the arm
  std::array<double, 2> pistonPosition{};  ///< m, x_p (includes mount deflection)
  std::array<double, 2> pistonVelocity{};  ///< m/s, v_p held over the step
  std::array<double, 2> valveCurrent{};    ///< A
  double actuatorTorque = 0.0;             ///< N m, sum_i J_i F_load,i (held over the step)
  double beamForce = 0.0;                  ///< N, force of the beam on the rod (>= 0)
  bool touching = false;                   ///< the rod touches the beam
  double pressureRatio = 1.0;  ///< P_eff / P_s (1 unless the supply-pressure drop is on)
};

class JointSimulator {
 public:
  /// @throws std::invalid_argument if the configuration fails JointSimulatorConfig::isValid
  ///   (the message names field, value and rule). Setup: allocates.
  explicit JointSimulator(const JointSimulatorConfig& config);
  JointSimulator(const JointSimulator&) = delete;
  JointSimulator& operator=(const JointSimulator&) = delete;

  /// Back to rest at t = 0 at arm angle `angle` (rad): arm and hub at rest, actuators reset to
  /// the matching piston positions with zero force, command zero, noise reseeded.
  /// @note real-time safe (no allocation).
  void reset(double angle = 0.0) noexcept;

  /// Holds `command` (N, per actuator) over one control period (plantStepsPerControl() plant
  /// steps) and samples the sensors at its end (sensors()).
  /// @return Ok; Saturated if a valve current was clipped (signals valid); InvalidInput for a
  ///   non-finite command (nothing advanced).
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  Status stepControlPeriod(const CommandFrame& command) noexcept;

  /// One plant period with the force commands `forceCommand` (N) entering the transport delay.
  /// Does not update sensors(). @return as stepControlPeriod(). @note real-time safe.
  Status stepPlant(const std::array<double, 2>& forceCommand) noexcept;

  /// Sensor frame sampled at the end of the last control period (or at reset): quantised LVDT
  /// (piston plus load-cell deflection, with noise), quantised load-cell force, the analog LVDT
  /// derivative, the valve currents; sensor errors applied when that effect is on.
  const SensorFrame& sensors() const { return sensors_; }
  /// Physical signals of the last plant step.
  const JointSignals& signals() const { return signals_; }
  const JointMechanicalState& mechanicalState() const { return x_; }
  const JointSimulatorConfig& config() const { return config_; }
  const Actuator& actuator(int index) const { return index == 0 ? actuator1_ : actuator2_; }
  double time() const { return static_cast<double>(plantSteps_) * config_.actuator.samplePeriod; }
  std::uint64_t controlTicks() const { return controlTicks_; }

 private:
  void derivatives(const JointMechanicalState& x, JointMechanicalState& dxdt) const noexcept;
  void sampleSensors() noexcept;

  JointSimulatorConfig config_;
  Actuator actuator1_;
  Actuator actuator2_;
  bool shaftFlexible_ = false;
  double hubInertia_ = 0.0;
  double armInertia_ = 0.0;
  double shaftStiffness_ = 0.0;
  double shaftDamping_ = 0.0;
  double halfPlay_ = 0.0;
  // Reciprocals and the kinematics' constants, so that the per-step code multiplies instead of
  // dividing (the arm's derivative is a serial chain).
  double inverseInertia_ = 0.0;
  double inverseHubInertia_ = 0.0;
  double inverseArmInertia_ = 0.0;
  double inverseCoulombVelocity_ = 0.0;
  CommandDelay delay_;
  boost::numeric::odeint::runge_kutta4<JointMechanicalState> stepper_;

  // Running state.
  JointMechanicalState x_{};
  std::int64_t plantSteps_ = 0;
  std::uint64_t controlTicks_ = 0;
  std::array<double, 2> mountDeflection_{};
  std::array<ActuatorOutput, 2> outputs_{};
  JointSignals signals_;
  SensorFrame sensors_;
  double heldActuatorTorque_ = 0.0;  // N m, read by derivatives()
};

/// The actuator configuration actuator `index` (0 or 1) of the joint runs: the shared one with
/// the joint's LVDT noise and seed (sensors.seed + index).
ActuatorConfig jointActuatorConfig(const JointSimulatorConfig& config, int index);

}  // namespace rigbench::sim
