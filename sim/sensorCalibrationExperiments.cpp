#include "sim/sensorCalibrationExperiments.h"

#include <cmath>
#include <stdexcept>

#include "core/common/validation.h"
#include "sim/actuator.h"
#include "sim/actuatorExperiments.h"

namespace rigbench::sim {

namespace {
struct Readings {
  std::vector<double> lvdt;   // m, with the sensor errors
  std::vector<double> force;  // N, with the sensor errors
};

// Runs `actuator` for `steps` periods with `input` and keeps the last `keep` readings.
Readings hold(Actuator* actuator, const ActuatorInput& input, std::size_t steps, std::size_t keep,
              const SensorErrors& errors) {
  Readings r;
  ActuatorOutput out;
  for (std::size_t k = 0; k < steps; ++k) {
    actuator->step(input, &out);
    if (k + keep >= steps) {
      r.lvdt.push_back(errors.lvdtGain * out.measuredLength + errors.lvdtOffset);
      r.force.push_back(out.measuredForce + errors.forceOffset);
    }
  }
  return r;
}

// At rest with the supply pressure off, piston locked at `length`. The actuator starts with the
// pressure off (1 Pa: the configuration wants > 0; forces scale with it, so they are ~1e-4 N):
// switching it off at rest instead would leave the load cell holding part of the rest force
// through the Dahl friction (up to F_c = 7 N), which is not a zero load.
Readings pressureOff(const ActuatorConfig& config, double length, std::size_t samples,
                     const SensorErrors& errors) {
  ActuatorConfig off = config;
  off.supplyPressure = 1.0;
  Actuator actuator(off, ForceLoop::OpenLoop);
  actuator.reset(length);
  const auto settle = static_cast<std::size_t>(std::llround(0.05 / config.samplePeriod));
  return hold(&actuator, {}, settle + samples, samples, errors);
}
}  // namespace

bool SensorCalibrationOptions::isValid(std::string* error) const {
  Validator v("SensorCalibrationOptions");
  v.finite("retractedLength", retractedLength);
  v.require(extendedLength > retractedLength, "extendedLength", extendedLength,
            "must exceed retractedLength");
  v.require(samplesPerPose >= 2, "samplesPerPose", static_cast<double>(samplesPerPose),
            "must be >= 2");
  v.require(testForcesN.size() >= 3, "testForcesN", static_cast<double>(testForcesN.size()),
            "needs at least 3 levels");
  v.positive("holdS", holdS);
  v.require(trimStepsA.size() >= 3, "trimStepsA", static_cast<double>(trimStepsA.size()),
            "needs at least 3 currents");
  return v.report(error);
}

SensorCalibrationResult calibrateSensors(const ActuatorConfig& config, const SensorErrors& errors,
                                         const SensorCalibrationOptions& options) {
  std::string error;
  if (!options.isValid(&error)) throw std::invalid_argument(error);
  if (!config.isValid(&error)) throw std::invalid_argument(error);
  if (!(errors.lvdtGain > 0.0)) {
    throw std::invalid_argument("SensorErrors: lvdtGain = " + std::to_string(errors.lvdtGain) +
                                ": must be > 0");
  }
  SensorCalibrationResult result;
  const double lvdtQ = config.sensors.lvdtResolution * errors.lvdtGain;
  const double forceQ = config.sensors.forceResolution;

  // LVDT at the two stops, pressure off.
  const Readings retracted =
      pressureOff(config, options.retractedLength, options.samplesPerPose, errors);
  const Readings extended =
      pressureOff(config, options.extendedLength, options.samplesPerPose, errors);
  result.lvdt = identification::lvdtFromStrokeEnds(
      identification::averageReading(retracted.lvdt, lvdtQ, "LVDT at the retracted stop"),
      identification::averageReading(extended.lvdt, lvdtQ, "LVDT at the extended stop"),
      options.retractedLength, options.extendedLength);

  // Load-cell offset at zero load: both poses, pressure off.
  std::vector<double> zeroLoad = retracted.force;
  zeroLoad.insert(zeroLoad.end(), extended.force.begin(), extended.force.end());
  result.forceOffset = identification::averageReading(zeroLoad, forceQ, "load cell at zero load");

  // Stiffness: the lead-lag loop holds each force level with the piston locked mid-stroke.
  const double mid = 0.5 * (options.retractedLength + options.extendedLength);
  const auto holdSteps =
      static_cast<std::size_t>(std::llround(options.holdS / config.samplePeriod));
  std::vector<double> force;
  std::vector<double> length;
  {
    Actuator actuator(config, ForceLoop::LeadLag);
    actuator.reset(mid);
    for (double level : options.testForcesN) {
      ActuatorInput in;
      in.forceCommand = level;
      const Readings r = hold(&actuator, in, holdSteps, holdSteps / 2, errors);
      for (std::size_t k = 0; k < r.force.size(); ++k) {
        force.push_back(r.force[k] - result.forceOffset.value);
        length.push_back((r.lvdt[k] - result.lvdt.offset.value) / result.lvdt.gain.value);
      }
    }
  }
  result.stiffness = identification::stiffnessFromLockedPiston(force, length);

  // Valve trim: open loop, zero command, the trim current stepped about the one in use; each
  // from rest (the hysteresis loaded to that current, as at power-up with that trim).
  result.trimInUseA = config.controller.currentOffset;
  // Two passes: the second is centred on the first's root, so that the currents straddle it and
  // the curvature of F~ (and of the hysteresis' virgin curve) does not bias the line's root.
  double centre = config.controller.currentOffset;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<double> currents;
    std::vector<double> forces;
    for (double step : options.trimStepsA) {
      ActuatorConfig c = config;
      c.controller.currentOffset = centre + step;
      Actuator actuator(c, ForceLoop::OpenLoop);
      actuator.reset(mid);
      const Readings r = hold(&actuator, {}, holdSteps, holdSteps / 2, errors);
      for (double f : r.force) {
        currents.push_back(c.controller.currentOffset);
        forces.push_back(f - result.forceOffset.value);
      }
    }
    result.valveTrim =
        identification::valveTrimFromForces(currents, forces, config.controller.currentResolution);
    centre = result.valveTrim.currentOffset.value;
  }

  result.residualBeforeN = zeroCommandResidual(config);
  ActuatorConfig trimmed = config;
  trimmed.controller.currentOffset = result.valveTrim.currentOffset.value;
  result.residualAfterN = zeroCommandResidual(trimmed);
  return result;
}

}  // namespace rigbench::sim
