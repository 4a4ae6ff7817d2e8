#include "hw/controlTick.h"

#include <cmath>
#include <limits>

namespace rigbench::hw {

void ControlTick::begin(double now, double startTolerance, StartRamp* ramp) noexcept {
  ramp_ = ramp;
  if (ramp_ != nullptr) ramp_->clear();
  supervisor_.beginRun(now);
  first_ = true;
  stale_ = 0;
  wakeLatency_ = std::numeric_limits<double>::quiet_NaN();
  startTolerance_ = startTolerance;
  startRefused_ = false;
  startAngle_ = startTarget_ = std::numeric_limits<double>::quiet_NaN();
}

Trip ControlTick::step(double runTime, double now, std::uint64_t tick, bool paused) noexcept {
  const Status readStatus = rig_.read(&frame_);
  if (readStatus != Status::Ok || !supervisor_.isFresh(frame_)) {
    ++stale_;
    const Trip trip = supervisor_.noFreshFrame(now, tick);
    // Published all the same, so that a consumer sees the gap as a gap, not as missing ticks.
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    TelemetrySample s;
    s.time = runTime;
    s.tick = tick;
    s.desiredAngle = s.desiredVelocity = s.desiredAcceleration = kNaN;
    s.angle = s.velocity = s.torque = kNaN;
    s.forceCommand = s.sensedForce = s.lvdt = s.valveCurrent = s.valveCurrentCommand = {kNaN, kNaN};
    s.paused = paused;
    s.status = readStatus;
    s.fresh = false;
    s.staleTicks = stale_;
    s.wakeLatency = wakeLatency_;
    telemetry_.push(s);
    return trip;
  }
  const bool first = first_;
  if (first_) {
    law_.reset(frame_);
    first_ = false;
  }
  SensorFrame lawFrame = frame_;
  lawFrame.time = runTime;
  law_.hold(paused);  // a pause holds the desired angle at rest (JointControlLaw::hold)
  Status lawStatus = law_.step(lawFrame, &output_);
  if (first && (lawStatus == Status::Ok || lawStatus == Status::Saturated)) {
    // Where the arm is against where the trajectory starts (the law's desired angle now).
    startAngle_ = output_.angle;
    startTarget_ = output_.desired.position;
    if (!(std::fabs(startAngle_ - startTarget_) <= startTolerance_)) {
      if (ramp_ == nullptr || !std::isfinite(startAngle_)) {
        startRefused_ = true;
        rig_.safeState();
        return Trip{};
      }
      // Move there slowly: the ramp starts where the arm is, the law starts again on it.
      ramp_->begin(startAngle_);
      law_.reset(frame_);
      lawStatus = law_.step(lawFrame, &output_);
    }
  }
  if (direct_ != nullptr) {
    // A direct-command run: the law's output is kept for the supervisor's motion checks, its
    // command replaced (and no force is clipped by the law, so no saturation either).
    direct_->command(runTime, &output_.command);
    output_.saturated = false;
  }
  Trip trip = supervisor_.check(frame_, output_, lawStatus, now, tick);
  if (!trip.tripped()) {
    const Status writeStatus = rig_.write(output_.command);
    if (writeStatus != Status::Ok) {
      Trip failure;
      failure.what = TripReason::BackendFailure;
      failure.signal = toString(writeStatus);
      failure.time = now;
      failure.tick = tick;
      supervisor_.trip(failure);
      trip = supervisor_.lastTrip();
    }
  }

  TelemetrySample s;
  s.time = runTime;
  s.tick = tick;
  s.desiredAngle = output_.desired.position;
  s.desiredVelocity = output_.desired.velocity;
  s.desiredAcceleration = output_.desired.acceleration;
  s.angle = output_.angle;
  s.velocity = output_.velocity;
  s.torque = output_.torque;
  // After a trip the rig holds its safe state, not this tick's command.
  s.forceCommand = trip.tripped() ? std::array<double, 2>{0.0, 0.0} : output_.command.force;
  s.sensedForce = frame_.force;
  s.lvdt = frame_.lvdt;
  s.valveCurrent = frame_.valveCurrent;
  if (output_.command.mode == CommandMode::ValveCurrent) {
    s.valveCurrentCommand =
        trip.tripped() ? std::array<double, 2>{0.0, 0.0} : output_.command.valveCurrent;
  } else {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
    s.valveCurrentCommand = {kNaN, kNaN};
  }
  s.contact = output_.contact;
  s.saturated = output_.saturated;
  s.paused = paused;
  s.status = lawStatus;
  s.staleTicks = stale_;
  s.wakeLatency = wakeLatency_;
  telemetry_.push(s);
  return trip;
}

}  // namespace rigbench::hw
