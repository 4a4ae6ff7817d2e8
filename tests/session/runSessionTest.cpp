// app::RunSession, the one run path: arm, start, poll and finish without blocking; every run
// stamped with the software version and source revision; the calibration in use applied to the
// controller and recorded; frames missing from the recording counted once, and only those.
#include <chrono>
#include <filesystem>
#include <memory>
#include <regex>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <unistd.h>

#include "app/session/calibrationInUse.h"
#include "app/session/experimentSession.h"
#include "app/session/rigBackends.h"
#include "app/session/runSession.h"
#include "app/session/softwareVersion.h"
#include "db/calibrationStore.h"
#include "db/runDatabase.h"
#include "hw/experiment.h"

namespace rigbench::app {
namespace {

std::string temporaryDatabase(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("rigbench-runSession-" + name + "-" + std::to_string(::getpid()) + ".db");
  std::filesystem::remove(path);
  return path.string();
}

/// The standard trajectory (2.25 s) and its settle margin, in lockstep as fast as possible.
hw::Experiment lockstepExperiment() {
  hw::Experiment e;
  e.loop.duration = 2.5;
  e.loop.asFastAsPossible = true;
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  return e;
}

void waitForEnd(const RunSession& session) {
  while (!session.ended()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
}

TEST(RunSession, ArmsStartsAndFinishesWithoutBlockingAndStampsTheVersionAndSourceRevision) {
  const std::string path = temporaryDatabase("stamp");
  const std::unique_ptr<RigInterface> rig = makeBackend("sim", {});
  SessionOptions options;
  options.databasePath = path;
  RunSession session(lockstepExperiment(), *rig, options);
  EXPECT_EQ(session.state(), SessionState::Idle);
  ASSERT_TRUE(session.arm()) << session.refusal();
  EXPECT_EQ(session.state(), SessionState::Armed);
  EXPECT_EQ(session.ticks(), 0u);  // armed: nothing runs yet
  session.start();                 // returns at once; the run goes on in its threads
  EXPECT_EQ(session.state(), SessionState::Running);
  waitForEnd(session);
  const SessionResult result = session.finish();
  EXPECT_EQ(session.state(), SessionState::Finished);
  ASSERT_EQ(result.result.outcome, hw::RunOutcome::Completed) << result.result.warning;
  EXPECT_EQ(result.result.ticks, 2500u);  // 2.5 s at 1 kHz

  // The version is the project's (CMakeLists.txt: project(RigBench VERSION 0.1.0)); the revision
  // is git describe's form (a commit hash, with a tag and -dirty where they apply), or "unknown"
  // outside a git checkout.
  EXPECT_EQ(softwareVersion(), "rigbench 0.1.0");
  EXPECT_TRUE(
      std::regex_match(sourceRevision(), std::regex("unknown|([^ ]+-g)?[0-9a-f]{7,40}(-dirty)?")))
      << sourceRevision();
  db::RunDatabase database(path);
  const db::RunInfo run = database.run(result.run);
  EXPECT_EQ(run.status, db::RunStatus::Completed);
  EXPECT_EQ(run.spec.softwareVersion, "rigbench 0.1.0");
  EXPECT_EQ(run.spec.sourceRevision, sourceRevision());
  EXPECT_EQ(run.sampleCount, 2500u);
  std::filesystem::remove(path);
}

TEST(RunSession, ARefusedArmIsStoredWithTheRevisionAndTheReasonAsItsOnlyEvent) {
  const std::string path = temporaryDatabase("refused");
  hw::Experiment e = lockstepExperiment();
  e.law.controller = ControllerKind::Pd;
  e.law.pd.gains.kp = 1e8;  // crossover about 1e4 rad/s, beyond pi/T at 1 kHz: unstable
  const std::unique_ptr<RigInterface> rig = makeBackend("sim", {});
  SessionOptions options;
  options.databasePath = path;
  RunSession session(e, *rig, options);
  EXPECT_FALSE(session.arm());
  EXPECT_EQ(session.state(), SessionState::Refused);
  EXPECT_EQ(session.refusal().rfind("arm refused: the design check failed: PD", 0), 0u)
      << session.refusal();
  EXPECT_THROW(session.start(), std::logic_error);  // nothing to start
  db::RunDatabase database(path);
  const db::RunInfo run = database.run(session.runId());
  EXPECT_EQ(run.status, db::RunStatus::Refused);
  EXPECT_EQ(run.tripReason, session.refusal());
  EXPECT_EQ(run.spec.sourceRevision, sourceRevision());
  const std::vector<db::Event> events = database.events(run.id);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, db::EventKind::Refusal);
  EXPECT_EQ(events[0].text, session.refusal());
  std::filesystem::remove(path);
}

// The move within what the actuators can do (thesis 2.1.4), checked by the session as the
// workbench's trajectory designer checks it. Before, only the designer checked, so the command
// line ran a move the workbench refused: 0.3 rad at 2 Hz (3.8 rad/s at its peak) asks the
// pistons for more than the 0.035 m/s of rig.toml wherever |J| > 0.0093 m/rad.
TEST(RunSession, AMoveBeyondTheActuatorsIsRefusedAtArmAndRecordedWithTheReason) {
  const std::string path = temporaryDatabase("infeasible");
  hw::Experiment e = lockstepExperiment();
  e.trajectory.kind = hw::TrajectoryKind::Sinusoid;
  e.trajectory.offset = 0.3;
  e.trajectory.amplitude = 0.3;
  e.trajectory.frequencyHz = 2.0;
  e.trajectory.phase = 0.0;
  e.trajectory.duration = 2.0;
  const std::unique_ptr<RigInterface> rig = makeBackend("sim", {});
  SessionOptions options;
  options.databasePath = path;
  options.rig = loadRigModel();
  RunSession session(e, *rig, options);
  EXPECT_FALSE(session.arm());
  EXPECT_EQ(session.state(), SessionState::Refused);
  EXPECT_EQ(session.refusal().rfind("arm refused: the trajectory is infeasible on the rig of ", 0),
            0u)
      << session.refusal();
  EXPECT_NE(session.refusal().find("velocity"), std::string::npos) << session.refusal();
  db::RunDatabase database(path);
  const db::RunInfo run = database.run(session.runId());
  EXPECT_EQ(run.status, db::RunStatus::Refused);
  EXPECT_EQ(run.tripReason, session.refusal());
  // The standard move is within the actuators: armed.
  RunSession standard(lockstepExperiment(), *rig, options);
  EXPECT_TRUE(standard.arm()) << standard.refusal();
  standard.disarm();
  std::filesystem::remove(path);
}

// Before, the stored drops were the sum over every telemetry consumer plus the recorder's ring:
// a live plot that fell behind counted as frames lost from the recording.
TEST(RunSession, StoredDropsAreTheFramesMissingFromTheRecordingAndNotALivePlotsDrops) {
  const std::string path = temporaryDatabase("drops");
  const std::unique_ptr<RigInterface> rig = makeBackend("sim", {});
  SessionOptions options;
  options.databasePath = path;
  hw::Telemetry::Ring* plot = nullptr;
  // A plot that is never drained: it keeps 64 samples and drops every later one.
  options.addConsumers = [&plot](hw::Telemetry& t) { plot = &t.addConsumer("plot", 64); };
  RunSession session(lockstepExperiment(), *rig, options);
  ASSERT_TRUE(session.arm());
  session.start();
  waitForEnd(session);
  const SessionResult result = session.finish();
  ASSERT_EQ(result.result.outcome, hw::RunOutcome::Completed) << result.result.warning;
  ASSERT_EQ(result.result.drops.size(), 2u);
  EXPECT_EQ(result.result.drops[1].name, "plot");
  // Every published sample but those the plot's ring held (its capacity, rounded up to a power
  // of two at most) was dropped for the plot.
  EXPECT_GE(result.result.drops[1].drops, 2500u - 128u);
  const std::uint64_t missing = result.result.drops[0].drops + result.recorderDrops;
  EXPECT_EQ(result.recordingDrops, missing);
  db::RunDatabase database(path);
  const db::RunInfo run = database.run(result.run);
  EXPECT_EQ(run.statistics.drops, missing);
  EXPECT_EQ(run.sampleCount + missing, 2500u);  // what is stored plus what is missing: the run
  std::filesystem::remove(path);
}

TEST(RunSession, TheCalibrationInUseIsTheControllersGeometryAndIsRecordedWithTheRun) {
  const std::string path = temporaryDatabase("calibration");
  hw::Experiment e = lockstepExperiment();
  const JointGeometry believed = e.law.geometry;
  db::ParameterSetId id = 0;
  {
    db::RunDatabase database(path);
    db::CalibrationStore store(database);
    db::Calibration c;
    c.rig = "sim";  // the backend's name, as `calibrate kinematics` stores it
    c.name = "kinematic test";
    c.procedure = "kinematic";
    c.parameters = {{"k1", "m", believed.k1 + 0.0015, 1e-5, false},
                    {"rho10", "m", believed.rho10 + 0.0010, 1e-5, false},
                    {"psi", "rad", believed.psi - 0.006, 1e-4, false}};
    id = store.add(c);
    store.use(id);
  }
  SessionOptions options;
  options.databasePath = path;
  const std::optional<db::Calibration> applied = applyCalibrationInUse(&e, &options);
  ASSERT_TRUE(applied.has_value());
  EXPECT_EQ(applied->id, id);
  EXPECT_EQ(options.calibrationId, std::optional<db::ParameterSetId>(id));
  EXPECT_DOUBLE_EQ(e.law.geometry.k1, believed.k1 + 0.0015);
  EXPECT_DOUBLE_EQ(e.law.geometry.rho10, believed.rho10 + 0.0010);
  EXPECT_DOUBLE_EQ(e.law.geometry.psi, believed.psi - 0.006);
  EXPECT_DOUBLE_EQ(e.law.geometry.r, believed.r);  // not calibrated: kept
  e.loop.moveToStart = true;  // the new geometry measures the arm at rest a little off 0 rad
  BackendOptions where;       // the plant: rig.toml's geometry, untouched
  const std::unique_ptr<RigInterface> rig = makeBackend("sim", where);
  const SessionResult result = ExperimentSession(e, *rig, options).run();
  ASSERT_NE(result.run, 0);
  db::RunDatabase database(path);
  const db::RunInfo run = database.run(result.run);
  EXPECT_EQ(run.spec.calibrationId, std::optional<db::ParameterSetId>(id));
  EXPECT_EQ(run.rigName, "sim");
  // The recorded experiment's geometry is the calibration's.
  const hw::Experiment recorded = hw::experimentFromJson(run.spec.configJson);
  EXPECT_DOUBLE_EQ(recorded.law.geometry.k1, believed.k1 + 0.0015);
  EXPECT_DOUBLE_EQ(recorded.law.geometry.rho10, believed.rho10 + 0.0010);
  EXPECT_DOUBLE_EQ(recorded.law.geometry.psi, believed.psi - 0.006);
  EXPECT_DOUBLE_EQ(recorded.law.geometry.k2, believed.k2);
  std::filesystem::remove(path);
}

TEST(RunSession, WithoutACalibrationInUseNothingChangesAndNoDatabaseIsCreated) {
  const std::string path = temporaryDatabase("none");
  hw::Experiment e = lockstepExperiment();
  const JointGeometry before = e.law.geometry;
  SessionOptions options;
  options.databasePath = path;
  EXPECT_FALSE(applyCalibrationInUse(&e, &options).has_value());
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(options.calibrationId.has_value());
  EXPECT_EQ(e.law.geometry.k1, before.k1);
  { db::RunDatabase database(path); }  // a database without calibrations
  EXPECT_FALSE(applyCalibrationInUse(&e, &options).has_value());
  EXPECT_FALSE(options.rigId.has_value());
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace rigbench::app
