// The emulator's headers come before Qt's: Qt defines `signals` as a macro, and the joint
// simulator has a member of that name.
#ifdef RIGBENCH_TEST_EMULATOR
#include <atomic>
#include <chrono>
#include <thread>

#include "app/emulator/rigEmulator.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#endif

#include <algorithm>
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QDockWidget>
#include <QElapsedTimer>
#include <QFile>
#include <QGuiApplication>
#include <QMenu>
#include <QMessageBox>
#include <QPushButton>
#include <QScreen>
#include <QSettings>
#include <QStatusBar>
#include <QTabWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include "app/gui/identificationWizardProcedures.h"
#include "app/gui/mainWindow.h"
#include "app/session/rigBackends.h"
#include "core/params/parameterFile.h"
#include "db/calibrationStore.h"
#include "db/runDatabase.h"
#include "widgets/bodeView.h"
#include "widgets/controllerPanel.h"
#include "widgets/diagnosisPanel.h"
#include "widgets/livePlot.h"
#include "widgets/nyquistView.h"
#include "widgets/rigStatusPanel.h"
#include "widgets/runBrowser.h"
#include "widgets/trajectoryDesigner.h"

#include "tests/support/storedCalibrations.h"

namespace rigbench::app {
namespace {

QApplication& application() {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "app_tests";
  static char* argv[] = {name, nullptr};
  // One per process (another test file of app_tests may have made it); never destroyed.
  static QApplication* app = qobject_cast<QApplication*>(QCoreApplication::instance())
                                 ? qobject_cast<QApplication*>(QCoreApplication::instance())
                                 : new QApplication(argc, argv);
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
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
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
  // A second run: while it runs, the status bar does not show the first run's jitter as its own.
  EXPECT_TRUE(w.jitterText().contains(QStringLiteral("\u00b5s"))) << w.jitterText().toStdString();
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  ASSERT_TRUE(w.start());
  EXPECT_TRUE(w.jitterText().contains(QStringLiteral("measuring"))) << w.jitterText().toStdString();
  // While it runs the field is live: this run's wake-ups so far (it used to wait for the end).
  {
    QElapsedTimer t;
    t.start();
    while (w.running() && !w.jitterText().contains(QStringLiteral("live")) && t.elapsed() < 20000)
      QApplication::processEvents(QEventLoop::AllEvents, 20);
  }
  EXPECT_TRUE(w.jitterText().contains(QStringLiteral("\u00b5s (live)")))
      << w.jitterText().toStdString();
  ASSERT_TRUE(waitForEnd(w, 30000));
  EXPECT_TRUE(w.jitterText().contains(QStringLiteral("\u00b5s"))) << w.jitterText().toStdString();
  EXPECT_FALSE(w.jitterText().contains(QStringLiteral("live"))) << w.jitterText().toStdString();
  // Every tick of the simulator had a fresh frame: the rig status says none was missing.
  EXPECT_EQ(w.rigStatus()->staleText(), QStringLiteral("0 of %1 ticks").arg(w.lastResult()->ticks));
  // The rig status shows the last sample: the standard move ends at rest at 0 rad, inside the
  // supervisor's angle band, with the priority the control thread got.
  using Rs = widgets::RigStatusPanel;
  EXPECT_EQ(w.rigStatus()->limitText(Rs::Angle), QStringLiteral("-0.25 \u2026 0.85 rad"));
  EXPECT_NE(w.rigStatus()->valueText(Rs::Angle), QStringLiteral("\u2014"));
  EXPECT_LT(w.rigStatus()->usedFraction(Rs::Angle), 0.9);
  EXPECT_TRUE(w.rigStatus()->realtimeText().contains(QStringLiteral("SCHED_FIFO")))
      << w.rigStatus()->realtimeText().toStdString();
  // The live plot draws the run's supervisor limits (resources defaults: -0.25 .. 0.85 rad).
  EXPECT_EQ(w.livePlot()->limitLines("angle"), (std::vector<double>{-0.25, 0.85}));
}

TEST(MainWindow, TheEmergencyStopShortcutTripsTheSupervisorAndBlocksReArming) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.show();
  w.setRunDuration(30.0);
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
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
  // The operator's stop has no measured value: none is shown, never "operator = nan".
  EXPECT_EQ(runs[0].tripReason.find("nan"), std::string::npos) << runs[0].tripReason;
}

TEST(MainWindow, AnInvalidDesignIsNotDrawnAsIfItWereTheLastValidOne) {
  application();
  Fixture f;
  MainWindow w(f.options());
  ASSERT_EQ(w.bodeView()->annotatedMargins().size(), 1u);
  widgets::ControllerDesignParameters p = w.controllerPanel()->parameters();
  p.pdZeta = 0.0;
  w.controllerPanel()->setParameters(p);
  EXPECT_TRUE(w.bodeView()->annotatedMargins().empty());
  EXPECT_NE(w.bodeView()->annotationText().find("Invalid design, nothing drawn: \u03b6 = 0"),
            std::string::npos)
      << w.bodeView()->annotationText();
  EXPECT_TRUE(w.nyquistView()->verdicts().empty());
  EXPECT_NE(w.nyquistView()->verdictText().find("Invalid design"), std::string::npos)
      << w.nyquistView()->verdictText();
  w.show();
  QApplication::processEvents();
  w.grab().save(screenshotPath("mainWindow_invalidDesign.png"));
  p.pdZeta = 0.9;
  w.controllerPanel()->setParameters(p);
  EXPECT_EQ(w.bodeView()->annotatedMargins().size(), 1u);
}

/// Processes events for `ms` milliseconds.
void spin(int ms) {
  QElapsedTimer t;
  t.start();
  while (t.elapsed() < ms) QApplication::processEvents(QEventLoop::AllEvents, 5);
}

/// A wall-clock run of 30 s, 200 ms under way.
void startLongRun(MainWindow& w) {
  w.show();
  w.setRunDuration(30.0);
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  ASSERT_TRUE(w.start()) << w.statusMessage().toStdString();
  spin(200);
  ASSERT_TRUE(w.running());
}

/// After the stop acted (synchronously), the run must end by the GUI tick after next (40 ms
/// each); on a loaded machine the timer can fire late, so the bound is 0.5 s of wall clock.
void expectEmergencyTripSoon(MainWindow& w) {
  EXPECT_EQ(w.statusMessage(), QStringLiteral("EMERGENCY STOP"));
  QElapsedTimer t;
  t.start();
  while (w.running() && t.elapsed() < 500) QApplication::processEvents(QEventLoop::AllEvents, 5);
  std::printf("run ended %lld ms after the stop key\n", static_cast<long long>(t.elapsed()));
  ASSERT_FALSE(w.running());
  ASSERT_TRUE(w.lastResult().has_value());
  EXPECT_EQ(w.lastResult()->outcome, hw::RunOutcome::Tripped);
  EXPECT_EQ(w.lastResult()->trip.what, hw::TripReason::EmergencyStop);
  EXPECT_TRUE(w.supervisorText().contains(QStringLiteral("emergency_stop")))
      << w.supervisorText().toStdString();
}

TEST(MainWindow, F12InsideAModalDialogTripsTheRun) {
  application();
  Fixture f;
  MainWindow w(f.options());
  startLongRun(w);
  // Any application-modal dialog (one a library or the platform opens): Qt ignores the blocked
  // window's shortcuts, application-wide ones too, while it is open.
  QMessageBox box(QMessageBox::Question, QStringLiteral("modal"), QStringLiteral("modal"),
                  QMessageBox::Ok, &w);
  box.setWindowModality(Qt::ApplicationModal);
  bool checked = false;
  QTimer::singleShot(100, &box, [&] {
    EXPECT_EQ(QApplication::activeModalWidget(), &box);
    QTest::keyClick(&box, Qt::Key_F12);
    expectEmergencyTripSoon(w);
    checked = true;
    box.done(0);
  });
  box.exec();
  EXPECT_TRUE(checked);
  EXPECT_TRUE(w.tripLatched());
}

TEST(MainWindow, EscInTheAboutBoxTripsTheRunAndTheBoxBlocksNoWindow) {
  application();
  Fixture f;
  MainWindow w(f.options());
  startLongRun(w);
  QWidget* about = w.showAbout();
  ASSERT_NE(about, nullptr);
  QApplication::processEvents();
  // Nothing blocks the main window: its red button takes clicks.
  EXPECT_EQ(QApplication::activeModalWidget(), nullptr);
  EXPECT_EQ(QGuiApplication::modalWindow(), nullptr);
  EXPECT_TRUE(about->isVisible());
  QTest::keyClick(about, Qt::Key_Escape);
  expectEmergencyTripSoon(w);
  EXPECT_TRUE(about->isVisible());  // Esc stopped the rig; it did not close the box
  about->close();
}

TEST(MainWindow, TheRedButtonTripsTheRunWhileTheAboutBoxIsOpen) {
  application();
  Fixture f;
  MainWindow w(f.options());
  startLongRun(w);
  QWidget* about = w.showAbout();
  QApplication::processEvents();
  ASSERT_EQ(QGuiApplication::modalWindow(), nullptr);
  QTest::mouseClick(w.emergencyStopButton(), Qt::LeftButton);
  expectEmergencyTripSoon(w);
  about->close();
}

TEST(MainWindow, TheEmergencyStopBarCannotBeHiddenFromTheViewMenu) {
  application();
  Fixture f;
  MainWindow w(f.options());
  std::unique_ptr<QMenu> menu(w.createPopupMenu());
  ASSERT_NE(menu, nullptr);
  EXPECT_FALSE(menu->actions().isEmpty());  // the docks' toggles are there
  for (const QAction* a : menu->actions()) {
    EXPECT_FALSE(a->text().contains(QStringLiteral("Emergency"), Qt::CaseInsensitive))
        << a->text().toStdString();
  }
}

TEST(MainWindow, CtrlRStartsOnlyARunTheOperatorArmed) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.setRunDuration(2.5);  // the standard trajectory's 2.25 s and the settle margin
  w.setAsFastAsPossible(true);
  w.show();
  w.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&w));
  QTest::keyClick(&w, Qt::Key_R, Qt::ControlModifier);
  spin(50);
  EXPECT_FALSE(w.running());  // one key does not arm and start
  EXPECT_FALSE(w.start());
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("arm first")))
      << w.statusMessage().toStdString();
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  EXPECT_FALSE(w.running());  // arming does not start either
  QTest::keyClick(&w, Qt::Key_R, Qt::ControlModifier);
  EXPECT_TRUE(w.running());
  ASSERT_TRUE(waitForEnd(w, 30000));
  EXPECT_EQ(w.lastResult()->outcome, hw::RunOutcome::Completed);
}

