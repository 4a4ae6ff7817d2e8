#include "hw/safetySupervisor.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench::hw {

bool SupervisorLimits::isValid(std::string* error) const {
  Validator v("SupervisorLimits");
  v.positive("maxForce", maxForce)
      .positive("maxValveCurrent", maxValveCurrent)
      .finite("minLvdt", minLvdt)
      .finite("maxLvdt", maxLvdt)
      .require(minLvdt < maxLvdt, "minLvdt", minLvdt, "must be < maxLvdt")
      .finite("minAngle", minAngle)
      .finite("maxAngle", maxAngle)
      .require(minAngle < maxAngle, "minAngle", minAngle, "must be < maxAngle")
      .positive("maxVelocity", maxVelocity)
      .positive("lvdtFullScale", lvdtFullScale)
      .require(!(lvdtFullScale < std::fabs(minLvdt)) && !(lvdtFullScale < std::fabs(maxLvdt)),
               "lvdtFullScale", lvdtFullScale, "must be >= |minLvdt| and >= |maxLvdt|")
      .positive("forceFullScale", forceFullScale)
      .require(!(forceFullScale < maxForce), "forceFullScale", forceFullScale,
               "must be >= maxForce")
      .require(frozenSamples == 0 || frozenSamples >= 2, "frozenSamples", frozenSamples,
               "must be 0 (off) or >= 2")
      .nonNegative("frozenLvdtMotion", frozenLvdtMotion)
      .nonNegative("frozenForceMotion", frozenForceMotion)
      .nonNegative("frozenCurrentMotion", frozenCurrentMotion)
      .positive("watchdogTimeout", watchdogTimeout)
      .positive("linkStartupGrace", linkStartupGrace);
  // A detector's limit may be +inf (off); its times must be finite.
  const auto limitOrOff = [&v](const char* field, double value) {
    v.require(value > 0.0 && !std::isnan(value), field, value, "must be > 0 (inf: off)");
  };
  limitOrOff("maxSaturationTime", maxSaturationTime);
  v.positive("oscillationCornerHz", oscillationCornerHz);
  limitOrOff("oscillationAmplitude", oscillationAmplitude);
  v.require(oscillationSwings >= 2 && oscillationSwings <= 32, "oscillationSwings",
            oscillationSwings, "must lie in [2, 32]")
      .positive("oscillationTime", oscillationTime);
  limitOrOff("maxTrackingError", maxTrackingError);
  v.positive("trackingErrorTime", trackingErrorTime);
  return v.report(error);
}

const char* toString(TripReason reason) noexcept {
  switch (reason) {
    case TripReason::None:
      return "none";
    case TripReason::EmergencyStop:
      return "emergency_stop";
    case TripReason::SensorNotFinite:
      return "sensor_not_finite";
    case TripReason::SensorOutOfRange:
      return "sensor_out_of_range";
    case TripReason::SensorFrozen:
      return "sensor_frozen";
    case TripReason::CommunicationLost:
      return "communication_lost";
    case TripReason::ForceLimit:
      return "force_limit";
    case TripReason::ValveCurrentLimit:
      return "valve_current_limit";
    case TripReason::StrokeLimit:
      return "stroke_limit";
    case TripReason::AngleLimit:
      return "angle_limit";
    case TripReason::VelocityLimit:
      return "velocity_limit";
    case TripReason::ControlLawFailure:
      return "control_law_failure";
    case TripReason::BackendFailure:
      return "backend_failure";
    case TripReason::ForceSaturation:
      return "force_saturation";
    case TripReason::Oscillation:
      return "oscillation";
    case TripReason::TrackingError:
      return "tracking_error";
    case TripReason::RecordingFailed:
      return "recording_failed";
  }
  return "unknown";
}

