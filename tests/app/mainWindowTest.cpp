#include <algorithm>

#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QTemporaryDir>

#include "app/gui/mainWindow.h"
#include "db/runDatabase.h"
#include "widgets/bodeView.h"
#include "widgets/controllerPanel.h"
#include "widgets/livePlot.h"
#include "widgets/runBrowser.h"
#include "widgets/trajectoryDesigner.h"

namespace rigbench::app {
namespace {

QApplication& application() {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "app_tests";
  static char* argv[] = {name, nullptr};
  static QApplication* app = new QApplication(argc, argv);  // never destroyed (see widgets tests)
  return *app;
}

QString screenshotPath(const char* file) {
  const QString dir = QStringLiteral(RIGBENCH_SCREENSHOT_DIR);
  QDir().mkpath(dir);
  return dir + QLatin1Char('/') + QString::fromLatin1(file);
}

/// A window on a private database and settings file.
struct Fixture {
  QTemporaryDir dir;
  MainWindowOptions options() const {
    MainWindowOptions o;
    o.databasePath = dir.filePath(QStringLiteral("runs.sqlite")).toStdString();
    o.settingsPath = dir.filePath(QStringLiteral("settings.ini")).toStdString();
    return o;
  }
};

/// Processes events until the window has no run any more (or the timeout).
bool waitForEnd(const MainWindow& w, int timeoutMs) {
  QElapsedTimer t;
  t.start();
  while (w.running() && t.elapsed() < timeoutMs)
    QApplication::processEvents(QEventLoop::AllEvents, 20);
  return !w.running();
}

TEST(MainWindow, BuildsWithEveryPanelAndAPreparedDesign) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.show();
  EXPECT_TRUE(w.controllerPanel()->isValid());
  EXPECT_TRUE(w.trajectoryDesigner()->feasible());
  EXPECT_FALSE(w.running());
  EXPECT_EQ(w.databasePath(), f.options().databasePath);
  const hw::Experiment e = w.currentExperiment();
  std::string error;
  EXPECT_TRUE(e.isValid(&error)) << error;
  EXPECT_EQ(e.backend, "sim");
  // The Bode view shows the panel's design, with the core's margins (oracle: PD 65.68235916 deg).
  ASSERT_EQ(w.bodeView()->annotatedMargins().size(), 1u);
  EXPECT_EQ(w.bodeView()->annotatedMargins()[0].margins.phaseMarginDeg,
            w.controllerPanel()->margins().phaseMarginDeg);
  EXPECT_NEAR(w.bodeView()->annotatedMargins()[0].margins.phaseMarginDeg, 65.68235916, 1e-5);
}

TEST(MainWindow, ASimulatedRunFromTheUiFillsThePlotAndIsRecordedAsCompleted) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.show();
  // On the wall clock, as an operator runs it; the standard trajectory's 2.25 s and the 0.25 s
  // settle margin (a shorter run is refused).
  w.setRunDuration(2.5);
  ASSERT_TRUE(w.start()) << w.statusMessage().toStdString();
  EXPECT_TRUE(w.running());
  ASSERT_TRUE(waitForEnd(w, 30000));
  ASSERT_TRUE(w.lastResult().has_value());
  EXPECT_EQ(w.lastResult()->outcome, hw::RunOutcome::Completed) << w.statusMessage().toStdString();
  EXPECT_EQ(w.plottedSamples(), w.lastResult()->ticks);
  // Every period of the 2.5 s at 1 kHz is a tick or a period skipped after an overrun (a loaded
  // machine); every tick is plotted.
  EXPECT_EQ(w.lastResult()->ticks + w.lastResult()->skippedPeriods, 2500u);
  EXPECT_GT(w.plottedSamples(), 250u);
  EXPECT_EQ(w.livePlot()->collectedSamples() + w.livePlot()->drops(), w.lastResult()->ticks);
  EXPECT_GT(w.livePlot()->bufferedSamples(), 0u);
  w.grab().save(screenshotPath("mainWindow_afterRun.png"));

