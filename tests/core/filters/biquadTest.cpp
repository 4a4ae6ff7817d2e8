#include <cmath>
#include <complex>

#include <gtest/gtest.h>

#include "core/filters/biquad.h"

namespace rigbench {
namespace {

TEST(Biquad, ImpulseResponseOfAResonatorIsTheClosedForm) {
  // Poles r e^{+-j theta}: 1/(1 - 2 r cos(theta) z^-1 + r^2 z^-2) has
  // h[k] = r^k sin((k + 1) theta) / sin(theta).
  const double r = 0.95;
  const double theta = 0.3;
  BiquadCoefficients k;
  k.a1 = -2.0 * r * std::cos(theta);
  k.a2 = r * r;
  Biquad f(k);
  for (int n = 0; n < 100; ++n) {
    const double y = f.step(n == 0 ? 1.0 : 0.0);
    EXPECT_NEAR(y, std::pow(r, n) * std::sin((n + 1) * theta) / std::sin(theta), 1e-12);
  }
}

TEST(Biquad, FirPartDelaysTheInput) {
  BiquadCoefficients k;
  k.b0 = 0.0;
  k.b1 = 0.0;
  k.b2 = 2.0;  // y[n] = 2 x[n-2]
  Biquad f(k);
  EXPECT_EQ(f.step(1.0), 0.0);
  EXPECT_EQ(f.step(5.0), 0.0);
  EXPECT_EQ(f.step(7.0), 2.0);
  EXPECT_EQ(f.step(0.0), 10.0);
}

TEST(Biquad, StepSettlesToTheDcGainAndResetToStartsThere) {
  BiquadCoefficients k{0.2, 0.1, 0.05, -0.5, 0.1};
  Biquad f(k);
  const double g = (0.2 + 0.1 + 0.05) / (1.0 - 0.5 + 0.1);
  EXPECT_NEAR(f.dcGain(), g, 1e-15);
  double y = 0.0;
  for (int n = 0; n < 200; ++n) y = f.step(1.0);
  EXPECT_NEAR(y, g, 1e-12);
  f.resetTo(-2.0);
  EXPECT_NEAR(f.step(-2.0), -2.0 * g, 1e-12);
  f.reset();
  EXPECT_EQ(f.state().s1, 0.0);
  EXPECT_EQ(f.state().s2, 0.0);
}

TEST(Biquad, NonFiniteInputLeavesTheStateUntouched) {
  Biquad f(BiquadCoefficients{0.5, 0.0, 0.0, -0.5, 0.0});
  static_cast<void>(f.step(1.0));
  const BiquadState before = f.state();
  double y = 42.0;
  EXPECT_EQ(f.step(std::nan(""), y), Status::InvalidInput);
  EXPECT_EQ(y, 42.0);
  EXPECT_TRUE(std::isnan(f.step(-std::numeric_limits<double>::infinity())));
  EXPECT_EQ(f.state().s1, before.s1);
  EXPECT_EQ(f.state().s2, before.s2);
}

TEST(BiquadCoefficients, RejectsPolesOnOrOutsideTheUnitCircle) {
  EXPECT_TRUE(BiquadCoefficients{}.isValid(nullptr));
  std::string error;
  // Double pole at z = 1 (integrator squared).
  EXPECT_FALSE((BiquadCoefficients{1.0, 0.0, 0.0, -2.0, 1.0}.isValid(&error)));
  EXPECT_NE(error.find("a2 = 1"), std::string::npos) << error;
  // Real poles 1.2 and 0.5: a1 = -1.7, a2 = 0.6 breaks |a1| < 1 + a2.
  EXPECT_FALSE((BiquadCoefficients{1.0, 0.0, 0.0, -1.7, 0.6}.isValid(&error)));
  EXPECT_NE(error.find("a1 = -1.7"), std::string::npos) << error;
  EXPECT_FALSE((BiquadCoefficients{std::nan(""), 0.0, 0.0, 0.0, 0.0}.isValid(&error)));
  EXPECT_NE(error.find("b0 = nan: must be finite"), std::string::npos) << error;
  EXPECT_THROW(Biquad(BiquadCoefficients{1.0, 0.0, 0.0, 0.0, 1.5}), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench
