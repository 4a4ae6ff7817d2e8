// app::ExperimentSession and its recording rules: refused starts are stored as refused runs with
// the reason as their event, ticks without a fresh frame are stored as gaps (NaN), not zeros, and
// a run whose recording fails stops.
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include <QTemporaryDir>

#include "app/session/experimentSession.h"
#include "app/session/rigBackends.h"
#include "db/dbTestSupport.h"
#include "db/matExport.h"
#include "db/rigLogCsv.h"
#include "db/rigLogTransfer.h"
#include "db/runDatabase.h"
#include "sim/actuator.h"
#include "sim/actuatorConfig.h"

#include <matio.h>

namespace rigbench::app {
namespace {

// A run that cannot be recorded stops at once: here another connection takes the file's write
// lock 0.1 s into a 3 s run on the wall clock (a full disk or damaged pages fail every commit
// the same way). Before, the run went on to its end and only finish() noticed.
TEST(ExperimentSession, ARunWhoseRecordingFailsTripsWithRecordingFailedAndSaysWhy) {
  db::test::TempDir dir;
  const std::string path = dir.file("runs.db");
  hw::Experiment experiment;
  experiment.loop.duration = 3.0;
  experiment.loop.asFastAsPossible = false;  // on the wall clock, as at the rig
  const std::unique_ptr<RigInterface> rig = makeBackend("sim", BackendOptions{});

  db::test::RawDb blocker(path);  // creates the file empty; RunDatabase gives it its schema
  std::atomic<bool> locked{false};
  SessionOptions options;
  options.databasePath = path;
  options.recorder.commitIntervalS = 0.05;
  options.recorder.database.busyTimeoutMs = 20;
  std::thread release;  // the lock goes away after 0.4 s, so the outcome can be stored
  options.progress = [&](double, std::uint64_t) {
    if (locked.exchange(true)) return;
    blocker.exec("BEGIN IMMEDIATE");
    release = std::thread([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(400));
      blocker.exec("ROLLBACK");
    });
  };
  ExperimentSession session(experiment, *rig, options);
  const SessionResult r = session.run();
  ASSERT_TRUE(locked.load());
  release.join();