  db::RunDatabase database(f.options().databasePath);
  const std::vector<db::RunInfo> runs = database.findRuns();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].id, w.lastRunId());
  EXPECT_EQ(runs[0].status, db::RunStatus::Completed);
  EXPECT_EQ(runs[0].spec.controller, "pd");
  EXPECT_EQ(runs[0].spec.backend, "sim");
  EXPECT_EQ(runs[0].sampleCount, w.lastResult()->ticks);
  // The run carries the rig-log columns, so its CSV export is a valid rig log.
  std::vector<std::string> names;
  for (const auto& c : database.channels(runs[0].id)) names.push_back(c.name);
  for (const char* required : {"t", "f1_cmd", "f2_cmd", "lvdt1", "lvdt2", "fs1", "fs2"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), required), names.end()) << required;
  }
  ASSERT_EQ(w.runBrowser()->visibleRunCount(), 1);
  EXPECT_EQ(w.runBrowser()->visibleRunId(0), w.lastRunId());
}

TEST(MainWindow, TheEmergencyStopShortcutTripsTheSupervisorAndBlocksReArming) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.show();
  w.setRunDuration(30.0);
  ASSERT_TRUE(w.start());
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < 200) QApplication::processEvents(QEventLoop::AllEvents, 20);
  EXPECT_TRUE(w.emergencyStopAction()->shortcuts().contains(QKeySequence(Qt::Key_Escape)));
  w.emergencyStopAction()->trigger();
  ASSERT_TRUE(waitForEnd(w, 10000));
  ASSERT_TRUE(w.lastResult().has_value());
  EXPECT_EQ(w.lastResult()->outcome, hw::RunOutcome::Tripped);
  EXPECT_EQ(w.lastResult()->trip.what, hw::TripReason::EmergencyStop);
  EXPECT_TRUE(w.tripLatched());
  EXPECT_TRUE(w.supervisorText().contains(QStringLiteral("emergency_stop")))
      << w.supervisorText().toStdString();
  w.grab().save(screenshotPath("mainWindow_tripped.png"));
  EXPECT_FALSE(w.start());
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("acknowledge")));
  w.acknowledgeTrip();
  EXPECT_FALSE(w.tripLatched());
  EXPECT_TRUE(w.arm());

  db::RunDatabase database(f.options().databasePath);
  const std::vector<db::RunInfo> runs = database.findRuns();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].status, db::RunStatus::Tripped);
  EXPECT_NE(runs[0].tripReason.find("emergency_stop"), std::string::npos) << runs[0].tripReason;
}

TEST(MainWindow, PauseHoldsTheRunAndAbortRecordsItAsAborted) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.show();
  w.setRunDuration(30.0);
  ASSERT_TRUE(w.start());
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < 100) QApplication::processEvents(QEventLoop::AllEvents, 20);
  w.pause(true);
  EXPECT_TRUE(w.statusMessage().startsWith(QStringLiteral("Paused")));
  t.restart();
  while (t.elapsed() < 300) QApplication::processEvents(QEventLoop::AllEvents, 20);
  EXPECT_TRUE(w.running());
  w.abort();
  ASSERT_TRUE(waitForEnd(w, 10000));
  ASSERT_TRUE(w.lastResult().has_value());
  EXPECT_EQ(w.lastResult()->outcome, hw::RunOutcome::Aborted);
  EXPECT_GT(w.lastResult()->pausedTicks, 0u);
  EXPECT_LT(w.lastResult()->runTime, 30.0);
  db::RunDatabase database(f.options().databasePath);
  const std::vector<db::RunInfo> runs = database.findRuns();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].status, db::RunStatus::Aborted);
}

TEST(MainWindow, ChangingTheDesignAfterArmingReArmsWithTheNewDesign) {
  application();
  Fixture f;
  MainWindow w(f.options());
  ASSERT_TRUE(w.arm());
  widgets::ControllerDesignParameters p = w.controllerPanel()->parameters();
  p.pdZeta = 0.9;
  w.controllerPanel()->setParameters(p);
  EXPECT_TRUE(w.statusMessage().startsWith(QStringLiteral("Re-armed")))
      << w.statusMessage().toStdString();
  ASSERT_TRUE(w.start());
  ASSERT_TRUE(waitForEnd(w, 30000));
  db::RunDatabase database(f.options().databasePath);
  // The recorded configuration is the new design: Kd = 2 zeta omega_n with zeta 0.9.
  const std::string config = database.run(w.lastRunId()).spec.configJson;
  const double omegaN = p.pdOmegaN;
  EXPECT_NE(config.find(std::to_string(2.0 * 0.9 * omegaN).substr(0, 5)), std::string::npos)
      << config;
}

