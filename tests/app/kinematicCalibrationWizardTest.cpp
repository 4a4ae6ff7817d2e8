// The kinematic calibration wizard end to end on the simulated rig whose TRUE geometry differs
// from the one the controller believes (Table 3.1, resources/rig.toml): the result page shows the
// truth, Save stores it; a cancelled run, a refused fit (r alone fixed: thesis C2) and the
// emergency stop show why and store nothing. Screenshots of every page (offscreen grabs).
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QElapsedTimer>
#include <QMenu>
#include <QMenuBar>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>

#include "app/gui/kinematicCalibrationWizard.h"
#include "app/gui/mainWindow.h"
#include "core/params/parameterFile.h"
#include "db/calibrationStore.h"
#include "db/runDatabase.h"
#include "widgets/calibrationResidualPlot.h"

#include "tests/app/wizardTestFixture.h"
#include "tests/support/storedCalibrations.h"

namespace rigbench::app {
namespace {

using namespace wizardTest;  // NOLINT(google-build-using-namespace): the shared fixture

// The rig as built (as tests/session/kinematicCalibrationRunTest): Table 3.1 with k1 +1.5 mm,
// rho10 +1.0 mm, rho20 +1.2 mm, psi -0.006 rad; r and k2 as measured (the drawing's).
constexpr double kTrueK1 = 0.2245;
constexpr double kTrueRho10 = 0.2219;
constexpr double kTrueRho20 = 0.2216;
constexpr double kTruePsi = 0.627;

// The simulated rig's parameter file: resources/rig.toml with the true geometry.
// The simulated rig with the true geometry in its parameter file (resources/rig.toml edited).
WizardRig trueRig(const QTemporaryDir& dir) {
  return simulatedRig(dir, writeEditedRig(dir, "rig-as-built.toml", [](std::string rig) {
                        rig = replaced(rig, "k1 = 0.2230 ", "k1 = 0.2245 ");
                        rig = replaced(rig, "rho10 = 0.2209 ", "rho10 = 0.2219 ");
                        rig = replaced(rig, "rho20 = 0.2204 ", "rho20 = 0.2216 ");
                        return replaced(rig, "psi = 0.633 ", "psi = 0.627 ");
                      }));
}

// Row of each parameter in the table (KinematicParameter order).
constexpr int kK1 = 0, kK2 = 1, kR = 2, kRho10 = 3, kRho20 = 4, kPsi = 5;

// The settings page names the sensor calibrations in use, which correct the poses' lengths.
TEST(KinematicCalibrationWizard, NamesTheSensorCalibrationsThatCorrectThePoses) {
  application();
  QTemporaryDir dir;
  const WizardRig rig = simulatedRig(dir);
  const std::vector<db::ParameterSetId> ids = test::storeAndUse(
      rig.databasePath,
      {test::sensorCalibration("sim", "sensors 2", 2, {{"lvdt_offset", "m", 4e-4, 1e-5, false}})});
  const KinematicWizardStart start = prepareKinematicWizard(rig, KinematicWizardSettings{});
  EXPECT_EQ(start.sensorsInUse, "calibration " + std::to_string(ids[0]) + " (sensors2)");
  KinematicCalibrationWizard wizard(rig);
  wizard.show();
  QApplication::processEvents();
  EXPECT_TRUE(wizard.settingsText().contains(
      QStringLiteral("corrected by the sensor calibrations in use: calibration %1 (sensors2)")
          .arg(ids[0])))
      << wizard.settingsText().toStdString();
  wizard.grab().save(screenshotPath("kinematicWizard_settingsWithSensors.png"));
}

TEST(KinematicCalibrationWizard, ShowsTheSimulatedRigsTrueGeometryAndSavesIt) {
  application();
  QTemporaryDir dir;
  const WizardRig rig = trueRig(dir);
  KinematicCalibrationWizard wizard(rig);
  wizard.show();
  ASSERT_EQ(wizard.currentId(), KinematicCalibrationWizard::SettingsPageId);
  EXPECT_EQ(wizard.posesBox()->value(), 50);
  EXPECT_EQ(wizard.samplesBox()->value(), 100);
  EXPECT_EQ(wizard.fixedBox()->currentIndex(), 0);  // r and k2
  // A fresh database: no sensor calibration corrects the poses' lengths, and the page says so.
  EXPECT_TRUE(wizard.settingsText().contains(
      QStringLiteral("No sensor calibration is in use: the poses' lengths are the raw LVDT")))
      << wizard.settingsText().toStdString();
  QApplication::processEvents();
  wizard.grab().save(screenshotPath("kinematicWizard_settings.png"));

  wizard.next();
  ASSERT_EQ(wizard.currentId(), KinematicCalibrationWizard::RunPageId);
  ASSERT_TRUE(wizard.running());
  EXPECT_FALSE(wizard.button(QWizard::NextButton)->isEnabled());
  ASSERT_TRUE(waitUntil([&] { return wizard.progressBar()->value() > 300; }, 120000));
  wizard.grab().save(screenshotPath("kinematicWizard_run.png"));
  ASSERT_TRUE(waitUntil([&] { return !wizard.running(); }, 180000));
  ASSERT_TRUE(wizard.outcome() && wizard.outcome()->fitted) << wizard.runMessage().toStdString();
  EXPECT_TRUE(wizard.runMessage().contains(QStringLiteral("completed")));
  EXPECT_TRUE(wizard.button(QWizard::NextButton)->isEnabled());

  wizard.next();
  ASSERT_EQ(wizard.currentId(), KinematicCalibrationWizard::ResultPageId);
  QApplication::processEvents();
  wizard.grab().save(screenshotPath("kinematicWizard_result.png"));
  // The page fits a 1366 x 768 screen (its layout did not grow the window).
  EXPECT_LE(wizard.height(), 740);
  EXPECT_LE(wizard.width(), 1366);
  const QTableWidget& t = *wizard.resultTable();
  // The truth within target C4's tolerances (the rig's 12-bit LVDTs: quantisation of C4's size),
  // in mm and rad as shown.
  EXPECT_NEAR(shown(t, kK1, 1), kTrueK1 * 1e3, 1.5);
  EXPECT_NEAR(shown(t, kRho10, 1), kTrueRho10 * 1e3, 1.5);
  EXPECT_NEAR(shown(t, kRho20, 1), kTrueRho20 * 1e3, 0.01);
  EXPECT_NEAR(shown(t, kPsi, 1), kTruePsi, 1e-3);
  // k1 and rho10 move together (both lengthen rho1): their difference is far better determined.
  EXPECT_NEAR(shown(t, kK1, 1) - shown(t, kRho10, 1), (kTrueK1 - kTrueRho10) * 1e3, 0.05);
  // The fixed ones keep the drawing's values; the change is against Table 3.1 (in use).
  EXPECT_EQ(t.item(kK2, 2)->text(), QStringLiteral("(fixed)"));
  EXPECT_EQ(t.item(kR, 2)->text(), QStringLiteral("(fixed)"));
  EXPECT_NEAR(shown(t, kK2, 1), 222.9, 1e-9);
  EXPECT_NEAR(shown(t, kR, 1), 63.74, 1e-9);
  EXPECT_NEAR(shown(t, kRho20, 3), 220.4, 1e-9);
  EXPECT_NEAR(shown(t, kRho20, 4), +1.2, 0.01);
  EXPECT_NEAR(shown(t, kPsi, 4), -0.006, 1e-3);
  EXPECT_GT(shown(t, kK1, 2), 0.0);  // a standard deviation shown for a free parameter
  EXPECT_TRUE(wizard.verdictText().startsWith(QStringLiteral("Accepted")))
      << wizard.verdictText().toStdString();
  EXPECT_TRUE(wizard.conditionText().contains(QStringLiteral("Condition number")));
  EXPECT_TRUE(wizard.conditionText().contains(QStringLiteral("Poorly determined: none")));
  EXPECT_EQ(wizard.residualPlot()->pointCount(), 50);
  ASSERT_TRUE(wizard.saveButton()->isEnabled());
  EXPECT_EQ(storedCalibrationCount(rig), 0u);

  wizard.useBox()->setChecked(true);
  wizard.saveButton()->click();
  ASSERT_NE(wizard.savedId(), 0) << wizard.saveText().toStdString();
  EXPECT_FALSE(wizard.saveButton()->isEnabled());  // saved once
  wizard.grab().save(screenshotPath("kinematicWizard_saved.png"));
  db::RunDatabase database(rig.databasePath);
  db::CalibrationStore store(database);
  ASSERT_EQ(store.list().size(), 1u);
  EXPECT_EQ(store.inUse("sim"), std::optional<db::ParameterSetId>(wizard.savedId()));
  const db::Calibration c = store.get(wizard.savedId());
  EXPECT_EQ(c.procedure, "kinematic");
  ASSERT_EQ(c.sourceRuns.size(), 1u);
  EXPECT_EQ(c.sourceRuns[0], wizard.outcome()->run.session.run);
  ASSERT_NE(c.find("psi"), nullptr);
  EXPECT_NEAR(c.find("psi")->value, kTruePsi, 1e-3);
  EXPECT_TRUE(c.find("k2")->fixed);
}

TEST(KinematicCalibrationWizard, CancelDuringTheRunAbortsItAndSavesNothing) {
  application();
  QTemporaryDir dir;
  const WizardRig rig = trueRig(dir);
  KinematicCalibrationWizard wizard(rig);
  wizard.show();
  // A long run (400 poses, 8 times the default's) cancelled at 1 %: the lockstep simulator runs
  // the default 50 poses (50 s) in about 0.3 s on an idle machine, which left the Cancel click
  // racing the run's end.
  wizard.posesBox()->setValue(400);
  wizard.next();
  ASSERT_TRUE(wizard.running());
  ASSERT_TRUE(waitUntil([&] { return wizard.progressBar()->value() > 10; }, 120000));
  wizard.button(QWizard::CancelButton)->click();
  EXPECT_TRUE(wizard.isVisible());  // stays to say how the run ended
  ASSERT_TRUE(waitUntil([&] { return !wizard.running(); }, 60000));
  ASSERT_TRUE(wizard.outcome());
  EXPECT_FALSE(wizard.outcome()->fitted);
  const QString message = wizard.runMessage();
  EXPECT_TRUE(message.contains(QStringLiteral("aborted"))) << message.toStdString();
  EXPECT_TRUE(message.contains(QStringLiteral("Nothing was fitted or saved")));
  EXPECT_FALSE(wizard.button(QWizard::NextButton)->isEnabled());
  wizard.grab().save(screenshotPath("kinematicWizard_cancelled.png"));
  EXPECT_EQ(storedCalibrationCount(rig), 0u);
  // The run itself is recorded, as aborted.
  db::RunDatabase database(rig.databasePath);
  const auto runs = database.findRuns();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].status, db::RunStatus::Aborted);
  // A second Cancel closes the wizard.
  wizard.button(QWizard::CancelButton)->click();
  EXPECT_FALSE(wizard.isVisible());
}

