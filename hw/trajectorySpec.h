#pragma once
/// @file trajectorySpec.h
/// A trajectory described as a value (kind + parameters), for experiment files, and the factory
/// that builds the core trajectory from it.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/trajectory/trajectory.h"

namespace rigbench::hw {

enum class TrajectoryKind : std::uint8_t {
  Standard,   ///< the standard trajectory of every joint experiment (standardTrajectory.h)
  ViaPoints,  ///< LSPB through times/positions with blend acceleration (linearParabolicBlend.h)
  Step,       ///< step.h: stepTime, from, to, duration
  Sinusoid,   ///< sinusoid.h: offset, amplitude, frequencyHz, phase, duration
  Chirp,      ///< chirp.h: offset, amplitude, f0Hz, f1Hz, duration, logarithmic
  Prbs,       ///< prbs.h: offset, amplitude, bitPeriod, registerLength, seed, duration
};

/// "standard", "via_points", "step", "sinusoid", "chirp", "prbs".
const char* toString(TrajectoryKind kind) noexcept;
/// @return false (out untouched) for an unknown name.
bool trajectoryKindFromString(const std::string& name, TrajectoryKind* out);

/// Most via points a via_points trajectory may have.
inline constexpr std::size_t kMaxViaPoints = 1000;

/// Only the fields of `kind` are used (see TrajectoryKind). Angles in rad, times in s.
struct TrajectorySpec {
  TrajectoryKind kind = TrajectoryKind::Standard;
  std::vector<double> times;      ///< via_points [s], at most kMaxViaPoints
  std::vector<double> positions;  ///< via_points [rad]
  double acceleration = 10.0;     ///< via_points: blend acceleration [rad/s^2]
  double stepTime = 0.0;          ///< step [s]
  double from = 0.0;              ///< step [rad]
  double to = 0.0;                ///< step [rad]
  double offset = 0.0;            ///< sinusoid, chirp, prbs [rad]
  double amplitude = 0.0;         ///< sinusoid, chirp, prbs [rad]
  double frequencyHz = 0.0;       ///< sinusoid [Hz]
  double phase = 0.0;             ///< sinusoid [rad]
  double f0Hz = 0.0;              ///< chirp start frequency [Hz]
  double f1Hz = 0.0;              ///< chirp end frequency [Hz]
  bool logarithmic = false;       ///< chirp: logarithmic (true) or linear sweep
  double bitPeriod = 0.01;        ///< prbs [s]
  int registerLength = 10;        ///< prbs LFSR length n
  std::uint32_t seed = 1;         ///< prbs initial register
  double duration = 1.0;          ///< step, sinusoid, chirp, prbs [s]

  /// Builds the trajectory to find out. @return false with the constructor's message, prefixed
  /// with "TrajectorySpec(<kind>)", in `error`.
  bool isValid(std::string* error) const;
};

/// Builds the core trajectory. Setup code.
/// @throws std::invalid_argument with "TrajectorySpec(<kind>): " and the constructor's message
///   for invalid parameters.
std::unique_ptr<Trajectory> makeTrajectory(const TrajectorySpec& spec);

}  // namespace rigbench::hw
