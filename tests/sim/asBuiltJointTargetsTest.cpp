// The joint targets with the as-built set (resources/rig-as-built.toml, docs/model.md 7.4-7.5):
// J10's force regulation, asserted by value, with its overshoot recomputed from the run's own
// beam force as a step from the force at detection down to 10 N.
#include <algorithm>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "sim/jointExperiments.h"

namespace rigbench::sim {
namespace {

std::string asBuiltFile() { return std::string(RIGBENCH_RESOURCE_DIR) + "/rig-as-built.toml"; }

double measure(const TargetResult& t, const std::string& name) {
  for (const TargetMeasure& m : t.measures) {
    if (m.name == name) return m.value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

TEST(AsBuiltJointTargets, J10RegulatesToTenNewtonsWithAnOvershootOfItsStepDownBelowHalf) {
  const JointExperiment e = targetJ10(loadJointSimulatorConfig(asBuiltFile()));
  const TargetResult& t = e.target;
  // docs/model.md 7.5: detected at 1.568 s with 19.6 N on the beam (the PD pressed on since the
  // first touch at 1.485 s); 9.58 N 0.5 s later, within 0.49 N of 10 N; lowest 6.55 N, so the
  // regulation overshoot is 3.45 / 9.56 = 36 % (the old peak-over-10-N reading: 102 %).
  EXPECT_NEAR(measure(t, "detectedAt"), 1.568, 0.02) << t.note;
  EXPECT_NEAR(t.value, 9.58, 0.3);
  EXPECT_NEAR(measure(t, "worstDeviation"), 0.49, 0.1);
  const RigLogSamples& r = e.runs.at(0).samples;
  std::size_t detected = 0;
  while (detected < r.size() && r.contact[detected] < 0.5) ++detected;
  ASSERT_LT(detected, r.size());
  double lowest = r.beamForce[detected];
  for (std::size_t k = detected; k < r.size(); ++k) lowest = std::min(lowest, r.beamForce[k]);
  const double atDetection = r.beamForce[detected];
  EXPECT_NEAR(atDetection, 19.56, 1.0);
  EXPECT_NEAR(lowest, 6.55, 0.7);
  EXPECT_NEAR(measure(t, "overshoot"), (10.0 - lowest) / (atDetection - 10.0), 1e-12);
  EXPECT_LT(measure(t, "overshoot"), 0.5);
  EXPECT_TRUE(t.pass) << t.note;
}

}  // namespace
}  // namespace rigbench::sim