TEST(MainWindow, EscWithNothingArmedLatchesNoTripAndOnAnArmedRunLatchesOne) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.show();
  QTest::keyClick(&w, Qt::Key_Escape);
  QTest::keyClick(&w, Qt::Key_Escape);
  EXPECT_FALSE(w.tripLatched());  // nothing was armed: nothing to stop
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("nothing is armed")))
      << w.statusMessage().toStdString();
  EXPECT_TRUE(w.arm()) << w.statusMessage().toStdString();
  QTest::keyClick(&w, Qt::Key_Escape);
  EXPECT_TRUE(w.tripLatched());  // an armed rig was put in its safe state
  EXPECT_FALSE(w.start());       // disarmed and latched
  QTest::keyClick(&w, Qt::Key_Escape);
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("latched already")))
      << w.statusMessage().toStdString();
  w.acknowledgeTrip();  // one acknowledgement clears it
  EXPECT_FALSE(w.tripLatched());
  EXPECT_TRUE(w.arm()) << w.statusMessage().toStdString();
}

TEST(MainWindow, QuitDuringARunAsksAndOnYesStopsAndRecordsTheRunFirst) {
  application();
  Fixture f;
  MainWindow w(f.options());
  startLongRun(w);
  int asked = 0;
  QString question;
  w.setQuitQuestion([&](const QString& q) {
    ++asked;
    question = q;
    return false;
  });
  EXPECT_FALSE(w.close());  // answered no: the run goes on
  EXPECT_EQ(asked, 1);
  EXPECT_TRUE(question.contains(QStringLiteral("Stop it"))) << question.toStdString();
  EXPECT_TRUE(w.isVisible());
  EXPECT_TRUE(w.running());
  w.setQuitQuestion([&](const QString&) {
    ++asked;
    return true;
  });
  EXPECT_TRUE(w.close());
  EXPECT_EQ(asked, 2);
  EXPECT_FALSE(w.running());  // the control thread was joined before the window closed
  ASSERT_TRUE(w.lastResult().has_value());
  EXPECT_EQ(w.lastResult()->outcome, hw::RunOutcome::Aborted);
  EXPECT_LT(w.lastResult()->runTime, 30.0);
  db::RunDatabase database(f.options().databasePath);
  const std::vector<db::RunInfo> runs = database.findRuns();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].status, db::RunStatus::Aborted);
  EXPECT_NE(runs[0].tripReason.find("quit"), std::string::npos) << runs[0].tripReason;
}

