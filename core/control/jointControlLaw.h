#pragma once
/// @file jointControlLaw.h
/// One complete tick of the joint's digital controller, as run at 1 kHz: sensor frame ->
/// actuator lengths (LVDT minus load-cell deflection) -> joint angle (direct kinematics) ->
/// velocity estimate (FIR + low-pass, Jacobian) -> trajectory sample -> position controller ->
/// force allocation (minimum 2-norm or infinity-norm, pre-load, variable-bandwidth add-on) ->
/// force limits -> command frame. After a detected contact (when enabled) the position
/// controller is replaced by the force regulation of section 5.5.2.

#include <string>

#include <Eigen/Core>

#include "core/common/status.h"
#include "core/control/contactDetector.h"
#include "core/control/hInfLead.h"
#include "core/control/pdComputedTorque.h"
#include "core/control/rigFrames.h"
#include "core/control/robustPid.h"
#include "core/control/velocityEstimator.h"
#include "core/kinematics/jointGeometry.h"
#include "core/trajectory/trajectory.h"

namespace rigbench {

enum class ControllerKind : std::uint8_t { Pd, RobustPid, HInfLead };
enum class AllocationKind : std::uint8_t { MinimumTwoNorm, MinimumInfinityNorm };

/// Name used in configuration files and logs ("pd", "pid", "hinf").
const char* toString(ControllerKind kind);
const char* toString(AllocationKind kind);  ///< "min_2norm", "min_infnorm"

struct JointControlLawConfig {
  JointGeometry geometry = JointGeometry::thesisTable31();
  VelocityEstimatorConfig velocity;
  ControllerKind controller = ControllerKind::Pd;
  PdComputedTorqueConfig pd;
  RobustPidConfig pid;
  HInfLeadConfig hinf;
  AllocationKind allocation = AllocationKind::MinimumTwoNorm;
  double preloadN = 0.0;              ///< F_pl along the null space [N]; 2-norm only
  double variableBandwidthFaN = 0.0;  ///< F_a of the variable-bandwidth add-on [N]; 0 = off
  bool contactRegulation = false;     ///< switch to force regulation when contact is detected
  ContactDetectorConfig contact;
  double contactTorque = -4.91;  ///< [N m] commanded after contact (about 10 N on the beam)
  double maxPushForce = 900.0;   ///< [N], > 0: commands are clipped to [maxPullForce, maxPushForce]
  double maxPullForce = -700.0;  ///< [N], < 0

  /// @return false, with the field, value and rule in `error`, for any invalid part
  ///         (including a pre-load with the infinity-norm allocation, which cannot carry one).
  bool isValid(std::string* error) const;
};

/// Whether a running control law may be retuned from `running` to `next` (JointControlLaw::retune):
/// `next` must be valid, and only what can change between two ticks without a restart may differ:
/// the gains and options of each controller (not their sample times), the allocation, pre-load,
/// F_a, contact regulation and torque, and the force limits. The geometry, the velocity estimator,
/// the contact detector and the kind of controller are fixed for a run (changing them needs
/// fresh filter and controller state: disarm first).
/// @return false with the field, both values and the rule in `error`. Setup side; may allocate.
bool isRetunable(const JointControlLawConfig& running, const JointControlLawConfig& next,
                 std::string* error);

/// The tunable fields that differ between `before` and `after`, as "field old -> new" joined by
/// ", " (e.g. "pd.kp 632 -> 700, preloadN 0 -> 50"); empty when none differ. Setup side.
std::string describeRetune(const JointControlLawConfig& before, const JointControlLawConfig& after);

/// What one tick computed, for the command, the telemetry and the supervisor.
struct JointControlOutput {
  CommandFrame command;
  TrajectorySample desired;
  double angle = 0.0;                                ///< gamma [rad]
  double velocity = 0.0;                             ///< gamma' [rad/s]
  double torque = 0.0;                               ///< commanded joint torque [N m]
  Eigen::Vector2d length = Eigen::Vector2d::Zero();  ///< rho [m]
  Eigen::Vector2d jacobian = Eigen::Vector2d::Zero();
  int sensorUsed = 0;      ///< which actuator's length gave the angle
  bool contact = false;    ///< contact detected (this or an earlier tick)
  bool saturated = false;  ///< a force command was clipped to its limit
};

class JointControlLaw {
 public:
  /// @param trajectory must outlive this object.
  /// @throws std::invalid_argument for an invalid configuration.
  JointControlLaw(const JointControlLawConfig& config, const Trajectory& trajectory);
  JointControlLaw(const JointControlLaw&) = delete;
  JointControlLaw& operator=(const JointControlLaw&) = delete;

  /// One control tick at time frame.time.
  /// @return Ok or Saturated with `out` filled; InvalidInput (NaN/inf sensor value) or Singular
  ///         (kinematics or allocation) with out->command set to zero force, the safe command.
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  Status step(const SensorFrame& frame, JointControlOutput* out) noexcept;

  /// Clears controller and filter state, starting the filters at this frame's readings.
  /// @note real-time safe.
  void reset(const SensorFrame& first) noexcept;

  /// Takes the tunable parts of `next` from the next step() on (see isRetunable()); controller
  /// memory is kept (the robust PID bumplessly, see RobustPid::retune).
  /// @pre isRetunable(config(), next) holds; the control thread cannot check it without
  ///   allocating, so the hand-off to it (hw::RetuneChannel) only carries checked configurations.
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  void retune(const JointControlLawConfig& next) noexcept;

  /// Holds (true) or releases the desired motion. While held, step() aims at the trajectory's
  /// angle at frame.time with zero desired velocity and acceleration, so a pause (whose clock
  /// stands still) holds the arm where it was asked to be instead of chasing a frozen desired
  /// velocity. Controller memory carries on: the robust PID keeps integrating the hold error
  /// (stiff at DC, as designed) and the H-inf lead its filter state; on release the trajectory
  /// resumes from the same time, so the desired angle is continuous.
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  void hold(bool on) noexcept { hold_ = on; }
  bool holding() const noexcept { return hold_; }

  const JointControlLawConfig& config() const { return config_; }

 private:
  PositionController& activeController() noexcept;
  Status allocate(const Eigen::Vector2d& jacobian, double torque, Eigen::Vector2d* f) noexcept;

  JointControlLawConfig config_;
  const Trajectory& trajectory_;
  VelocityEstimator velocity_;
  PdComputedTorque pd_;
  RobustPid pid_;
  HInfLead hinf_;
  ContactDetector contact_;
  bool hold_ = false;
};

}  // namespace rigbench
