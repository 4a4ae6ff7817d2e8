#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/lti/transferFunction.h"

#include "jointLoops.h"

namespace rigbench::lti {
namespace {

// Runs f, expecting std::invalid_argument whose message contains every fragment.
template <typename F>
void expectInvalid(F f, std::initializer_list<const char*> fragments) {
  try {
    f();
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    for (const char* fragment : fragments) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
          << "'" << e.what() << "' lacks '" << fragment << "'";
    }
  }
}

TEST(TransferFunction, RejectsANonProperTransferFunctionGivingBothDegrees) {
  expectInvalid(
      [] {
        TransferFunction({0.0, 0.0, 1.0}, {1.0, 1.0});
      },
      {"not proper", "numerator degree 2", "denominator degree 1"});
}

TEST(TransferFunction, RejectsAZeroDenominator) {
  expectInvalid([] { TransferFunction({1.0}, {0.0, 0.0}); }, {"denominator is zero"});
}

TEST(TransferFunction, RejectsNonFiniteCoefficientsNamingWhich) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expectInvalid(
      [&] {
        TransferFunction({1.0, nan}, {1.0, 1.0});
      },
      {"numerator coefficient 1", "nan", "finite"});
  expectInvalid(
      [&] {
        TransferFunction({1.0}, {std::numeric_limits<double>::infinity(), 1.0});
      },
      {"denominator coefficient 0"});
}

TEST(TransferFunction, RejectsNonPositiveSampleTime) {
  expectInvalid([] { TransferFunction::discrete({1.0}, {0.0, 1.0}, 0.0); }, {"sampleTime = 0"});
  expectInvalid(
      [] {
        TransferFunction::discrete({1.0}, {0.0, 1.0}, -1e-3);
      },
      {"sampleTime = -0.001"});
  expectInvalid([] { TransferFunction::fromZPK({}, {0.5}, 1.0, Domain::Continuous, 1e-3); },
                {"must be 0 for a continuous"});
}

TEST(TransferFunction, RefusesToMixDomainsOrSampleTimes) {
  const TransferFunction c({1.0}, {1.0, 1.0});
  const TransferFunction d = TransferFunction::discrete({1.0}, {-0.5, 1.0}, 1e-3);
  const TransferFunction d2 = TransferFunction::discrete({1.0}, {-0.5, 1.0}, 2e-3);
  expectInvalid([&] { static_cast<void>(c * d); }, {"series", "continuous and a discrete"});
  expectInvalid([&] { static_cast<void>(c + d); }, {"parallel"});
  expectInvalid([&] { static_cast<void>(feedback(d, c)); }, {"feedback"});
  expectInvalid([&] { static_cast<void>(d * d2); }, {"sample times differ"});
  expectInvalid([&] { static_cast<void>(feedback(c, c, 0)); }, {"sign = 0"});
}

TEST(TransferFunction, EvaluatesAndGivesFrequencyResponse) {
  const TransferFunction h({2.0}, {1.0, 1.0});  // 2/(s + 1)
  const auto v = h.frequencyResponse(1.0);      // 2/(1 + j) = 1 - j
  EXPECT_NEAR(std::abs(v - std::complex<double>(1.0, -1.0)), 0.0, 1e-15);
  // Discrete: z = exp(j w T).
  const double ts = 0.01;
  const TransferFunction hz = TransferFunction::discrete({0.0, 1.0}, {-0.5, 1.0}, ts);  // z/(z-0.5)
  const std::complex<double> z = std::polar(1.0, 3.0 * ts);
  EXPECT_NEAR(std::abs(hz.frequencyResponse(3.0) - z / (z - 0.5)), 0.0, 1e-15);
}