std::string describe(const Trip& trip) {
  if (!trip.tripped()) return "not tripped";
  std::ostringstream out;
  out << trip.name() << ": " << trip.signal;
  if (trip.actuator != 0) out << ' ' << trip.actuator;
  out << " = " << trip.value;
  if (!std::isnan(trip.limit)) out << " (limit " << trip.limit << ')';
  out << " at t = " << trip.time << " s, tick " << trip.tick;
  return out.str();
}

namespace {
const SupervisorLimits& validated(const SupervisorLimits& limits) {
  std::string error;
  if (!limits.isValid(&error)) throw std::invalid_argument(error);
  return limits;
}

constexpr double kPi = 3.14159265358979323846;

// A frozen channel repeats its reading bit for bit (a stuck ADC word, a held NaN); == would miss
// the NaN and take -0.0 for 0.0.
bool sameBits(double a, double b) noexcept {
  std::uint64_t ua = 0;
  std::uint64_t ub = 0;
  std::memcpy(&ua, &a, sizeof a);
  std::memcpy(&ub, &b, sizeof b);
  return ua == ub;
}

Trip make(TripReason what, const char* signal, int actuator, double value, double limit, double now,
          std::uint64_t tick) noexcept {
  Trip t;
  t.what = what;
  t.signal = signal;
  t.actuator = actuator;
  t.value = value;
  t.limit = limit;
  t.time = now;
  t.tick = tick;
  return t;
}
}  // namespace

SafetySupervisor::SafetySupervisor(const SupervisorLimits& limits, RigInterface& rig)
    : limits_(validated(limits)), rig_(rig) {}

Status SafetySupervisor::arm() {
  if (tripped() || emergencyStopRequested()) return Status::Error;
  return rig_.arm();
}

Status SafetySupervisor::disarm() noexcept { return rig_.disarm(); }

void SafetySupervisor::acknowledge() noexcept {
  emergencyStop_.store(false, std::memory_order_release);
  recordingFailed_.store(false, std::memory_order_release);
  latched_.store(false, std::memory_order_release);
}

void SafetySupervisor::beginRun(double now) noexcept {
  haveFrame_ = false;
  lastSequence_ = 0;
  lastFreshTime_ = now;
  previousReading_.fill(0.0);
  frozenCount_.fill(0);
  stretchOtherLvdt_.fill(0.0);
  stretchCommand_.fill({0.0, 0.0});
  previousCommand_.fill(0.0);
  stretchCurrent_.fill({0.0, 0.0});
  previousCurrent_.fill(0.0);
  runStart_ = now;
  haveDynamics_ = false;
  lastCheck_ = now;
  saturatedFor_ = previousError_ = highPassed_ = swingPeak_ = trackingFor_ = 0.0;
  swingSide_ = swingCount_ = swingNext_ = 0;
}

bool SafetySupervisor::isFresh(const SensorFrame& frame) const noexcept {
  return !haveFrame_ || frame.sequence > lastSequence_;
}

void SafetySupervisor::trip(const Trip& t) noexcept {
  rig_.safeState();
  if (!latched_.load(std::memory_order_acquire)) {
    last_ = t;
    ++tripCount_;
    latched_.store(true, std::memory_order_release);
  }
}

Trip SafetySupervisor::raise(const Trip& t) noexcept {
  trip(t);
  return last_;
}

Trip SafetySupervisor::noFreshFrame(double now, std::uint64_t tick) noexcept {
  if (tripped()) return last_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (emergencyStopRequested()) {
    return raise(make(TripReason::EmergencyStop, "operator", 0, nan, nan, now, tick));
  }
  if (recordingFailed_.load(std::memory_order_acquire)) {
    return raise(make(TripReason::RecordingFailed, "recorder", 0, nan, nan, now, tick));
  }
  const double silence = now - lastFreshTime_;
  // The start-up grace: a longer silence is allowed while the link's stream settles.
  const double timeout = now - runStart_ < limits_.linkStartupGrace
                             ? std::max(limits_.watchdogTimeout, limits_.linkStartupGrace)
                             : limits_.watchdogTimeout;
  if (silence > timeout) {
    return raise(make(TripReason::CommunicationLost, "frame", 0, silence, timeout, now, tick));
  }
  return Trip{};
}

