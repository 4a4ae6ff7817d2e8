#pragma once
/// @file calibrationCommands.h
/// `rigbench-cli calibrate kinematics` (the autonomous kinematic calibration as a recorded run,
/// fitted and, when accepted, stored) and `rigbench-cli calibrations list|show|use|export` (the
/// calibrations of the run database and the one in use). docs/calibration.md.
/// Exit codes: 0 done, 2 bad input, 3 database or rig error, 5 the calibration run did not
/// complete (nothing fitted), 8 the fit was refused (nothing saved; the reasons are printed).

#include <CLI/CLI.hpp>

namespace rigbench::cli {

/// Registers `calibrate` and `calibrations`.
void addCalibrationCommands(CLI::App& app);

}  // namespace rigbench::cli
