#pragma once
/// @file experiment.h
/// An experiment: the complete, serialisable configuration of one run (backend, controller and
/// its parameters, allocation, pre-load, F_a, feedforward, force-loop type, trajectory, duration,
/// rate, limits), its JSON form, and the runner that turns it into an ExperimentResult.

#include <string>

#include "core/control/jointControlLaw.h"
#include "core/control/rigInterface.h"
#include "hw/controlLoop.h"
#include "hw/designCheck.h"
#include "hw/directCommand.h"
#include "hw/runResult.h"
#include "hw/safetySupervisor.h"
#include "hw/telemetry.h"
#include "hw/trajectorySpec.h"

namespace rigbench::hw {

/// Names of the analog force-loop types a backend can be set to (thesis chapter 2):
/// "open_loop", "proportional", "lead_lag".
inline constexpr const char* kForceLoopNames[] = {"open_loop", "proportional", "lead_lag"};

/// Version tag written to and required in experiment JSON.
inline constexpr const char* kExperimentSchema = "rigbench-experiment/1";

struct Experiment {
  std::string name = "experiment";  ///< free text, non-empty
  std::string backend = "sim";      ///< the backend's name() the experiment must run on
  /// One of kForceLoopNames; default the thesis's standard condition (lead-lag, as rig.toml).
  std::string forceLoop = "lead_lag";
  /// Controller kind and parameters (pd / pid / hinf, each with its feedforward flag),
  /// allocation, pre-load F_pl, F_a, contact regulation, force clipping, geometry, velocity
  /// estimator.
  JointControlLawConfig law;
  TrajectorySpec trajectory;
  ControlLoopConfig loop;  ///< rate, duration, scheduling
  SupervisorLimits limits;
  /// A direct-command run (procedures: actuator identification, sensor calibration): the
  /// actuators are driven by this instead of the control law's command (disabled by default).
  /// The run must last at least direct.duration(); ValveCurrent needs a backend whose
  /// valveCurrentLimit() is above zero (checked when armed), and direct.limit must not exceed
  /// limits.maxValveCurrent (ValveCurrent) or limits.maxForce (Force).
  DirectCommand direct;
  RunChecks checks;  ///< rules of the pre-run checks (design check, run long enough for its move)
  /// Run even when the design check fails (the operator's explicit decision). Stored with the
  /// experiment, so every recorded run says whether it was overridden.
  bool overrideDesignCheck = false;

  /// Every part valid, every sample time of the control law (velocity estimator, PID,
  /// H-inf lead) equal to the loop period 1 / loop.rateHz (relative 1e-9), and a run long enough
  /// for its move: loop.duration >= the trajectory's duration + checks.settleMargin (the
  /// message names both times).
  /// @return false, with every broken rule (field, value, rule) in `error`.
  bool isValid(std::string* error) const;
};

/// Pretty-printed JSON (schema kExperimentSchema). Lossless: doubles are written with
/// round-trip precision; infinities and NaN as the strings "inf", "-inf", "nan" (a NaN, which
/// no valid experiment has, is written so that the reader refuses it by name).
std::string toJson(const Experiment& experiment);

/// Largest experiment JSON accepted (bytes); a full experiment is about 4 kB.
inline constexpr std::size_t kMaxExperimentJsonBytes = 1u << 20;
/// Deepest nesting of objects and arrays accepted in experiment JSON (the format needs 4).
inline constexpr int kMaxExperimentJsonDepth = 16;

/// Parses experiment JSON. Keys left out keep their values in `base` (default: Experiment's
/// defaults; the command line gives the rig's numbers, app::applyRigModel()); unknown keys are
/// errors. Text larger than kMaxExperimentJsonBytes or nested deeper than kMaxExperimentJsonDepth
/// is refused before it is parsed.
/// @throws std::invalid_argument naming the JSON path and the problem, e.g.
///   "experiment.controller.pd.kp: expected a number, got string", for malformed JSON, a wrong
///   schema, wrong types, unknown names or keys, "nan" for a number. The result is not
///   validated: call isValid().
Experiment experimentFromJson(const std::string& text, const Experiment& base = Experiment{});

/// JSON of a result (outcome, trip, jitter, counts, drops, warnings); for reports.
std::string toJson(const ExperimentResult& result);

/// The verdict of the pre-run design check of an experiment (hw/designCheck.h: its law at its
/// loop rate, with its checks).
struct PreRunVerdict {
  bool refused = false;     ///< the design failed and was not overridden: do not arm
  bool overridden = false;  ///< the design failed and overrideDesignCheck is set: arm, and say so
  /// For a refusal "the design check failed: <reason> (override: --override-design-check)";
  /// for an override "design check overridden by the operator: <reason>"; else the passing
  /// verdict with its margins.
  std::string reason;
  SampledLoopCheck design;
};

/// Checks an experiment's design before it is armed. Setup code.
/// @throws std::invalid_argument as checkDesign().
PreRunVerdict preRunCheck(const Experiment& experiment);

/// Runs an experiment on a backend to its end, blocking, without recording: an ExperimentRun
/// (experimentRun.h) armed, started and waited for. A refused arm (design check, handshake, start
/// position) ends with outcome Refused and the reason ("arm refused: ...") in the warning,
/// nothing armed; an overridden design runs with the reason at the head of the warning. Setup
/// code; blocks for the run. (app::ExperimentSession is the same with recording.)
/// @throws std::invalid_argument for an invalid experiment or when rig.name() differs from
///   experiment.backend.
ExperimentResult runExperiment(const Experiment& experiment, RigInterface& rig,
                               Telemetry& telemetry);

}  // namespace rigbench::hw