TEST(MainWindow, QuitWithoutARunDoesNotAsk) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.show();
  int asked = 0;
  w.setQuitQuestion([&](const QString&) {
    ++asked;
    return false;
  });
  EXPECT_TRUE(w.close());
  EXPECT_EQ(asked, 0);
}

TEST(MainWindow, SwitchingPdToRobustPidToPdWithTheNyquistTabShownDoesNotCrash) {
  // Reproduced three times by an operator: the Nyquist view's resize handler replotted, the
  // replot resized the canvas again, and the stack overflowed.
  application();
  Fixture f;
  MainWindow w(f.options());
  w.resize(1366, 768);
  w.show();
  QTabWidget* tabs = nullptr;
  for (QWidget* p = w.nyquistView()->parentWidget(); p != nullptr && tabs == nullptr;
       p = p->parentWidget()) {
    tabs = qobject_cast<QTabWidget*>(p);
  }
  ASSERT_NE(tabs, nullptr);
  tabs->setCurrentWidget(w.nyquistView());
  spin(50);
  ASSERT_TRUE(w.nyquistView()->isVisible());
  for (ControllerKind kind : {ControllerKind::RobustPid, ControllerKind::Pd,
                              ControllerKind::RobustPid, ControllerKind::Pd}) {
    widgets::ControllerDesignParameters p = w.controllerPanel()->parameters();
    p.controller = kind;
    w.controllerPanel()->setParameters(p);
    spin(50);
  }
  EXPECT_TRUE(w.nyquistView()->verdictText().rfind("PD: closed loop stable", 0) == 0)
      << w.nyquistView()->verdictText();
  w.grab().save(screenshotPath("mainWindow_nyquistAfterSwitching.png"));
}

/// The window's smallest size in its current state, printed for the record.
QSize minimumOf(MainWindow& w, const char* state) {
  QApplication::processEvents();
  const QSize m = w.minimumSizeHint().expandedTo(w.minimumSize());
  std::printf("minimum size %s: %d x %d\n", state, m.width(), m.height());
  return m;
}

TEST(MainWindow, FitsALaptopScreenWhileReviewingOverlayingAndAfterRedocking) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.show();
  const QSize laptop(1366, 768);
  const auto fits = [&laptop](const QSize& m) {
    return m.width() <= laptop.width() && m.height() <= laptop.height();
  };
  EXPECT_TRUE(fits(minimumOf(w, "at start")));
  w.setRunDuration(2.5);  // the standard trajectory's 2.25 s and the settle margin
  w.setAsFastAsPossible(true);
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
    ASSERT_TRUE(w.start());
    ASSERT_TRUE(waitForEnd(w, 30000));
  }
  EXPECT_TRUE(fits(minimumOf(w, "after two runs")));
  const std::int64_t second = w.lastRunId();
  w.runBrowser()->openRuns({second});
  EXPECT_TRUE(fits(minimumOf(w, "reviewing a run")));
  w.runBrowser()->openRuns({second - 1, second});
  EXPECT_TRUE(fits(minimumOf(w, "overlaying two runs")));
  for (QDockWidget* dock : w.findChildren<QDockWidget*>()) {
    dock->setFloating(true);
    QApplication::processEvents();
    dock->setFloating(false);
  }
  EXPECT_TRUE(fits(minimumOf(w, "after re-docking every dock")));
  w.resize(laptop);
  QApplication::processEvents();
  EXPECT_EQ(w.size(), laptop);
  // The status bar (rate, overruns, supervisor) is inside the window at that size.
  EXPECT_LE(w.statusBar()->geometry().bottom(), laptop.height());
  w.grab().save(screenshotPath("mainWindow_1366x768.png"));
}

