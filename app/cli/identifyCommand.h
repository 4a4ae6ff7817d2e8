#pragma once
/// @file identifyCommand.h
/// `rigbench-cli identify actuator|joint|sensors [--out DIR]` on the simulated rig
/// (docs/identification.md):
/// - actuator: locked piston, PRBS on the valve current, ARX order search; then the
///   proportional force loop by random-phase multisines (H1 with coherence). Writes
///   DIR/actuator_arx.json (orders, coefficients, fit %, poles, zeros, every candidate),
///   DIR/actuator_response.csv (identified, linear-block and eq. 2.14 responses relative to DC),
///   DIR/actuator_h1.csv and DIR/forceloop_response.csv (frequency, gain, phase, coherence) and
///   DIR/actuator_summary.json (bandwidths and margins beside targets A3-A5).
/// - joint: the PD joint by multisines: DIR/joint_response.csv (measured and ideal) and
///   DIR/joint_summary.json (J11 deviation, measured and designed bandwidth and margins).
/// - sensors: calibration and valve trim on a simulated rig with the given sensor errors:
///   DIR/sensors.json (each value with its standard uncertainty and the truth it should find).
/// Without --out only the summary is printed. Exit codes: 0 done, 2 invalid input or failure.

#include <CLI/CLI.hpp>

namespace rigbench::cli {

void addIdentifyCommand(CLI::App& app);

}  // namespace rigbench::cli
