#pragma once
/// @file databaseCommands.h
/// `rigbench-cli list|show|export|import|annotate|delete`: the run database from the command
/// line. Every command takes `--db PATH`; the default database is
/// $XDG_DATA_HOME/rigbench/runs.sqlite (or ~/.local/share/rigbench/runs.sqlite), created on first
/// use. Exit codes: 0 done, 2 bad input (unknown run, refused file, bad option value),
/// 3 database error, 4 refused by the user (delete not confirmed).

#include <CLI/CLI.hpp>
#include <string>

namespace rigbench::cli {

/// The per-user default database path (XDG base directory specification).
std::string defaultDatabasePath();

/// Registers the database subcommands.
void addDatabaseCommands(CLI::App& app);

}  // namespace rigbench::cli
