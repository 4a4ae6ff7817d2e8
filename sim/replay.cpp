#include "sim/replay.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "core/kinematics/jointKinematics.h"
#include "sim/jointSimulator.h"

namespace rigbench::sim {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void checkTimeBase(const std::vector<double>& time, double period) {
  if (time.empty()) throw std::invalid_argument("replay: time has no samples");
  for (std::size_t k = 0; k < time.size(); ++k) {
    if (!std::isfinite(time[k])) {
      throw std::invalid_argument("replay: time[" + std::to_string(k) + "] is not finite");
    }
    if (k > 0 && std::abs(time[k] - time[k - 1] - period) > 1e-6) {
      throw std::invalid_argument(
          "replay: time[" + std::to_string(k) + "] = " + std::to_string(time[k]) + " s, spacing " +
          std::to_string(time[k] - time[k - 1]) + " s must equal the control period " +
          std::to_string(period) + " s");
    }
  }
}

void checkChannel(const char* name, const std::vector<double>& values, std::size_t n) {
  if (values.size() != n) {
    throw std::invalid_argument(std::string("replay: ") + name + " has " +
                                std::to_string(values.size()) + " samples, time has " +
                                std::to_string(n));
  }
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(values[k])) {
      throw std::invalid_argument(std::string("replay: ") + name + "[" + std::to_string(k) +
                                  "] is not finite");
    }
  }
}

/// Appends the sensor side of one sample.
void recordSensors(const JointSimulator& sim, double t, RigLogSamples* log) {
  const SensorFrame& s = sim.sensors();
  log->t.push_back(t);
  log->lvdt1.push_back(s.lvdt[0]);
  log->lvdt2.push_back(s.lvdt[1]);
  log->fs1.push_back(s.force[0]);
  log->fs2.push_back(s.force[1]);
  log->i1.push_back(s.valveCurrent[0]);
  log->i2.push_back(s.valveCurrent[1]);
  log->gammaTrue.push_back(sim.signals().angle);
  log->beamForce.push_back(sim.signals().beamForce);
  log->touching.push_back(sim.signals().touching ? 1.0 : 0.0);
}
}  // namespace

void RigLogSamples::reserve(std::size_t n) {
  for (std::vector<double>* v :
       {&t, &gammaDes, &gammaDesDot, &gammaDesDdot, &f1Cmd, &f2Cmd, &lvdt1, &lvdt2, &fs1, &fs2,
        &gamma, &tauCmd, &i1, &i2, &contact, &gammaTrue, &beamForce, &touching}) {
    v->reserve(n);
  }
}

void appendControlSample(const JointControlOutput& out, Status status, RigLogSamples* log) {
  log->gammaDes.push_back(out.desired.position);
  log->gammaDesDot.push_back(out.desired.velocity);
  log->gammaDesDdot.push_back(out.desired.acceleration);
  log->gamma.push_back(status == Status::Ok || status == Status::Saturated ? out.angle : kNaN);
  log->tauCmd.push_back(out.torque);
  log->contact.push_back(out.contact ? 1.0 : 0.0);
  log->f1Cmd.push_back(out.command.force[0]);
  log->f2Cmd.push_back(out.command.force[1]);
}

RigLogSamples replayOpenLoop(const JointSimulatorConfig& config, const std::vector<double>& time,
                             const std::vector<double>& f1Cmd, const std::vector<double>& f2Cmd,
                             double initialAngle) {
  checkTimeBase(time, config.controlPeriod);
  checkChannel("f1_cmd", f1Cmd, time.size());
  checkChannel("f2_cmd", f2Cmd, time.size());
  JointSimulator sim(config);
  sim.reset(initialAngle);
  const Eigen::Vector2d ks(config.actuator.mechanics.sensorStiffness,
                           config.actuator.mechanics.sensorStiffness);
  RigLogSamples log;
  log.reserve(time.size());
  for (std::size_t k = 0; k < time.size(); ++k) {
    recordSensors(sim, time[k], &log);
    const SensorFrame& s = sim.sensors();
    const Eigen::Vector2d rho =
        measuredLengths(config.geometry, Eigen::Vector2d(s.lvdt[0], s.lvdt[1]),
                        Eigen::Vector2d(s.force[0], s.force[1]), ks);
    DirectKinematicsResult dk;
    log.gamma.push_back(directKinematics(config.geometry, rho, &dk) == Status::Ok ? dk.gamma
                                                                                  : kNaN);
    log.gammaDes.push_back(kNaN);
    log.gammaDesDot.push_back(kNaN);
    log.gammaDesDdot.push_back(kNaN);
    log.tauCmd.push_back(kNaN);
    log.contact.push_back(0.0);
    log.f1Cmd.push_back(f1Cmd[k]);
    log.f2Cmd.push_back(f2Cmd[k]);
    CommandFrame command;
    command.sequence = k;
    command.force = {f1Cmd[k], f2Cmd[k]};
    sim.stepControlPeriod(command);
  }
  return log;
}

