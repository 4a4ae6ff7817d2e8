#pragma once
/// @file diagnoseCommand.h
/// `rigbench-cli diagnose --on RUN|FILE... [--held-out RUN|FILE...] [--params FILE]
/// [--effects a,b,...] [--jobs N] [--db FILE] --out DIR`: the sim-to-real gap diagnosis
/// (issue 11, docs/diagnosis.md). Writes DIR/diagnosis.json, DIR/report.md with PNG figures and
/// DIR/augmented.toml. Progress on stderr; SIGINT stops cleanly (exit 130). Exit 2 for bad input.

#include <CLI/CLI.hpp>

namespace rigbench::cli {

void addDiagnoseCommand(CLI::App& app);

}  // namespace rigbench::cli
