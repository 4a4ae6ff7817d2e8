// The workbench and the command line run an experiment through the same session (app::RunSession)
// and so store the same thing about the same run: completion, a trip, a refusal. Before, the
// workbench assembled its own run: it stored no trip event, its refusals read "Refused: ..." where
// the command line's read "arm refused: ...", and its version text was its own.
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QTemporaryDir>

#include "app/gui/mainWindow.h"
#include "app/session/experimentSession.h"
#include "app/session/rigBackends.h"
#include "app/session/softwareVersion.h"
#include "db/runDatabase.h"
#include "hw/trajectorySpec.h"
#include "widgets/controllerPanel.h"
#include "widgets/runBrowser.h"
#include "widgets/runTableModel.h"

namespace rigbench::app {
namespace {

QApplication& application() {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "app_tests";
  static char* argv[] = {name, nullptr};
  static QApplication* app = qobject_cast<QApplication*>(QCoreApplication::instance())
                                 ? qobject_cast<QApplication*>(QCoreApplication::instance())
                                 : new QApplication(argc, argv);
  return *app;
}

struct Fixture {
  QTemporaryDir dir;
  std::string file(const char* name) const {
    return dir.filePath(QString::fromLatin1(name)).toStdString();
  }
  MainWindowOptions options() const {
    MainWindowOptions o;
    o.databasePath = file("workbench.sqlite");
    o.settingsPath = file("settings.ini");
    o.restoreSettings = false;
    return o;
  }
};

bool waitForEnd(const MainWindow& w, int timeoutMs) {
  QElapsedTimer t;
  t.start();
  while (w.running() && t.elapsed() < timeoutMs) {
    QApplication::processEvents(QEventLoop::AllEvents, 20);
  }
  return !w.running();
}

/// The same experiment the command line's way (`rigbench-cli run`: ExperimentSession).
SessionResult runAsTheCommandLine(const hw::Experiment& e, const std::string& path,
                                  bool emergencyStop = false) {
  BackendOptions where;
  where.initialAngle = hw::makeTrajectory(e.trajectory)->sample(0.0).position;
  where.forceLoop = e.forceLoop;
  const std::unique_ptr<RigInterface> rig = makeBackend(e.backend, where);
  SessionOptions options;
  options.databasePath = path;
  options.tags = {"workbench"};
  ExperimentSession session(e, *rig, options);
  if (emergencyStop) session.emergencyStop();  // forwarded at the start: trips at once
  return session.run();
}

struct Stored {
  db::RunInfo run;
  std::vector<db::Event> events;
};

Stored stored(const std::string& path, db::RunId id) {
  db::RunDatabase database(path);
  return {database.run(id), database.events(id)};
}

void expectSameStamp(const Stored& a, const Stored& b) {
  EXPECT_EQ(a.run.spec.softwareVersion, b.run.spec.softwareVersion);
  EXPECT_EQ(a.run.spec.softwareVersion, softwareVersion());
  EXPECT_EQ(a.run.spec.sourceRevision, b.run.spec.sourceRevision);
  EXPECT_EQ(a.run.spec.sourceRevision, sourceRevision());
  EXPECT_EQ(a.run.spec.configJson, b.run.spec.configJson);
  EXPECT_EQ(a.run.spec.tags, b.run.spec.tags);
  EXPECT_EQ(a.run.status, b.run.status);
}

TEST(OnePath, ACompletedRunIsStoredAlikeByTheWorkbenchAndTheCommandLine) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.setRunDuration(2.5);
  w.setAsFastAsPossible(true);  // lockstep: the same samples both ways
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  ASSERT_TRUE(w.start()) << w.statusMessage().toStdString();
  ASSERT_TRUE(waitForEnd(w, 60000));
  const Stored workbench = stored(f.options().databasePath, w.lastRunId());
  ASSERT_EQ(workbench.run.status, db::RunStatus::Completed) << workbench.run.tripReason;

  const std::string cliPath = f.file("cli.sqlite");
  const SessionResult cli =
      runAsTheCommandLine(hw::experimentFromJson(workbench.run.spec.configJson), cliPath);
  const Stored command = stored(cliPath, cli.run);
  expectSameStamp(workbench, command);
  EXPECT_EQ(workbench.run.tripReason, command.run.tripReason);
  EXPECT_EQ(workbench.run.sampleCount, command.run.sampleCount);
  EXPECT_EQ(workbench.run.statistics.drops, command.run.statistics.drops);
  EXPECT_EQ(workbench.events.size(), command.events.size());
  // Lockstep on the same simulated rig: the same measured angle, sample for sample.
  db::RunDatabase a(f.options().databasePath);
  db::RunDatabase b(cliPath);
  EXPECT_EQ(a.readChannel(workbench.run.id, "gamma"), b.readChannel(command.run.id, "gamma"));

