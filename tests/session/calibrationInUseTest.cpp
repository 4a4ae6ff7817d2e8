// The calibrations in use applied to a run (app/session/calibrationInUse.h): on a simulated rig
// whose true sensor errors and valve null differ from what its parameter file says, the sensor
// calibration of each actuator is measured, stored and put in use, and a later run on the same
// rig reads corrected forces, runs with the calibrated trim and records both calibrations: the
// force at rest with zero command falls from the load cells' offsets (4.2 N, -3.1 N) to below
// 1 N (A14). A backend that cannot set the trim says what to set; without a calibration in use
// nothing changes.
#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "app/session/calibrationInUse.h"
#include "app/session/calibrationProcedures.h"
#include "app/session/rigBackends.h"
#include "db/calibrationStore.h"
#include "db/runDatabase.h"
#include "sim/actuator.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"
#include "sim/jointSimulator.h"

#include "tests/session/sessionTestSupport.h"
#include "tests/support/storedCalibrations.h"

namespace rigbench::app {
namespace {

class CalibrationInUseTest : public ::testing::Test {
 protected:
  // The rig file with its sensor errors switched on (LVDT offsets 1.2 mm and -0.7 mm, gains
  // 1.03 and 0.98, load-cell offsets 4.2 N and -3.1 N) and the trim `trimError` A away from the
  // valve's null.
  void writeRigFile(double trimError) {
    sessionTest::SensorErrors errors;
    errors.lvdtOffset = {0.0012, -0.0007};
    errors.lvdtGain = {1.03, 0.98};
    errors.forceOffset = {4.2, -3.1};
    sessionTest::writeRigFileWithSensorErrors(rigFile_, errors, trimError);
  }

  hw::Experiment baseExperiment() const {
    return sessionTest::simulatedBaseExperiment(sim::loadJointSimulatorConfig(rigFile_));
  }

  BackendOptions backendOptions() const {
    BackendOptions b;
    b.parameterFile = rigFile_;
    b.initialAngle = 0.3;
    return b;
  }

