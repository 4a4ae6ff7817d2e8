#include <cmath>

#include <gtest/gtest.h>

#include "core/lti/stepResponse.h"

#include "jointLoops.h"

namespace rigbench::lti {
namespace {

TEST(StepResponse, ContinuousFirstOrderIsExactAtTheSamples) {
  const StepResponse r = stepResponse(TransferFunction({2.0}, {0.5, 1.0}), 4.0, 0.01);
  ASSERT_EQ(r.t.size(), 401u);
  EXPECT_DOUBLE_EQ(r.t.back(), 4.0);
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    EXPECT_NEAR(r.y[k], 4.0 * (1.0 - std::exp(-0.5 * r.t[k])), 1e-12);
  }
}

TEST(StepResponse, PdClosedLoopMatchesTheUnderdampedClosedForm) {
  // T = (Kd s + Kp)/(s^2 + Kd s + Kp): y = 1 - e^{-zeta wn t}(cos wd t + c sin wd t) with
  // the numerator zero included: c = (zeta wn - Kd) / wd.
  const double kp = 632.0;
  const double kd = 35.7;
  const double sigma = kd / 2.0;
  const double wd = std::sqrt(kp - sigma * sigma);
  const StepResponse r = stepResponse(unityFeedback(testing::pdLoop(kp, kd)), 0.5, 1e-3);
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const double t = r.t[k];
    const double expected =
        1.0 - std::exp(-sigma * t) * (std::cos(wd * t) + (sigma - kd) / wd * std::sin(wd * t));
    EXPECT_NEAR(r.y[k], expected, 1e-10) << "t = " << t;
  }
}

TEST(StepResponse, DiscreteUsesTheDifferenceEquation) {
  // y[k] = 0.5 y[k-1] + u[k-1]: y = 2 (1 - 0.5^k).
  const StepResponse r =
      stepResponse(TransferFunction::discrete({1.0}, {-0.5, 1.0}, 0.1), 1.0, 0.1);
  ASSERT_EQ(r.y.size(), 11u);
  for (std::size_t k = 0; k < r.y.size(); ++k) {
    EXPECT_NEAR(r.y[k], 2.0 * (1.0 - std::pow(0.5, static_cast<double>(k))), 1e-14);
  }
  EXPECT_THROW(stepResponse(TransferFunction::discrete({1.0}, {-0.5, 1.0}, 0.1), 1.0, 0.05),
               std::invalid_argument);
  EXPECT_THROW(stepResponse(TransferFunction({1.0}, {1.0, 1.0}), 1.0, 0.0), std::invalid_argument);
}

TEST(StepMetrics, SecondOrderMatchesTheTextbookFormulas) {
  // Standard second order wn^2/(s^2 + 2 zeta wn s + wn^2): overshoot exp(-pi zeta/sqrt(1-zeta^2)),
  // peak time pi/wd, final value 1.
  const double wn = 10.0;
  const double zeta = 0.3;
  const TransferFunction h({wn * wn}, {wn * wn, 2.0 * zeta * wn, 1.0});
  const StepResponse r = stepResponse(h, 5.0, 1e-4);
  const StepMetrics m = stepMetrics(r.t, r.y, 1.0);
  const double pi = std::acos(-1.0);
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  EXPECT_NEAR(m.overshootPercent, 100.0 * std::exp(-pi * zeta / std::sqrt(1.0 - zeta * zeta)),
              1e-3);
  EXPECT_NEAR(m.peakTime, pi / wd, 1e-4);
  EXPECT_NEAR(m.peak, 1.0 + std::exp(-pi * zeta / std::sqrt(1.0 - zeta * zeta)), 1e-6);
  EXPECT_NEAR(m.finalValue, 1.0, 1e-6);
  EXPECT_NEAR(m.steadyStateError, 0.0, 1e-6);
  // 2 % settling: the envelope rule 4/(zeta wn) is only an estimate; the true time is within it.
  EXPECT_GT(m.settlingTime, 0.5);
  EXPECT_LT(m.settlingTime, 4.0 / (zeta * wn) * 1.1);
  // The response stays inside the band after the settling time.
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    if (r.t[k] > m.settlingTime + 1e-4) {
      EXPECT_LE(std::abs(r.y[k] - 1.0), 0.02 + 1e-9);
    }
  }
}

TEST(StepMetrics, FirstOrderRiseTimeIsLnNineOverTheRate) {
  const double a = 4.0;
  const StepResponse r = stepResponse(TransferFunction({a}, {a, 1.0}), 5.0, 1e-4);
  const StepMetrics m = stepMetrics(r.t, r.y, 1.0);
  EXPECT_NEAR(m.riseTime, std::log(9.0) / a, 1e-6);
  EXPECT_NEAR(m.settlingTime, std::log(50.0) / a, 1e-6);  // e^{-at} = 0.02
  EXPECT_EQ(m.overshootPercent, 0.0);
}

TEST(StepMetrics, WorksOnADownwardStepFromANonZeroStart) {
  // Measured-style record: from 2 down to 0.5, first order with a = 2, noise-free.
  std::vector<double> t;
  std::vector<double> y;
  for (int k = 0; k <= 5000; ++k) {
    t.push_back(1.0 + k * 1e-3);
    y.push_back(0.5 + 1.5 * std::exp(-2.0 * k * 1e-3));
  }
  const StepMetrics m = stepMetrics(t, y, 0.5);
  EXPECT_NEAR(m.riseTime, std::log(9.0) / 2.0, 1e-6);
  EXPECT_NEAR(m.settlingTime, std::log(50.0) / 2.0, 1e-6);
  EXPECT_EQ(m.overshootPercent, 0.0);
  EXPECT_NEAR(m.finalValue, 0.5, 1e-4);
}

TEST(StepMetrics, ReportsNaNWhenTheRecordNeverSettlesOrRises) {
  const std::vector<double> t{0.0, 1.0, 2.0, 3.0};
  const std::vector<double> y{0.0, 0.2, 0.3, 0.35};
  const StepMetrics m = stepMetrics(t, y, 1.0);
  EXPECT_TRUE(std::isnan(m.riseTime));
  EXPECT_TRUE(std::isnan(m.settlingTime));
  EXPECT_NEAR(m.steadyStateError, 0.65, 1e-12);
}

TEST(StepMetrics, RejectsBadRecordsNamingTheProblem) {
  auto message = [](const std::vector<double>& t, const std::vector<double>& y, double target,
                    double band) {
    try {
      static_cast<void>(stepMetrics(t, y, target, band));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message({0.0, 1.0}, {0.0}, 1.0, 0.02).find("same size"), std::string::npos);
  EXPECT_NE(message({0.0, 0.0}, {0.0, 1.0}, 1.0, 0.02).find("t must increase"), std::string::npos);
  EXPECT_NE(message({0.0, 1.0}, {0.0, std::nan("")}, 1.0, 0.02).find("sample 1"),
            std::string::npos);
  EXPECT_NE(message({0.0, 1.0}, {1.0, 1.0}, 1.0, 0.02).find("differ from y[0]"), std::string::npos);
  EXPECT_NE(message({0.0, 1.0}, {0.0, 1.0}, 1.0, 0.0).find("settlingBand = 0"), std::string::npos);
}

}  // namespace
}  // namespace rigbench::lti
