#pragma once
/// @file nominalParameterFile.h
/// The nominal model a diagnosis is given, read once: the rig file's text and the simulator's
/// configuration parsed from that text by the loader the simulator and the CLI use
/// (sim::parseJointSimulatorConfig). The augmented model is written from the same text, so the
/// file is not read again (and a file changed meanwhile cannot mix into the result). Setup code.

#include <string>

#include "sim/jointConfig.h"

namespace rigbench::diagnosis {

struct NominalParameterFile {
  std::string path;  ///< the file read (messages, the report's header)
  std::string text;  ///< its text, as validated
  sim::JointSimulatorConfig config;
};

/// Reads and validates the rig file at `path` once (empty: sim::defaultRigFile()).
/// @throws std::invalid_argument with the loader's message (naming the file and the key, or a
///   directory, device or missing file as such).
NominalParameterFile loadNominalParameterFile(const std::string& path);

}  // namespace rigbench::diagnosis
