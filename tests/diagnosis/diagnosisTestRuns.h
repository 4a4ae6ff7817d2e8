#pragma once
// Simulator-made runs for the diagnosis tests: the truth is the configuration they were made with.
#include <string>

#include "sim/actuatorConfig.h"
#include "sim/diagnosis/recordedRun.h"
#include "sim/diagnosis/simulatedRecording.h"

namespace rigbench::diagnosis::testing {

inline sim::JointSimulatorConfig nominalConfig() {
  return sim::loadJointSimulatorConfig(sim::defaultRigFile());
}

inline JointControlLawConfig pdLaw(const sim::JointSimulatorConfig& c) {
  JointControlLawConfig law;
  law.geometry = c.geometry;
  return law;
}

/// A run of `kind` made by `truth` with noise seed `seed`, as a rig log.
inline db::RigLog testLog(const sim::JointSimulatorConfig& truth, const std::string& kind,
                          double seconds, std::uint64_t seed) {
  sim::JointSimulatorConfig c = truth;
  c.sensors.seed = seed;
  const auto trajectory = excitationTrajectory(kind, seconds, static_cast<unsigned>(seed));
  return simulatedRigLog(c, pdLaw(c), *trajectory, seconds, trajectory->sample(0.0).position, kind);
}

inline RecordedRun testRun(const sim::JointSimulatorConfig& truth, const std::string& kind,
                           double seconds, std::uint64_t seed) {
  return recordedRunFromRigLog(testLog(truth, kind, seconds, seed),
                               kind + std::to_string(seed) + ".csv", nominalConfig());
}

}  // namespace rigbench::diagnosis::testing
