#include <cmath>
#include <functional>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/trajectory/linearParabolicBlend.h"

namespace rigbench {
namespace {

using ::testing::HasSubstr;

// A path with rises, a reversal, a dwell and a final move.
const std::vector<double> kTimes = {0.0, 1.0, 2.5, 3.0, 4.2};
const std::vector<double> kPositions = {0.0, 0.4, -0.1, -0.1, 0.3};
constexpr double kAcceleration = 8.0;

LinearParabolicBlend example() { return LinearParabolicBlend(kTimes, kPositions, kAcceleration); }

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(LinearParabolicBlend, PositionAndVelocityAreContinuous) {
  // With |acceleration| <= a everywhere, p(t + h) = p(t) + v(t) h + O(a h^2 / 2) and
  // v(t + h) = v(t) + O(a h) for every t: no jumps anywhere, junctions included.
  const LinearParabolicBlend lspb = example();
  const double h = 1e-4;
  for (double t = -0.5; t < 4.7; t += h / 3.0) {
    const TrajectorySample s0 = lspb.sample(t);
    const TrajectorySample s1 = lspb.sample(t + h);
    EXPECT_LE(std::fabs(s1.position - s0.position - s0.velocity * h),
              0.5 * kAcceleration * h * h * (1 + 1e-6) + 1e-15)
        << t;
    EXPECT_LE(std::fabs(s1.velocity - s0.velocity), kAcceleration * h * (1 + 1e-6) + 1e-15) << t;
  }
}

TEST(LinearParabolicBlend, VelocityAndAccelerationAreTheDerivatives) {
  const LinearParabolicBlend lspb = example();
  const double h = 1e-6;
  for (double t = 0.013; t < 4.2; t += 0.0371) {
    const double numericVelocity =
        (lspb.sample(t + h).position - lspb.sample(t - h).position) / (2 * h);
    EXPECT_NEAR(lspb.sample(t).velocity, numericVelocity, 1e-5) << t;
  }
}

TEST(LinearParabolicBlend, BlendAccelerationsEqualTheLimit) {
  const LinearParabolicBlend lspb = example();
  bool positive = false;
  bool negative = false;
  for (double t = 0.0; t < 4.2; t += 1e-4) {
    const double a = lspb.sample(t).acceleration;
    EXPECT_TRUE(a == 0.0 || a == kAcceleration || a == -kAcceleration) << t << " " << a;
    positive = positive || a == kAcceleration;
    negative = negative || a == -kAcceleration;
  }
  EXPECT_TRUE(positive);
  EXPECT_TRUE(negative);
}

TEST(LinearParabolicBlend, StartsAndEndsAtRestOnTheEndPoints) {
  const LinearParabolicBlend lspb = example();
  EXPECT_DOUBLE_EQ(lspb.sample(0.0).position, 0.0);
  EXPECT_EQ(lspb.sample(0.0).velocity, 0.0);
  EXPECT_NEAR(lspb.sample(4.2 - 1e-12).position, 0.3, 1e-12);
  EXPECT_EQ(lspb.sample(4.2).position, 0.3);
  EXPECT_EQ(lspb.sample(4.2).velocity, 0.0);
  // Held before the start and after the end.
  EXPECT_EQ(lspb.sample(-3.0).position, 0.0);
  EXPECT_EQ(lspb.sample(10.0).position, 0.3);
  EXPECT_EQ(lspb.sample(10.0).acceleration, 0.0);
  EXPECT_DOUBLE_EQ(lspb.duration(), 4.2);
}

TEST(LinearParabolicBlend, LinesPassThroughTheInteriorViaPoints) {
  // Craig's construction: the straight part of segment j, extended, passes through the via points
  // at both of its ends when those are interior (the blends are centred on them).
  const LinearParabolicBlend lspb = example();
  for (std::size_t j = 1; j + 2 < kTimes.size(); ++j) {
    const double tm = 0.5 * (kTimes[j] + kTimes[j + 1]);
    const TrajectorySample s = lspb.sample(tm);
    ASSERT_EQ(s.acceleration, 0.0) << "segment " << j << " midpoint is not on the line";
    EXPECT_NEAR(s.position + s.velocity * (kTimes[j] - tm), kPositions[j], 1e-12) << j;
    EXPECT_NEAR(s.position + s.velocity * (kTimes[j + 1] - tm), kPositions[j + 1], 1e-12) << j;
  }
  // The first line passes through the second via point, the last line through the last but one.
  const TrajectorySample first = lspb.sample(0.5);
  EXPECT_NEAR(first.position + first.velocity * (kTimes[1] - 0.5), kPositions[1], 1e-12);
  const TrajectorySample last = lspb.sample(3.6);
  EXPECT_NEAR(last.position + last.velocity * (kTimes[3] - 3.6), kPositions[3], 1e-12);
}

TEST(LinearParabolicBlend, InteriorCornersAreRoundedByATkSquaredOverEight) {
  // A blend of acceleration a lasting t_k = |v_out - v_in| / a centred on the via time misses the
  // via point by a t_k^2 / 8 (towards the inside of the corner).
  const LinearParabolicBlend lspb = example();
  for (std::size_t k = 1; k + 1 < kTimes.size(); ++k) {
    const double vIn = lspb.sample(0.5 * (kTimes[k - 1] + kTimes[k])).velocity;
    const double vOut = lspb.sample(0.5 * (kTimes[k] + kTimes[k + 1])).velocity;
    const double tk = std::fabs(vOut - vIn) / kAcceleration;
    const double a = vOut > vIn ? kAcceleration : -kAcceleration;
    EXPECT_NEAR(lspb.sample(kTimes[k]).position - kPositions[k], a * tk * tk / 8.0, 1e-12) << k;
  }
}

TEST(LinearParabolicBlend, DwellHoldsTheViaValueExactly) {
  const LinearParabolicBlend lspb = example();
  EXPECT_NEAR(lspb.sample(2.75).position, -0.1, 1e-12);
  EXPECT_NEAR(lspb.sample(2.75).velocity, 0.0, 1e-12);
}

TEST(LinearParabolicBlend, TwoPointMoveMatchesTheRestToRestClosedForm) {
  // Craig eq. 7.19: t_b = t/2 - sqrt(a^2 t^2 - 4 a d) / (2 a); peak speed a t_b.
  const double T = 2.0, d = 0.5, a = 2.0;
  const LinearParabolicBlend lspb({0.0, T}, {0.0, d}, a);
  const double tb = T / 2 - std::sqrt(a * a * T * T - 4 * a * d) / (2 * a);
  EXPECT_NEAR(lspb.sample(T / 2).velocity, a * tb, 1e-12);
  EXPECT_NEAR(lspb.peakVelocity(), a * tb, 1e-12);
  EXPECT_NEAR(lspb.sample(T / 2).position, d / 2, 1e-12);
  EXPECT_NEAR(lspb.sample(tb).position, 0.5 * a * tb * tb, 1e-12);
  EXPECT_EQ(lspb.sample(0.5 * tb).acceleration, a);
  EXPECT_EQ(lspb.sample(T - 0.5 * tb).acceleration, -a);
}

TEST(LinearParabolicBlend, TooLowAccelerationIsRejectedWithTheLeastAcceleration) {
  // Rest to rest over 1 rad in 1 s needs at least 4 d / T^2 = 4 rad/s^2 (triangular profile).
  const std::string message = messageOf([] { LinearParabolicBlend({0.0, 1.0}, {0.0, 1.0}, 1.0); });
  EXPECT_THAT(message, HasSubstr("segment 0"));
  EXPECT_THAT(message, HasSubstr("needs acceleration >= 4"));
  EXPECT_THAT(message, HasSubstr("got 1"));
}

TEST(LinearParabolicBlend, OverlappingBlendsAreRejectedNamingTheSegment) {
  // A sharp reversal in a short segment: the blends at its two ends do not fit.
  const std::string message = messageOf([] {
    LinearParabolicBlend({0.0, 1.0, 1.1, 2.1}, {0.0, 0.5, -0.5, 0.0}, 30.0);
  });
  EXPECT_THAT(message, HasSubstr("blends overlap on segment"));
  EXPECT_THAT(message, HasSubstr("30"));
}

TEST(LinearParabolicBlend, BadViaPointsAreRejectedNamingTheEntry) {
  EXPECT_THAT(messageOf([] {
                LinearParabolicBlend({0.0, 1.0, 1.0}, {0.0, 1.0, 2.0}, 50.0);
              }),
              HasSubstr("times[2] = 1 s: must be > times[1] = 1 s"));
  EXPECT_THAT(messageOf([] {
                LinearParabolicBlend({0.0, 1.0}, {0.0}, 50.0);
              }),
              HasSubstr("positions has 1"));
  EXPECT_THAT(messageOf([] { LinearParabolicBlend({0.0}, {0.0}, 50.0); }),
              HasSubstr("at least 2 via points, got 1"));
  EXPECT_THAT(messageOf([] {
                LinearParabolicBlend({0.0, 1.0}, {0.0, std::nan("")}, 50.0);
              }),
              HasSubstr("via point 1"));
  EXPECT_THAT(messageOf([] {
                LinearParabolicBlend({0.0, 1.0}, {0.0, 1.0}, -2.0);
              }),
              HasSubstr("acceleration = -2: must be finite and > 0"));
}

TEST(LinearParabolicBlend, WithLimitsKeepsSpeedAndAccelerationWithinTheLimits) {
  const double vmax = 0.6, amax = 5.0;
  const std::vector<double> points = {0.1, 0.6, 0.6, -0.2, 0.0, 0.05};
  const LinearParabolicBlend lspb = LinearParabolicBlend::withLimits(points, vmax, amax, 0.5);
  EXPECT_DOUBLE_EQ(lspb.viaTimes().front(), 0.5);
  double peakSpeed = 0.0;
  for (double t = 0.0; t <= lspb.duration() + 0.1; t += 1e-4) {
    const TrajectorySample s = lspb.sample(t);
    peakSpeed = std::fmax(peakSpeed, std::fabs(s.velocity));
    EXPECT_TRUE(s.acceleration == 0.0 || std::fabs(s.acceleration) == amax) << t;
  }
  EXPECT_LE(peakSpeed, vmax + 1e-12);
  EXPECT_GT(peakSpeed, 0.5 * vmax);
  EXPECT_DOUBLE_EQ(lspb.sample(0.5).position, 0.1);
  EXPECT_NEAR(lspb.sample(lspb.duration()).position, 0.05, 1e-12);
  EXPECT_THAT(messageOf([&] { LinearParabolicBlend::withLimits(points, 0.0, amax); }),
              HasSubstr("maxVelocity = 0"));
  EXPECT_THAT(messageOf([&] { LinearParabolicBlend::withLimits(points, vmax, -1.0); }),
              HasSubstr("maxAcceleration = -1"));
}

}  // namespace
}  // namespace rigbench
