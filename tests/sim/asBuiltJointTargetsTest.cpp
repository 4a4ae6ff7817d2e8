// The joint targets with the as-built set (resources/rig-as-built.toml, docs/model.md 7.4-7.5):
// J10's contact detection at the impact on the beam's modal mass, over the joint sensor seeds
// 1-8, and its force regulation asserted by value, with its overshoot recomputed from the run's
// own beam force as a step from the force at detection down to 10 N; J9 with that beam.
#include <algorithm>
#include <cstdint>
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

// The as-built beam has a modal mass that the rod hits (docs/model.md 7.1): the impact decelerates
// the arm within a millisecond and actuator 2's load cell jumps by more than 10 N between two
// samples at the impact, as the thesis's rig detected "the collision" (ch. 6). So detection comes
// 1 ms after the first touch (1.485 s) with every joint sensor seed, not on the PD's pressing ramp
// 70-130 ms later (seeds 2, 4, 5, 6, 8 never detected with the massless beam).
TEST(AsBuiltJointTargets, J10DetectsTheImpactWithEveryJointSensorSeedAndRegulatesToTenNewtons) {
  JointSimulatorConfig c = loadJointSimulatorConfig(asBuiltFile());
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    c.sensors.seed = seed;
    const JointExperiment e = targetJ10(c);
    const TargetResult& t = e.target;
    const RigLogSamples& r = e.runs.at(0).samples;
    std::size_t touch = 0;
    while (touch < r.size() && r.touching[touch] < 0.5) ++touch;
    std::size_t detected = 0;
    while (detected < r.size() && r.contact[detected] < 0.5) ++detected;
    ASSERT_LT(detected, r.size()) << "seed " << seed << ": " << t.note;
    EXPECT_NEAR(r.t[touch], 1.485, 0.002) << "seed " << seed;
    EXPECT_LE(detected - touch, 2u) << "seed " << seed << ": " << t.note;
    // The jump the detector saw: 11.5-14.8 N over the seeds (docs/model.md 7.5); before the touch
    // the largest was 4.8 N.
    EXPECT_GT(r.fs2[detected] - r.fs2[detected - 1], 10.0) << "seed " << seed;
    // The regulation starts from the beam force at the impact (13.2-13.6 N) and settles to
    // 9.74 N, its lowest 9.68 N: an overshoot of 9-10 % of its step down.
    EXPECT_NEAR(r.beamForce[detected], 13.3, 1.0) << "seed " << seed;
    EXPECT_NEAR(t.value, 9.74, 0.2) << "seed " << seed;
    EXPECT_LT(measure(t, "worstDeviation"), 0.5) << "seed " << seed;
    double lowest = r.beamForce[detected];
    for (std::size_t k = detected; k < r.size(); ++k) lowest = std::min(lowest, r.beamForce[k]);
    EXPECT_NEAR(measure(t, "overshoot"), (10.0 - lowest) / (r.beamForce[detected] - 10.0), 1e-12);
    EXPECT_LT(measure(t, "overshoot"), 0.15) << "seed " << seed;
    EXPECT_TRUE(t.pass) << "seed " << seed << ": " << t.note;
  }
}

// J9 with the as-built beam: the impact gives beam-force peaks that are the impact's, but the
// control forces keep the thesis's ratio (PD at the 900 N command limit, "actuator 2 saturates")
// and the rod never leaves the beam ("no bouncing").
TEST(AsBuiltJointTargets, J9KeepsTheControlForceRatioAndNeverBouncesOffTheBeamWithAModalMass) {
  const TargetResult t = targetJ9(loadJointSimulatorConfig(asBuiltFile())).target;
  EXPECT_NEAR(t.value, 900.0 / 240.2, 0.1) << t.note;
  EXPECT_EQ(measure(t, "contactLosses"), 0.0) << t.note;
  EXPECT_TRUE(t.pass) << t.note;
}

}  // namespace
}  // namespace rigbench::sim
