// The calibrations in use applied to a run (app/session/calibrationInUse.h): on a simulated rig
// whose true sensor errors and valve null differ from what its parameter file says, the sensor
// calibration of each actuator is measured, stored and put in use, and a later run on the same
// rig reads corrected forces, runs with the calibrated trim and records both calibrations: the
// force at rest with zero command falls from the load cells' offsets (4.2 N, -3.1 N) to below
// 1 N (A14). A backend that cannot set the trim says what to set; without a calibration in use
// nothing changes.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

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

namespace rigbench::app {
namespace {

class CalibrationInUseTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto stem = std::filesystem::temp_directory_path() /
                      ("rigbench-calibration-in-use-" + std::to_string(::getpid()));
    db_ = stem.string() + ".db";
    rigFile_ = stem.string() + ".toml";
    std::filesystem::remove(db_);
  }
  void TearDown() override {
    for (const char* suffix : {"", "-wal", "-shm", "-recording.lock"}) {
      std::filesystem::remove(db_ + suffix);
    }
    std::filesystem::remove(rigFile_);
  }

  // The rig file with the given sensor errors switched on and the trim `trimError` A away from
  // the valve's null (the file's trim is restCurrentOffset() of the file, A14).
  void writeRigFile(double trimError) {
    std::ifstream in(sim::defaultRigFile());
    std::stringstream text;
    text << in.rdbuf();
    std::string s = text.str();
    const double trim = sim::restCurrentOffset(sim::loadActuatorConfig(sim::defaultRigFile()));
    std::ostringstream line;
    line.precision(17);
    line << "currentOffset = " << trim + trimError;
    s = std::regex_replace(s, std::regex("currentOffset = [-0-9.e]+"), line.str());
    s = std::regex_replace(
        s,
        std::regex(R"(\[effects\.sensor_errors\]\nenabled = false\nlvdtOffset = [^\n]*\n)"
                   R"(lvdtGain = [^\n]*\nforceOffset = [^\n]*\n)"),
        "[effects.sensor_errors]\nenabled = true\nlvdtOffset = [0.0012, -0.0007]\n"
        "lvdtGain = [1.03, 0.98]\nforceOffset = [4.2, -3.1]\n");
    std::ofstream out(rigFile_);
    out << s;
    ASSERT_TRUE(out.good());
  }

  hw::Experiment baseExperiment() const {
    const sim::JointSimulatorConfig believed = sim::loadJointSimulatorConfig(rigFile_);
    hw::Experiment e;
    e.backend = "sim";
    e.law = sim::standardControlLaw(believed, ControllerKind::Pd);
    e.loop.rateHz = 1.0 / believed.controlPeriod;
    e.loop.asFastAsPossible = true;
    e.loop.realtimePriority = false;
    e.loop.lockMemory = false;
    return e;
  }

  BackendOptions backendOptions() const {
    BackendOptions b;
    b.parameterFile = rigFile_;
    b.initialAngle = 0.3;
    return b;
  }

  std::string db_;
  std::string rigFile_;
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
  {
    db::RunDatabase database(db_);
    db::CalibrationStore store(database);
    db::Calibration c;
    c.rig = "emulator";
    c.name = "sensors 1";
    c.procedure = "sensors";
    c.parameters = {{"lvdt1_gain", "m/m", 1.03, 1.5e-4, false},
                    {"force1_offset", "N", 4.2, 0.11, false},
                    {"valve1_current_offset", "A", -0.1673, 1.4e-4, false}};
    store.use(store.add(c));
  }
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
