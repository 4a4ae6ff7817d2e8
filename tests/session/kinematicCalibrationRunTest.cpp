// The autonomous kinematic calibration on the simulated rig whose TRUE geometry differs from the
// geometry the controller believes (Table 3.1): the recorded pose procedure recovers the truth,
// and the standard trajectory tracks the true angle better once the calibration is applied.
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "app/session/kinematicCalibrationRun.h"
#include "core/kinematics/jointKinematics.h"
#include "db/calibrationStore.h"
#include "db/runDatabase.h"
#include "hw/telemetry.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"
#include "sim/simulatedRig.h"

#include "tests/session/sessionTestSupport.h"
#include "tests/support/storedCalibrations.h"

namespace rigbench::app {
namespace {

// The rig as built: k1, rho10, rho20 and psi differ from the drawing (Table 3.1); r and k2 are
// measured, so they are the drawing's. (Much larger differences in k1 - rho10 make the two
// sensors disagree by several 0.01 rad where the direct kinematics switches sensor, at rho1 =
// rho2, and the PD law limit-cycles there until the supervisor trips: docs/calibration.md.)
JointGeometry trueGeometry() {
  JointGeometry g = JointGeometry::thesisTable31();
  g.k1 += 0.0015;
  g.rho10 += 0.0010;
  g.rho20 += 0.0012;
  g.psi -= 0.006;
  return g;
}

hw::Experiment baseExperiment(const sim::JointSimulatorConfig& believed) {
  return sessionTest::simulatedBaseExperiment(believed);
}

// RMS of gamma_des - gamma_true over the standard trajectory, gamma_true from the recorded
// sensors through the TRUE geometry.
double trueRmsError(const sim::JointSimulatorConfig& rigConfig, const JointControlLawConfig& law) {
  hw::Experiment e = baseExperiment(rigConfig);
  e.law = law;
  e.loop.duration = 2.5;
  // A wrong geometry measures the arm at rest off 0 rad: move it to the start first.
  e.loop.moveToStart = true;
  sim::SimulatedRig rig(rigConfig, 0.0);
  hw::Telemetry telemetry;
  hw::Telemetry::Ring& ring = telemetry.addConsumer("check", 1 << 14);
  const hw::ExperimentResult r = hw::runExperiment(e, rig, telemetry);
  EXPECT_EQ(r.outcome, hw::RunOutcome::Completed) << r.warning;
  hw::TelemetrySample s;
  double sum = 0.0;
  int n = 0;
  const Eigen::Vector2d ks = law.velocity.loadCellStiffness;
  while (ring.tryPop(&s, 1)) {
    const Eigen::Vector2d rho =
        measuredLengths(rigConfig.geometry, Eigen::Vector2d(s.lvdt[0], s.lvdt[1]),
                        Eigen::Vector2d(s.sensedForce[0], s.sensedForce[1]), ks);
    DirectKinematicsResult k;
    if (directKinematics(rigConfig.geometry, rho, &k) != Status::Ok) continue;
    sum += (s.desiredAngle - k.gamma) * (s.desiredAngle - k.gamma);
    ++n;
  }
  EXPECT_GT(n, 2000);
  return std::sqrt(sum / n);
}

TEST(KinematicCalibrationRun, RecoversTheTrueGeometryAndImprovesTheStandardTrajectory) {
  const sim::JointSimulatorConfig believed = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  sim::JointSimulatorConfig rigConfig = believed;
  rigConfig.geometry = trueGeometry();
  ASSERT_DOUBLE_EQ(believed.geometry.k2, rigConfig.geometry.k2);

  const sessionTest::TemporaryDatabase database{"kinematic-calibration"};
  KinematicCalibrationRunOptions options;
  options.session.databasePath = database.path();
  // The rig's 12-bit LVDTs (1.78e-5 m) with their noise, averaged over 100 samples.
  options.fit.lengthNoiseStd =
      averagedLengthNoise(believed.actuator.sensors.lvdtResolution, believed.sensors.lvdtNoise,
                          options.procedure.samplesPerPose);
  sim::SimulatedRig rig(rigConfig, 0.0);
  const KinematicCalibrationRun run =
      runKinematicCalibration(baseExperiment(believed), rig, options);
  std::printf("%s", run.fit.summary().c_str());

  ASSERT_TRUE(run.fit.converged) << run.fit.summary();
  EXPECT_TRUE(run.fit.accepted) << run.fit.summary();
  EXPECT_EQ(run.dwells.poses.size(), 50u);
  const JointGeometry truth = trueGeometry();
  // Target C4's tolerances (the rig's averaged noise is of C4's size: quantisation).
  EXPECT_NEAR(run.fit.fitted.k1, truth.k1, 1.5e-3);
  EXPECT_NEAR(run.fit.fitted.rho10, truth.rho10, 1.5e-3);
  EXPECT_NEAR(run.fit.fitted.rho20, truth.rho20, 1.5e-3);
  EXPECT_NEAR(run.fit.fitted.psi, truth.psi, 1e-3);
  // And within three of its own standard deviations.
  const KinematicParameterVector error =
      toParameterVector(run.fit.fitted) - toParameterVector(truth);
  for (int j = 0; j < kKinematicParameterCount; ++j) {
    EXPECT_LE(std::abs(error(j)), 3.0 * run.fit.predictedStandardDeviation(j) + 1e-15)
        << kinematicParameterName(static_cast<KinematicParameter>(j));
  }

  // The run is recorded, tagged and complete.
  {
    db::RunDatabase stored(options.session.databasePath);
    EXPECT_EQ(stored.run(run.session.run).status, db::RunStatus::Completed);
  }

  // Closed loop: the standard trajectory with the calibrated geometry tracks the TRUE angle
  // better than with the drawing's geometry.
  JointControlLawConfig before = sim::standardControlLaw(believed, ControllerKind::Pd);
  JointControlLawConfig after = before;
  after.geometry = run.fit.fitted;
  const double rmsBefore = trueRmsError(rigConfig, before);
  const double rmsAfter = trueRmsError(rigConfig, after);
  std::printf("standard trajectory true RMS error: %.3g rad before, %.3g rad after\n", rmsBefore,
              rmsAfter);
  EXPECT_LT(rmsAfter, 0.7 * rmsBefore);
}

// The poses' lengths go through the sensor calibration in use, as every run's readings do: on a
// simulated rig whose geometry is the file's but whose LVDTs read 0.8 mm and -0.8 mm off (true
// offsets the parameter file does not know), the fit without a sensor calibration takes the
// offsets for geometry (an LVDT offset is a shift of rho_i0: k1 - rho10 and rho20, the
// well-determined combinations, come out about the offsets off); with the offsets in use it comes
// out at the true geometry, and the run records the sensor calibrations it ran with. (Offsets
// that do not shift both sensors' angle alike, 1.2 and -0.7 mm or 0.5 and 0.6 mm, make the two
// sensors disagree on the angle so much that the uncorrected run limit-cycles where the direct
// kinematics switches sensor, and trips: 0.023 and 0.045 rad of high-passed tracking error.)
TEST(KinematicCalibrationRun, TheSensorCalibrationInUseCorrectsThePoseLengthsAndTheFit) {
  const sessionTest::TemporaryDatabase database{"kinematic-sensor-offset"};
  sessionTest::SensorErrors errors;
  errors.lvdtOffset = {0.0008, -0.0008};
  sessionTest::writeRigFileWithSensorErrors(database.rigFile(), errors, 0.0);
  const sim::JointSimulatorConfig file = sim::loadJointSimulatorConfig(database.rigFile());
  ASSERT_TRUE(file.effects.sensorErrors.enabled);
  const JointGeometry truth = file.geometry;

  const auto calibrate = [&] {
    hw::Experiment base = baseExperiment(file);
    KinematicCalibrationRunOptions options;
    options.session.databasePath = database.path();
    options.fit.lengthNoiseStd =
        averagedLengthNoise(file.actuator.sensors.lvdtResolution, file.sensors.lvdtNoise,
                            options.procedure.samplesPerPose);
    BackendOptions backend;
    backend.parameterFile = database.rigFile();
    std::optional<AppliedSensorCalibrations> applied;
    const std::unique_ptr<RigInterface> rig =
        kinematicCalibrationRig("sim", backend, "sim", &base, &options.session, &applied);
    KinematicCalibrationRun run = runKinematicCalibration(base, *rig, options);
    EXPECT_TRUE(run.fit.converged) << run.fit.summary();
    return std::make_pair(run, options.session.calibrationIds);
  };
  // The distance of a fit from the truth in what the poses determine well (k1 and rho10 only as
  // k1 - rho10: each alone has a standard deviation near 0.9 mm, their difference 0.01 mm).
  const auto distance = [&](const JointGeometry& g) {
    return std::hypot((g.k1 - g.rho10) - (truth.k1 - truth.rho10), g.rho20 - truth.rho20);
  };

  { db::RunDatabase create(database.path()); }
  const auto [raw, rawIds] = calibrate();
  EXPECT_TRUE(rawIds.empty());

  std::vector<db::Calibration> sensors;
  for (int actuator = 1; actuator <= 2; ++actuator) {
    sensors.push_back(test::sensorCalibration(
        "sim", "sensors " + std::to_string(actuator), actuator,
        {{"lvdt_gain", "", 1.0, 1e-4, false},
         {"lvdt_offset", "m", errors.lvdtOffset[static_cast<std::size_t>(actuator - 1)], 1e-5,
          false}}));
  }
  const std::vector<db::ParameterSetId> sensorIds = test::storeAndUse(database.path(), sensors);
  const auto [corrected, correctedIds] = calibrate();
  EXPECT_EQ(correctedIds, sensorIds);

  const double before = distance(raw.fit.fitted);
  const double after = distance(corrected.fit.fitted);
  std::printf("kinematic fit from the truth: %.3g m with the raw LVDTs, %.3g m corrected\n",
              before, after);
  EXPECT_GT(before, 5e-4);  // the offsets (0.8 mm each, 1.1 mm together) taken for geometry
  EXPECT_LT(after, 0.1 * before);
  EXPECT_NEAR(corrected.fit.fitted.rho10, truth.rho10, 1.5e-3);  // C4's tolerances
  EXPECT_NEAR(corrected.fit.fitted.rho20, truth.rho20, 1.5e-3);
  EXPECT_NEAR(corrected.fit.fitted.k1, truth.k1, 1.5e-3);
  EXPECT_NEAR(corrected.fit.fitted.psi, truth.psi, 1e-3);
  db::RunDatabase stored(database.path());
  db::CalibrationStore store(stored);
  EXPECT_EQ(store.runCalibrations(corrected.session.run), sensorIds);
  EXPECT_TRUE(store.runCalibrations(raw.session.run).empty());
}

}  // namespace
}  // namespace rigbench::app