std::array<double, 2> SafetySupervisor::commandedCurrent(const JointControlOutput& out) noexcept {
  return out.command.mode == CommandMode::ValveCurrent ? out.command.valveCurrent
                                                       : std::array<double, 2>{0.0, 0.0};
}

bool SafetySupervisor::motionEvidence(std::size_t c, const std::array<double, 4>& reading,
                                      const JointControlOutput& out) const noexcept {
  if (c >= 2) {  // load cell c - 2: its own force command has moved
    const std::size_t k = c - 2;
    // In valve-current mode the force command stays 0: the commanded current is the evidence.
    return std::fabs(previousCommand_[k] - stretchCommand_[c][k]) > limits_.frozenForceMotion ||
           std::fabs(previousCurrent_[k] - stretchCurrent_[c][k]) > limits_.frozenCurrentMotion;
  }
  const std::size_t other = 1 - c;
  const double otherMotion = std::fabs(reading[other] - stretchOtherLvdt_[c]);
  const auto i = static_cast<Eigen::Index>(c), o = static_cast<Eigen::Index>(other);
  // Expected motion of actuator i: |J_i / J_other| times the other's motion, the ratio capped at
  // 1. Near the other's singularity its length changes to second order (J_other -> 0), so a
  // change there still means at least as much motion here, not an unbounded amount.
  const double ji = std::fabs(out.jacobian(i)), jo = std::fabs(out.jacobian(o));
  const double mapped = otherMotion * (ji < jo ? ji / jo : 1.0);
  return mapped > limits_.frozenLvdtMotion;
}

Trip SafetySupervisor::sensorSanity(const SensorFrame& f, const JointControlOutput& out, double now,
                                    std::uint64_t tick) noexcept {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (!std::isfinite(f.time)) {
    return make(TripReason::SensorNotFinite, "time", 0, f.time, nan, now, tick);
  }
  for (int i = 0; i < 2; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (!std::isfinite(f.lvdt[k])) {
      return make(TripReason::SensorNotFinite, "lvdt", i + 1, f.lvdt[k], nan, now, tick);
    }
    if (!std::isfinite(f.force[k])) {
      return make(TripReason::SensorNotFinite, "load-cell force", i + 1, f.force[k], nan, now,
                  tick);
    }
    // NaN means "not measured" for these two; infinity is a fault.
    if (std::isinf(f.valveCurrent[k])) {
      return make(TripReason::SensorNotFinite, "valve current", i + 1, f.valveCurrent[k], nan, now,
                  tick);
    }
    if (std::isinf(f.lvdtVelocity[k])) {
      return make(TripReason::SensorNotFinite, "lvdt velocity", i + 1, f.lvdtVelocity[k], nan, now,
                  tick);
    }
  }
  for (int i = 0; i < 2; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (std::fabs(f.lvdt[k]) > limits_.lvdtFullScale) {
      return make(TripReason::SensorOutOfRange, "lvdt", i + 1, f.lvdt[k], limits_.lvdtFullScale,
                  now, tick);
    }
    if (std::fabs(f.force[k]) > limits_.forceFullScale) {
      return make(TripReason::SensorOutOfRange, "load-cell force", i + 1, f.force[k],
                  limits_.forceFullScale, now, tick);
    }
  }
  if (limits_.frozenSamples > 0) {
    const std::array<double, 4> reading{f.lvdt[0], f.lvdt[1], f.force[0], f.force[1]};
    for (std::size_t c = 0; c < reading.size(); ++c) {
      if (!haveFrame_ || !sameBits(reading[c], previousReading_[c])) {
        // A new stretch begins: remember what the other evidence was at its start.
        frozenCount_[c] = 0;
        stretchOtherLvdt_[c] = c < 2 ? reading[1 - c] : 0.0;
        stretchCommand_[c] = previousCommand_;
        // At a run's first frame nothing was commanded before: the current held from the start
        // (the trim) is no motion.
        stretchCurrent_[c] = haveFrame_ ? previousCurrent_ : commandedCurrent(out);
      } else if (motionEvidence(c, reading, out)) {
        ++frozenCount_[c];
      }
      if (frozenCount_[c] >= limits_.frozenSamples) {
        return make(TripReason::SensorFrozen, c < 2 ? "lvdt" : "load-cell force",
                    static_cast<int>(c % 2) + 1, frozenCount_[c], limits_.frozenSamples, now, tick);
      }
    }
  }
  return Trip{};
}

