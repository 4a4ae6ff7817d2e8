#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/trajectory/chirp.h"
#include "core/trajectory/prbs.h"
#include "core/trajectory/standardTrajectory.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#include "sim/replay.h"

namespace rigbench::sim {
namespace {

/// The number of samples of `v` that are not finite.
std::size_t nonFinite(const std::vector<double>& v) {
  std::size_t n = 0;
  for (double x : v) n += std::isfinite(x) ? 0 : 1;
  return n;
}

/// A closed-loop run of the PD law on `trajectory` for `samples` ms with the supply-pressure drop
/// on at `resistance` (Pa s/m^3) and `minimumRatio`.
RigLogSamples run(const Trajectory& trajectory, std::size_t samples, double resistance,
                  double minimumRatio) {
  JointSimulatorConfig c = loadJointSimulatorConfig(defaultRigFile());
  c.effects.supplyPressureDrop.enabled = true;
  c.effects.supplyPressureDrop.resistance = resistance;
  c.effects.supplyPressureDrop.minimumRatio = minimumRatio;
  JointControlLawConfig law;
  law.geometry = c.geometry;
  return runClosedLoop(c, law, trajectory, samples, trajectory.sample(0.0).position);
}

// It was NaN within 0.1 s from R_s = 2e10 on the standard move and from about 8e9 on the
// diagnosis's excitations: the load cell's deflection rate was part of the flow the pressure
// drop saw one step later, and that loop diverged.
TEST(SupplyPressureDropClosedLoop, StaysFiniteFromTheCatalogueBoundsToBeyondTheDefaultResistance) {
  const LinearParabolicBlend standard = standardTrajectory();
  const Chirp chirp(0.3, 0.08, 0.5, 6.0, 2.5);
  const Prbs prbs(0.3, 0.08, 0.15, 7, 6, 2.5);
  const std::vector<const Trajectory*> moves = {&standard, &chirp, &prbs};
  for (const Trajectory* move : moves) {
    for (double resistance : {1e9, 5e9, 8e9, 2e10, 1e11}) {
      const RigLogSamples s = run(*move, 2500, resistance, 0.3);
      ASSERT_EQ(s.gamma.size(), 2500u);
      EXPECT_EQ(nonFinite(s.gamma), 0u) << "resistance " << resistance;
      EXPECT_EQ(nonFinite(s.f1Cmd) + nonFinite(s.f2Cmd), 0u) << "resistance " << resistance;
      EXPECT_EQ(nonFinite(s.fs1) + nonFinite(s.fs2), 0u) << "resistance " << resistance;
    }
  }
}

// Finite is not enough: the arm must still follow the standard move (the PD loop tracks it to
// a few mrad nominally), and a larger resistance must cost tracking, not improve it.
TEST(SupplyPressureDropClosedLoop, ALargerResistanceDegradesTheTrackingSmoothly) {
  const LinearParabolicBlend standard = standardTrajectory();
  double previous = 0.0;
  for (double resistance : {1e8, 2e10, 1e11}) {
    const RigLogSamples s = run(standard, 2500, resistance, 0.3);
    double worst = 0.0;
    for (std::size_t k = 0; k < s.gamma.size(); ++k) {
      worst = std::max(worst, std::abs(s.gamma[k] - s.gammaDes[k]));
    }
    EXPECT_LT(worst, 0.05) << "resistance " << resistance;  // rad, of a 0.5 rad move
    EXPECT_GE(worst, 0.9 * previous) << "resistance " << resistance;
    previous = worst;
  }
}

}  // namespace
}  // namespace rigbench::sim