TEST(KinematicCalibrationWizard, RefusesToSaveAFitWithROnlyFixedAndSaysWhy) {
  // Thesis C2: with r alone fixed, k1, k2 and rho10 are poorly determined (the mechanism nearly
  // scales): the fit is refused and Save says so.
  application();
  QTemporaryDir dir;
  const WizardRig rig = trueRig(dir);
  KinematicCalibrationWizard wizard(rig);
  wizard.show();
  wizard.fixedBox()->setCurrentIndex(1);
  wizard.next();
  ASSERT_TRUE(waitUntil([&] { return !wizard.running(); }, 180000));
  ASSERT_TRUE(wizard.outcome() && wizard.outcome()->fitted) << wizard.runMessage().toStdString();
  wizard.next();
  ASSERT_EQ(wizard.currentId(), KinematicCalibrationWizard::ResultPageId);
  QApplication::processEvents();
  wizard.grab().save(screenshotPath("kinematicWizard_refused.png"));
  // The page fits a 1366 x 768 screen (its layout did not grow the window).
  EXPECT_LE(wizard.height(), 740);
  EXPECT_LE(wizard.width(), 1366);
  EXPECT_TRUE(wizard.verdictText().startsWith(QStringLiteral("Refused")))
      << wizard.verdictText().toStdString();
  EXPECT_TRUE(wizard.verdictText().contains(QStringLiteral("poorly determined")));
  EXPECT_FALSE(wizard.conditionText().contains(QStringLiteral("Poorly determined: none")));
  EXPECT_TRUE(
      wizard.resultTable()->item(kK2, 5)->text().startsWith(QStringLiteral("poorly determined")));
  EXPECT_FALSE(wizard.saveButton()->isEnabled());
  EXPECT_TRUE(wizard.saveText().contains(QStringLiteral("refused")));
  EXPECT_FALSE(wizard.save());
  EXPECT_EQ(storedCalibrationCount(rig), 0u);
}

