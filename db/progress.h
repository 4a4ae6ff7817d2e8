#pragma once
/// @file progress.h
/// Progress reports and cancellation for long database operations (exports of long runs).

#include <functional>
#include <stdexcept>
#include <string>

namespace rigbench::db {

/// Called now and then with the fraction done, in [0, 1], non-decreasing; returning false asks
/// the operation to stop (it then throws Cancelled and leaves nothing half-written behind).
using Progress = std::function<bool(double fraction)>;

/// Thrown when a Progress callback asked an operation to stop.
class Cancelled : public std::runtime_error {
 public:
  explicit Cancelled(const std::string& what) : std::runtime_error(what + ": cancelled") {}
};

/// Reports `fraction` to `progress` (if any). @throws Cancelled naming `operation` when asked to.
inline void reportProgress(const Progress& progress, double fraction, const char* operation) {
  if (progress && !progress(fraction)) throw Cancelled(operation);
}

}  // namespace rigbench::db
