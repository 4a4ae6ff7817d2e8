#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "core/trajectory/sinusoid.h"

#include "excitationTestSupport.h"

namespace rigbench {
namespace {

TEST(Sinusoid, HasTheGivenOffsetAmplitudeFrequencyAndPhase) {
  const Sinusoid s(0.3, 0.05, 2.0, 0.25, 5.0);
  EXPECT_NEAR(s.sample(0.0).position, 0.3 + 0.05 * std::sin(0.25), 1e-15);
  // One period later (0.5 s) the value repeats.
  EXPECT_NEAR(s.sample(0.5 + 0.1).position, s.sample(0.1).position, 1e-14);
  EXPECT_NEAR(s.sample(0.1).velocity, 0.05 * 4 * M_PI * std::cos(4 * M_PI * 0.1 + 0.25), 1e-13);
  EXPECT_EQ(s.duration(), 5.0);
}

TEST(Sinusoid, DerivativesMatchFiniteDifferences) {
  const Sinusoid s(0.3, 0.05, 3.0, -1.0, 2.0);
  testsupport::expectDerivativesMatchFiniteDifferences(s, 0.0, 2.0, 0.013, 1e-6, 1e-7, 1e-5);
}

TEST(Sinusoid, NegativeFrequencyIsRejected) {
  EXPECT_THROW(Sinusoid(0.0, 1.0, -1.0, 0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(Sinusoid(0.0, 1.0, 1.0, 0.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench
