#pragma once
/// @file augmentedParameters.h
/// The augmented model as a parameter file: the nominal rig.toml with the diagnosed effects
/// switched on at their fitted values (and any nominal refit applied), which
/// sim::loadJointSimulatorConfig, the emulator and `rigbench-cli reproduce --params` read as
/// they read rig.toml. Setup code.

#include <map>
#include <string>
#include <vector>

#include "sim/actuator.h"
#include "sim/diagnosis/nominalParameterFile.h"

namespace rigbench::diagnosis {

/// Writes the nominal file's text (as read and validated once, `nominal`) with, for each effect of
/// `effects`, [effects.<name>] enabled = true and every "<name>.<key>" of `parameters` set
/// ("lvdtOffset[1]" sets that element of the array); "nominal.inertia" sets [joint] inertia,
/// "nominal.valveGain" [actuator.valve] gain, "nominal.dampingScale" scales [actuator.damping]
/// amplitudes, "nominal.forceLoopGain" sets [actuator.controller] leadLagGain (runLoop lead-lag) or
/// kf (proportional). `header` lines are written first as comments. The file's own comments are not
/// kept (toml++ rewrites it).
/// @throws std::invalid_argument naming the file and key (unparsable text, unknown key);
///   std::runtime_error when the output cannot be written.
void writeAugmentedParameterFile(const NominalParameterFile& nominal,
                                 const std::vector<std::string>& effects,
                                 const std::map<std::string, double>& parameters,
                                 sim::ForceLoop runLoop, const std::vector<std::string>& header,
                                 const std::string& outPath);

}  // namespace rigbench::diagnosis