SampledTrajectory::SampledTrajectory(std::vector<TrajectorySample> samples, double startTime,
                                     double period)
    : samples_(std::move(samples)), startTime_(startTime), period_(period) {
  if (samples_.empty()) throw std::invalid_argument("SampledTrajectory: no samples");
  if (!(period_ > 0.0) || !std::isfinite(startTime_)) {
    throw std::invalid_argument("SampledTrajectory: period " + std::to_string(period_) +
                                " must be > 0 and startTime finite");
  }
  for (std::size_t k = 0; k < samples_.size(); ++k) {
    const TrajectorySample& s = samples_[k];
    if (!std::isfinite(s.position) || !std::isfinite(s.velocity) ||
        !std::isfinite(s.acceleration)) {
      throw std::invalid_argument("SampledTrajectory: sample " + std::to_string(k) +
                                  " is not finite");
    }
  }
}

TrajectorySample SampledTrajectory::sample(double t) const noexcept {
  const double index = std::floor((t - startTime_) / period_ + 0.5);
  if (!(index > 0.0)) return samples_.front();
  if (index >= static_cast<double>(samples_.size() - 1)) {
    TrajectorySample last = samples_.back();
    if (index > static_cast<double>(samples_.size() - 1)) {
      last.velocity = 0.0;
      last.acceleration = 0.0;
    }
    return last;
  }
  return samples_[static_cast<std::size_t>(index)];
}

double SampledTrajectory::duration() const {
  return static_cast<double>(samples_.size() - 1) * period_;
}

RigLogSamples runClosedLoop(const JointSimulatorConfig& config, const JointControlLawConfig& law,
                            const Trajectory& trajectory, std::size_t samples,
                            double initialAngle) {
  JointSimulator sim(config);
  sim.reset(initialAngle);
  JointControlLaw control(law, trajectory);
  control.reset(sim.sensors());
  RigLogSamples log;
  log.reserve(samples);
  JointControlOutput out;
  for (std::size_t k = 0; k < samples; ++k) {
    const SensorFrame& frame = sim.sensors();
    const Status s = control.step(frame, &out);
    recordSensors(sim, frame.time, &log);
    appendControlSample(out, s, &log);
    sim.stepControlPeriod(out.command);
  }
  return log;
}

RigLogSamples replayClosedLoop(const JointSimulatorConfig& config, const JointControlLawConfig& law,
                               const std::vector<double>& time, const std::vector<double>& gammaDes,
                               const std::vector<double>& gammaDesDot,
                               const std::vector<double>& gammaDesDdot) {
  checkTimeBase(time, config.controlPeriod);
  checkChannel("gamma_des", gammaDes, time.size());
  checkChannel("gamma_des_dot", gammaDesDot, time.size());
  checkChannel("gamma_des_ddot", gammaDesDdot, time.size());
  std::vector<TrajectorySample> reference(time.size());
  for (std::size_t k = 0; k < time.size(); ++k) {
    reference[k] = {gammaDes[k], gammaDesDot[k], gammaDesDdot[k]};
  }
  // The simulation runs from t = 0; the recording's first time is added back afterwards.
  const SampledTrajectory trajectory(std::move(reference), 0.0, config.controlPeriod);
  RigLogSamples log = runClosedLoop(config, law, trajectory, time.size(), gammaDes.front());
  for (std::size_t k = 0; k < time.size(); ++k) log.t[k] = time[k];
  return log;
}

}  // namespace rigbench::sim