TEST(MainWindow, AGainChangeWhileRunningIsAppliedAtATickAndRecordedAsAnEvent) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.show();
  w.setRunDuration(2.5);
  ASSERT_TRUE(w.start()) << w.statusMessage().toStdString();
  QElapsedTimer t;
  t.start();
  while (w.running() && w.plottedSamples() < 300 && t.elapsed() < 20000) {
    QApplication::processEvents(QEventLoop::AllEvents, 20);
  }
  ASSERT_TRUE(w.running());
  EXPECT_TRUE(w.controllerPanel()->isEnabled());
  widgets::ControllerDesignParameters p = w.controllerPanel()->parameters();
  p.pdOmegaN = 20.0;  // Kp = omega_n^2 = 400, Kd = 2 zeta omega_n
  w.controllerPanel()->setParameters(p);
  ASSERT_TRUE(waitForEnd(w, 30000));
  ASSERT_EQ(w.lastResult()->outcome, hw::RunOutcome::Completed) << w.statusMessage().toStdString();
  EXPECT_EQ(w.appliedRetunes(), 1);

  db::RunDatabase database(f.options().databasePath);
  std::vector<db::Event> changes;
  for (const db::Event& e : database.events(w.lastRunId())) {
    if (e.kind == db::EventKind::ParameterChange) changes.push_back(e);
  }
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_NE(changes[0].text.find("pd.kp 632 -> 400"), std::string::npos) << changes[0].text;
  EXPECT_GT(changes[0].timeS, 0.2);
  EXPECT_LT(changes[0].timeS, 1.5);
  EXPECT_NE(changes[0].payloadJson.find("\"tick\""), std::string::npos);
  // The stored run's configuration stays the one it started with; the event holds the change.
  EXPECT_NE(database.run(w.lastRunId()).spec.configJson.find("632"), std::string::npos);
}

TEST(MainWindow, AControllerKindChangeWhileRunningIsRefusedWithTheReason) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.setRunDuration(30.0);
  ASSERT_TRUE(w.start()) << w.statusMessage().toStdString();
  widgets::ControllerDesignParameters p = w.controllerPanel()->parameters();
  p.controller = ControllerKind::HInfLead;
  w.controllerPanel()->setParameters(p);
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("controller = pd -> hinf")))
      << w.statusMessage().toStdString();
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("disarm")))
      << w.statusMessage().toStdString();
  w.abort();
  ASSERT_TRUE(waitForEnd(w, 30000));
  EXPECT_EQ(w.appliedRetunes(), 0);
  EXPECT_EQ(w.lastResult()->outcome, hw::RunOutcome::Aborted);
}

TEST(MainWindow, TheBackendListOffersEveryBackendAndAMissingCardIsRefusedNamingTheDevice) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.setAsFastAsPossible(true);
  EXPECT_FALSE(w.selectBackend("nonsense"));
  ASSERT_TRUE(w.selectBackend("emulator", "127.0.0.1:1"));
  EXPECT_EQ(w.currentExperiment().backend, "emulator");
  EXPECT_FALSE(w.currentExperiment().loop.asFastAsPossible);  // only the simulator runs lockstep
  w.show();
  QApplication::processEvents();
  w.grab().save(screenshotPath("mainWindow_emulatorBackend.png"));
  ASSERT_TRUE(w.selectBackend("comedi"));
  EXPECT_FALSE(w.arm());
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("no DAQ card: cannot open /dev/comedi0")))
      << w.statusMessage().toStdString();
  EXPECT_FALSE(w.running());
  ASSERT_TRUE(w.selectBackend("sim"));
  EXPECT_TRUE(w.arm()) << w.statusMessage().toStdString();
}

