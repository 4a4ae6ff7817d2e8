#include <cmath>

#include <gtest/gtest.h>

#include "sim/diagnosis/runReplay.h"

#include "diagnosis/diagnosisTestRuns.h"

namespace rigbench::diagnosis {
namespace {

double rmsDifference(const std::vector<double>& a, const std::vector<double>& b, std::size_t from) {
  double s = 0.0;
  for (std::size_t k = from; k < a.size(); ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s / static_cast<double>(a.size() - from));
}

TEST(RunReplay, ARunRecordedByTheSimulatorReplaysWithinOneLvdtCountWithItsOwnConfiguration) {
  // Same configuration and seed: the replay differs from the recording only through the start,
  // which is the measured (12-bit) angle, not the true one: within one LVDT count, 1.78e-5 m on
  // the piston, about 3e-4 rad on the angle and 0.37 N on the load cell.
  const RecordedRun run = testing::testRun(testing::nominalConfig(), "standard", 1.0, 1);
  sim::JointSimulatorConfig c = configForRun(testing::nominalConfig(), run);
  c.sensors.seed = 1;
  const ChannelMap replay = replayRun(c, run);
  EXPECT_LT(rmsDifference(run.measured.at("gamma"), replay.at("gamma"), 0), 3e-4);
  EXPECT_LT(rmsDifference(run.measured.at("lvdt1"), replay.at("lvdt1"), 0), 1.78e-5);
  EXPECT_LT(rmsDifference(run.measured.at("fs2"), replay.at("fs2"), 0), 2.0);
  // Started at exactly the recorded angle it is the recording, sample for sample.
  RecordedRun exact = run;
  exact.initialAngle = 0.0;  // the standard trajectory starts at rest at 0 rad
  const ChannelMap same = replayRun(c, exact);
  for (const char* ch : {"gamma", "lvdt1", "fs2", "f1_cmd"}) {
    EXPECT_EQ(rmsDifference(run.measured.at(ch), same.at(ch), 0), 0.0) << ch;
  }
}

TEST(RunReplay, AnotherNoiseSeedLeavesOnlyNoiseAndTheReinitialisedReplayFollowsTheRun) {
  const RecordedRun run = testing::testRun(testing::nominalConfig(), "standard", 1.0, 7);
  const sim::JointSimulatorConfig c = configForRun(testing::nominalConfig(), run);
  const ChannelMap free = replayRun(c, run);
  // 12-bit LVDT (1.78e-5 m on a 0.064 m arm: ~3e-4 rad per count) and 2e-6 m noise: the angle
  // residual of two noise realisations stays within a count.
  EXPECT_LT(rmsDifference(run.measured.at("gamma"), free.at("gamma"), 50), 3e-4);
  // Restarted at rest every 0.25 s with a 0.3 s lead-in (about five closed-loop time constants
  // of the PD loop, 1 / (zeta wn) = 0.056 s): the restart transient has decayed to the noise.
  const ChannelMap reinit = reinitialisedReplay(c, run, 0.25, 0.3);
  ASSERT_EQ(reinit.at("gamma").size(), run.size());
  EXPECT_LT(rmsDifference(run.measured.at("gamma"), reinit.at("gamma"), 50), 3e-4);
  EXPECT_THROW((void)reinitialisedReplay(c, run, 0.01, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::diagnosis
