#pragma once
/// @file databaseCommands.h
/// `rigbench-cli list|show|export|import|annotate|delete`: the run database from the command
/// line. Every command takes `--db PATH`; the default database is
/// db::defaultDatabasePath() ($XDG_DATA_HOME/rigbench/runs.db), created on first
/// use. Exit codes: 0 done, 2 bad input (unknown run, refused file, bad option value),
/// 3 database error, 4 refused by the user (delete not confirmed).

#include <string>

#include <CLI/CLI.hpp>

namespace rigbench::cli {

/// Registers the database subcommands.
void addDatabaseCommands(CLI::App& app);

}  // namespace rigbench::cli
