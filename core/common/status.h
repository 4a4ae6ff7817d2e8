#pragma once
/// @file status.h
/// Result of a call made from the real-time path. Real-time methods return a Status instead of
/// throwing; setup code may throw.

#include <cstdint>

namespace rigbench {

/// Outcome of one real-time call.
enum class Status : std::uint8_t {
  Ok,            ///< the call did its work
  InvalidInput,  ///< an input was NaN, infinite or out of its documented range; outputs untouched
  Singular,      ///< the kinematics or the allocation is at (or too near) a singular configuration
  Saturated,     ///< the output was clipped to a limit (the result is still usable)
  Error,         ///< any other failure; the caller must go to its safe state
};

/// Short lower-case name of a status, for logs and messages (never allocates).
constexpr const char* toString(Status s) {
  switch (s) {
    case Status::Ok:
      return "ok";
    case Status::InvalidInput:
      return "invalid input";
    case Status::Singular:
      return "singular configuration";
    case Status::Saturated:
      return "saturated";
    case Status::Error:
      return "error";
  }
  return "unknown";
}

}  // namespace rigbench
