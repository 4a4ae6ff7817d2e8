// The sensor calibration and valve trim wizard end to end on the simulated rig whose sensors
// read off (LVDT 3 % high with a 1.2 mm offset, load cell 4.2 N at zero load, k_s 3.9e6 N/m
// against the drawing's 3.7592e6) and whose trim is 0.01 A off the null: the result page shows
// the truth within its uncertainty and A14 met; a frozen LVDT says why and stores nothing.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QTemporaryDir>

#include "app/gui/sensorCalibrationWizard.h"
#include "core/params/parameterFile.h"
#include "db/calibrationStore.h"
#include "db/runDatabase.h"

#include "tests/app/wizardTestFixture.h"

namespace rigbench::app {
namespace {

using namespace wizardTest;  // NOLINT(google-build-using-namespace): the shared fixture

// resources/rig.toml's trim is the null of its valve: restCurrentOffset() (its comment, A14).
constexpr double kNullCurrent = -0.1673;
constexpr double kTrueStiffness = 3.9e6;

WizardRig miscalibratedRig(const QTemporaryDir& dir, double lvdtGain) {
  const std::string file = writeEditedRig(dir, "rig-as-built.toml", [lvdtGain](std::string rig) {
    rig = replaced(rig, "[effects.sensor_errors]\nenabled = false",
                   "[effects.sensor_errors]\nenabled = true");
    rig = replaced(rig, "lvdtOffset = [0.0, 0.0]", "lvdtOffset = [0.0012, 0.0]");
    std::ostringstream gain;
    gain << "lvdtGain = [" << lvdtGain << ", 1.0]";
    rig = replaced(rig, "lvdtGain = [1.0, 1.0]", gain.str());
    rig = replaced(rig, "forceOffset = [0.0, 0.0]", "forceOffset = [4.2, 0.0]");
    rig = replaced(rig, "currentOffset = -0.1673", "currentOffset = -0.1573");
    return replaced(rig, "sensorStiffness = 3.7592e6", "sensorStiffness = 3.9e6");
  });
  return simulatedRig(dir, file);
}

TEST(SensorCalibrationWizard, ShowsTheRigsSensorErrorsAndTrimAndSavesThem) {
  application();
  QTemporaryDir dir;
  const WizardRig rig = miscalibratedRig(dir, 1.03);
  SensorCalibrationWizard wizard(rig);
  wizard.show();
  QApplication::processEvents();
  wizard.grab().save(screenshotPath("sensorWizard_settings.png"));
  wizard.next();
  ASSERT_EQ(wizard.currentId(), SensorCalibrationWizard::RunPageId);
  ASSERT_TRUE(waitUntil([&] { return !wizard.running(); }, 120000));
  ASSERT_TRUE(wizard.outcome() && wizard.outcome()->fitted) << wizard.runMessage().toStdString();
  wizard.next();
  ASSERT_EQ(wizard.currentId(), SensorCalibrationWizard::ResultPageId);
  QApplication::processEvents();
  wizard.grab().save(screenshotPath("sensorWizard_result.png"));
  // The page fits a 1366 x 768 screen (its layout did not grow the window).
  EXPECT_LE(wizard.height(), 740);
  EXPECT_LE(wizard.width(), 1366);
  const QTableWidget& t = *wizard.resultTable();
  ASSERT_EQ(t.rowCount(), 5);
  // Each within three of its own (shown) uncertainties of the truth.
  EXPECT_NEAR(shown(t, 0, 1), 1.03, 3.0 * shown(t, 0, 2));            // LVDT gain
  EXPECT_NEAR(shown(t, 1, 1), 1.2, 3.0 * shown(t, 1, 2));             // LVDT offset, mm
  EXPECT_NEAR(shown(t, 2, 1), 4.2, 3.0 * shown(t, 2, 2));             // load-cell offset, N
  EXPECT_NEAR(shown(t, 3, 1), kTrueStiffness, 3.0 * shown(t, 3, 2));  // k_s, N/m
  // Its uncertainty includes the LVDT's quantisation (about 2.4 % here: 7.5 counts of
  // deflection at 500 N, noise below a count), which the line's scatter alone misses.
  EXPECT_LT(shown(t, 3, 2), 0.05 * kTrueStiffness);
  EXPECT_GT(shown(t, 3, 2), 0.01 * kTrueStiffness);
  // The trim: the valve's null, within its uncertainty and the parameter file's rounding.
  EXPECT_NEAR(shown(t, 4, 1), kNullCurrent, 3.0 * shown(t, 4, 2) + 5e-5);
  // In use: the drawing's k_s and the trim the rig ran with; the change is the error found.
  EXPECT_NEAR(shown(t, 3, 3), 3.7592e6, 1.0);
  EXPECT_NEAR(shown(t, 4, 3), -0.1573, 1e-9);
  EXPECT_NEAR(shown(t, 4, 4), -0.01, 3.0 * shown(t, 4, 2) + 5e-5);
  // A14: below 1 N at rest with zero command once trimmed, and better than before.
  EXPECT_LT(wizard.outcome()->residualAfterN, 1.0);
  EXPECT_GT(wizard.outcome()->residualBeforeN, wizard.outcome()->residualAfterN);
  EXPECT_FALSE(wizard.measuredText().isEmpty());

  ASSERT_TRUE(wizard.saveButton()->isEnabled());
  wizard.saveButton()->click();
  ASSERT_NE(wizard.savedId(), 0) << wizard.saveText().toStdString();
  db::RunDatabase database(rig.databasePath);
  db::CalibrationStore store(database);
  const db::Calibration c = store.get(wizard.savedId());
  // Stored as `rigbench-cli calibrate sensors` stores it: one procedure name, one set of names.
  EXPECT_EQ(c.procedure, "sensor_calibration");
  EXPECT_EQ(nlohmann::json::parse(c.settingsJson).at("actuator"), 1);
  const nlohmann::json stored = nlohmann::json::parse(database.parameterSet(c.id).content);
  EXPECT_EQ(stored.at("procedure"), "sensor_calibration");
  ASSERT_NE(c.find("load_cell_stiffness"), nullptr);
  EXPECT_NEAR(c.find("load_cell_stiffness")->value, kTrueStiffness,
              3.0 * c.find("load_cell_stiffness")->standardDeviation);
  ASSERT_NE(c.find("lvdt_offset"), nullptr);
  EXPECT_NEAR(c.find("lvdt_offset")->value, 0.0012,
              3.0 * c.find("lvdt_offset")->standardDeviation);
  for (const char* name : {"lvdt_gain", "force_offset", "valve_current_offset"}) {
    EXPECT_NE(c.find(name), nullptr) << name;
  }
  // "Use it once saved" (checked by default): in use for actuator 1, beside any other kind.
  EXPECT_EQ(store.inUse(rig.resolvedRigName(), "sensors1"), wizard.savedId());
  EXPECT_FALSE(store.inUse(rig.resolvedRigName(), "kinematic").has_value());
  EXPECT_TRUE(wizard.saveText().contains(QStringLiteral("now in use for actuator 1")))
      << wizard.saveText().toStdString();
  QApplication::processEvents();
  wizard.grab().save(screenshotPath("sensorWizard_saved.png"));
  // Its sources are the recorded locked-piston run and the valve trim's two recorded runs, which
  // the page names, with the force at rest of each trim step.
  ASSERT_EQ(c.sourceRuns.size(), 3u);
  EXPECT_TRUE(
      wizard.measuredText().contains(QStringLiteral("recorded run %1").arg(c.sourceRuns.front())))
      << wizard.measuredText().toStdString();
  EXPECT_TRUE(wizard.measuredText().contains(
      QStringLiteral("recorded runs %1, %2").arg(c.sourceRuns[1]).arg(c.sourceRuns[2])))
      << wizard.measuredText().toStdString();
  EXPECT_EQ(wizard.outcome()->trimSteps.size(), 10u);  // five steps, two passes
  EXPECT_TRUE(wizard.measuredText().contains(QStringLiteral("Force at rest, pass 2")))
      << wizard.measuredText().toStdString();
  for (db::RunId id : {c.sourceRuns[1], c.sourceRuns[2]}) {
    const db::RunInfo info = database.run(id);
    EXPECT_EQ(info.status, db::RunStatus::Completed);
    EXPECT_NE(std::find(info.spec.tags.begin(), info.spec.tags.end(), "calibration"),
              info.spec.tags.end());
  }
}

TEST(SensorCalibrationWizard, AFrozenLvdtSaysWhyAndStoresNothing) {
  application();
  QTemporaryDir dir;
  // The LVDT barely moves between the stroke ends (gain 1e-6): it does not follow the piston.
  const WizardRig rig = miscalibratedRig(dir, 1e-6);
  SensorCalibrationWizard wizard(rig);
  wizard.show();
  wizard.next();
  ASSERT_TRUE(waitUntil([&] { return !wizard.running(); }, 120000));
  ASSERT_TRUE(wizard.outcome());
  EXPECT_FALSE(wizard.outcome()->fitted);
  EXPECT_TRUE(wizard.runMessage().contains(QStringLiteral("Nothing was fitted or saved")))
      << wizard.runMessage().toStdString();
  EXPECT_TRUE(wizard.runMessage().contains(QStringLiteral("did not follow the stroke")))
      << wizard.runMessage().toStdString();
  EXPECT_FALSE(wizard.button(QWizard::NextButton)->isEnabled());
  QApplication::processEvents();
  wizard.grab().save(screenshotPath("sensorWizard_frozenLvdt.png"));
  EXPECT_EQ(storedCalibrationCount(rig), 0u);
}

// Cancel reaches the recorded locked-piston run: pressed as the tests start, no run of the
// procedure completes (the k_s run is aborted through its session, or never starts), nothing is
// fitted and nothing is saved. Before, the wizard only looked at Cancel between the tests and the
// locked-piston run went on to its end (stored as completed).
TEST(SensorCalibrationWizard, CancelAbortsTheLockedPistonRunAndSavesNothing) {
  application();
  QTemporaryDir dir;
  const WizardRig rig = miscalibratedRig(dir, 1.03);
  SensorCalibrationWizard wizard(rig);
  wizard.show();
  wizard.next();
  ASSERT_TRUE(wizard.running());
  wizard.cancelRun();
  EXPECT_TRUE(wizard.runMessage().contains(QStringLiteral("aborted at its next tick")))
      << wizard.runMessage().toStdString();
  QApplication::processEvents();
  wizard.grab().save(screenshotPath("sensorWizard_cancelling.png"));
  ASSERT_TRUE(waitUntil([&] { return !wizard.running(); }, 120000));
  ASSERT_TRUE(wizard.outcome());
  EXPECT_FALSE(wizard.outcome()->fitted);
  EXPECT_NE(wizard.outcome()->error.find("cancelled"), std::string::npos)
      << wizard.outcome()->error;
  EXPECT_TRUE(wizard.runMessage().contains(QStringLiteral("Nothing was fitted or saved")))
      << wizard.runMessage().toStdString();
  EXPECT_FALSE(wizard.button(QWizard::NextButton)->isEnabled());
  QApplication::processEvents();
  wizard.grab().save(screenshotPath("sensorWizard_cancelled.png"));
  EXPECT_EQ(storedCalibrationCount(rig), 0u);
  db::RunDatabase database(rig.databasePath);
  for (const db::RunInfo& run : database.findRuns()) {
    EXPECT_NE(run.status, db::RunStatus::Completed) << "run " << run.id << " went on to its end";
  }
}

}  // namespace
}  // namespace rigbench::app