TEST(TransferFunction, DcGainCancelsCommonRootsAndIsInfiniteAtAnIntegrator) {
  EXPECT_DOUBLE_EQ(TransferFunction({2.0}, {4.0, 1.0}).dcGain(), 0.5);
  EXPECT_EQ(testing::pdLoop().dcGain(), std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(TransferFunction({0.0, 3.0}, {0.0, 2.0, 1.0}).dcGain(), 1.5);  // 3s/(s(s+2))
  EXPECT_DOUBLE_EQ(TransferFunction::discrete({0.2}, {-0.8, 1.0}, 1e-3).dcGain(), 1.0);
}

TEST(TransferFunction, PolesZerosAndStability) {
  const auto h = TransferFunction::fromZPK({-2.0}, {-1.0, {-3.0, 4.0}, {-3.0, -4.0}}, 5.0);
  EXPECT_EQ(h.poles().size(), 3u);
  ASSERT_EQ(h.zeros().size(), 1u);
  EXPECT_NEAR(h.zeros()[0].real(), -2.0, 1e-14);
  EXPECT_NEAR(h.numerator().leadingCoefficient(), 5.0, 1e-15);
  EXPECT_TRUE(h.isStable());
  EXPECT_FALSE(testing::plant().isStable());  // double integrator: poles on the boundary
  EXPECT_FALSE(TransferFunction::discrete({1.0}, {-1.0, 1.0}, 1e-3).isStable());
  EXPECT_TRUE(TransferFunction::discrete({1.0}, {-0.99, 1.0}, 1e-3).isStable());
  EXPECT_TRUE(TransferFunction({3.0}, {1.0}).zeros().empty());
}

TEST(TransferFunction, FeedbackOfTheThesisLoopsGivesTheOracleClosedLoopPoles) {
  // PD: s^2 + Kd s + Kp, poles -17.85 +- 17.70247158 j.
  for (const auto& p : unityFeedback(testing::pdLoop()).poles()) {
    EXPECT_NEAR(p.real(), -17.85, 1e-9);
    EXPECT_NEAR(std::abs(p.imag()), 17.70247158, 1e-7);
  }
  // PID: -6.96493284, -5.94253358 +- 0.55461706 j.
  int real = 0;
  for (const auto& p : unityFeedback(testing::pidLoop()).poles()) {
    if (std::abs(p.imag()) < 1e-9) {
      ++real;
      EXPECT_NEAR(p.real(), -6.96493284, 1e-7);
    } else {
      EXPECT_NEAR(p.real(), -5.94253358, 1e-7);
      EXPECT_NEAR(std::abs(p.imag()), 0.55461706, 1e-7);
    }
  }
  EXPECT_EQ(real, 1);
  // H-inf: wa^2 (3 s + wa)/(s + wa)^3, a triple pole at -15 (split by ~1e-4 numerically).
  const TransferFunction t = unityFeedback(testing::hInfLoop());
  ASSERT_EQ(t.poles().size(), 3u);
  for (const auto& p : t.poles()) EXPECT_NEAR(std::abs(p - (-15.0)), 0.0, 1e-3);
  EXPECT_NEAR(t.dcGain(), 1.0, 1e-12);
}

TEST(TransferFunction, SeriesParallelAndFeedbackAreTheRationalIdentities) {
  const TransferFunction a({1.0}, {1.0, 1.0});
  const TransferFunction b({2.0, 1.0}, {3.0, 1.0});
  const std::complex<double> s(0.3, 1.7);
  EXPECT_NEAR(std::abs((a * b).evaluate(s) - a.evaluate(s) * b.evaluate(s)), 0.0, 1e-14);
  EXPECT_NEAR(std::abs((a + b).evaluate(s) - (a.evaluate(s) + b.evaluate(s))), 0.0, 1e-14);
  const auto negative = a.evaluate(s) / (1.0 + a.evaluate(s) * b.evaluate(s));
  const auto positive = a.evaluate(s) / (1.0 - a.evaluate(s) * b.evaluate(s));
  EXPECT_NEAR(std::abs(feedback(a, b).evaluate(s) - negative), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(feedback(a, b, +1).evaluate(s) - positive), 0.0, 1e-14);
  EXPECT_NEAR(std::abs(a.scaled(3.0).evaluate(s) - 3.0 * a.evaluate(s)), 0.0, 1e-14);
}

TEST(TransferFunction, FeedbackRejectsAnImproperClosedLoop) {
  // F = -1 (static), unity feedback: 1 + F = 0.
  EXPECT_THROW(unityFeedback(TransferFunction::gain(-1.0)), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::lti
