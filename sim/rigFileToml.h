#pragma once
/// @file rigFileToml.h
/// Inside the sim layer: the rig parameter file as a TOML document, read once per load by the
/// actuator and joint readers (sim/actuatorConfig.h, sim/jointConfig.h). Setup code; throws.

#include <string>

#include <toml++/toml.h>

#include "sim/actuatorConfig.h"

namespace rigbench::sim {

/// Parses rig-file text and checks `schema = "rigbench-rig/1"` (kRigFileSchema).
/// @throws std::invalid_argument "rig file <source>: <syntax error> at line N", or naming the
///   schema found and the one expected.
toml::table parseRigToml(const std::string& text, const std::string& sourceName);

/// The [actuator...] tables of a parsed rig file; `path` names the file in messages.
/// @throws std::invalid_argument as loadActuatorConfig().
ActuatorConfig parseActuatorConfig(const toml::table& root, const std::string& path);

/// A TOML value for a message: its text (cut at 40 characters) and its type, "2.5
/// (floating-point)".
std::string describeTomlValue(const toml::node& node);

}  // namespace rigbench::sim
