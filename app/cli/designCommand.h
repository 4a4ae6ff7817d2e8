#pragma once
/// @file designCommand.h
/// `rigbench-cli design`: the thesis's controller designs (PD, robust PID for several inertia
/// estimates, H-infinity lead) with their gains, C(s), C(z) and loop analysis, as text or JSON.

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace rigbench::cli {

struct DesignOptions {
  std::string parameterFile;              ///< rig.toml; empty: the shipped default
  double inertia = 0.0;                   ///< true inertia I; 0: from the parameter file
  double sampleTime = 1e-3;               ///< [s]
  double pdKp = 632.0, pdKd = 35.7;       ///< published PD gains
  double pdOmegaN = 25.0, pdZeta = 0.71;  ///< PD design inputs (reported next to the gains)
  double pidKp = 118.4, pidKd = 18.85, pidKi = 248.1;  ///< published PID gains (eq. 5.39)
  double pidInnerKp = 25.3, pidInnerKd = 7.14;         ///< PID design inputs (reported)
  double pidRobustPole = -6.283185307179586;           ///< triple real pole [rad/s]
  double omegaA = 15.0;
  std::vector<double> inertiaEstimates{0.71, 0.36, 0.2};   ///< PID analysed at each
  std::vector<double> frequencies{0.1, 1.0, 10.0, 100.0};  ///< |S| reported at these [rad/s]
  bool json = false;
};

/// Registers the subcommand; the callback prints to stdout and returns through exit codes.
void addDesignCommand(CLI::App& app);

/// Runs the report. @return process exit code (0 ok, 2 invalid input, with a message on stderr).
int runDesign(const DesignOptions& options);

}  // namespace rigbench::cli