TEST(MainWindow, OpeningAnotherDatabaseRecordsThereAndJoinsTheRecentList) {
  application();
  Fixture f;
  const std::string other = f.dir.filePath(QStringLiteral("other.sqlite")).toStdString();
  {
    MainWindow w(f.options());
    ASSERT_TRUE(w.openDatabase(other)) << w.statusMessage().toStdString();
    EXPECT_EQ(w.databasePath(), other);
    w.setRunDuration(2.5);
    w.setAsFastAsPossible(true);
    ASSERT_TRUE(w.start());
    EXPECT_FALSE(w.openDatabase(f.options().databasePath));  // not while running
    ASSERT_TRUE(waitForEnd(w, 30000));
    EXPECT_EQ(w.runBrowser()->visibleRunCount(), 1);
    const QStringList recent = w.recentDatabases();
    ASSERT_GE(recent.size(), 1);
    EXPECT_EQ(recent.front().toStdString(), other);
    // A file that is not a run database is refused with the reason, and nothing changes.
    const std::string bogus = f.dir.filePath(QStringLiteral("bogus.db")).toStdString();
    QFile text(QString::fromStdString(bogus));
    ASSERT_TRUE(text.open(QIODevice::WriteOnly));
    text.write("not sqlite at all, just text long enough to be a header............");
    text.close();
    EXPECT_FALSE(w.openDatabase(bogus));
    EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("Cannot open run database")))
        << w.statusMessage().toStdString();
    EXPECT_EQ(w.databasePath(), other);
  }
  EXPECT_EQ(db::RunDatabase(other).findRuns().size(), 1u);
  EXPECT_TRUE(db::RunDatabase(f.options().databasePath).findRuns().empty());
}

TEST(MainWindow, AnInfeasibleMoveCannotBeArmed) {
  application();
  Fixture f;
  MainWindow w(f.options());
  hw::TrajectorySpec fast;
  fast.kind = hw::TrajectoryKind::ViaPoints;
  fast.times = {0.0, 0.4, 1.5};
  fast.positions = {0.0, 0.5, 0.5};
  fast.acceleration = 30.0;
  w.trajectoryDesigner()->setSpec(fast);
  EXPECT_FALSE(w.arm());
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("infeasible")))
      << w.statusMessage().toStdString();
}

TEST(MainWindow, TheLastConfigurationIsRestoredFromTheSettings) {
  application();
  Fixture f;
  {
    MainWindow w(f.options());
    w.show();
    widgets::ControllerDesignParameters p = w.controllerPanel()->parameters();
    p.controller = ControllerKind::HInfLead;
    p.omegaA = 12.0;
    w.controllerPanel()->setParameters(p);
    w.close();
  }
  MainWindow again(f.options());
  EXPECT_EQ(again.controllerPanel()->parameters().controller, ControllerKind::HInfLead);
  EXPECT_EQ(again.controllerPanel()->parameters().omegaA, 12.0);
}

}  // namespace
TEST(MainWindow, ArmingOnTheEmulatorWithNobodyListeningIsRefusedNamingTheAddress) {
  application();
  Fixture f;
  MainWindow w(f.options());
  ASSERT_TRUE(w.selectBackend("emulator", "127.0.0.1:9"));  // discard port: nobody answers
  EXPECT_FALSE(w.arm());
  EXPECT_TRUE(w.statusMessage().contains(
      QStringLiteral("no rig-emulator answered at 127.0.0.1:9 within 500 ms")))
      << w.statusMessage().toStdString();
  EXPECT_FALSE(w.running());
}

TEST(MainWindow, AnUnstableSampledDesignIsRefusedAtArmWithTheReason) {
  application();
  Fixture f;
  MainWindow w(f.options());
  widgets::ControllerDesignParameters p = w.controllerPanel()->parameters();
  p.controller = ControllerKind::RobustPid;
  p.inertiaEstimate = 0.07;  // below the 0.0789 at which the PID loop goes unstable (X7)
  w.controllerPanel()->setParameters(p);
  EXPECT_FALSE(w.arm());
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("the design check failed: robust PID")))
      << w.statusMessage().toStdString();
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("unstable")))
      << w.statusMessage().toStdString();
  p.inertiaEstimate = 0.71;
  w.controllerPanel()->setParameters(p);
  EXPECT_TRUE(w.arm()) << w.statusMessage().toStdString();
}

}  // namespace rigbench::app
