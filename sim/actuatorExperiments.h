#pragma once
/// @file actuatorExperiments.h
/// The chapter-2 experiments on one simulated actuator (piston locked to the mount unless
/// stated), and the reproduction targets A1-A18 of targets.md built from them. Each experiment
/// takes the configuration and its own stimulus parameters and returns measured numbers; none is
/// real-time safe (they allocate their records). docs/model.md defines every measurement.

#include <functional>
#include <string>
#include <vector>

#include "sim/actuator.h"
#include "sim/actuatorConfig.h"

namespace rigbench::sim {

/// A named number an experiment measured besides its value, checked by the target table.
struct TargetMeasure {
  std::string name;  ///< as in resources/targets.toml, e.g. "overshoot"
  double value = 0.0;
};

/// One reproduction target: measured value against its band. The experiments fill id, value,
/// measures and note; what, low, high and pass come from the target table (targetTable.h).
struct TargetResult {
  std::string id;    ///< e.g. "A4"
  std::string what;  ///< short description (from the table)
  double value = 0.0;
  double low = 0.0;   ///< band of value (from the table; -inf/+inf where open-ended)
  double high = 0.0;  ///< band of value (from the table)
  bool pass = false;  ///< every check of the table holds (or one, for rule "any")
  std::string note;   ///< how it was measured, extra numbers, or why it misses
  std::vector<TargetMeasure> measures;  ///< further measured numbers the table's checks bound
};

/// A recorded response: time (s), command (N or A) and sensed force F_s (N).
struct Record {
  std::vector<double> time;
  std::vector<double> command;
  std::vector<double> force;
};

/// Runs the actuator from rest for `duration` s with the stimulus `command(t)` (F_des in N for the
/// closed loops, valve current before the trim in A for OpenLoop; t is the start of each period)
/// and the piston locked, recording every period. For plots and CSV of any experiment.
Record simulate(const ActuatorConfig& config, ForceLoop loop,
                const std::function<double(double)>& command, double duration);

/// Steady sensed force (N) with the open-loop valve current held at `currentCommand` (A, before
/// the trim; beyond the limit it saturates) for `duration` s: mean of the last 20 %. (A1, A2)
double staticForce(const ActuatorConfig& config, double currentCommand, double duration = 0.3);

/// Fundamental gain of F_s against a sinusoidal stimulus of `amplitude` at `frequencyHz`, after
/// settling, fitted over whole cycles. `loop` OpenLoop: stimulus is the valve current (A), gain in
/// N/A; Proportional/LeadLag: stimulus is F_des (N), gain dimensionless.
double sineGain(const ActuatorConfig& config, ForceLoop loop, double amplitude, double frequencyHz);

/// Frequency (Hz) where sineGain first falls `attenuationDb` below its value at `referenceHz`,
/// found on a logarithmic grid from referenceHz to maxHz and refined by bisection to 0.5 %.
/// Returns maxHz if it never does. (A3: open loop, A4-A6: closed loop)
double bandwidth(const ActuatorConfig& config, ForceLoop loop, double amplitude,
                 double attenuationDb, double referenceHz = 2.0, double maxHz = 400.0);

/// Free response of the proportional loop with gain kf after a 5 ms, 20 N command pulse.
struct Oscillation {
  double rms = 0.0;          ///< N, RMS of F_s about its mean over the last 0.2 s
  double earlierRms = 0.0;   ///< N, same over the 0.2 s before
  double frequencyHz = 0.0;  ///< from zero crossings in the last 0.2 s (0 if none)
  bool sustained = false;    ///< rms > 1 N and rms >= 0.8 earlierRms
};
Oscillation freeOscillation(const ActuatorConfig& config, double kf, double duration = 0.8);

/// Smallest proportional gain in [kfLow, kfHigh] with a sustained oscillation (scan in steps of
/// 0.05, then bisection to 0.005); kf = kfHigh + 1 and frequency 0 if none. (A7, A8)
struct LimitCycleOnset {
  double kf = 0.0;
  double frequencyHz = 0.0;
};
LimitCycleOnset limitCycleOnset(const ActuatorConfig& config, double kfLow = 2.44,
                                double kfHigh = 6.0);

/// Lead-lag loop, command step from 0 to `stepN` at 0.05 s, run for `duration` s. (A10-A13)
struct StepMetrics {
  double steadyStateError = 0.0;  ///< N, step - mean F_s over the last 0.1 s
  double riseTime = 0.0;          ///< s, 10 % to 90 % of the final value
  double overshoot = 0.0;         ///< fraction of the final value
  double settlingTime = 0.0;      ///< s after the step, last exit from +-5 % of the final value
  Record record;
};
StepMetrics forceStep(const ActuatorConfig& config, ForceLoop loop, double stepN,
                      double duration = 0.6);

/// Lead-lag loop: 200 N for 0.3 s then 0 N for 0.5 s; |mean F_s| over the last 0.1 s (N). (A14)
double zeroCommandResidual(const ActuatorConfig& config);

/// Proportional loop, F_des = amplitude sin(2 pi f t): largest |F_des - F_s| over the second of
/// two cycles (N). (A15)
double lowFrequencyError(const ActuatorConfig& config, double amplitude, double frequencyHz);

/// Total harmonic distortion of F_s (harmonics 2-10 against the fundamental) for a sinusoidal
/// command under the proportional loop, over whole cycles after settling. (A16)
double sineDistortion(const ActuatorConfig& config, double amplitude, double frequencyHz);

/// The Fig. 2.9 family on a grid: 0..3.5 cm/s and the nine knot openings. (A17)
struct DampingCheck {
  double topCurveAt35 = 0.0;  ///< N, F_d at 3.5 cm/s, zero opening
  bool monotoneInVelocity = false;
  bool decreasingInOpening = false;
  bool odd = false;
};
DampingCheck checkDampingCurves(const ActuatorConfig& config);

/// Major loop and a set of nested partial reversals. (A18)
struct HysteresisCheck {
  double loopWidth = 0.0;  ///< m, descending - ascending branch at zero current
  bool minorLoopsInside = false;
  bool minorLoopsClose = false;
};
HysteresisCheck checkHysteresis(const ActuatorConfig& config);

/// Runs A1-A18 (standard conditions of targets.md) and returns one result per target, in order.
std::vector<TargetResult> runActuatorTargets(const ActuatorConfig& config);

}  // namespace rigbench::sim
