#include <cmath>
#include <complex>

#include <gtest/gtest.h>

#include "core/filters/allPoleLowPass2.h"

namespace rigbench {
namespace {

// |H(e^jw)| from the coefficients.
double magnitude(const BiquadCoefficients& k, double w) {
  const std::complex<double> z1 = std::polar(1.0, -w);
  return std::abs((k.b0 + k.b1 * z1 + k.b2 * z1 * z1) / (1.0 + k.a1 * z1 + k.a2 * z1 * z1));
}

TEST(AllPoleLowPass2, HasUnityDcGainAndADoublePoleAtP) {
  const AllPoleLowPass2 f;
  EXPECT_EQ(f.config().pole, 0.9391);
  const BiquadCoefficients& k = f.coefficients();
  EXPECT_NEAR((k.b0 + k.b1 + k.b2) / (1.0 + k.a1 + k.a2), 1.0, 1e-12);
  // 1 + a1 z^-1 + a2 z^-2 = (1 - p z^-1)^2: a1 = -2p, a2 = p^2, discriminant 0.
  EXPECT_NEAR(k.a1, -2.0 * 0.9391, 1e-15);
  EXPECT_NEAR(k.a2, 0.9391 * 0.9391, 1e-15);
  EXPECT_NEAR(k.a1 * k.a1 - 4.0 * k.a2, 0.0, 1e-14);
}

TEST(AllPoleLowPass2, ImpulseResponseIsTheClosedForm) {
  // h[k] = (1 - p)^2 (k + 1) p^k.
  const double p = 0.9391;
  AllPoleLowPass2 f;
  for (int k = 0; k < 200; ++k) {
    const double y = f.step(k == 0 ? 1.0 : 0.0);
    EXPECT_NEAR(y, (1 - p) * (1 - p) * (k + 1) * std::pow(p, k), 1e-15) << "k = " << k;
  }
}

TEST(AllPoleLowPass2, MinusThreeDbFrequencyIsTheClosedForm) {
  const double p = 0.9391;
  const double w3 = allPoleLowPass2CutoffRadPerSample(p);
  EXPECT_NEAR(magnitude(allPoleLowPass2Coefficients(p), w3), 1.0 / std::sqrt(2.0), 1e-12);
  // Each pole alone has its corner at -ln p = 10 Hz at 1 kHz; the pair is at 0.64 of that.
  EXPECT_NEAR(-std::log(p) * 1000.0 / (2.0 * std::acos(-1.0)), 10.0, 0.01);
  EXPECT_NEAR(w3 * 1000.0 / (2.0 * std::acos(-1.0)), 6.44, 0.01);
  EXPECT_THROW(allPoleLowPass2CutoffRadPerSample(1.0), std::invalid_argument);
}

TEST(AllPoleLowPass2, ResetToStartsInSteadyState) {
  AllPoleLowPass2 f;
  f.resetTo(3.0);
  for (int k = 0; k < 5; ++k) EXPECT_NEAR(f.step(3.0), 3.0, 1e-12);
  f.reset();
  EXPECT_NEAR(f.step(3.0), 3.0 * (1 - 0.9391) * (1 - 0.9391), 1e-15);
}

TEST(AllPoleLowPass2Config, RejectsPolesOutsideZeroToOne) {
  std::string error;
  EXPECT_TRUE(AllPoleLowPass2Config{}.isValid(&error)) << error;
  EXPECT_FALSE(AllPoleLowPass2Config{1.0}.isValid(&error));
  EXPECT_NE(error.find("AllPoleLowPass2Config.pole = 1"), std::string::npos) << error;
  EXPECT_FALSE(AllPoleLowPass2Config{std::nan("")}.isValid(nullptr));
  EXPECT_THROW(AllPoleLowPass2(AllPoleLowPass2Config{-0.1}), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench
