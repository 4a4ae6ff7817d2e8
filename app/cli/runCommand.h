#pragma once
/// @file runCommand.h
/// `rigbench-cli run`: runs an experiment (a JSON configuration file, and/or flags for the common
/// settings) on a backend, prints progress and, at the end, the outcome, jitter statistics,
/// overruns and drops, and records the run in the database.

#include <CLI/CLI.hpp>

namespace rigbench::cli {

void addRunCommand(CLI::App& app);

}  // namespace rigbench::cli
