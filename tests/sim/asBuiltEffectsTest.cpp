// The as-built force-loop effects (AsBuiltEffectsConfig, docs/model.md section 7): each is off in
// the published model, does exactly what its contract says when on, and the ARX reading of
// eq. 2.14 has the properties the thesis and the model sheet state.
#include <algorithm>
#include <cmath>
#include <complex>
#include <string>

#include <gtest/gtest.h>
#include <unsupported/Eigen/Polynomials>

#include "sim/actuator.h"
#include "sim/actuatorConfig.h"
#include "sim/linearBlocks.h"

namespace rigbench::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kT = 2.0e-4;

std::string asBuiltFile() { return std::string(RIGBENCH_RESOURCE_DIR) + "/rig-as-built.toml"; }

// Roots in z of sum_k c[k] z^-k for k = first..last (the polynomial z^(last) times it).
std::vector<std::complex<double>> rootsInZ(const ArxFilter::Coefficients& c, std::size_t first) {
  const std::size_t degree = c.size() - 1 - first;
  Eigen::VectorXd ascending(static_cast<Eigen::Index>(degree + 1));
  for (std::size_t i = 0; i <= degree; ++i) {
    ascending[static_cast<Eigen::Index>(i)] = c[c.size() - 1 - i];
  }
  Eigen::PolynomialSolver<double, Eigen::Dynamic> solver(ascending);
  std::vector<std::complex<double>> roots;
  for (Eigen::Index i = 0; i < solver.roots().size(); ++i) roots.push_back(solver.roots()[i]);
  return roots;
}

double frequencyHz(std::complex<double> p) { return std::abs(std::arg(p)) / (2.0 * kPi * kT); }

TEST(ArxLinearPart, PolesAreStableAndContainTheValveAndFluidPoles) {
  const auto poles = rootsInZ(makeArxModel().denominator(), 0);
  ASSERT_EQ(poles.size(), 10u);
  for (const auto& p : poles) EXPECT_LT(std::abs(p), 1.0) << p;
  // G(z)'s real poles 0.9762 and 0.4947 to 3 digits, D(z)'s pairs at 1268, 1631, 2223 Hz and the
  // pair near 313 Hz that G(z) D(z) lacks (model sheet).
  const auto has = [&poles](auto match) { return std::any_of(poles.begin(), poles.end(), match); };
  EXPECT_TRUE(has([](auto p) { return std::abs(p - 0.9762) < 1e-3; }));
  EXPECT_TRUE(has([](auto p) { return std::abs(p - 0.4947) < 1e-3; }));
  for (double f : {1268.0, 1631.0, 2223.0, 313.0}) {
    EXPECT_TRUE(has([f](auto p) { return p.imag() > 0.0 && std::abs(frequencyHz(p) - f) < 1.0; }))
        << f << " Hz";
  }
}

TEST(ArxLinearPart, HasTwoDelaysAndOnlyZerosOutsideTheUnitCircle) {
  const ArxFilter arx = makeArxModel();
  EXPECT_EQ(arx.numerator()[0], 0.0);
  EXPECT_EQ(arx.numerator()[1], 0.0);
  EXPECT_EQ(arx.numerator()[2], 0.0);
  const auto zeros = rootsInZ(arx.numerator(), 3);
  ASSERT_EQ(zeros.size(), 7u);
  for (const auto& z : zeros) EXPECT_GT(std::abs(z), 1.0) << z;
}

TEST(ArxLinearPart, LagsGdBy17Point6DegreesAt95HzWithTheSameMagnitude) {
  const ArxFilter arx = makeArxModel();
  const ValveFilter g = makeValveFilter(ValveDynamicsConfig{});
  const FluidFilter d = makeFluidFilter(FluidDynamicsConfig{});
  const auto z = std::polar(1.0, 2.0 * kPi * 95.0 * kT);
  const auto a = arx.response(z) / arx.dcGain();
  const auto gd = g.response(z) * d.response(z) / (g.dcGain() * d.dcGain());
  EXPECT_NEAR(std::arg(a) * 180.0 / kPi, -137.5, 0.1);   // model sheet
  EXPECT_NEAR(std::arg(gd) * 180.0 / kPi, -119.9, 0.1);  // model sheet
  EXPECT_NEAR(std::abs(a) / std::abs(gd), 1.0, 0.03);
}

TEST(ArxLinearPart, ValveNormalisationKeepsTheDcGainOfG) {
  const ValveDynamicsConfig valve;
  EXPECT_NEAR(makeArxValveFilter(valve).dcGain(), makeValveFilter(valve).dcGain(), 1e-12);
}