TEST(MainWindow, AChangedSettingIsInTheSettingsFileWithoutClosingTheWindow) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.show();
  widgets::ControllerDesignParameters p = w.controllerPanel()->parameters();
  p.controller = ControllerKind::HInfLead;
  p.omegaA = 12.0;
  w.controllerPanel()->setParameters(p);
  w.setRunDuration(7.25);
  spin(600);  // no close: as if the program crashed now
  ASSERT_TRUE(w.isVisible());
  QSettings s(QString::fromStdString(f.options().settingsPath), QSettings::IniFormat);
  const QVariantMap controller = s.value(QStringLiteral("controller")).toMap();
  EXPECT_EQ(controller.value(QStringLiteral("controller")).toInt(),
            static_cast<int>(ControllerKind::HInfLead));
  EXPECT_EQ(controller.value(QStringLiteral("omegaA")).toDouble(), 12.0);
  EXPECT_EQ(s.value(QStringLiteral("run/duration")).toDouble(), 7.25);
}

TEST(MainWindow, PauseHoldsTheRunAndAbortRecordsItAsAborted) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.show();
  w.setRunDuration(30.0);
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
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
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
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
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  ASSERT_TRUE(w.start()) << w.statusMessage().toStdString();
  widgets::ControllerDesignParameters p = w.controllerPanel()->parameters();
  p.controller = ControllerKind::HInfLead;
  w.controllerPanel()->setParameters(p);
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("controller = pd -> hinf")))
      << w.statusMessage().toStdString();
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("disarm")))
      << w.statusMessage().toStdString();
  // What is shown is what runs: the panel is back on PD, the views with it.
  EXPECT_EQ(w.controllerPanel()->parameters().controller, ControllerKind::Pd);
  ASSERT_EQ(w.bodeView()->annotatedMargins().size(), 1u);
  EXPECT_NEAR(w.bodeView()->annotatedMargins()[0].margins.phaseMarginDeg, 65.68235916, 1e-5);
  // The refusal stays readable whole, wrapped, in the Messages dock.
  EXPECT_TRUE(w.messageLog().contains(w.statusMessage())) << w.messageLog().toStdString();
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
    ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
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

// The window opens covering the primary screen's available geometry and maximised (at
// 1920 x 1200 it was 1600 x 1000, the frequency-response dock's plots cut at its right edge);
// a geometry the user left is restored as it was, not maximised over.
TEST(MainWindow, OpensMaximisedOverTheAvailableScreenUnlessAGeometryWasSaved) {
  application();
  Fixture f;
  const QRect available = QGuiApplication::primaryScreen()->availableGeometry();
  {
    MainWindow w(f.options());
    EXPECT_EQ(w.size(), available.size());
    w.showFittingTheScreen();
    QApplication::processEvents();
    EXPECT_TRUE(w.isMaximized());
    w.showNormal();
    w.resize(640, 480);
    QApplication::processEvents();
    w.close();
  }
  MainWindow again(f.options());
  again.showFittingTheScreen();
  QApplication::processEvents();
  EXPECT_FALSE(again.isMaximized());
  EXPECT_EQ(again.size(), QSize(640, 480));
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
  // Beside the gains, before anyone arms: the same check, in red.
  EXPECT_FALSE(w.controllerPanel()->designCheckOk());
  EXPECT_TRUE(w.controllerPanel()->designCheckText().contains(QStringLiteral("unstable")))
      << w.controllerPanel()->designCheckText().toStdString();
  // The refused start is a refused run (it was stored as nothing, and by the loop as aborted),
  // with the reason the operator saw as its event.
  {
    db::RunDatabase database(f.options().databasePath);
    const std::vector<db::RunInfo> runs = database.findRuns();
    ASSERT_EQ(runs.size(), 1u);
    EXPECT_EQ(runs[0].status, db::RunStatus::Refused);
    EXPECT_EQ(runs[0].sampleCount, 0u);
    EXPECT_EQ(runs[0].tripReason, w.statusMessage().toStdString());
    const std::vector<db::Event> events = database.events(runs[0].id);
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].kind, db::EventKind::Refusal);
    EXPECT_EQ(events[0].text, w.statusMessage().toStdString());
    EXPECT_EQ(w.runBrowser()->visibleRunCount(), 1);
  }
  p.inertiaEstimate = 0.71;
  w.controllerPanel()->setParameters(p);
  EXPECT_TRUE(w.controllerPanel()->designCheckOk());
  EXPECT_TRUE(w.controllerPanel()->designCheckText().startsWith(
      QStringLiteral("Design check at 1000 Hz: passed")))
      << w.controllerPanel()->designCheckText().toStdString();
  EXPECT_TRUE(w.arm()) << w.statusMessage().toStdString();
}

