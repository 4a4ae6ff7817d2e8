#pragma once
/// @file runReplay.h
/// Replaying a recorded run through the simulator (issue 11, step 1): closed loop from the logged
/// reference with the logged controller, started at the measured angle of the first sample; and
/// a re-initialised replay that restarts the simulator from the measured angle every window, so
/// that a drift does not smear a local gap over the whole run. Setup code: allocates, throws.

#include <map>
#include <string>
#include <vector>

#include "sim/diagnosis/recordedRun.h"
#include "sim/jointConfig.h"
#include "sim/replay.h"

namespace rigbench::diagnosis {

/// Channels by rig-log column name, one value per control sample.
using ChannelMap = std::map<std::string, std::vector<double>>;

/// The channels of a replay under their rig-log names (gamma, lvdt1, lvdt2, fs1, fs2, f1_cmd,
/// f2_cmd, tau_cmd, i1, i2, contact).
ChannelMap rigLogChannels(const sim::RigLogSamples& samples);

/// Closed-loop replay of the first `samples` rows of `run` (all when 0 or more than the run has)
/// with `config` (already configForRun()), from rest at run.initialAngle.
/// @throws std::invalid_argument for an invalid configuration.
ChannelMap replayRun(const sim::JointSimulatorConfig& config, const RecordedRun& run,
                     std::size_t samples = 0);

/// Re-initialised replay: the run cut in windows of `windowSeconds` (0.05..5 s); for each, the
/// simulator starts at rest at the measured angle `leadInSeconds` (>= 0) before the window (or at
/// the run's start) and runs the logged reference to the window's end; the window's samples are
/// kept. The simulator cannot be started moving (the hidden actuator states are not measured),
/// so the lead-in lets the restart transient decay before the window is compared.
/// @throws std::invalid_argument for a window outside its range or a negative lead-in.
ChannelMap reinitialisedReplay(const sim::JointSimulatorConfig& config, const RecordedRun& run,
                               double windowSeconds, double leadInSeconds);

}  // namespace rigbench::diagnosis