  sessionTest::TemporaryDatabase temporary_{"calibration-in-use"};
  const std::string db_ = temporary_.path();
  const std::string rigFile_ = temporary_.rigFile();
};

TEST_F(CalibrationInUseTest, TheSensorCalibrationInUseCorrectsTheForceAtRestAndEveryRunRecordsIt) {
  writeRigFile(0.01);
  const sim::JointSimulatorConfig truth = sim::loadJointSimulatorConfig(rigFile_);
  ASSERT_TRUE(truth.effects.sensorErrors.enabled);
  ASSERT_EQ(truth.effects.sensorErrors.forceOffset[0], 4.2);

  // The sensor calibration of both actuators on the raw rig, stored and put in use.
  std::vector<db::ParameterSetId> sensorIds;
  for (int actuator = 0; actuator < 2; ++actuator) {
    SensorCalibrationRunOptions options;
    options.actuator = actuator;
    options.run.session.databasePath = db_;
    const std::unique_ptr<RigInterface> raw = makeBackend("sim", backendOptions());
    const SensorCalibrationRun r = runSensorCalibration(baseExperiment(), *raw, options);
    db::RunDatabase database(db_);
    db::CalibrationStore store(database);
    const db::ParameterSetId id = store.add(toCalibration(r, options, "sim"));
    store.use(id);
    sensorIds.push_back(id);
  }

  // Before: the parameter file's trim and the raw readings. The load cells' offsets (4.2 N and
  // -3.1 N) and the trim's 0.01 A error are in the force at rest.
  RestForceRunOptions check;
  check.run.session.databasePath = db_;
  const std::unique_ptr<RigInterface> plain = makeBackend("sim", backendOptions());
  const RestForceRun before = runRestForceCheck(baseExperiment(), *plain, check);
  EXPECT_GT(std::abs(before.meanForceN[0]), 3.0);
  EXPECT_GT(std::abs(before.meanForceN[1]), 2.0);

  // After: the calibrations in use applied as `rigbench-cli run` and the workbench apply them.
  hw::Experiment experiment = baseExperiment();
  RestForceRunOptions applied;
  applied.run.session.databasePath = db_;
  BackendOptions where = backendOptions();
  const std::optional<AppliedSensorCalibrations> sensors =
      applySensorCalibrationsInUse(&experiment, &applied.run.session, &where);
  ASSERT_TRUE(sensors.has_value());
  ASSERT_EQ(sensors->calibrations.size(), 2u);
  EXPECT_TRUE(sensors->note.empty()) << sensors->note;
  // The correction holds the measured values (within their uncertainty of the truth).
  EXPECT_NEAR(sensors->correction.forceOffset[0], 4.2, 0.5);
  EXPECT_NEAR(sensors->correction.forceOffset[1], -3.1, 0.5);
  EXPECT_NEAR(sensors->correction.lvdtGain[0], 1.03, 1e-3);
  EXPECT_NEAR(sensors->correction.lvdtOffset[1], -0.0007, 5e-5);
  // The trim reaches the simulated rig's controllers: the valve's null, not the file's.
  const double null = sim::restCurrentOffset(sim::loadActuatorConfig(sim::defaultRigFile()));
  EXPECT_NEAR(where.valveCurrentTrim[0], null, 1e-3);
  EXPECT_NEAR(experiment.law.velocity.loadCellStiffness(0),
              truth.actuator.mechanics.sensorStiffness,
              0.1 * truth.actuator.mechanics.sensorStiffness);
  EXPECT_EQ(applied.run.session.calibrationIds, sensorIds);
  const std::unique_ptr<RigInterface> rig =
      withSensorCorrection(makeBackend("sim", where), sensors);
  const RestForceRun after = runRestForceCheck(experiment, *rig, applied);
  EXPECT_LT(std::abs(after.meanForceN[0]), 1.0);  // A14
  EXPECT_LT(std::abs(after.meanForceN[1]), 1.0);
  EXPECT_LT(std::abs(after.meanForceN[0]), 0.25 * std::abs(before.meanForceN[0]));

  // The run says which calibrations it ran with; the one before ran with none.
  db::RunDatabase database(db_);
  db::CalibrationStore store(database);
  EXPECT_EQ(store.runCalibrations(after.run), sensorIds);
  EXPECT_TRUE(store.runCalibrations(before.run).empty());
}

TEST_F(CalibrationInUseTest, WithoutASensorCalibrationInUseNothingIsWrappedOrChanged) {
  writeRigFile(0.0);
  hw::Experiment experiment = baseExperiment();
  const hw::Experiment original = experiment;
  SessionOptions options;
  options.databasePath = db_;
  BackendOptions where = backendOptions();
  // No database file yet: nothing applied, nothing created.
  EXPECT_FALSE(applySensorCalibrationsInUse(&experiment, &options, &where).has_value());
  EXPECT_FALSE(std::filesystem::exists(db_));
  { db::RunDatabase database(db_); }
  EXPECT_FALSE(applySensorCalibrationsInUse(&experiment, &options, &where).has_value());
  EXPECT_TRUE(options.calibrationIds.empty());
  EXPECT_TRUE(std::isnan(where.valveCurrentTrim[0]));
  EXPECT_EQ(hw::toJson(experiment), hw::toJson(original));
  std::unique_ptr<RigInterface> backend = makeBackend("sim", where);
  RigInterface* raw = backend.get();
  EXPECT_EQ(withSensorCorrection(std::move(backend), std::nullopt).get(), raw);
}

TEST_F(CalibrationInUseTest, ATrimOnABackendThatCannotSetItIsNamedForTheOperator) {
  writeRigFile(0.0);
  test::storeAndUse(db_, {test::sensorCalibration("emulator", "sensors 1", 1,
                                                  {{"lvdt_gain", "", 1.03, 1.5e-4, false},
                                                   {"force_offset", "N", 4.2, 0.11, false},
                                                   {"valve_current_offset", "A", -0.1673,
                                                    1.4e-4, false}})});
  hw::Experiment experiment = baseExperiment();
  experiment.backend = "emulator";
  SessionOptions options;
  options.databasePath = db_;
  BackendOptions where;
  const auto applied = applySensorCalibrationsInUse(&experiment, &options, &where);
  ASSERT_TRUE(applied.has_value());
  EXPECT_EQ(applied->correction.forceOffset[0], 4.2);
  EXPECT_EQ(applied->correction.lvdtGain[1], 1.0);  // actuator 2 uncalibrated: unchanged
  EXPECT_TRUE(std::isnan(where.valveCurrentTrim[0]));
  EXPECT_NE(applied->note.find("'emulator' backend cannot set the valve trim"), std::string::npos)
      << applied->note;
  EXPECT_NE(applied->note.find("actuator 1 -0.1673 A"), std::string::npos) << applied->note;
}

}  // namespace
}  // namespace rigbench::app