#ifdef RIGBENCH_TEST_EMULATOR
TEST(MainWindow, AnArmAwayFromTheStartIsRefusedThenMovedThereWhenTheOperatorTicksMoveToStart) {
  application();
  emulator::EmulatorConfig config;
  config.rig = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  config.port = 0;
  config.initialAngle = 0.1;  // at rest 0.1 rad from the standard trajectory's start (0 rad)
  emulator::RigEmulator card(config);
  std::atomic<bool> stop{false};
  std::thread cardThread([&] { card.run(stop); });
  struct Join {
    std::atomic<bool>& stop;
    std::thread& thread;
    ~Join() {
      stop.store(true);
      thread.join();
    }
  } join{stop, cardThread};

  Fixture f;
  MainWindow w(f.options());
  w.show();
  w.setRunDuration(2.5);
  ASSERT_TRUE(w.selectBackend("emulator", card.address()));
  EXPECT_FALSE(w.moveToStartBox()->isEnabled());  // nothing to offer yet
  // Arm reads the rig's state in the handshake: refused, the move offered.
  EXPECT_FALSE(w.arm());
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("from the trajectory's start")))
      << w.statusMessage().toStdString();
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("move to start")))
      << w.statusMessage().toStdString();
  EXPECT_TRUE(w.moveToStartBox()->isEnabled());
  EXPECT_FALSE(w.currentExperiment().loop.moveToStart);  // offered, not chosen
  w.moveToStartBox()->setChecked(true);
  EXPECT_TRUE(w.currentExperiment().loop.moveToStart);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));  // the handshake's session ends
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  ASSERT_TRUE(w.start()) << w.statusMessage().toStdString();
  ASSERT_TRUE(waitForEnd(w, 30000));
  ASSERT_TRUE(w.lastResult().has_value());
  EXPECT_EQ(w.lastResult()->outcome, hw::RunOutcome::Completed)
      << w.statusMessage().toStdString() << " " << w.lastResult()->warning;
  // 0.1 rad at up to 0.1 rad/s: the run was extended by the move (about 1 s and more).
  EXPECT_NE(w.lastResult()->warning.find("moved to the start first"), std::string::npos)
      << w.lastResult()->warning;
  EXPECT_GT(w.lastResult()->runTime, 2.5 + 0.9);
  db::RunDatabase database(f.options().databasePath);
  const std::vector<db::RunInfo> runs = database.findRuns();
  ASSERT_EQ(runs.size(), 2u);  // newest first: the run, then the refused start
  EXPECT_EQ(runs[1].status, db::RunStatus::Refused);
  EXPECT_EQ(runs[0].status, db::RunStatus::Completed);
  EXPECT_NE(runs[0].spec.configJson.find("\"moveToStart\": true"), std::string::npos);
}
#endif

TEST(MainWindow, AnArmedRunThatAnEditMakesUnarmableIsDisarmedWithoutRecordingARefusal) {
  application();
  Fixture f;
  MainWindow w(f.options());
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  widgets::ControllerDesignParameters p = w.controllerPanel()->parameters();
  p.pdOmegaN = 1e4;  // Kp = 1e8: the design check refuses it
  w.controllerPanel()->setParameters(p);
  EXPECT_TRUE(w.statusMessage().startsWith(QStringLiteral("Disarmed")))
      << w.statusMessage().toStdString();
  EXPECT_TRUE(db::RunDatabase(f.options().databasePath).findRuns().empty());
  EXPECT_FALSE(w.arm());  // the operator's Arm is recorded
  EXPECT_EQ(db::RunDatabase(f.options().databasePath).findRuns().size(), 1u);
}

TEST(MainWindow, TheDesignCheckOverrideAsksFirstIsRedWhileSetAndIsRecordedWithTheRun) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.show();
  w.setRunDuration(2.5);
  w.setAsFastAsPossible(true);
  widgets::ControllerDesignParameters p = w.controllerPanel()->parameters();
  p.controller = ControllerKind::RobustPid;
  p.inertiaEstimate = 0.07;  // unstable at 1 kHz (|z| = 1.00009)
  w.controllerPanel()->setParameters(p);
  QCheckBox* box = w.controllerPanel()->overrideCheckBox();
  QStringList asked;
  bool answer = false;
  w.controllerPanel()->setOverrideQuestion([&](const QString& question) {
    asked << question;
    return answer;
  });
  box->click();  // "no": nothing overridden
  ASSERT_EQ(asked.size(), 1);
  EXPECT_TRUE(asked[0].contains(QStringLiteral("unstable"))) << asked[0].toStdString();
  EXPECT_FALSE(box->isChecked());
  EXPECT_FALSE(w.controllerPanel()->overrideDesignCheck());
  EXPECT_FALSE(w.arm());
  answer = true;
  box->click();
  EXPECT_TRUE(box->isChecked());
  EXPECT_TRUE(box->styleSheet().contains(QStringLiteral("#d00000")));
  EXPECT_TRUE(w.controllerPanel()->designCheckText().contains(
      QStringLiteral("design check overridden by the operator")))
      << w.controllerPanel()->designCheckText().toStdString();
  w.resize(1366, 768);
  QApplication::processEvents();
  w.grab().save(screenshotPath("mainWindow_overrideDesignCheck.png"));
  w.controllerPanel()->grab().save(screenshotPath("controllerPanel_override.png"));
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  ASSERT_TRUE(w.start()) << w.statusMessage().toStdString();
  ASSERT_TRUE(waitForEnd(w, 30000));
  db::RunDatabase database(f.options().databasePath);
  const db::RunInfo run = database.run(w.lastRunId());
  EXPECT_NE(run.spec.configJson.find("\"overrideDesignCheck\": true"), std::string::npos)
      << run.spec.configJson;
  const std::vector<db::Event> events = database.events(run.id);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events[0].kind, db::EventKind::Annotation);
  EXPECT_NE(events[0].text.find("design check overridden by the operator"), std::string::npos)
      << events[0].text;
  // Clearing never asks, and the box is plain again.
  box->click();
  EXPECT_EQ(asked.size(), 2);
  EXPECT_FALSE(w.controllerPanel()->overrideDesignCheck());
  EXPECT_TRUE(box->styleSheet().isEmpty());
}

