#pragma once
/// @file commandSupport.h
/// What rigbench-cli's database and calibration commands share: the documented exit codes
/// (docs/workbench.md, "Exit codes"), the database path with its folder made, and the guard that
/// turns a command body's exception into its message and exit code.

#include <exception>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

#include "db/runDatabase.h"

namespace rigbench::cli {

constexpr int kOk = 0;
constexpr int kBadInput = 2;
constexpr int kDatabaseError = 3;
constexpr int kRefused = 4;
constexpr int kRunFailed = 5;
constexpr int kFitRefused = 8;

/// `requested`, or the default database when empty; its folder is created if missing.
inline std::string preparedDatabasePath(const std::string& requested) {
  const std::string path = requested.empty() ? db::defaultDatabasePath() : requested;
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  return path;
}

/// Prints "rigbench-cli <command>: <what>" on stderr. @return code.
inline int commandFailed(const char* command, const std::exception& e, int code) {
  std::cerr << "rigbench-cli " << command << ": " << e.what() << "\n";
  return code;
}

/// Runs a command body, mapping its exceptions to exit codes with a message naming the command:
/// `Special` to `specialCode`, std::invalid_argument and std::out_of_range to kBadInput, any
/// other std::exception to kDatabaseError. @return the body's code, or that of its exception.
template <typename Special, int specialCode, typename Body>
int guardedCommand(const char* command, Body body) {
  try {
    return body();
  } catch (const Special& e) {
    return commandFailed(command, e, specialCode);
  } catch (const std::invalid_argument& e) {
    return commandFailed(command, e, kBadInput);
  } catch (const std::out_of_range& e) {
    return commandFailed(command, e, kBadInput);
  } catch (const std::exception& e) {
    return commandFailed(command, e, kDatabaseError);
  }
}

}  // namespace rigbench::cli
