#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/diagnosis/spectralEstimates.h"
#include "core/identification/measuredResponse.h"
#include "core/identification/multisine.h"

namespace rigbench::identification {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFs = 1000.0;

std::vector<double> noise(std::size_t n, unsigned seed, double sigma) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, sigma);
  std::vector<double> e(n);
  for (double& v : e) v = g(rng);
  return e;
}

// Second-order resonant filter y = (b0 + b1 q^-1) / (1 + a1 q^-1 + a2 q^-2) u.
struct Resonator {
  double b0 = 0.05, b1 = 0.05, a1 = -1.6, a2 = 0.81;
  std::complex<double> at(double f) const {
    const std::complex<double> zi = std::polar(1.0, -2.0 * kPi * f / kFs);
    return (b0 + b1 * zi) / (1.0 + a1 * zi + a2 * zi * zi);
  }
  std::vector<double> run(const std::vector<double>& u) const {
    std::vector<double> y(u.size(), 0.0);
    for (std::size_t t = 0; t < u.size(); ++t) {
      y[t] = b0 * u[t] + (t >= 1 ? b1 * u[t - 1] - a1 * y[t - 1] : 0.0) -
             (t >= 2 ? a2 * y[t - 2] : 0.0);
    }
    return y;
  }
};

TEST(MeasuredResponse, H1OfAKnownFilterMatchesItsAnalyticResponseWhereCoherenceIsHigh) {
  const Resonator filter;
  const std::vector<double> u = noise(1 << 15, 1, 1.0);
  std::vector<double> y = filter.run(u);
  const std::vector<double> e = noise(y.size(), 2, 0.05);
  for (std::size_t k = 0; k < y.size(); ++k) y[k] += e[k];
  const auto est = diagnosis::estimateFrequencyResponse(u, y, {kFs, 512, 0.5});
  const std::vector<std::size_t> bins = coherentBins(est, 0.9);
  ASSERT_GT(bins.size(), 60u);  // up to about 150 Hz; beyond, the lag is under the noise
  for (std::size_t k : bins) {
    const std::complex<double> h = filter.at(est.frequencyHz[k]);
    // H1 with a Hann window: bias from leakage near the 50 Hz resonance (Q ~ 10) and the noise.
    EXPECT_NEAR(20.0 * std::log10(std::abs(est.response[k]) / std::abs(h)), 0.0, 0.5)
        << est.frequencyHz[k];
    EXPECT_NEAR(std::arg(est.response[k] / h) * 180.0 / kPi, 0.0, 3.0) << est.frequencyHz[k];
  }
}

TEST(MeasuredResponse, BandwidthOfAFirstOrderLagMatchesTheClosedForm) {
  // y = (1 - a) / (1 - a q^-1) u: |H|^2 = 1/2 where cos w = 1 - (1 - a)^2 / (2 a).
  const double a = 0.9;
  const double expectedHz = std::acos(1.0 - (1.0 - a) * (1.0 - a) / (2.0 * a)) * kFs / (2.0 * kPi);
  const Multisine m = makeMultisine({kFs, 1024, 0.5, 400.0, 1.0});
  const std::vector<double> u = repeatPeriods(m, 12);
  std::vector<double> y(u.size(), 0.0);
  for (std::size_t t = 1; t < u.size(); ++t) y[t] = a * y[t - 1] + (1.0 - a) * u[t];
  const auto est = diagnosis::estimateFrequencyResponse(u, y, {kFs, 1024, 0.5});
  EXPECT_NEAR(measuredBandwidthHz(est, 3.0103, 1.0) / expectedHz, 1.0, 0.01) << expectedHz;
}

TEST(MeasuredResponse, MarginsOfALoopBehindAMeasuredClosedLoopMatchTheClosedForm) {
  // L(z) = k / (z (z - 1)), k = 0.2: |L| = 1 at 2 sin(w/2) = k, arg L = -pi/2 - 3w/2;
  // phase crossover at w = pi/3 with |L| = k.
  const double k = 0.2;
  const double wc = 2.0 * std::asin(k / 2.0);
  const double pmDeg = 90.0 - 1.5 * wc * 180.0 / kPi;
  const double gmDb = -20.0 * std::log10(k);
  // T = k z^-2 / (1 - z^-1 + k z^-2), driven by a multisine over the whole band.
  const Multisine m = makeMultisine({kFs, 1024, 1.0, 480.0, 1.0});
  const std::vector<double> r = repeatPeriods(m, 10);
  std::vector<double> y(r.size(), 0.0);
  for (std::size_t t = 2; t < r.size(); ++t) y[t] = y[t - 1] - k * y[t - 2] + k * r[t - 2];
  const auto est = diagnosis::estimateFrequencyResponse(r, y, {kFs, 1024, 0.5});
  const LoopFromClosedLoop loop = loopFromClosedLoop(est, 0.99);
  EXPECT_NEAR(loop.margins.gainCrossoverHz, wc * kFs / (2.0 * kPi), 0.2);
  EXPECT_NEAR(loop.margins.phaseMarginDeg, pmDeg, 0.5);
  EXPECT_NEAR(loop.margins.phaseCrossoverHz, kFs / 6.0, 0.5);
  EXPECT_NEAR(loop.margins.gainMarginDb, gmDb, 0.1);
}

TEST(MeasuredResponse, RefusesALoopWithoutCoherentBins) {
  diagnosis::FrequencyResponseEstimate empty;
  empty.frequencyHz = {0.0, 1.0, 2.0};
  empty.response = {0.0, 0.0, 0.0};
  empty.coherence = {0.0, 0.2, 0.3};
  empty.inputDensity = {1.0, 1.0, 1.0};
  EXPECT_THROW(loopFromClosedLoop(empty, 0.9), std::invalid_argument);
  EXPECT_TRUE(std::isnan(measuredBandwidthHz(empty, 3.0, 1.0)));
}

TEST(MeasuredResponse, BinsWithoutExcitationDoNotCountEvenAtCoherenceOne) {
  // A multisine over whole periods, no window, no noise: every bin is coherent, few are excited.
  const Multisine m = makeMultisine({kFs, 256, 50.0, 100.0, 1.0});
  const std::vector<double> u = repeatPeriods(m, 6);
  std::vector<double> y(u.size(), 0.0);
  for (std::size_t t = 1; t < u.size(); ++t) y[t] = 0.5 * y[t - 1] + u[t];
  diagnosis::WelchOptions o{kFs, 256, 0.0};
  o.window = diagnosis::SpectralWindow::Rectangular;
  const auto est =
      diagnosis::estimateFrequencyResponse(std::vector<double>(u.begin() + 256, u.end()),
                                           std::vector<double>(y.begin() + 256, y.end()), o);
  const std::vector<std::size_t> bins = coherentBins(est, 0.9);
  ASSERT_EQ(bins.size(), m.bins.size());
  for (std::size_t i = 0; i < bins.size(); ++i) EXPECT_EQ(bins[i], m.bins[i]);
}

}  // namespace
}  // namespace rigbench::identification