Trip SafetySupervisor::limitChecks(const SensorFrame& f, const JointControlOutput& out,
                                   Status lawStatus, double now, std::uint64_t tick) noexcept {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int i = 0; i < 2; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (f.lvdt[k] < limits_.minLvdt) {
      return make(TripReason::StrokeLimit, "lvdt", i + 1, f.lvdt[k], limits_.minLvdt, now, tick);
    }
    if (f.lvdt[k] > limits_.maxLvdt) {
      return make(TripReason::StrokeLimit, "lvdt", i + 1, f.lvdt[k], limits_.maxLvdt, now, tick);
    }
  }
  for (int i = 0; i < 2; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (std::fabs(f.force[k]) > limits_.maxForce) {
      return make(TripReason::ForceLimit, "load-cell force", i + 1, f.force[k], limits_.maxForce,
                  now, tick);
    }
  }
  for (int i = 0; i < 2; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (std::fabs(f.valveCurrent[k]) > limits_.maxValveCurrent) {  // false for NaN
      return make(TripReason::ValveCurrentLimit, "valve current", i + 1, f.valveCurrent[k],
                  limits_.maxValveCurrent, now, tick);
    }
  }
  if (lawStatus != Status::Ok && lawStatus != Status::Saturated) {
    return make(TripReason::ControlLawFailure, toString(lawStatus), 0, nan, nan, now, tick);
  }
  if (!(out.angle >= limits_.minAngle)) {
    return make(TripReason::AngleLimit, "joint angle", 0, out.angle, limits_.minAngle, now, tick);
  }
  if (!(out.angle <= limits_.maxAngle)) {
    return make(TripReason::AngleLimit, "joint angle", 0, out.angle, limits_.maxAngle, now, tick);
  }
  if (!(std::fabs(out.velocity) <= limits_.maxVelocity)) {
    return make(TripReason::VelocityLimit, "joint velocity", 0, out.velocity, limits_.maxVelocity,
                now, tick);
  }
  for (int i = 0; i < 2; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (!(std::fabs(out.command.force[k]) <= limits_.maxForce)) {
      return make(TripReason::ForceLimit, "force command", i + 1, out.command.force[k],
                  limits_.maxForce, now, tick);
    }
    if (out.command.mode == CommandMode::ValveCurrent &&
        !(std::fabs(out.command.valveCurrent[k]) <= limits_.maxValveCurrent)) {
      return make(TripReason::ValveCurrentLimit, "valve current command", i + 1,
                  out.command.valveCurrent[k], limits_.maxValveCurrent, now, tick);
    }
  }
  return Trip{};
}

