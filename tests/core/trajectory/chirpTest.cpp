#include <cmath>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/trajectory/chirp.h"

#include "excitationTestSupport.h"

namespace rigbench {
namespace {

TEST(Chirp, LinearSweepDerivativesMatchFiniteDifferences) {
  const Chirp chirp(0.3, 0.02, 0.5, 10.0, 4.0, Chirp::Sweep::Linear);
  testsupport::expectDerivativesMatchFiniteDifferences(chirp, 1e-3, 4.0 - 1e-3, 0.0113, 1e-6, 1e-7,
                                                       2e-4);
}

TEST(Chirp, LogarithmicSweepDerivativesMatchFiniteDifferences) {
  const Chirp chirp(0.3, 0.02, 0.5, 10.0, 4.0, Chirp::Sweep::Logarithmic);
  testsupport::expectDerivativesMatchFiniteDifferences(chirp, 1e-3, 4.0 - 1e-3, 0.0113, 1e-6, 1e-7,
                                                       2e-4);
}

TEST(Chirp, InstantaneousFrequencyRunsFromF0ToF1) {
  const Chirp linear(0.0, 1.0, 1.0, 9.0, 2.0, Chirp::Sweep::Linear);
  EXPECT_DOUBLE_EQ(linear.frequencyHz(0.0), 1.0);
  EXPECT_DOUBLE_EQ(linear.frequencyHz(1.0), 5.0);
  EXPECT_DOUBLE_EQ(linear.frequencyHz(2.0), 9.0);
  const Chirp log(0.0, 1.0, 1.0, 9.0, 2.0, Chirp::Sweep::Logarithmic);
  EXPECT_DOUBLE_EQ(log.frequencyHz(0.0), 1.0);
  EXPECT_NEAR(log.frequencyHz(1.0), 3.0, 1e-14);  // geometric mean
  EXPECT_NEAR(log.frequencyHz(2.0), 9.0, 1e-14);
  // The velocity amplitude is 2 pi f A at the instantaneous frequency.
  const Chirp slow(0.0, 0.1, 2.0, 2.0 + 1e-9, 1.0, Chirp::Sweep::Linear);
  EXPECT_NEAR(slow.sample(0.0).velocity, 2 * M_PI * 2.0 * 0.1, 1e-9);
}

TEST(Chirp, PhaseIsTheIntegralOfTheFrequency) {
  // Linear sweep 0 -> 2 Hz over 2 s: phi(T) = 2 pi (f0 + f1) T / 2 = 4 pi, i.e. two full cycles:
  // the position is back at the offset and the velocity at its positive peak 2 pi f1 A.
  const Chirp chirp(0.1, 0.5, 0.0, 2.0, 2.0, Chirp::Sweep::Linear);
  EXPECT_NEAR(chirp.sample(2.0).position, 0.1, 1e-12);
  EXPECT_NEAR(chirp.sample(2.0).velocity, 2 * M_PI * 2.0 * 0.5, 1e-12);
  // Log sweep 1 -> e Hz over 1 s: phi(T) = 2 pi f0 T (k - 1) / ln k = 2 pi (e - 1).
  const Chirp log(0.0, 1.0, 1.0, std::exp(1.0), 1.0, Chirp::Sweep::Logarithmic);
  EXPECT_NEAR(log.sample(1.0).position, std::sin(2 * M_PI * (std::exp(1.0) - 1.0)), 1e-12);
}

TEST(Chirp, IsOffOutsideItsDuration) {
  const Chirp chirp(0.3, 0.02, 0.5, 10.0, 4.0);
  EXPECT_EQ(chirp.sample(-0.1).position, 0.3);
  EXPECT_EQ(chirp.sample(4.1).position, 0.3);
  EXPECT_EQ(chirp.sample(4.1).velocity, 0.0);
}

TEST(Chirp, LogarithmicSweepFromZeroIsRejectedNamingF0) {
  try {
    Chirp(0.0, 1.0, 0.0, 10.0, 1.0, Chirp::Sweep::Logarithmic);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("Chirp.f0Hz = 0"));
  }
}

}  // namespace
}  // namespace rigbench
