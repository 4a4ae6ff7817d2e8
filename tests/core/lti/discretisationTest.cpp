// Target X5: the H-inf lead controller discretised by Tustin at 1 ms, and the exactness of the
// zero-order-hold discretisation against closed forms.

#include <cmath>

#include <gtest/gtest.h>

#include "core/lti/discretisation.h"
#include "core/lti/stepResponse.h"

#include "jointLoops.h"

namespace rigbench::lti {
namespace {

void expectRelative(double actual, double expected, double rel) {
  EXPECT_NEAR(actual, expected, rel * std::abs(expected));
}

TEST(Tustin, HInfLeadAtOneMillisecondMatchesTheOracleCoefficients) {
  const TransferFunction cz = tustin(testing::hInfController(15.0), 1e-3);
  ASSERT_EQ(cz.denominator().degree(), 1);
  ASSERT_TRUE(cz.isDiscrete());
  EXPECT_EQ(cz.sampleTime(), 1e-3);
  // (b0 z + b1)/(z + a1) = (b0 + b1 z^-1)/(1 + a1 z^-1) once the denominator is monic.
  const double lead = cz.denominator().coefficient(1);
  const double b0 = cz.numerator().coefficient(1) / lead;
  const double b1 = cz.numerator().coefficient(0) / lead;
  const double a1 = cz.denominator().coefficient(0) / lead;
  expectRelative(b0, 469.875916870416, 1e-12);
  expectRelative(b1, -467.53239608802, 1e-12);
  expectRelative(a1, -0.9559902200489, 1e-12);
  expectRelative(cz.evaluate(1.0).real(), 53.25, 1e-12);
  expectRelative(cz.evaluate(-1.0).real(), 479.25, 1e-12);
  expectRelative(cz.dcGain(), 53.25, 1e-12);  // = C(0) = I wa^2 / 3
}

TEST(Tustin, PrewarpingMatchesTheContinuousResponseAtTheChosenFrequency) {
  const TransferFunction c = testing::hInfController();
  const double ts = 5e-3;
  const double w = 200.0;
  const TransferFunction warped = tustin(c, ts, w);
  EXPECT_NEAR(std::abs(warped.frequencyResponse(w) - c.frequencyResponse(w)), 0.0,
              1e-10 * std::abs(c.frequencyResponse(w)));
  // Without prewarping the bilinear map sends w_d to w_c = (2/Ts) tan(w_d Ts/2).
  const TransferFunction plain = tustin(c, ts);
  const double wc = 2.0 / ts * std::tan(w * ts / 2.0);
  EXPECT_NEAR(std::abs(plain.frequencyResponse(w) - c.frequencyResponse(wc)), 0.0,
              1e-10 * std::abs(c.frequencyResponse(wc)));
}

TEST(Tustin, RejectsBadInput) {
  EXPECT_THROW(tustin(testing::hInfController(), 0.0), std::invalid_argument);
  EXPECT_THROW(tustin(testing::hInfController(), 1e-3, 4000.0), std::invalid_argument);
  EXPECT_THROW(tustin(tustin(testing::hInfController(), 1e-3), 1e-3), std::invalid_argument);
}

TEST(ZeroOrderHold, FirstOrderLagHasItsClosedForm) {
  // 1/(s + a) -> (1 - e^{-aT}) / (a (z - e^{-aT})).
  const double a = 3.0;
  const double ts = 0.1;
  const TransferFunction g = zeroOrderHold(TransferFunction({1.0}, {a, 1.0}), ts);
  const double e = std::exp(-a * ts);
  ASSERT_EQ(g.denominator().degree(), 1);
  EXPECT_NEAR(g.denominator().coefficient(0), -e, 1e-14);
  EXPECT_EQ(g.denominator().coefficient(1), 1.0);
  EXPECT_NEAR(g.numerator().coefficient(0), (1.0 - e) / a, 1e-14);
  EXPECT_EQ(g.numerator().coefficient(1), 0.0);
}

TEST(ZeroOrderHold, DoubleIntegratorHasItsClosedForm) {
  // 1/(I s^2) -> T^2 (z + 1) / (2 I (z - 1)^2).
  const double ts = 1e-3;
  const TransferFunction g = zeroOrderHold(testing::plant(), ts);
  const double k = ts * ts / (2.0 * testing::kInertia);
  const std::vector<double> num{k, k, 0.0};
  const std::vector<double> den{1.0, -2.0, 1.0};
  for (int i = 0; i <= 2; ++i) {
    EXPECT_NEAR(g.numerator().coefficient(i), num[static_cast<std::size_t>(i)], 1e-12 * k);
    EXPECT_NEAR(g.denominator().coefficient(i), den[static_cast<std::size_t>(i)], 1e-13);
  }
}

TEST(ZeroOrderHold, IsStepInvariant) {
  // The step response of the ZOH model equals the continuous one at the samples:
  // 1/(s + 1)^2 has y(t) = 1 - e^{-t} (1 + t).
  const double ts = 0.05;
  const TransferFunction g = zeroOrderHold(TransferFunction({1.0}, {1.0, 2.0, 1.0}), ts);
  const StepResponse r = stepResponse(g, 5.0, ts);
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    const double t = r.t[k];
    EXPECT_NEAR(r.y[k], 1.0 - std::exp(-t) * (1.0 + t), 1e-12) << "t = " << t;
  }
}

TEST(ZeroOrderHold, KeepsTheFeedthroughOfABiproperSystem) {
  // (s + 2)/(s + 1) = 1 + 1/(s + 1): D = 1.
  const TransferFunction g = zeroOrderHold(TransferFunction({2.0, 1.0}, {1.0, 1.0}), 0.1);
  const double e = std::exp(-0.1);
  EXPECT_NEAR(g.evaluate(1.0).real(), 2.0, 1e-12);  // DC gain preserved
  EXPECT_EQ(g.numerator().coefficient(1), 1.0);
  EXPECT_NEAR(g.numerator().coefficient(0), -e + (1.0 - e), 1e-14);
  EXPECT_THROW(zeroOrderHold(g, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::lti