Trip SafetySupervisor::dynamicChecks(const JointControlOutput& out, double now,
                                     std::uint64_t tick) noexcept {
  const double error = out.desired.position - out.angle;
  if (!haveDynamics_) {  // the first checked tick: history starts here
    haveDynamics_ = true;
    lastCheck_ = now;
    previousError_ = error;
    return Trip{};
  }
  const double dt = std::max(0.0, now - lastCheck_);
  lastCheck_ = now;

  // Sustained saturation: a clock up while clipped, down while not.
  saturatedFor_ = out.saturated ? saturatedFor_ + dt : std::max(0.0, saturatedFor_ - dt);
  if (saturatedFor_ > limits_.maxSaturationTime) {
    const int actuator = std::fabs(out.command.force[1]) > std::fabs(out.command.force[0]) ? 2 : 1;
    return make(TripReason::ForceSaturation, "saturated time", actuator, saturatedFor_,
                limits_.maxSaturationTime, now, tick);
  }

  // Oscillation: first-order high-pass y_k = a (y_{k-1} + e_k - e_{k-1}), a = tau / (tau + dt),
  // tau = 1 / (2 pi fc); then swings of y across the hysteresis band +-oscillationAmplitude.
  const bool tracking = !out.contact;  // after contact the law regulates force
  const double tau = 1.0 / (2.0 * kPi * limits_.oscillationCornerHz);
  const double a = tau / (tau + dt);
  highPassed_ = a * (highPassed_ + error - previousError_);
  previousError_ = error;
  swingPeak_ = std::max(swingPeak_, std::fabs(highPassed_));
  const double band = limits_.oscillationAmplitude;
  const int side = highPassed_ > band ? 1 : highPassed_ < -band ? -1 : 0;
  if (!tracking) {
    swingSide_ = swingCount_ = 0;
  } else if (side != 0 && side != swingSide_) {
    if (swingSide_ != 0) {  // from one side of the band to the other: a swing
      swingTimes_[static_cast<std::size_t>(swingNext_)] = now;
      swingPeaks_[static_cast<std::size_t>(swingNext_)] = swingPeak_;
      swingNext_ = (swingNext_ + 1) % kMaxSwings;
      swingCount_ = std::min(swingCount_ + 1, kMaxSwings);
      const int n = limits_.oscillationSwings;
      if (swingCount_ >= n) {
        // The n-th newest swing and the peak over the n swings.
        double peak = 0.0;
        int oldest = swingNext_;
        for (int i = 1; i <= n; ++i) {
          oldest = (swingNext_ - i + kMaxSwings) % kMaxSwings;
          peak = std::max(peak, swingPeaks_[static_cast<std::size_t>(oldest)]);
        }
        if (now - swingTimes_[static_cast<std::size_t>(oldest)] <= limits_.oscillationTime) {
          return make(TripReason::Oscillation, "high-passed tracking error", 0, peak, band, now,
                      tick);
        }
      }
    }
    swingSide_ = side;
    swingPeak_ = std::fabs(highPassed_);
  }

  // Tracking error beyond its limit for trackingErrorTime.
  trackingFor_ = tracking && std::fabs(error) > limits_.maxTrackingError ? trackingFor_ + dt : 0.0;
  if (trackingFor_ >= limits_.trackingErrorTime) {
    return make(TripReason::TrackingError, "tracking error", 0, error, limits_.maxTrackingError,
                now, tick);
  }
  return Trip{};
}

Trip SafetySupervisor::check(const SensorFrame& frame, const JointControlOutput& output,
                             Status lawStatus, double now, std::uint64_t tick) noexcept {
  if (tripped()) return last_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (emergencyStopRequested()) {
    return raise(make(TripReason::EmergencyStop, "operator", 0, nan, nan, now, tick));
  }
  if (recordingFailed_.load(std::memory_order_acquire)) {
    return raise(make(TripReason::RecordingFailed, "recorder", 0, nan, nan, now, tick));
  }
  Trip t = sensorSanity(frame, output, now, tick);
  if (!t.tripped()) t = limitChecks(frame, output, lawStatus, now, tick);
  if (!t.tripped()) t = dynamicChecks(output, now, tick);

  // History for the next tick: the watchdog and the frozen-sensor references.
  haveFrame_ = true;
  lastSequence_ = frame.sequence;
  lastFreshTime_ = now;
  previousReading_ = {frame.lvdt[0], frame.lvdt[1], frame.force[0], frame.force[1]};
  previousCommand_ = output.command.force;
  previousCurrent_ = commandedCurrent(output);

  if (t.tripped()) return raise(t);
  return t;
}

}  // namespace rigbench::hw
