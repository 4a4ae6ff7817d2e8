// The trajectory factory: each kind builds the same trajectory as its constructor.
#include <gtest/gtest.h>

#include "core/trajectory/chirp.h"
#include "core/trajectory/prbs.h"
#include "core/trajectory/sinusoid.h"
#include "core/trajectory/standardTrajectory.h"
#include "core/trajectory/step.h"
#include "hw/trajectorySpec.h"

namespace rigbench::hw {
namespace {

void expectSameSamples(const Trajectory& a, const Trajectory& b) {
  EXPECT_DOUBLE_EQ(a.duration(), b.duration());
  for (double t = -0.1; t < a.duration() + 0.2; t += 0.0137) {
    const TrajectorySample x = a.sample(t), y = b.sample(t);
    EXPECT_DOUBLE_EQ(x.position, y.position) << "t = " << t;
    EXPECT_DOUBLE_EQ(x.velocity, y.velocity) << "t = " << t;
    EXPECT_DOUBLE_EQ(x.acceleration, y.acceleration) << "t = " << t;
  }
}

TEST(TrajectorySpec, TheDefaultIsTheStandardTrajectory) {
  expectSameSamples(*makeTrajectory(TrajectorySpec{}), standardTrajectory());
}

TEST(TrajectorySpec, ViaPointsBuildTheirBlend) {
  TrajectorySpec s;
  s.kind = TrajectoryKind::ViaPoints;
  s.times = {0.0, 0.5, 1.5};
  s.positions = {0.0, 0.3, 0.1};
  s.acceleration = 8.0;
  expectSameSamples(*makeTrajectory(s), LinearParabolicBlend(s.times, s.positions, 8.0));
}

TEST(TrajectorySpec, StepSinusoidChirpAndPrbsBuildTheirTrajectories) {
  TrajectorySpec step;
  step.kind = TrajectoryKind::Step;
  step.stepTime = 0.2;
  step.from = 0.1;
  step.to = 0.3;
  step.duration = 1.0;
  expectSameSamples(*makeTrajectory(step), Step(0.2, 0.1, 0.3, 1.0));

  TrajectorySpec sine;
  sine.kind = TrajectoryKind::Sinusoid;
  sine.offset = 0.2;
  sine.amplitude = 0.1;
  sine.frequencyHz = 2.0;
  sine.phase = 0.5;
  sine.duration = 1.5;
  expectSameSamples(*makeTrajectory(sine), Sinusoid(0.2, 0.1, 2.0, 0.5, 1.5));

  TrajectorySpec chirp;
  chirp.kind = TrajectoryKind::Chirp;
  chirp.offset = 0.2;
  chirp.amplitude = 0.05;
  chirp.f0Hz = 0.5;
  chirp.f1Hz = 8.0;
  chirp.logarithmic = true;
  chirp.duration = 2.0;
  expectSameSamples(*makeTrajectory(chirp),
                    Chirp(0.2, 0.05, 0.5, 8.0, 2.0, Chirp::Sweep::Logarithmic));

  TrajectorySpec prbs;
  prbs.kind = TrajectoryKind::Prbs;
  prbs.offset = 0.25;
  prbs.amplitude = 0.02;
  prbs.bitPeriod = 0.02;
  prbs.registerLength = 7;
  prbs.seed = 5;
  prbs.duration = 1.0;
  expectSameSamples(*makeTrajectory(prbs), Prbs(0.25, 0.02, 0.02, 7, 5, 1.0));
}

TEST(TrajectorySpec, InvalidParametersAreReportedWithTheKind) {
  TrajectorySpec s;
  s.kind = TrajectoryKind::Step;
  s.stepTime = 2.0;
  s.duration = 1.0;  // before the step
  std::string error;
  EXPECT_FALSE(s.isValid(&error));
  EXPECT_EQ(error.rfind("TrajectorySpec(step): ", 0), 0u) << error;
  EXPECT_THROW(makeTrajectory(s), std::invalid_argument);

  TrajectorySpec via;
  via.kind = TrajectoryKind::ViaPoints;
  via.times = {0.0, 1.0};
  via.positions = {0.0};
  EXPECT_FALSE(via.isValid(&error));
  EXPECT_EQ(error.rfind("TrajectorySpec(via_points): ", 0), 0u) << error;
}

TEST(TrajectoryKind, NamesRoundTrip) {
  for (TrajectoryKind k :
       {TrajectoryKind::Standard, TrajectoryKind::ViaPoints, TrajectoryKind::Step,
        TrajectoryKind::Sinusoid, TrajectoryKind::Chirp, TrajectoryKind::Prbs}) {
    TrajectoryKind back = TrajectoryKind::Standard;
    ASSERT_TRUE(trajectoryKindFromString(toString(k), &back)) << toString(k);
    EXPECT_EQ(back, k);
  }
  TrajectoryKind untouched = TrajectoryKind::Chirp;
  EXPECT_FALSE(trajectoryKindFromString("ramp", &untouched));
  EXPECT_EQ(untouched, TrajectoryKind::Chirp);
}

}  // namespace
}  // namespace rigbench::hw
