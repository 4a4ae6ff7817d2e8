#pragma once
/// @file reproduceCommand.h
/// `rigbench-cli reproduce --out DIR`: runs the experiments behind targets.md in simulation and
/// writes DIR/report.md (ID, what, thesis value, model value, band, pass/miss, and why for every
/// miss), DIR/results.json (one object per target: id, what, value, low, high, pass, note), and a
/// PNG plot with its CSV data per experiment.

#include <CLI/CLI.hpp>

namespace rigbench::cli {

void addReproduceCommand(CLI::App& app);

}  // namespace rigbench::cli
