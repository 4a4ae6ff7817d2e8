// Closed-form checks of the linear blocks against oracle-values.md "Actuator blocks".
#include <cmath>
#include <complex>

#include <gtest/gtest.h>

#include "sim/actuatorConfig.h"
#include "sim/linearBlocks.h"

namespace rigbench::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kT = 2.0e-4;

std::complex<double> atHz(double f) { return std::polar(1.0, 2.0 * kPi * f * kT); }

TEST(ValveDynamics, DcGainIsTheOracleValue) {
  const ValveFilter g = makeValveFilter(ValveDynamicsConfig{});
  EXPECT_NEAR(g.dcGain(), 1.000321, 1e-6);
}

TEST(ValveDynamics, PolesSitAtTheOracleFrequencies) {
  const ValveDynamicsConfig config;
  // A real pole p at sample period T maps to s = ln(p)/T.
  EXPECT_NEAR(-std::log(config.poles[0]) / kT / (2.0 * kPi), 19.168459, 1e-5);
  EXPECT_NEAR(-std::log(config.poles[1]) / kT / (2.0 * kPi), 560.069, 1e-3);
  EXPECT_NEAR(-kT / std::log(config.poles[0]), 8.30296e-3, 1e-8);
  // The realised denominator has those roots: 1 - (p1 + p2) z^-1 + p1 p2 z^-2.
  const ValveFilter g = makeValveFilter(config);
  EXPECT_DOUBLE_EQ(g.denominator()[1], -(config.poles[0] + config.poles[1]));
  EXPECT_DOUBLE_EQ(g.denominator()[2], config.poles[0] * config.poles[1]);
}

TEST(ValveDynamics, SteppedStepResponseSettlesAtTheDcGain) {
  ValveFilter g = makeValveFilter(ValveDynamicsConfig{});
  double y = 0.0;
  for (int k = 0; k < 5000; ++k) y = g.step(1.0);  // 1 s, 120 time constants
  EXPECT_NEAR(y, 1.000321, 1e-6);
  // The z^-1 in G(z): the first output after a step is zero.
  ValveFilter fresh = makeValveFilter(ValveDynamicsConfig{});
  EXPECT_EQ(fresh.step(1.0), 0.0);
}

TEST(FluidDynamics, DcGainIsPositiveWithTheReconstructedSign) {
  const FluidFilter d = makeFluidFilter(FluidDynamicsConfig{});
  EXPECT_NEAR(d.dcGain(), 1.044026306, 1e-8);
}

TEST(FluidDynamics, MagnitudeMatchesTheOracleAcrossTheBand) {
  const FluidFilter d = makeFluidFilter(FluidDynamicsConfig{});
  const double frequencies[] = {1.0, 10.0, 100.0, 500.0, 1000.0, 2000.0};
  const double expected[] = {1.04403, 1.04412, 1.05337, 1.19785, 3.2041, 25.8703};
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(std::abs(d.response(atHz(frequencies[i]))), expected[i], 1e-4 * expected[i])
        << frequencies[i] << " Hz";
  }
}

TEST(FluidDynamics, ResetPutsTheFilterAtItsSteadyState) {
  FluidFilter d = makeFluidFilter(FluidDynamicsConfig{});
  d.reset(100.0);
  for (int k = 0; k < 20; ++k) EXPECT_NEAR(d.step(100.0), 104.4026306, 1e-6);
}

TEST(FluidDynamics, SinusoidThroughTheDifferenceEquationMatchesTheTransferFunction) {
  FluidFilter d = makeFluidFilter(FluidDynamicsConfig{});
  const double f = 100.0;
  std::complex<double> sum = 0.0;
  const int settle = 2000;
  const int record = 5000;  // 100 whole cycles
  for (int k = 0; k < settle + record; ++k) {
    const double phase = 2.0 * kPi * f * k * kT;
    const double y = d.step(std::sin(phase));
    if (k >= settle) sum += y * std::polar(1.0, -phase);
  }
  const std::complex<double> measured =
      2.0 * sum / static_cast<double>(record) / std::complex<double>(0.0, -1.0);
  const std::complex<double> expected = d.response(atHz(f));
  EXPECT_NEAR(std::abs(measured - expected), 0.0, 1e-6);
}

TEST(LeadLag, GainAndPhaseMatchTheOracle) {
  const LeadLagRealisation c = makeLeadLag(ControllerConfig{});
  const double frequencies[] = {1.0, 5.0, 10.0, 20.0, 50.0, 100.0};
  const double magnitude[] = {3.56955, 1.0696, 0.874624, 0.992484, 1.78291, 3.09622};
  const double phaseDeg[] = {-49.8354, -30.9697, -3.6719, 24.5086, 48.0794, 48.9922};
  for (int i = 0; i < 6; ++i) {
    const std::complex<double> r = c.response(frequencies[i]);
    EXPECT_NEAR(std::abs(r), magnitude[i], 1e-5 * magnitude[i]) << frequencies[i] << " Hz";
    EXPECT_NEAR(std::arg(r) * 180.0 / kPi, phaseDeg[i], 1e-3) << frequencies[i] << " Hz";
  }
}

TEST(LeadLag, DcAndHighFrequencyGainsAreTheCircuitGains) {
  const LeadLagRealisation c = makeLeadLag(ControllerConfig{});
  EXPECT_NEAR(std::abs(c.response(0.0)), 7.5, 1e-12);
  EXPECT_NEAR(c.d, 6.75, 1e-12);
}

TEST(LoadCell, DcComplianceIsTheInverseStiffness) {
  const MechanicsConfig m;
  EXPECT_NEAR(std::abs(loadCellResponse(m, 0.0)) * m.sensorStiffness, 1.0, 1e-12);
}

TEST(LoadCell, ResonanceIsWhereTheThesisTransferFunctionPutsIt) {
  const MechanicsConfig m;
  // Natural frequency and damping of m s^2 + b s + k against the oracle for S(s) (eq. 2.12); the
  // published S(s) coefficients are rounded, hence 1e-3.
  const double wn = std::sqrt(m.sensorStiffness / m.mass);
  const double zeta = m.sensorDamping / (2.0 * std::sqrt(m.sensorStiffness * m.mass));
  EXPECT_NEAR(wn / (2.0 * kPi), 412.357, 412.357e-3);
  EXPECT_NEAR(zeta, 0.146357, 0.146357e-3);
  // Peak of k_s |S| found by scanning the response.
  double peak = 0.0;
  double peakHz = 0.0;
  for (double f = 350.0; f < 450.0; f += 0.01) {
    const double g = std::abs(loadCellResponse(m, f)) * m.sensorStiffness;
    if (g > peak) {
      peak = g;
      peakHz = f;
    }
  }
  EXPECT_NEAR(peak, 3.454, 3.454e-3);
  EXPECT_NEAR(peakHz, 403.43, 0.5);
}

}  // namespace
}  // namespace rigbench::sim
