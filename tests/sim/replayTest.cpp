#include <cmath>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/trajectory/standardTrajectory.h"
#include "sim/jointExperiments.h"
#include "sim/replay.h"

namespace rigbench::sim {
namespace {

using ::testing::HasSubstr;

JointSimulatorConfig nominal() { return loadJointSimulatorConfig(defaultRigFile()); }

TEST(Replay, OpenLoopKeepsTheRecordingsTimeBaseAndCommands) {
  const std::size_t n = 300;
  std::vector<double> t(n), f1(n), f2(n);
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = 12.5 + 1e-3 * static_cast<double>(k);
    f1[k] = k < 150 ? 30.0 : -30.0;
    f2[k] = -f1[k];
  }
  const RigLogSamples log = replayOpenLoop(nominal(), t, f1, f2, 0.3);
  ASSERT_EQ(log.size(), n);
  EXPECT_EQ(log.t, t);
  EXPECT_EQ(log.f1Cmd, f1);
  EXPECT_EQ(log.f2Cmd, f2);
  EXPECT_TRUE(std::isnan(log.gammaDes[10]));
  // The angle computed from the sensors agrees with the simulated arm to LVDT resolution.
  for (std::size_t k = 0; k < n; ++k) EXPECT_NEAR(log.gamma[k], log.gammaTrue[k], 2e-3);
  EXPECT_GT(std::abs(log.gammaTrue.back() - 0.3), 1e-3);
}

TEST(Replay, OpenLoopRefusesAWrongTimeBaseOrMissingSamplesNamingThem) {
  const JointSimulatorConfig c = nominal();
  std::vector<double> t{0.0, 0.001, 0.003};
  std::vector<double> f{0.0, 0.0, 0.0};
  try {
    replayOpenLoop(c, t, f, f, 0.3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("time[2]"));
  }
  t = {0.0, 0.001, 0.002};
  std::vector<double> shortF{0.0, 0.0};
  try {
    replayOpenLoop(c, t, f, shortF, 0.3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("f2_cmd"));
  }
  std::vector<double> bad{0.0, std::nan(""), 0.0};
  EXPECT_THROW(replayOpenLoop(c, t, bad, f, 0.3), std::invalid_argument);
  EXPECT_THROW(replayOpenLoop(c, {}, {}, {}, 0.3), std::invalid_argument);
}

TEST(Replay, ClosedLoopReplayOfARecordedReferenceReproducesTheRun) {
  const JointSimulatorConfig c = nominal();
  const JointControlLawConfig law = standardControlLaw(c, ControllerKind::Pd);
  const RigLogSamples recorded = runStandardTrajectory(c, law, 1.0);
  const RigLogSamples replayed = replayClosedLoop(c, law, recorded.t, recorded.gammaDes,
                                                  recorded.gammaDesDot, recorded.gammaDesDdot);
  ASSERT_EQ(replayed.size(), recorded.size());
  for (std::size_t k = 0; k < recorded.size(); ++k) {
    ASSERT_EQ(replayed.f1Cmd[k], recorded.f1Cmd[k]) << k;
    ASSERT_EQ(replayed.lvdt2[k], recorded.lvdt2[k]) << k;
    ASSERT_EQ(replayed.gamma[k], recorded.gamma[k]) << k;
  }
}

TEST(Replay, OpenLoopReplayOfAClosedLoopRunsCommandsGivesTheSameSensors) {
  const JointSimulatorConfig c = nominal();
  const RigLogSamples recorded =
      runStandardTrajectory(c, standardControlLaw(c, ControllerKind::Pd), 0.8);
  const RigLogSamples replayed = replayOpenLoop(c, recorded.t, recorded.f1Cmd, recorded.f2Cmd, 0.0);
  for (std::size_t k = 0; k < recorded.size(); ++k) {
    ASSERT_EQ(replayed.lvdt1[k], recorded.lvdt1[k]) << k;
    ASSERT_EQ(replayed.fs2[k], recorded.fs2[k]) << k;
  }
}

TEST(SampledTrajectory, HoldsTheNearestSampleAndComesToRestAfterTheEnd) {
  const SampledTrajectory s({{0.0, 1.0, 0.0}, {0.1, 1.0, 0.0}, {0.2, 1.0, 0.0}}, 0.0, 0.1);
  EXPECT_EQ(s.sample(0.11).position, 0.1);
  EXPECT_EQ(s.sample(-1.0).position, 0.0);
  EXPECT_EQ(s.sample(5.0).position, 0.2);
  EXPECT_EQ(s.sample(5.0).velocity, 0.0);
  EXPECT_NEAR(s.duration(), 0.2, 1e-15);
  EXPECT_THROW(SampledTrajectory({}, 0.0, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::sim
