#include <atomic>
#include <chrono>
#include <stdexcept>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "app/session/experimentSession.h"
#include "db/dbTestSupport.h"
#include "db/runDatabase.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#include "sim/simulatedRig.h"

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
  sim::SimulatedRig rig(sim::loadJointSimulatorConfig(sim::defaultRigFile()), 0.0);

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
  ExperimentSession session(experiment, rig, options);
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

}  // namespace
}  // namespace rigbench::app