TEST(KinematicCalibrationWizard, TheWorkbenchsEmergencyStopKeyTripsTheWizardsRun) {
  application();
  QTemporaryDir dir;
  MainWindowOptions options;
  options.databasePath = dir.filePath(QStringLiteral("runs.db")).toStdString();
  options.settingsPath = dir.filePath(QStringLiteral("settings.ini")).toStdString();
  options.restoreSettings = false;
  MainWindow window(options);
  window.show();
  QAction* entry = nullptr;
  for (QAction* menu : window.menuBar()->actions()) {
    if (menu->text() != QStringLiteral("&Calibration")) continue;
    for (QAction* a : menu->menu()->actions()) {
      if (a->text().startsWith(QStringLiteral("&Kinematic"))) entry = a;
    }
  }
  ASSERT_NE(entry, nullptr) << "no Calibration > Kinematic calibration entry";
  entry->trigger();
  auto* wizard = window.findChild<KinematicCalibrationWizard*>();
  ASSERT_NE(wizard, nullptr);
  EXPECT_TRUE(wizard->isVisible());
  EXPECT_FALSE(wizard->isModal());
  // The longest pose plan: as fast as possible, the default 50 poses can end between two 0.1 s
  // progress polls on a loaded machine, before F12 is pressed (the run then completes); it trips
  // long before its end.
  wizard->posesBox()->setValue(400);
  wizard->next();
  ASSERT_TRUE(wizard->running());
  ASSERT_TRUE(waitUntil([&] { return wizard->progressBar()->value() > 20; }, 120000));
  // F12 in the wizard's window: the application-wide stop keys trip the wizard's run.
  QTest::keyClick(wizard, Qt::Key_F12);
  ASSERT_TRUE(waitUntil([&] { return !wizard->running(); }, 60000));
  ASSERT_TRUE(wizard->outcome());
  EXPECT_FALSE(wizard->outcome()->fitted);
  EXPECT_TRUE(wizard->runMessage().contains(QStringLiteral("tripped")))
      << wizard->runMessage().toStdString();
  db::RunDatabase database(options.databasePath);
  db::CalibrationStore store(database);
  EXPECT_TRUE(store.list().empty());
  const auto runs = database.findRuns();
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].status, db::RunStatus::Tripped);
  wizard->close();
}

}  // namespace
}  // namespace rigbench::app
