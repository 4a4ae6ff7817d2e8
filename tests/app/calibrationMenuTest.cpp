// The Calibration menu's "Calibrations in use...": the kinematic calibration and each actuator's
// sensor calibration in use on the rig, one of each kind, with their values; a rig with none says
// the controller runs with the parameter file's values.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <QApplication>
#include <QMainWindow>
#include <QMessageBox>
#include <QTemporaryDir>

#include "app/gui/calibrationMenu.h"
#include "db/calibrationStore.h"
#include "db/runDatabase.h"

#include "tests/app/wizardTestFixture.h"
#include "tests/support/storedCalibrations.h"

namespace rigbench::app {
namespace {

using namespace wizardTest;  // NOLINT(google-build-using-namespace): the shared fixture

TEST(CalibrationMenu, CalibrationsInUseNamesOneOfEachKindWithItsValues) {
  application();
  QTemporaryDir dir;
  const WizardRig rig = simulatedRig(dir);
  // A fresh database: none in use.
  EXPECT_EQ(calibrationsInUseReport(rig),
            "No calibration is in use on rig 'sim': the controller runs with the parameter "
            "file's values.");
  const std::vector<db::ParameterSetId> ids = test::storeAndUse(
      rig.databasePath,
      {test::kinematicCalibration(
           "sim", "kinematic test",
           {{"k1", "m", 0.2245, 8.8e-4, false}, {"r", "m", 0.06374, 0.0, true}}),
       test::sensorCalibration("sim", "sensors 2 test", 2,
                               {{"lvdt_gain", "", 0.98, 1.4e-4, false},
                                {"force_offset", "N", -3.1, 0.11, false}})});
  const db::ParameterSetId geometry = ids[0];
  const db::ParameterSetId sensors = ids[1];
  const std::string report = calibrationsInUseReport(rig);
  EXPECT_NE(report.find("kinematic: calibration " + std::to_string(geometry) + " 'kinematic test'"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("sensors2: calibration " + std::to_string(sensors) + " 'sensors 2 test'"),
            std::string::npos)
      << report;
  EXPECT_NE(report.find("k1 = 0.2245 m +- 0.00088 m"), std::string::npos) << report;
  EXPECT_NE(report.find("r = 0.06374 m (fixed)"), std::string::npos) << report;
  EXPECT_NE(report.find("force_offset = -3.1 N +- 0.11 N"), std::string::npos) << report;

  QMainWindow window;
  CalibrationMenuHooks hooks;
  hooks.rig = [rig] { return rig; };
  addCalibrationMenu(window, hooks);
  window.show();
  auto* box = qobject_cast<QMessageBox*>(showCalibrationsInUse(window, hooks));
  ASSERT_NE(box, nullptr);
  EXPECT_EQ(box->text().toStdString(), report);
  QApplication::processEvents();
  box->grab().save(screenshotPath("calibrationMenu_inUse.png"));
  box->close();
}

}  // namespace
}  // namespace rigbench::app