TEST(MainWindow, AnUnstableOrTooFastRetuneWhileRunningIsRefusedWithTheReasonBesideTheGains) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.setRunDuration(30.0);
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  ASSERT_TRUE(w.start()) << w.statusMessage().toStdString();
  const widgets::ControllerDesignParameters running = w.controllerPanel()->parameters();
  widgets::ControllerDesignParameters p = running;
  p.pdOmegaN = 1e4;  // Kp = 1e8: crossover far beyond pi/T, unstable at 1 kHz
  w.controllerPanel()->setParameters(p);
  EXPECT_TRUE(w.statusMessage().contains(QStringLiteral("the design check failed")))
      << w.statusMessage().toStdString();
  // Beside the gains: the reason, in red; the panel shows the gains that run.
  EXPECT_FALSE(w.controllerPanel()->designCheckOk());
  EXPECT_TRUE(w.controllerPanel()->designCheckText().contains(QStringLiteral("refused")))
      << w.controllerPanel()->designCheckText().toStdString();
  EXPECT_TRUE(w.controllerPanel()->designCheckText().contains(QStringLiteral("pi/T")))
      << w.controllerPanel()->designCheckText().toStdString();
  EXPECT_EQ(w.controllerPanel()->parameters().pdOmegaN, running.pdOmegaN);
  // A change that passes is still applied.
  p.pdOmegaN = 20.0;
  w.controllerPanel()->setParameters(p);
  QElapsedTimer t;
  t.start();
  while (w.running() && w.appliedRetunes() == 0 && t.elapsed() < 20000)
    QApplication::processEvents(QEventLoop::AllEvents, 20);
  EXPECT_EQ(w.appliedRetunes(), 1);
  EXPECT_TRUE(w.controllerPanel()->designCheckOk());
  w.abort();
  ASSERT_TRUE(waitForEnd(w, 30000));
}

}  // namespace rigbench::app

namespace rigbench::app {
namespace {

// The session keeps the window's consumer callback beyond arm(): it must reach the run's own
// rings, not arm()'s locals, through a disarm, a re-arm by a design change and a new arm.
TEST(MainWindow, ArmingDisarmingAndReArmingFeedsTheLivePlotFromTheRunThatRuns) {
  application();
  Fixture f;
  MainWindow w(f.options());
  w.show();
  w.setRunDuration(2.5);
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  w.abort();  // disarms the run that never started
  EXPECT_FALSE(w.start());
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  widgets::ControllerDesignParameters p = w.controllerPanel()->parameters();
  p.pdZeta = 0.8;
  w.controllerPanel()->setParameters(p);  // re-arms: a new session, the old one released
  ASSERT_TRUE(w.statusMessage().startsWith(QStringLiteral("Re-armed")))
      << w.statusMessage().toStdString();
  ASSERT_TRUE(w.start()) << w.statusMessage().toStdString();
  ASSERT_TRUE(waitForEnd(w, 30000));
  ASSERT_TRUE(w.lastResult().has_value());
  EXPECT_EQ(w.lastResult()->outcome, hw::RunOutcome::Completed) << w.statusMessage().toStdString();
  // Every tick reached the GUI's ring (plotted) and the live plot's (collected or dropped).
  EXPECT_EQ(w.plottedSamples(), w.lastResult()->ticks);
  EXPECT_EQ(w.livePlot()->collectedSamples() + w.livePlot()->drops(), w.lastResult()->ticks);
}

}  // namespace
}  // namespace rigbench::app