  // The run's details in the workbench name the version, the revision and the calibration.
  widgets::RunTableModel& model = w.runBrowser()->model();
  const int row = model.rowOf(workbench.run.id);
  ASSERT_GE(row, 0);
  const QString details =
      model.data(model.index(row, widgets::RunTableModel::Id), Qt::ToolTipRole).toString();
  EXPECT_TRUE(details.contains(QString::fromStdString("revision " + sourceRevision())))
      << details.toStdString();
  EXPECT_TRUE(details.contains(QString::fromStdString("software " + softwareVersion())))
      << details.toStdString();
  EXPECT_TRUE(details.contains(QStringLiteral("calibration none"))) << details.toStdString();
}

TEST(OnePath, ATripIsStoredAlikeWithItsTripEvent) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.setRunDuration(2.5);
  w.setAsFastAsPossible(true);
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  ASSERT_TRUE(w.start()) << w.statusMessage().toStdString();
  w.emergencyStop();
  ASSERT_TRUE(waitForEnd(w, 60000));
  const Stored workbench = stored(f.options().databasePath, w.lastRunId());

  const std::string cliPath = f.file("cli.sqlite");
  const SessionResult cli =
      runAsTheCommandLine(hw::experimentFromJson(workbench.run.spec.configJson), cliPath, true);
  const Stored command = stored(cliPath, cli.run);
  expectSameStamp(workbench, command);
  ASSERT_EQ(workbench.run.status, db::RunStatus::Tripped);
  for (const Stored* s : {&workbench, &command}) {
    // The reason in the operator's words (no "= nan" for a trip without a value), and the trip
    // as the run's event, at its time, with the same words.
    EXPECT_EQ(s->run.tripReason.rfind("emergency_stop: operator at t = ", 0), 0u)
        << s->run.tripReason;
    ASSERT_EQ(s->events.size(), 1u) << s->run.tripReason;
    EXPECT_EQ(s->events[0].kind, db::EventKind::Trip);
    EXPECT_EQ(s->events[0].text, s->run.tripReason);
  }
}

TEST(OnePath, ARefusedArmIsStoredAlikeWithTheSameReason) {
  application();
  Fixture f;
  MainWindow w(f.options());
  widgets::ControllerDesignParameters p = w.controllerPanel()->parameters();
  p.controller = ControllerKind::RobustPid;
  p.inertiaEstimate = 0.07;  // below the 0.0789 at which the PID loop goes unstable (X7)
  w.controllerPanel()->setParameters(p);
  const hw::Experiment experiment = w.currentExperiment();
  EXPECT_FALSE(w.arm());
  const Stored workbench = stored(f.options().databasePath, w.lastRunId());

  const std::string cliPath = f.file("cli.sqlite");
  const SessionResult cli = runAsTheCommandLine(experiment, cliPath);
  EXPECT_EQ(cli.result.outcome, hw::RunOutcome::Refused);
  const Stored command = stored(cliPath, cli.run);
  expectSameStamp(workbench, command);
  EXPECT_EQ(workbench.run.status, db::RunStatus::Refused);
  EXPECT_EQ(workbench.run.tripReason, command.run.tripReason);
  EXPECT_EQ(workbench.run.tripReason.rfind("arm refused: the design check failed: robust PID", 0),
            0u)
      << workbench.run.tripReason;
  EXPECT_EQ(workbench.run.tripReason, w.statusMessage().toStdString());  // what the operator saw
  ASSERT_EQ(workbench.events.size(), 1u);
  ASSERT_EQ(command.events.size(), 1u);
  EXPECT_EQ(workbench.events[0].kind, db::EventKind::Refusal);
  EXPECT_EQ(workbench.events[0].text, command.events[0].text);
}

// Before, the designer swapped in limits of its own when the rig file could not be read, and the
// standard move passed them: the workbench armed against a rig nobody described.
TEST(OnePath, WithoutAReadableRigFileTheWorkbenchRefusesToArmNamingTheFile) {
  application();
  Fixture f;
  const std::string missing = f.file("no-such-rig.toml");
  const QByteArray before = qgetenv("RIGBENCH_PARAMETERS");
  const bool had = qEnvironmentVariableIsSet("RIGBENCH_PARAMETERS");
  qputenv("RIGBENCH_PARAMETERS", QByteArray::fromStdString(missing));
  MainWindow w(f.options());
  if (had) {
    qputenv("RIGBENCH_PARAMETERS", before);
  } else {
    qunsetenv("RIGBENCH_PARAMETERS");
  }
  EXPECT_FALSE(w.arm());
  const std::string status = w.statusMessage().toStdString();
  EXPECT_EQ(
      status.rfind("Refused: the trajectory is infeasible: no rig to check the move against", 0),
      0u)
      << status;
  EXPECT_NE(status.find(missing), std::string::npos) << status;
  EXPECT_FALSE(w.running());
}

}  // namespace
}  // namespace rigbench::app
