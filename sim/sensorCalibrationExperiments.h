#pragma once
/// @file sensorCalibrationExperiments.h
/// Sensor calibration and valve trim on one simulated actuator (issue 13; thesis chapter 2,
/// "Sensor Calibration and Dynamics"; target A14), with the mathematics of
/// core/identification/sensorCalibration.h:
/// - LVDT offset and gain from the two stroke ends, supply pressure off (no force, so no
///   load-cell deflection in the reading);
/// - load-cell offset at zero load (pressure off);
/// - load-cell stiffness k_s from a locked-piston force test (lead-lag loop holding a few force
///   levels; the calibrated LVDT follows the deflection F / k_s);
/// - valve current trim: the current at which the open-loop force at rest is zero, from the
///   forces at a few currents about the trim in use, then again about that root; checked by
///   A14's residual before and after. Its uncertainty is the line fit's (noise only).
/// The simulator's sensors are ideal up to quantisation and noise, so the rig's offsets and gains
/// are applied to its readings here (SensorErrors): the calibration must find them.
/// Setup code: allocates, not real-time safe; throws std::invalid_argument for bad options.

#include <cstddef>
#include <string>
#include <vector>

#include "core/identification/sensorCalibration.h"
#include "sim/actuatorConfig.h"

namespace rigbench::sim {

/// The rig's sensor chain on top of the simulator's readings:
/// LVDT reading = lvdtGain * length + lvdtOffset, force reading = F_s + forceOffset.
struct SensorErrors {
  double lvdtGain = 1.0;     ///< > 0
  double lvdtOffset = 0.0;   ///< m
  double forceOffset = 0.0;  ///< N
};

struct SensorCalibrationOptions {
  double retractedLength = 0.0;      ///< m, piston extension at the retracted stop
  double extendedLength = 0.05;      ///< m, at the extended stop, > retractedLength
  std::size_t samplesPerPose = 100;  ///< readings averaged per pose (the thesis averaged 100), >= 2
  std::vector<double> testForcesN{-500.0, -250.0, 0.0, 250.0, 500.0};  ///< stiffness test, >= 3
  double holdS = 0.3;  ///< per force level or trim current; the last half is used
  std::vector<double> trimStepsA{-0.01, -0.005, 0.0, 0.005, 0.01};  ///< about the trim in use
  bool isValid(std::string* error) const;
};

struct SensorCalibrationResult {
  identification::LvdtCalibration lvdt;
  identification::Estimate forceOffset;  ///< N
  identification::StiffnessEstimate stiffness;
  identification::ValveTrim valveTrim;  ///< absolute trim current (A)
  double trimInUseA = 0.0;              ///< config.controller.currentOffset before
  double residualBeforeN = 0.0;         ///< A14 residual with the trim in use
  double residualAfterN = 0.0;          ///< A14 residual with the fitted trim
};

/// @throws std::invalid_argument for invalid options, errors or configuration, or when a fit
///   fails (its message says which and why).
SensorCalibrationResult calibrateSensors(const ActuatorConfig& config, const SensorErrors& errors,
                                         const SensorCalibrationOptions& options = {});

}  // namespace rigbench::sim
