#include "sim/linearBlocks.h"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace rigbench::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;

// Coefficients of a product of polynomials, highest power first.
std::vector<double> multiply(const std::vector<double>& p, const std::vector<double>& q) {
  std::vector<double> r(p.size() + q.size() - 1, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = 0; j < q.size(); ++j) r[i + j] += p[i] * q[j];
  }
  return r;
}
}  // namespace

ValveFilter makeValveFilter(const ValveDynamicsConfig& config) {
  const double p1 = config.poles[0];
  const double p2 = config.poles[1];
  return ValveFilter({0.0, config.gain, 0.0}, {1.0, -(p1 + p2), p1 * p2});
}

FluidFilter makeFluidFilter(const FluidDynamicsConfig& config) {
  std::vector<double> num{config.gain};
  num = multiply(num, {1.0, -config.realZero});
  for (const auto& q : config.numeratorQuadratics) num = multiply(num, {1.0, q[0], q[1]});
  std::vector<double> den{1.0};
  for (int i = 0; i < config.delayPoles; ++i) den = multiply(den, {1.0, 0.0});
  for (const auto& q : config.denominatorQuadratics) den = multiply(den, {1.0, q[0], q[1]});
  const std::size_t order = den.size() - 1;
  if (order > 8 || num.size() - 1 > order) {
    throw std::invalid_argument("FluidDynamicsConfig: D(z) must be proper and of order <= 8, got " +
                                std::to_string(order));
  }
  // In powers of z^-1 with the denominator's order: numerator shifted by the relative degree.
  FluidFilter::Coefficients b{};
  FluidFilter::Coefficients a{};
  const std::size_t shift = order - (num.size() - 1);
  for (std::size_t i = 0; i < num.size(); ++i) b[i + shift] = num[i];
  for (std::size_t i = 0; i <= order; ++i) a[i] = den[i];
  return FluidFilter(b, a);
}

ArxFilter makeArxModel() {
  return ArxFilter(
      {0.0, 0.0, 0.0, -0.0997, 0.1360, 0.0258, -0.1094, 0.4047, 0.1323, 0.4253, 0.7851},
      {1.0, -0.4223, -0.3765, -0.2802, -0.1959, 0.1930, 0.2234, -0.0532, -0.0051, -0.0903, 0.0394});
}

ArxFilter makeArxValveFilter(const ValveDynamicsConfig& valve) {
  const ArxFilter arx = makeArxModel();
  const double scale = makeValveFilter(valve).dcGain() / arx.dcGain();
  ArxFilter::Coefficients b = arx.numerator();
  for (double& v : b) v *= scale;
  return ArxFilter(b, arx.denominator());
}

std::complex<double> LeadLagRealisation::response(double frequencyHz) const {
  const std::complex<double> s(0.0, kTwoPi * frequencyHz);
  // C (sI - A)^-1 B for the controllable canonical form: (c1 s + c0) / (s^2 + a1 s + a0).
  return (c1 * s + c0) / (s * s + a1 * s + a0) + d;
}

LeadLagRealisation makeLeadLag(const ControllerConfig& config) {
  const double tz1 = config.leadLagZeroTimeConstants[0];
  const double tz2 = config.leadLagZeroTimeConstants[1];
  const double tp1 = config.leadLagPoleTimeConstants[0];
  const double tp2 = config.leadLagPoleTimeConstants[1];
  const double lead = tp1 * tp2;
  // Monic forms: numerator b2 s^2 + b1 s + b0, denominator s^2 + a1 s + a0.
  const double b2 = config.leadLagGain * tz1 * tz2 / lead;
  const double b1 = config.leadLagGain * (tz1 + tz2) / lead;
  const double b0 = config.leadLagGain / lead;
  LeadLagRealisation r;
  r.a1 = (tp1 + tp2) / lead;
  r.a0 = 1.0 / lead;
  r.d = b2;
  r.c1 = b1 - b2 * r.a1;
  r.c0 = b0 - b2 * r.a0;
  return r;
}

std::complex<double> loadCellResponse(const MechanicsConfig& config, double frequencyHz) {
  const std::complex<double> s(0.0, kTwoPi * frequencyHz);
  return 1.0 / (config.mass * s * s + config.sensorDamping * s + config.sensorStiffness);
}

}  // namespace rigbench::sim