namespace rigbench::app {
namespace {

// The designer reads no file: the window parses the rig once and gives it to the designer (its
// standard move passes); a parameter file that cannot be used is named in the designer's refusal
// and Arm is refused with it.
TEST(MainWindow, GivesTheDesignerTheRigItParsedAndNamesAFileThatCannotBeUsed) {
  application();
  {
    Fixture f;
    MainWindow w(f.options());
    EXPECT_TRUE(w.trajectoryDesigner()->feasible())
        << w.trajectoryDesigner()->statusText().toStdString();
  }
  Fixture f;
  const QString missing = f.dir.filePath(QStringLiteral("no-such-rig.toml"));
  const QByteArray before = qgetenv("RIGBENCH_PARAMETERS");
  const bool had = qEnvironmentVariableIsSet("RIGBENCH_PARAMETERS");
  qputenv("RIGBENCH_PARAMETERS", missing.toLocal8Bit());
  {
    MainWindow w(f.options());
    EXPECT_FALSE(w.trajectoryDesigner()->feasible());
    EXPECT_TRUE(w.trajectoryDesigner()->statusText().contains(missing))
        << w.trajectoryDesigner()->statusText().toStdString();
    EXPECT_FALSE(w.arm());
    EXPECT_TRUE(w.statusMessage().contains(missing)) << w.statusMessage().toStdString();
  }
  if (had) {
    qputenv("RIGBENCH_PARAMETERS", before);
  } else {
    qunsetenv("RIGBENCH_PARAMETERS");
  }
}

// One parameter source: the window reads the rig file once, and that value is what the designer
// checks, the controller is built with and the simulator runs. Before, Arm read the file again
// (a file deleted after start-up refused the run: "cannot open the parameter file") and the
// controller kept the compiled-in Table 3.1 geometry and 0.71 kg m^2 whatever the file said.
/// The shipped rig file with k1 22.40 cm (shipped 22.30) and inertia 0.75 kg m^2 (0.71), written
/// to `path`.
void writeRigB(const QString& path) {
  QFile shipped(QString::fromStdString(defaultParameterFilePath()));
  ASSERT_TRUE(shipped.open(QIODevice::ReadOnly));
  QByteArray text = shipped.readAll();
  ASSERT_TRUE(text.contains("k1 = 0.2230") && text.contains("inertia = 0.71"));
  text.replace("k1 = 0.2230", "k1 = 0.2240").replace("inertia = 0.71", "inertia = 0.75");
  QFile other(path);
  ASSERT_TRUE(other.open(QIODevice::WriteOnly));
  other.write(text);
}

TEST(MainWindow, ARunArmedAfterTheRigFileWasDeletedRunsTheRigThatWasLoaded) {
  application();
  Fixture f;
  const QString rigPath = f.dir.filePath(QStringLiteral("rig-b.toml"));
  writeRigB(rigPath);
  const QByteArray before = qgetenv("RIGBENCH_PARAMETERS");
  const bool had = qEnvironmentVariableIsSet("RIGBENCH_PARAMETERS");
  qputenv("RIGBENCH_PARAMETERS", rigPath.toLocal8Bit());
  auto w = std::make_unique<MainWindow>(f.options());
  if (had) {
    qputenv("RIGBENCH_PARAMETERS", before);
  } else {
    qunsetenv("RIGBENCH_PARAMETERS");
  }
  ASSERT_TRUE(QFile::remove(rigPath));
  EXPECT_TRUE(w->trajectoryDesigner()->feasible())
      << w->trajectoryDesigner()->statusText().toStdString();
  w->setRunDuration(2.5);
  w->setAsFastAsPossible(true);
  ASSERT_TRUE(w->arm()) << w->statusMessage().toStdString();
  ASSERT_TRUE(w->start()) << w->statusMessage().toStdString();
  ASSERT_TRUE(waitForEnd(*w, 60000));
  const std::int64_t id = w->lastRunId();
  w.reset();
  db::RunDatabase database(f.options().databasePath);
  const db::RunInfo run = database.run(id);
  ASSERT_EQ(run.status, db::RunStatus::Completed) << run.tripReason;
  // The controller: the file's geometry and inertia, as stored with the run.
  const hw::Experiment e = hw::experimentFromJson(run.spec.configJson);
  EXPECT_DOUBLE_EQ(e.law.geometry.k1, 0.2240);
  EXPECT_DOUBLE_EQ(e.checks.plantInertia, 0.75);
  // The simulator: at rest at gamma = 0 (the standard move's start) actuator 1 is k1 long
  // (pivot 1, the axis and the arm's tip in a line), so its LVDT reads k1 - rho10 plus the load
  // cell's deflection F / k_s: 3.1 mm with the file's k1 (2.1 mm with the shipped one).
  const std::vector<double> lvdt = database.readChannel(id, "lvdt1", 0, 1);
  const std::vector<double> force = database.readChannel(id, "fs1", 0, 1);
  ASSERT_EQ(lvdt.size(), 1u);
  ASSERT_EQ(force.size(), 1u);
  EXPECT_NEAR(lvdt[0] - force[0] / 3.7592e6, 0.2240 - 0.2209, 5e-5);
  // And the controller, with the same geometry, measures the arm where it is.
  const std::vector<double> angle = database.readChannel(id, "gamma", 0, 1);
  ASSERT_EQ(angle.size(), 1u);
  EXPECT_NEAR(angle[0], 0.0, 2e-3);
}

// The calibration and identification wizards and the diagnosis panel are given the rig model the
// window loaded, as the run is: with the file deleted after start-up (and RIGBENCH_PARAMETERS
// still naming it), the kinematic wizard starts from that file's geometry (k1 22.40 cm), the
// identification identifies that rig, and a diagnosis gets as far as the runs it is asked for.
// Before, each read the file again: "cannot open" the deleted file, or the shipped k1 22.30 cm.
TEST(MainWindow, TheWizardsAndTheDiagnosisUseTheRigModelTheWindowLoaded) {
  application();
  Fixture f;
  const QString rigPath = f.dir.filePath(QStringLiteral("rig-b.toml"));
  writeRigB(rigPath);
  const QByteArray before = qgetenv("RIGBENCH_PARAMETERS");
  const bool had = qEnvironmentVariableIsSet("RIGBENCH_PARAMETERS");
  qputenv("RIGBENCH_PARAMETERS", rigPath.toLocal8Bit());
  struct Restore {
    QByteArray before;
    bool had;
    ~Restore() {
      if (had) {
        qputenv("RIGBENCH_PARAMETERS", before);
      } else {
        qunsetenv("RIGBENCH_PARAMETERS");
      }
    }
  } restore{before, had};
  MainWindow w(f.options());
  ASSERT_TRUE(QFile::remove(rigPath));

  const WizardRig rig = w.wizardRig();
  ASSERT_TRUE(rig.model);
  EXPECT_EQ(rig.backendOptions.rig, rig.model);  // the simulated rig is the same value
  EXPECT_EQ(rig.model->path, rigPath.toStdString());

  KinematicWizardSettings settings;
  const KinematicWizardStart start = prepareKinematicWizard(rig, settings);
  EXPECT_DOUBLE_EQ(start.inUse.k1, 0.2240);
  EXPECT_NE(start.inUseName.find(rigPath.toStdString()), std::string::npos) << start.inUseName;
  // What the wizards did before (no model given: read the file again) fails on the deleted file.
  WizardRig reading = rig;
  reading.model = nullptr;
  reading.backendOptions.rig = nullptr;
  try {
    (void)prepareKinematicWizard(reading, settings);
    ADD_FAILURE() << "the deleted rig file was read";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(rigPath.toStdString()), std::string::npos) << e.what();
  }

