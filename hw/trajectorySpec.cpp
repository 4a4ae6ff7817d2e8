#include "hw/trajectorySpec.h"

#include <stdexcept>
#include <string>

#include "core/trajectory/chirp.h"
#include "core/trajectory/linearParabolicBlend.h"
#include "core/trajectory/prbs.h"
#include "core/trajectory/sinusoid.h"
#include "core/trajectory/standardTrajectory.h"
#include "core/trajectory/step.h"

namespace rigbench::hw {

namespace {
constexpr TrajectoryKind kKinds[] = {TrajectoryKind::Standard, TrajectoryKind::ViaPoints,
                                     TrajectoryKind::Step,     TrajectoryKind::Sinusoid,
                                     TrajectoryKind::Chirp,    TrajectoryKind::Prbs};
}  // namespace

const char* toString(TrajectoryKind kind) noexcept {
  switch (kind) {
    case TrajectoryKind::Standard:
      return "standard";
    case TrajectoryKind::ViaPoints:
      return "via_points";
    case TrajectoryKind::Step:
      return "step";
    case TrajectoryKind::Sinusoid:
      return "sinusoid";
    case TrajectoryKind::Chirp:
      return "chirp";
    case TrajectoryKind::Prbs:
      return "prbs";
  }
  return "unknown";
}

bool trajectoryKindFromString(const std::string& name, TrajectoryKind* out) {
  for (TrajectoryKind k : kKinds) {
    if (name == toString(k)) {
      if (out != nullptr) *out = k;
      return true;
    }
  }
  return false;
}

std::unique_ptr<Trajectory> makeTrajectory(const TrajectorySpec& s) {
  try {
    switch (s.kind) {
      case TrajectoryKind::Standard:
        return std::make_unique<LinearParabolicBlend>(standardTrajectory());
      case TrajectoryKind::ViaPoints:
        return std::make_unique<LinearParabolicBlend>(s.times, s.positions, s.acceleration);
      case TrajectoryKind::Step:
        return std::make_unique<Step>(s.stepTime, s.from, s.to, s.duration);
      case TrajectoryKind::Sinusoid:
        return std::make_unique<Sinusoid>(s.offset, s.amplitude, s.frequencyHz, s.phase,
                                          s.duration);
      case TrajectoryKind::Chirp:
        return std::make_unique<Chirp>(
            s.offset, s.amplitude, s.f0Hz, s.f1Hz, s.duration,
            s.logarithmic ? Chirp::Sweep::Logarithmic : Chirp::Sweep::Linear);
      case TrajectoryKind::Prbs:
        return std::make_unique<Prbs>(s.offset, s.amplitude, s.bitPeriod, s.registerLength, s.seed,
                                      s.duration);
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("TrajectorySpec(") + toString(s.kind) +
                                "): " + e.what());
  }
  throw std::invalid_argument("TrajectorySpec.kind = " + std::to_string(static_cast<int>(s.kind)) +
                              ": unknown kind");
}

bool TrajectorySpec::isValid(std::string* error) const {
  if (kind == TrajectoryKind::ViaPoints &&
      (times.size() > kMaxViaPoints || positions.size() > kMaxViaPoints)) {
    if (error != nullptr) {
      *error = "TrajectorySpec(via_points): " + std::to_string(times.size()) + " times and " +
               std::to_string(positions.size()) + " positions, at most " +
               std::to_string(kMaxViaPoints) + " via points";
    }
    return false;
  }
  try {
    makeTrajectory(*this);
  } catch (const std::invalid_argument& e) {
    if (error != nullptr) *error = e.what();
    return false;
  }
  if (error != nullptr) error->clear();
  return true;
}

}  // namespace rigbench::hw
