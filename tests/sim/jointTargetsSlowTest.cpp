// The whole joint target set J1-J11 (the reproduction report's joint half). Targets that pass
// are asserted to pass; the known misses are asserted by value against the numbers docs/model.md
// publishes for them (section 5, "Results with the shipped rig.toml"), so a change that fixes a
// miss, or breaks it differently (J10 "contact never detected", J8 losing its 200 N floor), fails
// here until the document and this test are updated together.
#include <algorithm>
#include <limits>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "sim/jointExperiments.h"
#include "sim/targetTable.h"

namespace rigbench::sim {
namespace {

// A measure of a result by name (NaN when the experiment did not report it).
double measure(const TargetResult& t, const std::string& name) {
  for (const TargetMeasure& m : t.measures) {
    if (m.name == name) return m.value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

TEST(JointTargetsSlow, EveryJointTargetRunsAndTheKnownMissesMissByTheirDocumentedValues) {
  const std::vector<JointExperiment> all =
      runJointTargets(loadJointSimulatorConfig(defaultRigFile()));
  ASSERT_EQ(all.size(), 11u);
  const std::set<std::string> knownMisses{"J4", "J5", "J7", "J8"};
  for (std::size_t i = 0; i < all.size(); ++i) {
    const TargetResult& t = all[i].target;
    EXPECT_EQ(t.id, "J" + std::to_string(i + 1));
    EXPECT_EQ(t.what, TargetTable::standard().at(t.id).what);
    EXPECT_FALSE(t.note.empty()) << t.id;
    EXPECT_FALSE(all[i].runs.empty()) << t.id;
    EXPECT_EQ(t.pass, knownMisses.count(t.id) == 0)
        << t.id << ": " << t.value << " [" << t.low << ", " << t.high << "] " << t.note;
  }
  // docs/model.md: J4 RMS ratio 2.57; J5 ratio 1.68; J7 H-inf x1.80 (the smaller ratio);
  // J8 smallest |f_i| 200 N, rise 0.188 s against 0.185 s; J10 detected at 1.556 s, 9.53 N
  // 0.5 s later, within 0.50 N from then on. Tolerances: 10 % of each value (the sensor noise is
  // on; the published numbers are rounded).
  EXPECT_NEAR(all[3].target.value, 2.57, 0.26);
  EXPECT_NEAR(all[4].target.value, 1.68, 0.17);
  EXPECT_NEAR(all[6].target.value, 1.80, 0.18);
  const TargetResult& j8 = all[7].target;
  EXPECT_NEAR(j8.value, 200.0, 1e-6);
  EXPECT_NEAR(measure(j8, "riseRatio"), 0.188 / 0.185, 0.01);
  const TargetResult& j10 = all[9].target;
  EXPECT_NEAR(measure(j10, "detectedAt"), 1.556, 0.05) << "contact must be detected: " << j10.note;
  EXPECT_NEAR(j10.value, 9.53, 0.5);
  EXPECT_NEAR(measure(j10, "worstDeviation"), 0.50, 0.1);
  // The regulation starts at detection from 17.8 N (the PD has pressed on the beam for 70 ms
  // since the first touch at 1.485 s): its overshoot is the dip below 10 N over that step down,
  // recomputed here from the run's own beam force (the peak above 10 N, 80 % of 10 N, is the
  // force the regulator started from, not an overshoot of it).
  const RigLogSamples& r = all[9].runs[0].samples;
  std::size_t detected = 0;
  while (detected < r.size() && r.contact[detected] < 0.5) ++detected;
  ASSERT_LT(detected, r.size());
  double lowest = r.beamForce[detected];
  for (std::size_t k = detected; k < r.size(); ++k) lowest = std::min(lowest, r.beamForce[k]);
  const double atDetection = r.beamForce[detected];
  EXPECT_NEAR(atDetection, 17.8, 1.8);
  EXPECT_NEAR(measure(j10, "overshoot"), (10.0 - lowest) / (atDetection - 10.0), 1e-12);
  EXPECT_NEAR(measure(j10, "overshoot"), 0.35, 0.05);
  EXPECT_NEAR(measure(j10, "peakAfterDetection"), 18.0, 1.8);
}

}  // namespace
}  // namespace rigbench::sim