  EXPECT_EQ(r.result.outcome, hw::RunOutcome::Tripped);
  EXPECT_EQ(r.result.trip.what, hw::TripReason::RecordingFailed);
  EXPECT_LT(r.result.trip.time, 1.5) << "the run went on after its recording failed";
  EXPECT_NE(r.result.warning.find("recording failed: "), std::string::npos) << r.result.warning;
  db::RunDatabase database(path);
  const db::RunInfo info = database.run(r.run);
  EXPECT_EQ(info.status, db::RunStatus::Tripped);
  EXPECT_NE(info.tripReason.find("recording_failed"), std::string::npos) << info.tripReason;
  EXPECT_NE(info.tripReason.find("recorder failed: "), std::string::npos) << info.tripReason;
}

TEST(ExperimentSession, ATickWithoutAFreshFrameIsRecordedAsItsTimeAndNaNElsewhere) {
  hw::TelemetrySample s;
  s.time = 1.234;
  s.tick = 1234;
  s.angle = 0.5;  // whatever a stale sample carries, it is not recorded as a measurement
  s.fresh = false;
  double frame[kRecordedChannelCount];
  recordedFrame(s, frame);
  EXPECT_EQ(frame[0], 1.234);
  for (std::size_t i = 1; i < kRecordedChannelCount; ++i) {
    EXPECT_TRUE(std::isnan(frame[i])) << recordedChannels(1000.0)[i].name << " = " << frame[i];
  }
  s.fresh = true;
  recordedFrame(s, frame);
  EXPECT_EQ(frame[4], 0.5);  // gamma
  EXPECT_EQ(frame[7], 0.0);  // f1_cmd of a fresh sample is what was sent
}

TEST(ExperimentSession, EachOutcomeIsStoredUnderItsOwnStatus) {
  EXPECT_EQ(storedStatus(hw::RunOutcome::Completed), db::RunStatus::Completed);
  EXPECT_EQ(storedStatus(hw::RunOutcome::Aborted), db::RunStatus::Aborted);
  EXPECT_EQ(storedStatus(hw::RunOutcome::Tripped), db::RunStatus::Tripped);
  EXPECT_EQ(storedStatus(hw::RunOutcome::Refused), db::RunStatus::Refused);  // was aborted
}

TEST(ExperimentSession, ADesignRefusedAtArmIsRecordedAsARefusedRunWithTheReasonShown) {
  QTemporaryDir dir;
  const std::string path = dir.filePath(QStringLiteral("runs.db")).toStdString();
  hw::Experiment e;
  e.law.controller = ControllerKind::Pd;
  e.law.pd.gains.kp = 1e8;  // crossover about 1e4 rad/s, beyond pi/T at 1 kHz: unstable
  e.loop.asFastAsPossible = true;
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  const std::unique_ptr<RigInterface> rig = makeBackend("sim", {});
  SessionOptions options;
  options.databasePath = path;
  options.tags = {"cli"};
  ExperimentSession session(e, *rig, options);
  const SessionResult result = session.run();
  ASSERT_EQ(result.result.outcome, hw::RunOutcome::Refused);
  ASSERT_NE(result.run, 0);
  db::RunDatabase database(path);
  const db::RunInfo run = database.run(result.run);
  EXPECT_EQ(run.status, db::RunStatus::Refused);
  EXPECT_EQ(run.sampleCount, 0u);
  EXPECT_EQ(run.tripReason, result.result.warning);
  EXPECT_EQ(run.spec.tags, std::vector<std::string>{"cli"});
  EXPECT_EQ(run.spec.backend, "sim");
  const std::vector<db::Event> events = database.events(result.run);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, db::EventKind::Refusal);
  EXPECT_EQ(events[0].text, result.result.warning);
  EXPECT_NE(events[0].text.find("the design check failed"), std::string::npos) << events[0].text;
}

TEST(ExperimentSession, AnArmAwayFromTheStartIsRecordedAsRefusedNotAborted) {
  QTemporaryDir dir;
  const std::string path = dir.filePath(QStringLiteral("runs.db")).toStdString();
  hw::Experiment e;
  e.loop.asFastAsPossible = true;
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  BackendOptions where;
  where.initialAngle = 0.3;  // the standard trajectory starts at 0 rad (measured: 0.2999)
  const std::unique_ptr<RigInterface> rig = makeBackend("sim", where);
  SessionOptions options;
  options.databasePath = path;
  const SessionResult result = ExperimentSession(e, *rig, options).run();
  ASSERT_EQ(result.result.outcome, hw::RunOutcome::Refused);
  db::RunDatabase database(path);
  const db::RunInfo run = database.run(result.run);
  EXPECT_EQ(run.status, db::RunStatus::Refused);
  EXPECT_NE(run.tripReason.find("refused at the start: the arm is at 0.29"), std::string::npos)
      << run.tripReason;
  const std::vector<db::Event> events = database.events(result.run);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, db::EventKind::Refusal);
  EXPECT_EQ(events[0].text, run.tripReason);
}

