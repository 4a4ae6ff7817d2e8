#pragma once
/// @file replay.h
/// Driving the simulated joint by the inputs of a recorded run, so model and rig can be compared
/// sample by sample: open-loop (the recorded force commands f1_cmd, f2_cmd) or closed-loop (the
/// recorded reference trajectory with a controller configuration). Both return the channels the
/// rig logs (formats/rig-log-csv.md) on the recording's time base. Plain vectors in and out: the
/// CSV itself is read by db/. Setup code: allocates, may throw; not real-time safe.

#include <vector>

#include "core/control/jointControlLaw.h"
#include "core/trajectory/trajectory.h"
#include "sim/jointConfig.h"

namespace rigbench::sim {

/// The rig-log channels of a run, one entry per control sample (row k: sensors read at t[k] and
/// the command written at t[k], held until t[k+1]).
struct RigLogSamples {
  std::vector<double> t;             ///< s
  std::vector<double> gammaDes;      ///< rad (closed loop; NaN in open-loop replay)
  std::vector<double> gammaDesDot;   ///< rad/s
  std::vector<double> gammaDesDdot;  ///< rad/s^2
  std::vector<double> f1Cmd, f2Cmd;  ///< N
  std::vector<double> lvdt1, lvdt2;  ///< m, as measured
  std::vector<double> fs1, fs2;      ///< N, as measured
  std::vector<double> gamma;         ///< rad, computed from the sensors as the rig does
  std::vector<double> tauCmd;        ///< N m (closed loop; NaN in open-loop replay)
  std::vector<double> i1, i2;        ///< A, valve currents
  std::vector<double> contact;       ///< 1 while contact is detected (closed loop), else 0
  // Simulator-only channels (not in a rig log): the physical truth.
  std::vector<double> gammaTrue;  ///< rad, arm angle
  std::vector<double> beamForce;  ///< N, force of the beam on the rod
  std::vector<double> touching;   ///< 1 while the rod touches the beam

  std::size_t size() const { return t.size(); }
  void reserve(std::size_t n);
};

/// Appends the control law's side of one closed-loop sample to `log` (reference, angle, torque,
/// contact, force commands): the angle is NaN when `status` is neither Ok nor Saturated.
/// Setup code (allocates).
void appendControlSample(const JointControlOutput& out, Status status, RigLogSamples* log);

/// Open-loop replay: each recorded command pair is held over one control period.
/// @param time sample times (s): at least 1 sample, strictly increasing with a constant spacing
///   equal to config.controlPeriod (to 1e-6 s); the first may be non-zero (the output keeps it).
/// @param f1Cmd, f2Cmd force commands (N), finite, one per sample.
/// @param initialAngle arm angle at rest at the first sample (rad).
/// @throws std::invalid_argument naming the input and sample index when sizes differ, the time
///   base is wrong or a command is not finite; or for an invalid configuration.
RigLogSamples replayOpenLoop(const JointSimulatorConfig& config, const std::vector<double>& time,
                             const std::vector<double>& f1Cmd, const std::vector<double>& f2Cmd,
                             double initialAngle);

/// A recorded reference trajectory, one sample per control period from `startTime`; holds the
/// last sample (at rest) afterwards and the first before.
class SampledTrajectory final : public Trajectory {
 public:
  /// @throws std::invalid_argument if empty, a sample is not finite or period <= 0.
  SampledTrajectory(std::vector<TrajectorySample> samples, double startTime, double period);
  TrajectorySample sample(double t) const noexcept override;
  double duration() const override;

 private:
  std::vector<TrajectorySample> samples_;
  double startTime_;
  double period_;
};

/// Closed-loop run: the control law of `law` on `trajectory`, in lockstep with the simulator,
/// for `samples` control periods, starting at rest at `initialAngle` (rad) at time 0.
/// @throws std::invalid_argument for invalid configurations.
RigLogSamples runClosedLoop(const JointSimulatorConfig& config, const JointControlLawConfig& law,
                            const Trajectory& trajectory, std::size_t samples, double initialAngle);

/// Closed-loop replay of a recorded reference (gamma_des, gamma_des_dot, gamma_des_ddot per
/// sample on `time`, as replayOpenLoop's time base) with the given controller configuration;
/// starts at rest at gammaDes[0].
/// @throws std::invalid_argument as replayOpenLoop (naming the reference vectors).
RigLogSamples replayClosedLoop(const JointSimulatorConfig& config, const JointControlLawConfig& law,
                               const std::vector<double>& time, const std::vector<double>& gammaDes,
                               const std::vector<double>& gammaDesDot,
                               const std::vector<double>& gammaDesDdot);

}  // namespace rigbench::sim
