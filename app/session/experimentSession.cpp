#include "app/session/experimentSession.h"

#include <chrono>
#include <limits>
#include <stdexcept>
#include <thread>

#include "core/control/jointControlLaw.h"
#include "db/runDatabase.h"
#include "db/runRecorder.h"
#include "hw/controlLoop.h"
#include "hw/safetySupervisor.h"
#include "hw/trajectorySpec.h"

namespace rigbench::app {

namespace {

constexpr std::size_t kRecorderRing = 1 << 15;  // 32 s at 1 kHz: the pump may fall far behind

}  // namespace

void recordedFrame(const hw::TelemetrySample& s, double* frame) noexcept {
  const double values[kRecordedChannelCount] = {s.time,
                                                s.desiredAngle,
                                                s.desiredVelocity,
                                                s.desiredAcceleration,
                                                s.angle,
                                                s.velocity,
                                                s.torque,
                                                s.forceCommand[0],
                                                s.forceCommand[1],
                                                s.lvdt[0],
                                                s.lvdt[1],
                                                s.sensedForce[0],
                                                s.sensedForce[1],
                                                s.valveCurrent[0],
                                                s.valveCurrent[1],
                                                s.contact ? 1.0 : 0.0,
                                                s.saturated ? 1.0 : 0.0,
                                                static_cast<double>(static_cast<int>(s.status))};
  for (std::size_t i = 0; i < kRecordedChannelCount; ++i) frame[i] = values[i];
  if (!s.fresh) {
    // No fresh frame at this tick: only its time is known; the rest is "not recorded" (NaN,
    // empty in a rig-log export), never 0.
    for (std::size_t i = 1; i < kRecordedChannelCount; ++i) {
      frame[i] = std::numeric_limits<double>::quiet_NaN();
    }
  }
}

db::RunStatus storedStatus(hw::RunOutcome outcome) noexcept {
  switch (outcome) {
    case hw::RunOutcome::Completed:
      return db::RunStatus::Completed;
    case hw::RunOutcome::Tripped:
      return db::RunStatus::Tripped;
    case hw::RunOutcome::Refused:
      return db::RunStatus::Refused;
    case hw::RunOutcome::Aborted:
      break;
  }
  return db::RunStatus::Aborted;
}

db::RunSpec runSpecFor(const hw::Experiment& experiment, const std::string& softwareVersion) {
  db::RunSpec spec;
  spec.controller = toString(experiment.law.controller);
  spec.configJson = hw::toJson(experiment);
  spec.backend = experiment.backend;
  spec.softwareVersion = softwareVersion;
  spec.sampleRateHz = experiment.loop.rateHz;
  return spec;
}

db::RunId recordRefusedStart(const std::string& databasePath, const db::RunSpec& spec,
                             const std::string& reason) {
  db::RunDatabase database(databasePath);
  db::RunDatabase::Transaction tx(database);
  const db::RunId run = database.createRun(spec, recordedChannels(spec.sampleRateHz));
  database.addEvent(run, {0, 0.0, db::EventKind::Refusal, reason, ""});
  db::RunOutcome outcome;
  outcome.status = db::RunStatus::Refused;
  outcome.tripReason = reason;
  database.finishRun(run, outcome);
  tx.commit();
  return run;
}

std::vector<db::ChannelSpec> recordedChannels(double rateHz) {
  return {{"t", "s", rateHz},
          {"gamma_des", "rad", rateHz},
          {"gamma_des_dot", "rad/s", rateHz},
          {"gamma_des_ddot", "rad/s^2", rateHz},
          {"gamma", "rad", rateHz},
          {"gamma_dot", "rad/s", rateHz},
          {"tau_cmd", "N m", rateHz},
          {"f1_cmd", "N", rateHz},
          {"f2_cmd", "N", rateHz},
          {"lvdt1", "m", rateHz},
          {"lvdt2", "m", rateHz},
          {"fs1", "N", rateHz},
          {"fs2", "N", rateHz},
          {"i1", "A", rateHz},
          {"i2", "A", rateHz},
          {"contact", "", rateHz},
          {"saturated", "", rateHz},
          {"status", "", rateHz}};
}

ExperimentSession::ExperimentSession(hw::Experiment experiment, RigInterface& rig,
                                     SessionOptions options)
    : experiment_(std::move(experiment)), rig_(rig), options_(std::move(options)) {}

SessionResult ExperimentSession::run() {
  std::string error;
  if (!experiment_.isValid(&error)) throw std::invalid_argument(error);
  if (experiment_.backend != rig_.name()) {
    throw std::invalid_argument("Experiment.backend = '" + experiment_.backend +
                                "': the rig given is '" + rig_.name() + "'");
  }
  // The design is checked before anything is armed: a refusal records a refused run (no
  // samples) with the reason the operator is shown.
  const hw::PreRunVerdict verdict = hw::preRunCheck(experiment_);
  if (verdict.refused) {
    SessionResult refused;
    refused.result.outcome = hw::RunOutcome::Refused;
    refused.result.rateHz = experiment_.loop.rateHz;
    refused.result.asFastAsPossible = experiment_.loop.asFastAsPossible;
    refused.result.warning = "arm refused: " + verdict.reason;
    if (!options_.databasePath.empty()) {
      db::RunSpec spec = runSpecFor(experiment_, options_.softwareVersion);
      spec.backend = rig_.name();
      spec.notes = options_.notes;
      spec.tags = options_.tags;
      refused.run = recordRefusedStart(options_.databasePath, spec, refused.result.warning);
    }
    return refused;
  }
  const std::unique_ptr<Trajectory> trajectory = hw::makeTrajectory(experiment_.trajectory);
  hw::StartRamp ramp(*trajectory, experiment_.loop.moveToStartVelocity);  // loop.moveToStart
  JointControlLaw law(experiment_.law, ramp);
  hw::SafetySupervisor supervisor(experiment_.limits, rig_);
  hw::Telemetry telemetry;
  hw::Telemetry::Ring& ring = telemetry.addConsumer("recorder", kRecorderRing);
  if (options_.addConsumers) options_.addConsumers(telemetry);
  hw::ControlLoop loop(experiment_.loop, law, supervisor, rig_, telemetry);
  loop.attachStartRamp(&ramp);

  SessionResult out;
  std::unique_ptr<db::RunRecorder> recorder;
  if (!options_.databasePath.empty()) {
    recorder = std::make_unique<db::RunRecorder>(options_.databasePath, options_.recorder);
    db::RunSpec spec = runSpecFor(experiment_, options_.softwareVersion);
    spec.backend = rig_.name();
    spec.notes = options_.notes;
    spec.tags = options_.tags;
    spec.rigId = options_.rigId;
    spec.calibrationId = options_.calibrationId;
    out.run = recorder->begin(spec, recordedChannels(experiment_.loop.rateHz));
    // The override is in the stored experiment JSON; the event puts the reason on the run.
    if (verdict.overridden) {
      recorder->addEvent({0, 0.0, db::EventKind::Annotation, verdict.reason, ""});
    }
  }

  std::atomic<bool> finished{false};
  // The pump: drains the recorder ring, forwards operator requests, reports progress.
  std::thread pump([&] {
    hw::TelemetrySample sample;
    auto last = std::chrono::steady_clock::now();
    bool pausedForwarded = false, abortForwarded = false, stopForwarded = false;
    bool recordingFailureForwarded = false;
    for (;;) {
      const bool done = finished.load(std::memory_order_acquire);
      while (ring.tryPop(&sample, 1)) {
        if (recorder) {
          double frame[kRecordedChannelCount];
          recordedFrame(sample, frame);
          if (recorder->appendFrame(frame, kRecordedChannelCount) == Status::Ok) {
            ++out.framesRecorded;
          }
        }
      }
      if (done) break;
      // A run that cannot be recorded stops at once (disk full, file locked or damaged).
      if (recorder && recorder->failed() && !recordingFailureForwarded) {
        supervisor.recordingFailed();
        recordingFailureForwarded = true;
      }
      if (abortRequested_.load() && !abortForwarded) {
        loop.abort();
        abortForwarded = true;
      }
      if (emergencyStopRequested_.load() && !stopForwarded) {
        supervisor.emergencyStop();
        stopForwarded = true;
      }
      const bool paused = pauseRequested_.load();
      if (paused != pausedForwarded) {
        loop.pause(paused);
        pausedForwarded = paused;
      }
      const auto now = std::chrono::steady_clock::now();
      if (options_.progress && now - last > std::chrono::milliseconds(100)) {
        options_.progress(loop.runTime(), loop.ticks());
        last = now;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  try {
    out.result = loop.run();
  } catch (...) {
    finished.store(true, std::memory_order_release);
    pump.join();
    if (recorder) recorder->finish({db::RunStatus::Aborted, "setup failed", {}, ""});
    throw;
  }
  finished.store(true, std::memory_order_release);
  pump.join();
  if (verdict.overridden) {
    out.result.warning =
        verdict.reason + (out.result.warning.empty() ? "" : "; " + out.result.warning);
  }

  if (recorder) {
    db::RunOutcome outcome;
    outcome.status = storedStatus(out.result.outcome);
    if (out.result.trip.tripped()) {
      outcome.tripReason = hw::describe(out.result.trip);
    } else if (out.result.outcome == hw::RunOutcome::Aborted) {
      outcome.tripReason = "aborted by the operator";
    } else if (out.result.outcome == hw::RunOutcome::Refused) {
      outcome.tripReason =
          out.result.warning.empty() ? "refused: the rig could not be armed" : out.result.warning;
    }
    const hw::JitterStats& j = out.result.jitter;
    outcome.statistics = {
        j.p50, j.p99, j.p999, j.max, out.result.overruns, 0, out.result.staleFrames};
    for (const auto& d : out.result.drops) outcome.statistics.drops += d.drops;
    if (out.result.trip.tripped()) {
      recorder->addEvent(
          {0, out.result.trip.time, db::EventKind::Trip, hw::describe(out.result.trip), ""});
    }
    if (out.result.outcome == hw::RunOutcome::Refused) {
      recorder->addEvent({0, 0.0, db::EventKind::Refusal, outcome.tripReason, ""});
    }
    out.recorderDrops = recorder->framesDropped();
    outcome.statistics.drops += out.recorderDrops;
    try {
      recorder->finish(outcome);
    } catch (const std::runtime_error& e) {
      // The run stopped on it (recording_failed); the reason goes where the operator reads it.
      out.result.warning = "recording failed: " + std::string(e.what()) +
                           (out.result.warning.empty() ? "" : "; " + out.result.warning);
    }
  }
  return out;
}

}  // namespace rigbench::app