  IdentificationWizardSettings identification;
  identification.forceLoop = false;
  identification.joint = false;
  identification.prbsDurationS = 0.5;
  const IdentificationWizardOutcome identified =
      runIdentificationWizard(rig, identification, {}, {});
  EXPECT_TRUE(identified.completed) << identified.error;

  // Runs 998 and 999 are not in the database: the diagnosis fails there, past its nominal model.
  widgets::DiagnosisPanel& panel = *w.diagnosisPanel();
  panel.addRuns({998, 999}, true);
  panel.setLeaveOneRunOut(true);
  ASSERT_TRUE(panel.start()) << panel.statusText().toStdString();
  QElapsedTimer t;
  t.start();
  while (panel.busy() && t.elapsed() < 60000)
    QApplication::processEvents(QEventLoop::AllEvents, 20);
  ASSERT_FALSE(panel.busy());
  EXPECT_EQ(panel.state(), widgets::DiagnosisPanel::State::Failed);
  const std::string failure = panel.statusText().toStdString();
  EXPECT_NE(failure.find("run 998"), std::string::npos) << failure;
  EXPECT_EQ(failure.find("rig-b.toml"), std::string::npos) << failure;
}

// Issue 12: the workbench's defaults are the thesis's standard conditions (lead-lag force loops,
// as rig.toml's joint_model.forceLoop), and a simulated run starts at rest at its move's first
// angle (before: the proportional loop, and the arm at 0 rad whatever the move).
TEST(MainWindow, ANewWindowRunsTheStandardForceLoopsFromRestAtTheMovesFirstAngle) {
  application();
  Fixture f;
  auto w = std::make_unique<MainWindow>(f.options());
  EXPECT_EQ(w->currentExperiment().forceLoop, "lead_lag");
  hw::TrajectorySpec move;
  move.kind = hw::TrajectoryKind::ViaPoints;
  move.times = {0.0, 1.0, 2.0};
  move.positions = {0.2, 0.4, 0.4};
  move.acceleration = 10.0;
  w->trajectoryDesigner()->setSpec(move);
  w->setRunDuration(2.25);
  w->setAsFastAsPossible(true);
  ASSERT_TRUE(w->arm()) << w->statusMessage().toStdString();
  ASSERT_TRUE(w->start()) << w->statusMessage().toStdString();
  ASSERT_TRUE(waitForEnd(*w, 60000));
  const std::int64_t id = w->lastRunId();
  w.reset();
  db::RunDatabase database(f.options().databasePath);
  const db::RunInfo run = database.run(id);
  ASSERT_EQ(run.status, db::RunStatus::Completed) << run.tripReason;
  EXPECT_EQ(hw::experimentFromJson(run.spec.configJson).forceLoop, "lead_lag");
  const std::vector<double> angle = database.readChannel(id, "gamma", 0, 1);
  ASSERT_EQ(angle.size(), 1u);
  EXPECT_NEAR(angle[0], 0.2, 2e-3);  // at rest where the move starts, not at 0 rad
}

TEST(MainWindow, ARunIsArmedAndRecordedWithTheKinematicAndTheSensorCalibrationInUse) {
  application();
  Fixture f;
  const JointGeometry g = JointGeometry::thesisTable31();
  // Both stay in use: one of each kind.
  const std::vector<db::ParameterSetId> ids = test::storeAndUse(
      f.options().databasePath,
      {test::kinematicCalibration(
           "sim", "kinematic",
           {{"k1", "m", g.k1, 1e-4, false},
            {"k2", "m", g.k2, 0.0, true},
            {"r", "m", g.r, 0.0, true},
            {"rho10", "m", g.rho10, 1e-4, false},
            {"rho20", "m", g.rho20, 1e-6, false},
            {"psi", "rad", g.psi, 1e-4, false}}),
       test::sensorCalibration("sim", "sensors 1", 1,
                               {{"lvdt_gain", "", 1.0, 1.5e-4, false},
                                {"force_offset", "N", 0.5, 0.11, false}})});
  const db::ParameterSetId geometry = ids[0];
  const db::ParameterSetId sensors = ids[1];
  MainWindow w(f.options());
  w.show();
  w.setRunDuration(2.5);
  w.setAsFastAsPossible(true);
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  const QString armed = w.statusMessage();
  EXPECT_TRUE(armed.contains(
      QStringLiteral("with calibrations %1 (kinematic), %2 (sensors1)").arg(geometry).arg(sensors)))
      << armed.toStdString();
  ASSERT_TRUE(w.start()) << w.statusMessage().toStdString();
  ASSERT_TRUE(waitForEnd(w, 60000));
  ASSERT_NE(w.lastRunId(), 0);
  db::RunDatabase database(f.options().databasePath);
  db::CalibrationStore store(database);
  EXPECT_EQ(database.run(w.lastRunId()).spec.calibrationId, geometry);
  EXPECT_EQ(store.runCalibrations(w.lastRunId()),
            (std::vector<db::ParameterSetId>{geometry, sensors}));
}

}  // namespace
}  // namespace rigbench::app
