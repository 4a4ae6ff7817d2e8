#include "app/session/kinematicCalibrationRun.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/kinematics/jointKinematics.h"
#include "db/runDatabase.h"

namespace rigbench::app {

double averagedLengthNoise(double resolution, double noiseStd, int samples) {
  if (!(resolution >= 0.0) || !(noiseStd >= 0.0) || samples < 1) {
    throw std::invalid_argument("averagedLengthNoise: resolution = " + std::to_string(resolution) +
                                " m, noise = " + std::to_string(noiseStd) + " m, samples = " +
                                std::to_string(samples) + ": need >= 0, >= 0 and >= 1");
  }
  return std::sqrt(noiseStd * noiseStd / samples + resolution * resolution / 12.0);
}

hw::Experiment kinematicCalibrationExperiment(const hw::Experiment& base, const PosePlan& plan) {
  hw::Experiment e = base;
  e.name = "kinematic calibration (" + std::to_string(plan.angles.size()) + " poses)";
  e.trajectory = hw::TrajectorySpec{};
  e.trajectory.kind = hw::TrajectoryKind::ViaPoints;
  e.trajectory.times = plan.viaTimes;
  e.trajectory.positions = plan.viaAngles;
  e.trajectory.acceleration = plan.acceleration;
  e.loop.duration = plan.duration + base.checks.settleMargin;
  return e;
}

std::unique_ptr<RigInterface> kinematicCalibrationRig(
    const std::string& name, BackendOptions backend, const std::string& rigName,
    hw::Experiment* base, SessionOptions* session,
    std::optional<AppliedSensorCalibrations>* applied) {
  const std::optional<AppliedSensorCalibrations> sensors =
      applySensorCalibrationsInUse(base, session, &backend, rigName);
  std::unique_ptr<RigInterface> rig = withSensorCorrection(makeBackend(name, backend), sensors);
  if (applied != nullptr) *applied = sensors;
  return rig;
}

KinematicCalibrationRun runKinematicCalibration(const hw::Experiment& base, RigInterface& rig,
                                                const KinematicCalibrationRunOptions& options) {
  if (options.session.databasePath.empty()) {
    throw std::invalid_argument(
        "kinematic calibration: no run database given: the poses are read back from the "
        "recorded run");
  }
  std::string error;
  if (!options.fit.isValid(&error)) throw std::invalid_argument(error);
  PoseProcedureSettings procedure = options.procedure;
  procedure.sampleRateHz = base.loop.rateHz;
  // Start where the arm is, as the geometry in use measures it: a wrong geometry (the reason to
  // calibrate) puts the arm at rest some way off the angle it would be with the true one.
  SensorFrame frame;
  if (rig.read(&frame) != Status::Ok) {
    throw std::runtime_error("kinematic calibration: cannot read the rig's sensors before the run");
  }
  DirectKinematicsResult start;
  const Eigen::Vector2d rhoStart = measuredLengths(
      base.law.geometry, Eigen::Vector2d(frame.lvdt[0], frame.lvdt[1]),
      Eigen::Vector2d(frame.force[0], frame.force[1]), base.law.velocity.loadCellStiffness);
  if (directKinematics(base.law.geometry, rhoStart, &start) != Status::Ok) {
    throw std::runtime_error(
        "kinematic calibration: the arm's start angle cannot be measured "
        "(lengths " +
        std::to_string(rhoStart(0)) + ", " + std::to_string(rhoStart(1)) + " m)");
  }
  procedure.startAngle = start.gamma;
  KinematicCalibrationRun out;
  out.plan = planPoses(procedure);
  const hw::Experiment experiment = kinematicCalibrationExperiment(base, out.plan);
  if (!experiment.isValid(&error)) throw std::invalid_argument(error);

  SessionOptions session = options.session;
  if (session.tags.empty() ||
      std::find(session.tags.begin(), session.tags.end(), "calibration") == session.tags.end()) {
    session.tags.push_back("calibration");
  }
  ExperimentSession runner(experiment, rig, session);
  if (options.sessionControl) {
    options.sessionControl(&runner);
    try {
      out.session = runner.run();
    } catch (...) {
      options.sessionControl(nullptr);
      throw;
    }
    options.sessionControl(nullptr);
  } else {
    out.session = runner.run();
  }
  if (out.session.result.outcome != hw::RunOutcome::Completed) {
    throw std::runtime_error("the calibration run (run " + std::to_string(out.session.run) +
                             ") ended " + hw::toString(out.session.result.outcome) + ": " +
                             (out.session.result.trip.tripped()
                                  ? hw::describe(out.session.result.trip)
                                  : out.session.result.warning) +
                             "; nothing was fitted");
  }

  // Read the recorded run back: measured lengths LVDT - F_s / k_s per sample.
  db::DatabaseOptions readOnly;
  readOnly.readOnly = true;
  db::RunDatabase database(options.session.databasePath, readOnly);
  const std::vector<double> t = database.readChannel(out.session.run, "t");
  const std::vector<double> lvdt1 = database.readChannel(out.session.run, "lvdt1");
  const std::vector<double> lvdt2 = database.readChannel(out.session.run, "lvdt2");
  const std::vector<double> fs1 = database.readChannel(out.session.run, "fs1");
  const std::vector<double> fs2 = database.readChannel(out.session.run, "fs2");
  const Eigen::Vector2d ks = experiment.law.velocity.loadCellStiffness;
  std::vector<double> rho1m(t.size());
  std::vector<double> rho2m(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    rho1m[i] = lvdt1[i] - fs1[i] / ks(0);
    rho2m[i] = lvdt2[i] - fs2[i] / ks(1);
  }
  try {
    out.dwells = averageDwells(out.plan, t, rho1m, rho2m, procedure.samplesPerPose);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("the calibration run (run " + std::to_string(out.session.run) +
                             ") cannot be averaged: " + e.what());
  }

  // An arm that did not follow the poses (pressure off, a seized joint, a frozen sensor) gives
  // lengths that barely change: say so rather than fit noise.
  const JointGeometry& believed = base.law.geometry;
  const double planned1 = inverseKinematics(believed, out.plan.angles.back())(0) -
                          inverseKinematics(believed, out.plan.angles.front())(0);
  const double planned2 = inverseKinematics(believed, out.plan.angles.back())(1) -
                          inverseKinematics(believed, out.plan.angles.front())(1);
  const double moved1 = out.dwells.poses.back().rho1m - out.dwells.poses.front().rho1m;
  const double moved2 = out.dwells.poses.back().rho2m - out.dwells.poses.front().rho2m;
  if (!(std::abs(moved1) >= 0.5 * std::abs(planned1)) ||
      !(std::abs(moved2) >= 0.5 * std::abs(planned2))) {
    std::ostringstream message;
    message << "the arm did not follow the poses of the calibration run (run " << out.session.run
            << "): actuator 1 moved " << moved1 * 1e3 << " mm of the " << planned1 * 1e3
            << " mm the poses span, actuator 2 " << moved2 * 1e3 << " mm of " << planned2 * 1e3
            << " mm (pressure off, joint seized or a frozen LVDT?); nothing was fitted";
    throw std::runtime_error(message.str());
  }
  out.fit = calibrateKinematics(out.dwells.poses, believed, options.fit);
  return out;
}

}  // namespace rigbench::app
