#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <boost/numeric/odeint/integrate/integrate_const.hpp>
#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/actuatorConfig.h"
#include "sim/actuatorExperiments.h"
#include "sim/hydraulicDamping.h"

namespace rigbench::sim {
namespace {

ActuatorConfig rig() { return loadActuatorConfig(defaultRigFile()); }

TEST(HydraulicDamping, IsOddInVelocity) {
  const ActuatorConfig c = rig();
  const HydraulicDamping d(c.damping, c.supplyPressure);
  for (double o = 0.0; o < 2e-5; o += 2.5e-6) {
    for (double v = 0.001; v < 0.05; v += 0.003) {
      EXPECT_DOUBLE_EQ(d.force(o, -v), -d.force(o, v));
    }
  }
  EXPECT_EQ(d.force(0.0, 0.0), 0.0);
}

TEST(HydraulicDamping, RigCurvesReproduceFigure29) {
  const DampingCheck check = checkDampingCurves(rig());
  EXPECT_GE(check.topCurveAt35, 900.0);  // A17: top curve 900-1300 N within 3.5 cm/s
  EXPECT_LE(check.topCurveAt35, 1300.0);
  EXPECT_TRUE(check.monotoneInVelocity);
  EXPECT_TRUE(check.decreasingInOpening);
  EXPECT_TRUE(check.odd);
}

TEST(HydraulicDamping, InterpolantPassesThroughTheKnots) {
  const ActuatorConfig c = rig();
  const DampingConfig& k = c.damping;
  const HydraulicDamping d(k, k.referencePressure);
  for (std::size_t i = 0; i < k.knotCount; ++i) {
    const DampingCurve curve = d.curve(k.openings[i]);
    EXPECT_NEAR(curve.amplitude, k.amplitudes[i], 1e-9);
    EXPECT_NEAR(curve.sharpness, k.sharpness[i], 1e-9);
    EXPECT_NEAR(curve.offset, k.offsets[i], 1e-12);
  }
}

TEST(HydraulicDamping, MonotoneCubicDoesNotOvershootMonotoneData) {
  std::array<double, kMaxDampingKnots> x{0.0, 0.1, 0.2, 5.0, 6.0};
  std::array<double, kMaxDampingKnots> y{0.0, 0.0, 1.0, 1.1, 3.0};
  const MonotoneCubic spline(x, y, 5);
  double previous = spline(0.0);
  for (double t = 0.0; t <= 6.0; t += 0.001) {
    EXPECT_GE(spline(t), previous - 1e-12);
    previous = spline(t);
  }
  EXPECT_DOUBLE_EQ(spline(-1.0), 0.0);  // held beyond the ends
  EXPECT_DOUBLE_EQ(spline(7.0), 3.0);
}

TEST(HydraulicDamping, AmplitudeScalesWithSupplyPressure) {
  const ActuatorConfig c = rig();
  const HydraulicDamping nominal(c.damping, c.damping.referencePressure);
  const HydraulicDamping low(c.damping, 0.5 * c.damping.referencePressure);
  const double v = 0.02;
  EXPECT_NEAR(low.force(0.0, v) - c.damping.linear * v,
              0.5 * (nominal.force(0.0, v) - c.damping.linear * v), 1e-9);
}

TEST(HydraulicDamping, RunTimeSupplyPressureEqualsTheOneGivenAtConstruction) {
  const ActuatorConfig c = rig();
  const HydraulicDamping nominal(c.damping, c.supplyPressure);
  const HydraulicDamping low(c.damping, 0.6 * c.supplyPressure);
  for (const double v : {-0.03, -0.001, 0.0, 0.004, 0.02}) {
    for (const double opening : {0.0, 5e-6, 1.5e-5}) {
      EXPECT_NEAR(nominal.curve(opening, 0.6 * c.supplyPressure).force(v), low.force(opening, v),
                  1e-9);
    }
  }
  EXPECT_EQ(nominal.curve(4e-6, c.supplyPressure).force(0.01), nominal.force(4e-6, 0.01));
}

TEST(HydraulicDamping, TanhByExpAgreesWithStdTanhToRoundOff) {
  double worst = 0.0;
  for (double x = -40.0; x <= 40.0; x += 0.001)
    worst = std::max(worst, std::abs(tanhByExp(x) - std::tanh(x)));
  EXPECT_LT(worst, 1e-15);
  EXPECT_EQ(tanhByExp(0.0), 0.0);
  EXPECT_EQ(tanhByExp(-3.0), -tanhByExp(3.0));
  EXPECT_EQ(tanhByExp(1e300), 1.0);
  EXPECT_EQ(tanhByExp(-1e300), -1.0);
}

TEST(HydraulicDamping, TanhByExpSaturatesExactlyWhereTheFormulaRoundsToOne) {
  // From |x| = 19 on tanhByExp skips the exp: e = exp(-2|x|) <= exp(-38) < 2^-54, where the
  // quotient (1 - e) / (1 + e) of the formula is already exactly 1 in double: the shortcut gives
  // the formula's bits.
  const double e = std::exp(-38.0);
  EXPECT_LT(e, std::ldexp(1.0, -54));
  auto formula = [](double x) {
    const double ex = std::exp(-2.0 * std::abs(x));
    return std::copysign((1.0 - ex) / (1.0 + ex), x);
  };
  for (double x = 19.0; x <= 800.0; x += 0.0137) {
    ASSERT_EQ(tanhByExp(x), formula(x)) << x;
    ASSERT_EQ(tanhByExp(-x), formula(-x)) << -x;
    ASSERT_EQ(tanhByExp(x), 1.0) << x;
  }
  // Just below the threshold the formula is still used and is not yet 1 everywhere below it.
  EXPECT_LT(tanhByExp(18.0), 1.0);
  EXPECT_EQ(tanhByExp(std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_TRUE(std::isnan(tanhByExp(std::numeric_limits<double>::quiet_NaN())));
}

TEST(HydraulicDamping, BadKnotsThrowNamingTheField) {
  DampingConfig config = rig().damping;
  config.openings[3] = config.openings[2];
  EXPECT_THAT(
      [&] { HydraulicDamping d(config, 3.45e6); },
      ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("damping.openings")));
}

// Dahl friction integrated at constant velocity against its closed form
// F(t) = target - g0 / (1 + sigma g0 v t) for the gap g0 = target - F(0).
double integrateDahl(double f0, double v, double sigma, double fc, double duration) {
  std::array<double, 1> f{f0};
  auto rate = [&](const std::array<double, 1>& x, std::array<double, 1>& dx, double) {
    dx[0] = dahlFrictionRate(x[0], v, sigma, fc);
  };
  boost::numeric::odeint::integrate_const(
      boost::numeric::odeint::runge_kutta4<std::array<double, 1>>(), rate, f, 0.0, duration, 1e-5);
  return f[0];
}

TEST(DahlFriction, RelaxesToPlusCoulombForPositiveVelocity) {
  const double sigma = 1.0e4;
  const double fc = 7.0;
  const double v = 0.01;
  const double t = 0.05;
  const double gap = fc - (-fc);
  EXPECT_NEAR(integrateDahl(-fc, v, sigma, fc, t), fc - gap / (1.0 + sigma * gap * v * t), 1e-6);
  EXPECT_NEAR(integrateDahl(-fc, v, sigma, fc, 2.0), fc, 0.01);
}

TEST(DahlFriction, RelaxesToMinusCoulombForNegativeVelocity) {
  EXPECT_NEAR(integrateDahl(7.0, -0.01, 1.0e4, 7.0, 2.0), -7.0, 0.01);
}

TEST(DahlFriction, HoldsItsValueAtRest) { EXPECT_EQ(dahlFrictionRate(3.0, 0.0, 1.0e4, 7.0), 0.0); }

}  // namespace
}  // namespace rigbench::sim
