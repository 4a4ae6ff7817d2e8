#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/identification/arxModel.h"

namespace rigbench::identification {
namespace {

constexpr double kTwoPi = 6.283185307179586;

std::vector<double> whiteInput(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> u(n);
  for (double& v : u) v = g(rng);
  return u;
}

// y = B/A u + e/A (equation error e, white with sigma).
std::vector<double> arxOutput(const ArxModel& m, const std::vector<double>& u, double sigma,
                              unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<double> y(u.size(), 0.0);
  for (std::size_t t = 0; t < u.size(); ++t) {
    double v = sigma > 0.0 ? g(rng) : 0.0;
    for (std::size_t i = 1; i <= m.a.size() && i <= t; ++i) v -= m.a[i - 1] * y[t - i];
    for (std::size_t i = 0; i < m.b.size(); ++i) {
      const std::size_t lag = static_cast<std::size_t>(m.orders.nk) + i;
      if (lag <= t) v += m.b[i] * u[t - lag];
    }
    y[t] = v;
  }
  return y;
}

ArxModel secondOrder() {
  ArxModel m;
  m.orders = {2, 2, 2};
  m.a = {-1.5, 0.7};
  m.b = {1.0, 0.5};
  m.sampleTime = 1e-3;
  return m;
}

// Eq. 2.14 as read in the model sheet (reference/model-sheet.md): na 10, nb 8, nk 3.
ArxModel thesisEquation214() {
  ArxModel m;
  m.orders = {10, 8, 3};
  m.a = {-0.4223, -0.3765, -0.2802, -0.1959, 0.1930, 0.2234, -0.0532, -0.0051, -0.0903, 0.0394};
  m.b = {-0.0997, 0.1360, 0.0258, -0.1094, 0.4047, 0.1323, 0.4253, 0.7851};
  m.sampleTime = 2e-4;
  return m;
}

TEST(ArxFit, RecoversAKnownSecondOrderModelExactlyWithoutNoise) {
  const ArxModel truth = secondOrder();
  const std::vector<double> u = whiteInput(2000, 1);
  const std::vector<double> y = arxOutput(truth, u, 0.0, 2);
  const ArxFit fit = fitArx(u, y, truth.orders, truth.sampleTime);
  ASSERT_EQ(fit.model.a.size(), 2u);
  ASSERT_EQ(fit.model.b.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_NEAR(fit.model.a[i], truth.a[i], 1e-10);
    EXPECT_NEAR(fit.model.b[i], truth.b[i], 1e-10);
  }
  EXPECT_NEAR(fit.fitPercent, 100.0, 1e-6);
  EXPECT_LT(fit.lossFunction, 1e-20);
}

TEST(ArxFit, RecoversTheThesisTenthOrderModelWithTwoDelaysWithoutNoise) {
  const ArxModel truth = thesisEquation214();
  const std::vector<double> u = whiteInput(4000, 3);
  const std::vector<double> y = arxOutput(truth, u, 0.0, 4);
  const ArxFit fit = fitArx(u, y, truth.orders, truth.sampleTime);
  for (std::size_t i = 0; i < truth.a.size(); ++i) EXPECT_NEAR(fit.model.a[i], truth.a[i], 1e-8);
  for (std::size_t i = 0; i < truth.b.size(); ++i) EXPECT_NEAR(fit.model.b[i], truth.b[i], 1e-8);
  // The model sheet: the poles include G(z)'s 0.9762 and 0.495.
  bool slow = false, valve = false;
  for (const auto& p : fit.model.poles()) {
    if (std::abs(p - 0.9762) < 2e-3) slow = true;
    if (std::abs(p - 0.495) < 2e-3) valve = true;
  }
  EXPECT_TRUE(slow);
  EXPECT_TRUE(valve);
  // "All its zeros lie outside the unit circle."
  const auto zeros = fit.model.zeros();
  ASSERT_EQ(zeros.size(), 7u);
  for (const auto& z : zeros) EXPECT_GT(std::abs(z), 1.0);
}

TEST(ArxFit, WithEquationNoiseEachParameterLiesWithinFourStandardDeviationsOfTheTruth) {
  const ArxModel truth = secondOrder();
  const std::vector<double> u = whiteInput(5000, 5);
  const std::vector<double> y = arxOutput(truth, u, 0.2, 6);
  const ArxFit fit = fitArx(u, y, truth.orders, truth.sampleTime);
  const std::vector<double> theta{truth.a[0], truth.a[1], truth.b[0], truth.b[1]};
  const std::vector<double> est{fit.model.a[0], fit.model.a[1], fit.model.b[0], fit.model.b[1]};
  ASSERT_EQ(fit.parameterStdDev.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_GT(fit.parameterStdDev[i], 0.0);
    EXPECT_LT(fit.parameterStdDev[i], 0.01) << i;
    EXPECT_LT(std::abs(est[i] - theta[i]), 4.0 * fit.parameterStdDev[i]) << i;
  }
  // Loss is the equation-error variance sigma^2 = 0.04 (within 5 % for N = 5000).
  EXPECT_NEAR(fit.lossFunction, 0.04, 0.002);
  EXPECT_GT(fit.finalPredictionError, fit.lossFunction);
}

TEST(ArxFit, ReportedStandardDeviationsMatchTheScatterOverRepeatedExperiments) {
  const ArxModel truth = secondOrder();
  const int trials = 200;
  double sum = 0.0, sumSq = 0.0, reported = 0.0;
  for (int k = 0; k < trials; ++k) {
    const std::vector<double> u = whiteInput(600, 100 + static_cast<unsigned>(k));
    const std::vector<double> y = arxOutput(truth, u, 0.3, 900 + static_cast<unsigned>(k));
    const ArxFit fit = fitArx(u, y, truth.orders, truth.sampleTime);
    sum += fit.model.b[0];
    sumSq += fit.model.b[0] * fit.model.b[0];
    reported += fit.parameterStdDev[2];
  }
  const double mean = sum / trials;
  const double scatter = std::sqrt(sumSq / trials - mean * mean);
  EXPECT_NEAR(scatter / (reported / trials), 1.0, 0.15);
}

TEST(ArxModel, ResponsePolesAndZerosMatchTheClosedForm) {
  const ArxModel m = secondOrder();
  const double f = 37.0;
  const std::complex<double> zi = std::polar(1.0, -kTwoPi * f * m.sampleTime);
  const std::complex<double> expected =
      (zi * zi + 0.5 * zi * zi * zi) / (1.0 - 1.5 * zi + 0.7 * zi * zi);
  EXPECT_NEAR(std::abs(m.response(f) - expected), 0.0, 1e-12);
  EXPECT_NEAR(m.staticGain(), 1.5 / 0.2, 1e-12);
  // z^2 - 1.5 z + 0.7: 0.75 +- j sqrt(0.7 - 0.5625).
  const auto poles = m.poles();
  ASSERT_EQ(poles.size(), 2u);
  for (const auto& p : poles) {
    EXPECT_NEAR(p.real(), 0.75, 1e-12);
    EXPECT_NEAR(std::abs(p.imag()), std::sqrt(0.1375), 1e-12);
  }
  const auto zeros = m.zeros();
  ASSERT_EQ(zeros.size(), 1u);
  EXPECT_NEAR(zeros[0].real(), -0.5, 1e-12);
}

TEST(ArxOrderSelection, PicksTheTrueOrdersAndDelayFromAGrid) {
  const ArxModel truth = secondOrder();
  const std::vector<double> u = whiteInput(4000, 7);
  const std::vector<double> y = arxOutput(truth, u, 0.05, 8);
  const ArxOrderSelection s =
      selectArxOrders(u, y, arxOrderGrid(1, 4, 1, 3, 0, 3), truth.sampleTime);
  EXPECT_EQ(s.candidates.size(), 48u);
  EXPECT_EQ(s.chosen.model.orders.na, 2);
  EXPECT_EQ(s.chosen.model.orders.nb, 2);
  EXPECT_EQ(s.chosen.model.orders.nk, 2);
  EXPECT_GT(s.validationFitPercent, 95.0);
}

TEST(ArxFit, RefusesMismatchedLengthsAZeroInputAndBadOrders) {
  const std::vector<double> u(100, 0.0);
  const std::vector<double> y = whiteInput(100, 9);
  try {
    fitArx(u, std::vector<double>(99, 1.0), {2, 2, 1}, 1e-3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("100 samples, output 99"), std::string::npos);
  }
  try {
    fitArx(u, y, {2, 2, 1}, 1e-3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("identically zero"), std::string::npos) << e.what();
  }
  try {
    fitArx(y, y, {2, 0, 1}, 1e-3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nb"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigbench::identification