TEST(AsBuiltEffects, AreOffInThePublishedModel) {
  const ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  EXPECT_FALSE(c.asBuilt.arxLinearPart);
  EXPECT_EQ(c.asBuilt.driverBandwidthHz, 0.0);
  EXPECT_EQ(c.asBuilt.driverSlewRate, 0.0);
  EXPECT_EQ(c.asBuilt.loopDelay, 0.0);
  EXPECT_EQ(c.asBuilt.forceRateLimit, 0.0);
  EXPECT_EQ(c.asBuilt.fixtureStiffnessPush, 0.0);
  EXPECT_EQ(c.asBuilt.fixtureStiffnessPull, 0.0);
  EXPECT_EQ(c.asBuilt.fixtureNonlinearity, 0.0);
  EXPECT_EQ(c.asBuilt.lowFrequencyGainRatio, 1.0);
  EXPECT_EQ(c.asBuilt.lowFrequencyGainSpan, 0.0);
}

TEST(AsBuiltEffects, AsBuiltFileSwitchesTheFittedEffectsOnWithTheRestTrimOfItsUnderlap) {
  const ActuatorConfig c = loadActuatorConfig(asBuiltFile());
  const ActuatorConfig published = loadActuatorConfig(defaultRigFile());
  EXPECT_TRUE(c.asBuilt.arxLinearPart);
  EXPECT_EQ(c.asBuilt.driverBandwidthHz, 0.0);
  // The driver's slew limit stays off as built (sixth round, docs/model.md 7.5).
  EXPECT_EQ(c.asBuilt.driverSlewRate, 0.0);
  EXPECT_NEAR(c.asBuilt.loopDelay, 3 * kT, 1e-12);
  EXPECT_GE(c.asBuilt.forceRateLimit, 2e4);  // docs/model.md 7.1: plausible 2e4-1e6 N/s
  EXPECT_LE(c.asBuilt.forceRateLimit, 1e6);
  // The fixture: compliant, stiffer in tension than in compression, within the plausible range
  // of docs/model.md 7.1 (an aluminium mounting piece: 1e6-5e7 N/m).
  EXPECT_GE(c.asBuilt.fixtureStiffnessPush, 1e6);
  EXPECT_LE(c.asBuilt.fixtureStiffnessPull, 5e7);
  EXPECT_GT(c.asBuilt.fixtureStiffnessPull, c.asBuilt.fixtureStiffnessPush);
  // The low-frequency null gain is on as built since the fifth round (fit run 9, docs/model.md
  // 7.3), inside the plausible range of 7.1: static gain up to about 2, corner 1e-3 to 200 Hz.
  EXPECT_NEAR(c.asBuilt.lowFrequencyGainRatio, 1.30, 1e-12);
  EXPECT_NEAR(c.asBuilt.lowFrequencyGainCornerHz, 0.165, 1e-12);
  EXPECT_EQ(c.asBuilt.lowFrequencyGainSpan, 0.0);
  // The trim is recomputed for the refitted underlap: F~ = 0 at rest (to the file's 1e-4 A).
  EXPECT_NE(c.controller.currentOffset, published.controller.currentOffset);
  EXPECT_NEAR(c.controller.currentOffset, restCurrentOffset(c), 1e-4);
  EXPECT_NEAR(restCurrentOffset(c), -0.1682, 1e-3);
}

// Open loop, no driver resolution: the valve current the actuator reports after a current step.
std::vector<double> currentAfterStep(const ActuatorConfig& c, double step, int samples) {
  Actuator actuator(c, ForceLoop::OpenLoop);
  ActuatorOutput out;
  ActuatorInput in;
  in.currentCommand = step;
  std::vector<double> current;
  for (int k = 0; k < samples; ++k) {
    actuator.step(in, &out);
    current.push_back(out.valveCurrent - c.controller.currentOffset);
  }
  return current;
}

TEST(AsBuiltEffects, LoopDelayHoldsTheValveCurrentForExactlyThatManyPlantPeriods) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.controller.currentResolution = 0.0;
  c.asBuilt.loopDelay = 3 * kT;
  const auto current = currentAfterStep(c, 0.1, 6);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(current[k], 0.0, 1e-15) << k;
  for (int k = 3; k < 6; ++k) EXPECT_NEAR(current[k], 0.1, 1e-15) << k;
}

TEST(AsBuiltEffects, ValveDriverIsAFirstOrderLagOfItsBandwidth) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.controller.currentResolution = 0.0;
  c.asBuilt.driverBandwidthHz = 100.0;
  const auto current = currentAfterStep(c, 0.1, 50);
  // Exact discretisation of 1/(s/(2 pi f) + 1) with the current held: 1 - exp(-2 pi f k T).
  for (int k : {1, 8, 50}) {
    EXPECT_NEAR(current[k - 1], 0.1 * (1.0 - std::exp(-2.0 * kPi * 100.0 * k * kT)), 1e-12) << k;
  }
}

