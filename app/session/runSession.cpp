#include "app/session/runSession.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "app/session/calibrationInUse.h"
#include "app/session/rigBackends.h"
#include "app/session/softwareVersion.h"
#include "app/session/tripText.h"
#include "core/trajectory/feasibility.h"
#include "hw/trajectorySpec.h"

namespace rigbench::app {

namespace {
constexpr double kFeasibilitySampleTime = 1e-3;  // [s], as the trajectory designer samples a move
}  // namespace

db::RunSpec sessionRunSpec(const hw::Experiment& experiment, const SessionOptions& options) {
  db::RunSpec spec = runSpecFor(experiment, options.softwareVersion);
  spec.notes = options.notes;
  spec.tags = options.tags;
  spec.rigId = options.rigId;
  spec.calibrationId = options.calibrationId;
  return spec;
}

/// The recorder pump: drains the recorder's ring, stops the run when the recording fails, reports
/// progress.
struct RunSession::Pump {
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> framesRecorded{0};
  std::thread thread;
};

RunSession::RunSession(hw::Experiment experiment, RigInterface& rig, SessionOptions options)
    : experiment_(std::move(experiment)), rig_(rig), options_(std::move(options)) {}

RunSession::~RunSession() {
  if (state_ == SessionState::Running) {
    abort();
    try {
      setAbortReason("aborted: the session was closed during the run");
      finish();
    } catch (...) {
      // A destructor cannot report; the loop and the pump are joined by their own destructors.
    }
  }
  if (pump_ && pump_->thread.joinable()) {
    pump_->stop.store(true);
    pump_->thread.join();
  }
}

void RunSession::releaseRun() {
  run_.reset();
  recorderRing_ = nullptr;
  telemetry_.reset();
}

bool RunSession::arm(bool recordRefusal) {
  if (state_ != SessionState::Idle && state_ != SessionState::Refused) {
    throw std::logic_error("RunSession::arm: the session is armed or has run already");
  }
  refusal_.clear();
  overrideNote_.clear();
  startOffered_ = false;
  runId_ = 0;
  const auto refuse = [&](const std::string& refusal) {
    state_ = SessionState::Refused;
    refusal_ = refusal;
    if (recordRefusal && !options_.databasePath.empty()) {
      runId_ = recordRefusedStart(options_.databasePath, sessionRunSpec(experiment_, options_),
                                  refusal_);
      recordRunCalibrations(options_.databasePath, runId_, options_.calibrationIds);
    }
    return false;
  };
  if (options_.rig && !experiment_.direct.enabled) {
    // The move within what the actuators can do (thesis 2.1.4), as the trajectory designer
    // checks it: the command line's runs are refused where the workbench's are.
    std::string error;
    if (!experiment_.isValid(&error)) throw std::invalid_argument(error);
    const RigModel& rig = *options_.rig;
    const FeasibilityReport report =
        checkFeasibility(*hw::makeTrajectory(experiment_.trajectory), rig.geometry, rig.limits,
                         rig.inertia, kFeasibilitySampleTime);
    if (!report.feasible) {
      return refuse("arm refused: the trajectory is infeasible on the rig of " + rig.path + ": " +
                    report.reason);
    }
  }
  telemetry_ = std::make_unique<hw::Telemetry>();
  recorderConsumer_ = 0;
  recorderRing_ = &telemetry_->addConsumer("recorder", options_.recorderRingCapacity);
  if (options_.addConsumers) options_.addConsumers(*telemetry_);
  run_ = std::make_unique<hw::ExperimentRun>(experiment_, rig_, *telemetry_);
  if (options_.retune) run_->enableRetune();
  bool armed = false;
  try {
    armed = run_->arm();
  } catch (...) {
    releaseRun();
    throw;
  }
  if (!armed) {
    startOffered_ = run_->moveToStartWouldHelp();
    const std::string refusal = run_->refusal();
    releaseRun();
    return refuse(refusal);
  }
  overrideNote_ = run_->overrideNote();
  state_ = SessionState::Armed;
  return true;
}

std::string RunSession::start() {
  if (state_ != SessionState::Armed) {
    throw std::logic_error("RunSession::start: arm first, then start");
  }
  try {
    if (!options_.databasePath.empty()) {
      recorder_ = std::make_unique<db::RunRecorder>(options_.databasePath, options_.recorder);
      runId_ = recorder_->begin(sessionRunSpec(experiment_, options_),
                                recordedChannels(experiment_.loop.rateHz));
      // Every calibration the run is made with (the spec holds the kinematic one only).
      recordRunCalibrations(options_.databasePath, runId_, options_.calibrationIds);
      // The override is in the stored experiment JSON; the event puts the reason on the run.
      if (!overrideNote_.empty()) {
        recorder_->addEvent({0, 0.0, db::EventKind::Annotation, overrideNote_, ""});
      }
    }
  } catch (...) {
    recorder_.reset();
    runId_ = 0;
    releaseRun();
    state_ = SessionState::Idle;
    throw;
  }
  pump_ = std::make_unique<Pump>();
  std::string warning;
  try {
    warning = run_->start();
  } catch (...) {
    if (recorder_) recorder_->finish({db::RunStatus::Aborted, "setup failed", {}, ""});
    recorder_.reset();
    releaseRun();
    state_ = SessionState::Idle;
    throw;
  }
  state_ = SessionState::Running;
  pump_->thread = std::thread([this] { pumpMain(); });
  return warning;
}

void RunSession::pumpMain() {
  hw::TelemetrySample sample;
  auto last = std::chrono::steady_clock::now();
  bool failureForwarded = false;
  double frame[kRecordedChannelCount];
  for (;;) {
    const bool done = pump_->stop.load(std::memory_order_acquire);
    while (recorderRing_->tryPop(&sample, 1)) {
      if (recorder_) {
        recordedFrame(sample, frame);
        if (recorder_->appendFrame(frame, kRecordedChannelCount) == Status::Ok) {
          pump_->framesRecorded.fetch_add(1, std::memory_order_relaxed);
        }
      }
    }
    if (done) break;
    // A run that cannot be recorded stops at once (disk full, file locked or damaged).
    if (recorder_ && recorder_->failed() && !failureForwarded) {
      run_->recordingFailed();
      failureForwarded = true;
    }
    const auto now = std::chrono::steady_clock::now();
    if (options_.progress && now - last > std::chrono::milliseconds(100)) {
      options_.progress(run_->runTime(), run_->ticks());
      last = now;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void RunSession::pause(bool paused) noexcept {
  if (state_ == SessionState::Running) run_->pause(paused);
}

void RunSession::abort() noexcept {
  if (state_ == SessionState::Running) run_->abort();
}

void RunSession::emergencyStop() noexcept {
  if (state_ == SessionState::Running) {
    run_->emergencyStop();
  } else if (state_ == SessionState::Armed) {
    run_->emergencyStop();  // safe state, disarmed
    releaseRun();
    state_ = SessionState::Idle;
  }
}

void RunSession::disarm() {
  if (state_ != SessionState::Armed) return;
  releaseRun();
  state_ = SessionState::Idle;
}

bool RunSession::ended() const noexcept { return state_ == SessionState::Running && run_->ended(); }

std::uint64_t RunSession::recordingDrops() const noexcept {
  if (!telemetry_ || !recorder_) return 0;  // nothing recorded, nothing missing from it
  return telemetry_->drops(recorderConsumer_) + recorder_->framesDropped();
}

void RunSession::addEvent(const db::Event& event) {
  if (!recorder_) throw std::logic_error("RunSession::addEvent: no run is being recorded");
  recorder_->addEvent(event);
}

SessionResult RunSession::finish() {
  if (state_ != SessionState::Running) {
    throw std::logic_error("RunSession::finish: no started run");
  }
  SessionResult out;
  out.run = runId_;
  out.result = run_->wait();  // an override note heads its warning
  pump_->stop.store(true, std::memory_order_release);
  pump_->thread.join();
  out.framesRecorded = pump_->framesRecorded.load();
  state_ = SessionState::Finished;
  out.recorderDrops = recorder_ ? recorder_->framesDropped() : 0;
  out.recordingDrops = recordingDrops();
  if (recorder_) {
    const hw::ExperimentResult& r = out.result;
    db::RunOutcome outcome;
    outcome.status = storedStatus(r.outcome);
    if (r.trip.tripped()) {
      outcome.tripReason = tripText(r.trip);
    } else if (r.outcome == hw::RunOutcome::Aborted) {
      outcome.tripReason = abortReason_;
    } else if (r.outcome == hw::RunOutcome::Refused) {
      // e.g. the arm away from the trajectory's start at the first frame
      outcome.tripReason = r.warning.empty() ? "refused: the rig could not be armed" : r.warning;
    }
    const hw::JitterStats& j = r.jitter;
    outcome.statistics = {j.p50,        j.p99, j.p999, j.max, r.overruns, out.recordingDrops,
                          r.staleFrames};
    try {
      if (r.trip.tripped()) {
        recorder_->addEvent({0, r.trip.time, db::EventKind::Trip, tripText(r.trip), ""});
      }
      if (r.outcome == hw::RunOutcome::Refused) {
        recorder_->addEvent({0, 0.0, db::EventKind::Refusal, outcome.tripReason, ""});
      }
      recorder_->finish(outcome);
    } catch (const std::exception& e) {
      // The run stopped on it (recording_failed); the reason goes where the operator reads it.
      out.result.warning = "recording failed: " + std::string(e.what()) +
                           (out.result.warning.empty() ? "" : "; " + out.result.warning);
    }
  }
  return out;
}

}  // namespace rigbench::app
