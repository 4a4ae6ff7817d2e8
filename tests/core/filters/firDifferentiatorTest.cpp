#include <cmath>
#include <complex>
#include <numeric>

#include <gtest/gtest.h>

#include "core/filters/firDifferentiator.h"

namespace rigbench {
namespace {

TEST(FirDifferentiator, TapsAreTheLeastSquaresSlopeOverSevenSamples) {
  const double ts = 1e-3;
  const FirDifferentiator d(FirDifferentiatorConfig{ts});
  const double expected[7] = {3, 2, 1, 0, -1, -2, -3};
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(d.taps()[static_cast<std::size_t>(i)], expected[i] / (28.0 * ts), 1e-9);
  }
  EXPECT_EQ(FirDifferentiator::delaySamples(), 3);
}

TEST(FirDifferentiator, DcGainIsZeroAndRampGainIsOne) {
  const FirDifferentiator d(FirDifferentiatorConfig{2e-3});
  const auto& h = d.taps();
  EXPECT_NEAR(std::accumulate(h.begin(), h.end(), 0.0), 0.0, 1e-12);
  // Response to x[k] = k Ts: sum_i h_i (k - i) Ts = -Ts sum_i i h_i must be 1.
  double slope = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) slope -= static_cast<double>(i) * 2e-3 * h[i];
  EXPECT_NEAR(slope, 1.0, 1e-12);
}

TEST(FirDifferentiator, RecoversRampSlopesExactlyAfterTheWindowFills) {
  const double ts = 1e-3;
  FirDifferentiator d(FirDifferentiatorConfig{ts});
  for (double slope : {1.0, -3.5, 250.0}) {
    d.reset(0.7);
    for (int k = 0; k < 50; ++k) {
      const double x = 0.7 + slope * (k + 1) * ts;
      const double y = d.step(x);
      if (k >= 6) {
        EXPECT_NEAR(y, slope, 1e-9 * std::max(1.0, std::abs(slope))) << "k = " << k;
      }
    }
  }
}

TEST(FirDifferentiator, ConstantInputGivesZeroAfterReset) {
  FirDifferentiator d;
  d.reset(4.2);
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(d.step(4.2), 0.0, 1e-9);
}

TEST(FirDifferentiator, FrequencyResponseIsAThreeSampleDelayedDerivativeAtLowFrequency) {
  // H(e^jwT) = sum_i h_i e^{-j w T i} = j w e^{-3 j w T} (1 + O((wT)^2)); linear phase.
  const double ts = 1e-3;
  const FirDifferentiator d(FirDifferentiatorConfig{ts});
  for (double w : {1.0, 10.0, 50.0}) {
    std::complex<double> h = 0.0;
    for (std::size_t i = 0; i < d.taps().size(); ++i) {
      h += d.taps()[i] * std::polar(1.0, -w * ts * static_cast<double>(i));
    }
    const std::complex<double> ideal =
        std::complex<double>(0.0, w) * std::polar(1.0, -3.0 * w * ts);
    EXPECT_NEAR(std::abs(h - ideal) / w, 0.0, 2.0 * (w * ts) * (w * ts)) << "w = " << w;
    // Antisymmetric taps: the phase is exactly 90 deg - 3 w T.
    EXPECT_NEAR(std::arg(h * std::polar(1.0, 3.0 * w * ts)), std::acos(-1.0) / 2.0, 1e-12);
  }
}

TEST(FirDifferentiator, RejectsNonFiniteInputWithoutTouchingTheHistory) {
  FirDifferentiator d(FirDifferentiatorConfig{0.1});
  d.reset(1.0);
  double out = 123.0;
  EXPECT_EQ(d.step(std::nan(""), out), Status::InvalidInput);
  EXPECT_EQ(out, 123.0);
  EXPECT_TRUE(std::isnan(d.step(std::numeric_limits<double>::infinity())));
  EXPECT_EQ(d.step(1.0, out), Status::Ok);
  EXPECT_NEAR(out, 0.0, 1e-12);
}

TEST(FirDifferentiatorConfig, DefaultsAreValidAndBadSampleTimeIsNamed) {
  EXPECT_TRUE(FirDifferentiatorConfig{}.isValid(nullptr));
  std::string error;
  EXPECT_FALSE(FirDifferentiatorConfig{0.0}.isValid(&error));
  EXPECT_NE(error.find("FirDifferentiatorConfig.sampleTime = 0"), std::string::npos) << error;
  EXPECT_THROW(FirDifferentiator(FirDifferentiatorConfig{-1e-3}), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench
