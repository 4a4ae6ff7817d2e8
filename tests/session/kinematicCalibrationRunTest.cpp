// The autonomous kinematic calibration on the simulated rig whose TRUE geometry differs from the
// geometry the controller believes (Table 3.1): the recorded pose procedure recovers the truth,
// and the standard trajectory tracks the true angle better once the calibration is applied.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "app/session/kinematicCalibrationRun.h"
#include "core/kinematics/jointKinematics.h"
#include "db/runDatabase.h"
#include "hw/telemetry.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"
#include "sim/simulatedRig.h"

namespace rigbench::app {
namespace {

std::string temporaryDatabase(const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("rigbench-" + name + "-" + std::to_string(::getpid()) + ".db");
  std::filesystem::remove(path);
  return path.string();
}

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
  hw::Experiment e;
  e.backend = "sim";
  e.law = sim::standardControlLaw(believed, ControllerKind::Pd);
  e.loop.rateHz = 1.0 / believed.controlPeriod;
  e.loop.asFastAsPossible = true;
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  return e;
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

  KinematicCalibrationRunOptions options;
  options.session.databasePath = temporaryDatabase("kinematic-calibration");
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
  db::RunDatabase database(options.session.databasePath);
  const db::RunInfo info = database.run(run.session.run);
  EXPECT_EQ(info.status, db::RunStatus::Completed);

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
  std::filesystem::remove(options.session.databasePath);
}

}  // namespace
}  // namespace rigbench::app
