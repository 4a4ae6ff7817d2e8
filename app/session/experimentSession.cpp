#include "app/session/experimentSession.h"

#include <chrono>
#include <limits>
#include <stdexcept>
#include <thread>

#include "app/session/runSession.h"
#include "app/session/softwareVersion.h"
#include "db/runDatabase.h"

namespace rigbench::app {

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
                                                s.valveCurrentCommand[0],
                                                s.valveCurrentCommand[1],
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
  spec.softwareVersion = softwareVersion.empty() ? app::softwareVersion() : softwareVersion;
  spec.sourceRevision = sourceRevision();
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
          {"i1_cmd", "A", rateHz},
          {"i2_cmd", "A", rateHz},
          {"contact", "", rateHz},
          {"saturated", "", rateHz},
          {"status", "", rateHz}};
}

ExperimentSession::ExperimentSession(hw::Experiment experiment, RigInterface& rig,
                                     SessionOptions options)
    : experiment_(std::move(experiment)), rig_(rig), options_(std::move(options)) {}

SessionResult ExperimentSession::run() {
  RunSession session(experiment_, rig_, options_);
  if (!session.arm()) {
    SessionResult refused;
    refused.result.outcome = hw::RunOutcome::Refused;
    refused.result.rateHz = experiment_.loop.rateHz;
    refused.result.asFastAsPossible = experiment_.loop.asFastAsPossible;
    refused.result.warning = session.refusal();
    refused.run = session.runId();
    return refused;
  }
  if (abortRequested_.load()) {
    // Aborted before anything moved (Ctrl-C while arming): nothing to record.
    session.disarm();
    SessionResult aborted;
    aborted.result.outcome = hw::RunOutcome::Aborted;
    aborted.result.rateHz = experiment_.loop.rateHz;
    aborted.result.asFastAsPossible = experiment_.loop.asFastAsPossible;
    return aborted;
  }
  session.start();
  // This thread polls: it forwards the operator's requests (set from any thread, a signal
  // handler's included) until the control thread ends.
  bool pausedForwarded = false, abortForwarded = false, stopForwarded = false;
  while (!session.ended()) {
    if (abortRequested_.load() && !abortForwarded) {
      session.abort();
      abortForwarded = true;
    }
    if (emergencyStopRequested_.load() && !stopForwarded) {
      session.emergencyStop();
      stopForwarded = true;
    }
    const bool paused = pauseRequested_.load();
    if (paused != pausedForwarded) {
      session.pause(paused);
      pausedForwarded = paused;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return session.finish();
}

}  // namespace rigbench::app
