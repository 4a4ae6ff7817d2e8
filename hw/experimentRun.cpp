#include "hw/experimentRun.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "hw/networkedRig.h"
#include "hw/trajectorySpec.h"

namespace rigbench::hw {

namespace {

std::string formatNumber(double v, int precision) {
  std::ostringstream out;
  out.precision(precision);
  out << v;
  return out.str();
}

}  // namespace

ExperimentRun::ExperimentRun(Experiment experiment, RigInterface& rig, Telemetry& telemetry)
    : experiment_(std::move(experiment)), rig_(rig), telemetry_(telemetry) {}

ExperimentRun::~ExperimentRun() {
  if (started_ && loop_->running()) {
    loop_->abort();
    try {
      loop_->wait();
    } catch (...) {
      // A destructor cannot report; the loop's own destructor joins its thread.
    }
  }
}

void ExperimentRun::release() noexcept {
  loop_.reset();
  direct_.reset();
  retune_.reset();
  supervisor_.reset();
  law_.reset();
  ramp_.reset();
  trajectory_.reset();
  started_ = false;
}

bool ExperimentRun::arm() {
  if (loop_ || started_) throw std::logic_error("ExperimentRun::arm: armed already");
  refusal_.clear();
  overrideNote_.clear();
  startOffered_ = false;
  std::string error;
  if (!experiment_.isValid(&error)) throw std::invalid_argument(error);
  if (experiment_.backend != rig_.name()) {
    throw std::invalid_argument("Experiment.backend = '" + experiment_.backend +
                                "': the rig given is '" + rig_.name() + "'");
  }
  auto refuse = [this](const std::string& reason) {
    release();
    refusal_ = "arm refused: " + reason;
    return false;
  };
  // The sampled loop must be stable with a crossover the loop rate supports (hw/designCheck.h).
  const PreRunVerdict verdict = preRunCheck(experiment_);
  if (verdict.refused) return refuse(verdict.reason);
  if (verdict.overridden) overrideNote_ = verdict.reason;
  // Armed only when the rig answered and its state is known (a networked rig's handshake).
  SensorFrame state;
  if (linkHandshake(rig_, &error, &state) != Status::Ok) return refuse(error);
  // Valve currents only where the backend can command them (known after the handshake).
  if (experiment_.direct.enabled && experiment_.direct.mode == CommandMode::ValveCurrent &&
      !(rig_.valveCurrentLimit() > 0.0)) {
    return refuse("the run commands valve currents directly, and " + rig_.valveCurrentMissing());
  }
  trajectory_ = makeTrajectory(experiment_.trajectory);
  ramp_ = std::make_unique<StartRamp>(*trajectory_, experiment_.loop.moveToStartVelocity);
  law_ = std::make_unique<JointControlLaw>(experiment_.law, *ramp_);
  if (state.sequence > 0 && !experiment_.loop.moveToStart) {
    // Where is the arm, before anything is energised? (The law starts afresh at the run's first
    // frame.)
    law_->reset(state);
    JointControlOutput at;
    law_->step(state, &at);
    const double start = trajectory_->sample(0.0).position;
    const double tolerance = experiment_.loop.startTolerance;
    if (std::isfinite(at.angle) && !(std::fabs(at.angle - start) <= tolerance)) {
      refuse("the arm is at " + formatNumber(at.angle, 4) + " rad, " +
             formatNumber(std::fabs(at.angle - start), 4) + " rad from the trajectory's start " +
             formatNumber(start, 4) +
             " rad (tolerance loop.startTolerance = " + formatNumber(tolerance, 4) +
             " rad): tick \"move to start\" (--move-to-start) to move it there first at up to " +
             formatNumber(experiment_.loop.moveToStartVelocity, 4) + " rad/s, then arm again");
      startOffered_ = true;
      return false;
    }
  }
  supervisor_ = std::make_unique<SafetySupervisor>(experiment_.limits, rig_);
  loop_ = std::make_unique<ControlLoop>(experiment_.loop, *law_, *supervisor_, rig_, telemetry_);
  loop_->attachStartRamp(ramp_.get());  // used when loop.moveToStart is set
  if (experiment_.direct.enabled) {
    direct_ = std::make_unique<DirectCommandSource>(experiment_.direct);
    loop_->attachDirectCommand(direct_.get());
  }
  if (retuneWanted_) {
    retune_ = std::make_unique<RetuneChannel>(experiment_.law);
    loop_->attachRetuneChannel(retune_.get());
  }
  return true;
}

std::string ExperimentRun::start() {
  if (!loop_ || started_) throw std::logic_error("ExperimentRun::start: arm first, then start");
  const std::string warning = loop_->start();
  started_ = true;
  return warning;
}

ExperimentResult ExperimentRun::wait() {
  if (!started_) throw std::logic_error("ExperimentRun::wait: no started run");
  ExperimentResult result = loop_->wait();
  if (!overrideNote_.empty()) {
    result.warning = overrideNote_ + (result.warning.empty() ? "" : "; " + result.warning);
  }
  return result;
}

void ExperimentRun::emergencyStop() noexcept {
  if (started_) {
    supervisor_->emergencyStop();
  } else if (loop_) {
    supervisor_->emergencyStop();
    rig_.safeState();
    supervisor_->disarm();
    release();
  }
}

void ExperimentRun::disarm() noexcept {
  if (loop_ && !started_) release();
}

}  // namespace rigbench::hw