// The commanded valve currents reach the recording, the rig-log CSV (columns i1_cmd, i2_cmd in
// A) and the MAT export, and come back from a CSV import unchanged: a direct valve-current run
// on the simulated rig, pistons locked, about the valves' null current (the currents are
// absolute), with two levels on valve 1 (null + 0.2 mA, then null - 0.4 mA, 0.1 s each) and
// valve 2 held at null + 0.1 mA.
TEST(ExperimentSession, TheCommandedValveCurrentsAreRecordedExportedAndImportedBack) {
  db::test::TempDir dir;
  const std::string path = dir.file("runs.db");
  hw::Experiment e;
  e.loop.asFastAsPossible = true;
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  e.loop.moveToStart = false;
  e.trajectory.kind = hw::TrajectoryKind::Step;  // the arm held where it rests
  e.trajectory.from = e.trajectory.to = 0.0;
  e.trajectory.duration = 0.1;
  e.loop.duration = 0.4;  // the step's 0.1 s and the 0.25 s settle margin
  e.direct.enabled = true;
  e.direct.mode = CommandMode::ValveCurrent;
  e.direct.actuator = 0;
  const double null = sim::restCurrentOffset(sim::loadActuatorConfig(sim::defaultRigFile()));
  e.direct.hold = {null, null + 0.1e-3};
  e.direct.levels = {0.2e-3, -0.4e-3};
  e.direct.levelHoldS = 0.1;
  e.direct.limit = 0.5;
  const std::unique_ptr<RigInterface> rig = makeBackend("sim", BackendOptions{});
  // Valve currents are commanded with the pistons locked (as the identification and the sensor
  // calibration command them): the simulated rig takes them only so.
  std::string error;
  ASSERT_EQ(rig->lockPistons(PistonLock{{true, true}}, &error), Status::Ok) << error;
  SessionOptions options;
  options.databasePath = path;
  const SessionResult r = ExperimentSession(e, *rig, options).run();
  ASSERT_EQ(r.result.outcome, hw::RunOutcome::Completed)
      << r.result.warning << hw::describe(r.result.trip);

  db::RunDatabase database(path);
  const std::vector<double> t = database.readChannel(r.run, "t");
  const std::vector<double> i1 = database.readChannel(r.run, "i1_cmd");
  const std::vector<double> i2 = database.readChannel(r.run, "i2_cmd");
  ASSERT_EQ(i1.size(), t.size());
  ASSERT_GT(t.size(), 350u);
  std::size_t first = 0, second = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_EQ(i2[k], null + 0.1e-3) << "t = " << t[k];
    if (t[k] > 0.01 && t[k] < 0.09) {
      EXPECT_EQ(i1[k], null + 0.2e-3) << "t = " << t[k];
      ++first;
    } else if (t[k] > 0.11) {
      EXPECT_EQ(i1[k], null + -0.4e-3) << "t = " << t[k];  // the last level holds to the end
      ++second;
    }
  }
  EXPECT_GT(first, 70u);
  EXPECT_GT(second, 250u);
  bool hasUnit = false;
  for (const db::ChannelSpec& c : database.channels(r.run)) {
    if (c.name == "i1_cmd") hasUnit = c.unit == "A";
  }
  EXPECT_TRUE(hasUnit);

  // CSV out and back in: the same values in a new run.
  const std::string csv = dir.file("run.csv");
  db::exportRigLogFile(database, r.run, csv);
  const db::RigLog log = db::readRigLogFile(csv);
  ASSERT_NE(log.column("i1_cmd"), nullptr);
  ASSERT_NE(log.column("i2_cmd"), nullptr);
  const db::RigLogImportResult imported = db::importRigLog(database, log);
  EXPECT_EQ(database.readChannel(imported.run, "i1_cmd"), i1);
  EXPECT_EQ(database.readChannel(imported.run, "i2_cmd"), i2);

  // MAT: run.channels.i1_cmd, run.units.i1_cmd.
  const std::string mat = dir.file("run.mat");
  db::exportRunMat(database, r.run, mat);
  mat_t* file = Mat_Open(mat.c_str(), MAT_ACC_RDONLY);
  ASSERT_NE(file, nullptr);
  matvar_t* var = Mat_VarRead(file, "run");
  ASSERT_NE(var, nullptr);
  matvar_t* channels = Mat_VarGetStructFieldByName(var, "channels", 0);
  ASSERT_NE(channels, nullptr);
  matvar_t* field = Mat_VarGetStructFieldByName(channels, "i1_cmd", 0);
  ASSERT_NE(field, nullptr);
  ASSERT_EQ(field->class_type, MAT_C_DOUBLE);
  const auto* values = static_cast<const double*>(field->data);
  const std::vector<double> fromMat(values, values + field->dims[0]);
  EXPECT_EQ(fromMat, i1);
  Mat_VarFree(var);
  Mat_Close(file);
}

}  // namespace
}  // namespace rigbench::app