TEST(AsBuiltEffects, DriverSlewRateRampsTheCurrentAtItsRateToTheCommandedValue) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.controller.currentResolution = 0.0;
  c.asBuilt.driverSlewRate = 500.0;  // 0.1 A per plant period of 0.2 ms
  // A 0.35 A step: 0.1, 0.2, 0.3 A after one, two, three periods, then the command itself.
  const auto up = currentAfterStep(c, 0.35, 6);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(up[k], 0.1 * (k + 1), 1e-12) << k;
  for (int k = 3; k < 6; ++k) EXPECT_NEAR(up[k], 0.35, 1e-12) << k;
  // Downwards alike, and a step inside one period's slew passes at once.
  const auto down = currentAfterStep(c, -0.25, 4);
  EXPECT_NEAR(down[0], -0.1, 1e-12);
  EXPECT_NEAR(down[1], -0.2, 1e-12);
  EXPECT_NEAR(down[2], -0.25, 1e-12);
  EXPECT_NEAR(currentAfterStep(c, 0.05, 1)[0], 0.05, 1e-12);
}

TEST(AsBuiltEffects, DriverSlewRateFollowsTheDriverLagAndStartsAtTheTrim) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.controller.currentResolution = 0.0;
  c.asBuilt.driverBandwidthHz = 100.0;
  c.asBuilt.driverSlewRate = 50.0;  // 0.01 A per period: slower than the lag's first steps
  // At rest with no command the slew limiter holds the trim (nothing to slew).
  EXPECT_NEAR(currentAfterStep(c, 0.0, 3)[2], 0.0, 1e-15);
  const auto current = currentAfterStep(c, 0.1, 60);
  // The lag's first step is 0.1 (1 - exp(-2 pi 100 T)) = 0.0118 A > 0.01 A: the slew limits it.
  EXPECT_NEAR(current[0], 0.01, 1e-12);
  // Late in the step the lag's steps are small and the slewed current reaches the lag's value
  // (the lag itself runs unlimited ahead of the slew limiter).
  EXPECT_NEAR(current[59], 0.1 * (1.0 - std::exp(-2.0 * kPi * 100.0 * 60 * kT)), 1e-9);
}

TEST(AsBuiltEffects, ForceRateLimitBoundsThePressureForceRateAndKeepsItsEndValue) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.asBuilt.forceRateLimit = 2.0e4;
  Actuator limited(c, ForceLoop::OpenLoop);
  Actuator free(loadActuatorConfig(defaultRigFile()), ForceLoop::OpenLoop);
  ActuatorOutput a;
  ActuatorOutput b;
  ActuatorInput in;
  in.currentCommand = 2.0;  // saturated: F~ jumps towards 900 N within a few periods
  double previous = 0.0;
  limited.step(ActuatorInput{}, &a);
  previous = a.staticForce;
  double largestStep = 0.0;
  for (int k = 0; k < 1500; ++k) {
    limited.step(in, &a);
    free.step(in, &b);
    largestStep = std::max(largestStep, std::abs(a.staticForce - previous));
    previous = a.staticForce;
  }
  EXPECT_LE(largestStep, 2.0e4 * kT + 1e-9);
  EXPECT_GT(largestStep, 0.99 * 2.0e4 * kT);  // the limit was reached
  EXPECT_NEAR(a.staticForce, b.staticForce, 1e-9);
}

TEST(AsBuiltEffects, ArxLinearPartKeepsTheLockedStaticForces) {
  ActuatorConfig c = loadActuatorConfig(defaultRigFile());
  c.asBuilt.arxLinearPart = true;
  for (double i : {-2.0, 2.0, 0.01}) {
    Actuator arx(c, ForceLoop::OpenLoop);
    Actuator published(loadActuatorConfig(defaultRigFile()), ForceLoop::OpenLoop);
    ActuatorOutput a;
    ActuatorOutput b;
    ActuatorInput in;
    in.currentCommand = i;
    for (int k = 0; k < 2500; ++k) {
      arx.step(in, &a);
      published.step(in, &b);
    }
    EXPECT_NEAR(a.sensedForce, b.sensedForce, 1e-6 * std::max(1.0, std::abs(b.sensedForce))) << i;
  }
}

TEST(AsBuiltEffects, ValidationNamesTheFieldValueAndRule) {
  ActuatorConfig c;
  c.asBuilt.driverBandwidthHz = 5.0;
  c.asBuilt.driverSlewRate = 0.5;
  c.asBuilt.loopDelay = 1.0;
  c.asBuilt.forceRateLimit = 10.0;
  std::string error;
  EXPECT_FALSE(c.isValid(&error));
  EXPECT_NE(error.find("asBuilt.driverBandwidthHz"), std::string::npos) << error;
  EXPECT_NE(error.find("asBuilt.driverSlewRate"), std::string::npos) << error;
  EXPECT_NE(error.find("asBuilt.loopDelay"), std::string::npos) << error;
  EXPECT_NE(error.find("asBuilt.forceRateLimit"), std::string::npos) << error;
}

}  // namespace
}  // namespace rigbench::sim
