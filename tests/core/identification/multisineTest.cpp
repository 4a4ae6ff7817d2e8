#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/identification/multisine.h"

namespace rigbench::identification {
namespace {

constexpr double kTwoPi = 6.283185307179586;

TEST(Multisine, PutsEqualPowerOnTheBandsBinsAndNoneElsewhere) {
  const MultisineOptions o{1000.0, 256, 10.0, 100.0, 2.0};
  const Multisine m = makeMultisine(o);
  // df = 3.90625 Hz: bins 3 (11.7 Hz) .. 25 (97.7 Hz).
  ASSERT_EQ(m.bins.size(), 23u);
  EXPECT_EQ(m.bins.front(), 3u);
  EXPECT_EQ(m.bins.back(), 25u);
  double peak = 0.0;
  for (double v : m.period) peak = std::max(peak, std::abs(v));
  EXPECT_NEAR(peak, 2.0, 1e-12);
  std::vector<double> magnitude(129);
  for (std::size_t k = 0; k <= 128; ++k) {
    std::complex<double> s = 0.0;
    for (std::size_t n = 0; n < 256; ++n) {
      s += m.period[n] * std::polar(1.0, -kTwoPi * static_cast<double>(k * n) / 256.0);
    }
    magnitude[k] = std::abs(s);
  }
  for (std::size_t k = 0; k <= 128; ++k) {
    if (k >= 3 && k <= 25) {
      EXPECT_NEAR(magnitude[k] / magnitude[3], 1.0, 1e-9) << k;
    } else {
      EXPECT_LT(magnitude[k], 1e-9 * magnitude[3]) << k;
    }
  }
  // Schroeder phases: crest factor well below that of equal phases (sqrt(2 K) = 6.8).
  double power = 0.0;
  for (double v : m.period) power += v * v / 256.0;
  EXPECT_LT(peak / std::sqrt(power), 2.5);
}

TEST(Multisine, RandomPhaseRealisationsDifferButKeepTheAmplitudeSpectrumShape) {
  MultisineOptions o{1000.0, 128, 10.0, 200.0, 1.0};
  o.randomPhaseSeed = 1;
  const Multisine a = makeMultisine(o);
  o.randomPhaseSeed = 2;
  const Multisine b = makeMultisine(o);
  o.randomPhaseSeed = 1;
  const Multisine again = makeMultisine(o);
  ASSERT_EQ(a.bins, b.bins);
  EXPECT_NE(a.phases, b.phases);
  EXPECT_EQ(a.phases, again.phases);
  for (std::size_t k : a.bins) {
    std::complex<double> sa = 0.0, sb = 0.0;
    for (std::size_t n = 0; n < 128; ++n) {
      const auto e = std::polar(1.0, -kTwoPi * static_cast<double>(k * n) / 128.0);
      sa += a.period[n] * e;
      sb += b.period[n] * e;
    }
    EXPECT_NEAR(std::abs(sa) / a.scale, std::abs(sb) / b.scale, 1e-9) << k;
  }
}

TEST(Multisine, RefusesABandWithoutABin) {
  try {
    makeMultisine({1000.0, 64, 20.0, 25.0, 1.0});  // df = 15.6 Hz: no bin in [20, 25]
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("minHz"), std::string::npos) << e.what();
  }
  EXPECT_THROW(makeMultisine({1000.0, 64, 20.0, 600.0, 1.0}), std::invalid_argument);
}

TEST(Multisine, RepeatsWholePeriods) {
  const Multisine m = makeMultisine({100.0, 16, 5.0, 30.0, 1.0});
  const std::vector<double> u = repeatPeriods(m, 3);
  ASSERT_EQ(u.size(), 48u);
  for (std::size_t n = 0; n < 16; ++n) EXPECT_EQ(u[n + 32], m.period[n]);
}

TEST(Multisine, ContinuousTimeValueAndDerivativesAgreeWithThePeriodAndFiniteDifferences) {
  const double fs = 200.0;
  const Multisine m = makeMultisine({fs, 64, 5.0, 40.0, 0.3});
  for (std::size_t n = 0; n < 64; n += 7) {
    EXPECT_NEAR(multisineAt(m, static_cast<double>(n) / fs).value, m.period[n], 1e-12);
  }
  const double t = 0.0123;
  const double h = 1e-5;
  const MultisineSample s = multisineAt(m, t);
  const double rate = (multisineAt(m, t + h).value - multisineAt(m, t - h).value) / (2.0 * h);
  const double acc = (multisineAt(m, t + h).rate - multisineAt(m, t - h).rate) / (2.0 * h);
  EXPECT_NEAR(s.rate, rate, 1e-5 * std::abs(rate) + 1e-9);
  EXPECT_NEAR(s.acceleration, acc, 1e-5 * std::abs(acc) + 1e-6);
}

}  // namespace
}  // namespace rigbench::identification
