#include "sim/actuator.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>

#include "sim/tableExpPair.h"

namespace rigbench::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;

const ActuatorConfig& validated(const ActuatorConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument(error);
  return config;
}

double quantise(double value, double resolution) {
  return resolution > 0.0 ? resolution * std::round(value / resolution) : value;
}

// Damping slopes of the exponential integrator's grid: D_j = D_0 2^(j/2), j = 0..kSlopes-1,
// D_0 = max(c, kLowestSlope) (the damping's slope never falls below its linear term c).
constexpr std::size_t kSlopes = 24;
constexpr double kLowestSlope = 100.0;  // N s/m, for a damping without linear term
// RK4 steps per period: `substeps`, and at least 2 where the exponential integrator was asked
// for but cannot serve (a compliant fixture), the RK4 step the as-built file uses.
int rungeKuttaSubsteps(const ActuatorConfig& config) {
  return config.integrator == ActuatorIntegrator::Exponential ? std::max(2, config.substeps)
                                                              : config.substeps;
}
#if defined(__SSE2__)
// stepPair's RK4 evaluates the two actuators' derivatives in the two lanes of SSE2 vectors, on a
// state interleaved entry by entry (x[2 k + lane]): the same IEEE operations in the same order as
// Actuator::derivatives, DampingCurve::force, tanhByExp, tableExp and dahlFrictionRate (no FMA on
// baseline x86-64), so each lane has the bits of its actuator's own derivatives() (actuatorTest's
// StepPairGivesTheBitsOfTwoSingleSteps). The held inputs and parameters of the period, per lane:
struct PairLanes {
  __m128d pistonVelocity, velocityFactor, amplitude, sharpness, offset, base, linear, force,
      stiffness, sensorDamping, inverseMass, velocityPole, sigma, coulomb, command, minusA0, a1;
  __m128d leadLag;  // all ones in a lane whose loop is LeadLag (its rows 4, 5 move), else zero
};

__m128d lanes(double a, double b) { return _mm_set_pd(b, a); }

// -1, 0 or 1 by lane from the sign of v (0 for 0 and NaN), as the scalar code's ternaries.
__m128d signOf(__m128d v, __m128d magnitude) {
  const __m128d zero = _mm_setzero_pd();
  return _mm_or_pd(_mm_and_pd(_mm_cmpgt_pd(v, zero), magnitude),
                   _mm_and_pd(_mm_cmplt_pd(v, zero), _mm_sub_pd(zero, magnitude)));
}

// tanhByExp by lane: the |x| >= 19 lanes take sgn(x) (their exp is computed and discarded).
inline __attribute__((always_inline)) __m128d tanhByExpPair(__m128d x) {
  const __m128d signBit = _mm_set1_pd(-0.0);
  const __m128d one = _mm_set1_pd(1.0);
  const __m128d magnitude = _mm_andnot_pd(signBit, x);
  const __m128d e = tableExpPair(_mm_mul_pd(_mm_set1_pd(-2.0), magnitude));
  const __m128d ratio = _mm_div_pd(_mm_sub_pd(one, e), _mm_add_pd(one, e));
  const __m128d saturated = _mm_cmpge_pd(magnitude, _mm_set1_pd(19.0));
  const __m128d value = _mm_or_pd(_mm_and_pd(saturated, one), _mm_andnot_pd(saturated, ratio));
  return _mm_or_pd(_mm_andnot_pd(signBit, value), _mm_and_pd(signBit, x));
}

// The derivatives of both lanes at x (rows 0..5 of the interleaved state, one vector per row).
inline __attribute__((always_inline)) void pairDerivatives(const PairLanes& p, const __m128d* x,
                                                           __m128d* d) {
  const __m128d one = _mm_set1_pd(1.0);
  const __m128d relativeVelocity =
      _mm_add_pd(p.pistonVelocity, _mm_mul_pd(p.velocityFactor, x[1]));
  // DampingCurve::force(x2)
  const __m128d magnitude = _mm_andnot_pd(_mm_set1_pd(-0.0), x[2]);
  const __m128d shape = tanhByExpPair(_mm_mul_pd(p.sharpness, _mm_add_pd(magnitude, p.offset)));
  const __m128d shaped = _mm_mul_pd(p.amplitude, _mm_sub_pd(shape, p.base));
  const __m128d damping =
      _mm_add_pd(_mm_mul_pd(shaped, signOf(x[2], one)), _mm_mul_pd(p.linear, x[2]));
  d[0] = x[1];
  d[1] = _mm_mul_pd(_mm_sub_pd(_mm_sub_pd(_mm_sub_pd(_mm_sub_pd(p.force, damping), x[3]),
                                          _mm_mul_pd(p.stiffness, x[0])),
                               _mm_mul_pd(p.sensorDamping, x[1])),
                    p.inverseMass);
  d[2] = _mm_mul_pd(p.velocityPole, _mm_sub_pd(relativeVelocity, x[2]));
  // dahlFrictionRate(x3, relativeVelocity, sigma, coulomb)
  const __m128d gap = _mm_sub_pd(x[3], signOf(relativeVelocity, p.coulomb));
  d[3] = _mm_mul_pd(_mm_mul_pd(_mm_mul_pd(p.sigma, gap), gap), relativeVelocity);
  const __m128d error = _mm_sub_pd(p.command, _mm_mul_pd(p.stiffness, x[0]));
  d[4] = _mm_and_pd(p.leadLag, x[5]);
  d[5] = _mm_and_pd(
      p.leadLag,
      _mm_add_pd(_mm_sub_pd(_mm_mul_pd(p.minusA0, x[4]), _mm_mul_pd(p.a1, x[5])), error));
}

// odeint's runge_kutta4 (do_step: k1 at x; x_tmp = 1 x + dh k; ...; x = 1 x + dt6 k1 + dt3 k2 +
// dt3 k3 + dt6 k4, summed left to right), operation for operation, on the vectors of the two
// lanes, so that the state stays in registers through the stages.
void pairRungeKutta4(const PairLanes& p, __m128d* x, double dt) {
  const __m128d one = _mm_set1_pd(1.0);
  const __m128d half = _mm_set1_pd(dt / 2.0);
  const __m128d full = _mm_set1_pd(dt);
  const __m128d sixth = _mm_set1_pd(dt / 6.0);
  const __m128d third = _mm_set1_pd(dt / 3.0);
  __m128d k1[6], k2[6], k3[6], k4[6], tmp[6];
  pairDerivatives(p, x, k1);
  for (std::size_t r = 0; r < 6; ++r) tmp[r] = _mm_add_pd(_mm_mul_pd(one, x[r]), _mm_mul_pd(half, k1[r]));
  pairDerivatives(p, tmp, k2);
  for (std::size_t r = 0; r < 6; ++r) tmp[r] = _mm_add_pd(_mm_mul_pd(one, x[r]), _mm_mul_pd(half, k2[r]));
  pairDerivatives(p, tmp, k3);
  for (std::size_t r = 0; r < 6; ++r) tmp[r] = _mm_add_pd(_mm_mul_pd(one, x[r]), _mm_mul_pd(full, k3[r]));
  pairDerivatives(p, tmp, k4);
  for (std::size_t r = 0; r < 6; ++r) {
    __m128d sum = _mm_add_pd(_mm_mul_pd(one, x[r]), _mm_mul_pd(sixth, k1[r]));
    sum = _mm_add_pd(sum, _mm_mul_pd(third, k2[r]));
    sum = _mm_add_pd(sum, _mm_mul_pd(third, k3[r]));
    x[r] = _mm_add_pd(sum, _mm_mul_pd(sixth, k4[r]));
  }
}
#endif

}  // namespace

// The continuous part x = (x_s, x_s', v_f, F_f, c_1, c_2) is split as x' = L_j x + g(x): L_j the
// linear part with the damping linearised at the grid slope D_j (the load cell, the friction
// force's action on it, the velocity filter, the lead-lag driven by -k_s x_s; the friction row is
// zero), g = f - L_j x the rest: (F - F_d(v_f) + D_j v_f) / m, 2 pi f_v v_p, the Dahl rate and
// F_des in rows 1, 2, 3, 5. Cox-Matthews ETDRK4 over a step h:
//   a = E_2 x + Q g(x),  b = E_2 x + Q g(a),  c = E_2 a + Q (2 g(b) - g(x)),
//   x+ = E x + W_1 g(x) + W_2 (g(a) + g(b)) + W_3 g(c),
// E = e^(L h), E_2 = e^(L h / 2), Q = h/2 phi_1(L h / 2), W_1 = h (phi_1 - 3 phi_2 + 4 phi_3),
// W_2 = 2 h (phi_2 - 2 phi_3), W_3 = h (4 phi_3 - phi_2) at L h. Q and the W keep the columns
// 1, 2, 3, 5 only (g's other rows are zero). Row-major.
struct ExponentialCoefficients {
  std::array<double, 36> e{};
  std::array<double, 36> eHalf{};
  std::array<double, 24> q{};
  std::array<double, 24> w1{};
  std::array<double, 24> w2{};
  std::array<double, 24> w3{};
};

struct ExponentialTable {
  // What the coefficients depend on (the cache's key).
  std::array<double, 8> key{};
  double lowestSlope = 0.0;
  std::array<double, kSlopes> slopes{};  // N s/m, D_j
  std::array<ExponentialCoefficients, kSlopes> at{};
};

namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

std::array<double, 36> rowMajor(const Matrix6& m) {
  std::array<double, 36> out{};
  for (Eigen::Index r = 0; r < 6; ++r) {
    for (Eigen::Index c = 0; c < 6; ++c) out[static_cast<std::size_t>(6 * r + c)] = m(r, c);
  }
  return out;
}

std::array<double, 24> remainderColumns(const Matrix6& m) {
  constexpr Eigen::Index kColumns[4] = {1, 2, 3, 5};
  std::array<double, 24> out{};
  for (Eigen::Index r = 0; r < 6; ++r) {
    for (Eigen::Index c = 0; c < 4; ++c)
      out[static_cast<std::size_t>(4 * r + c)] = m(r, kColumns[c]);
  }
  return out;
}

// phi_0..phi_3 of M (phi_0 = e^M) from the exponential of the augmented block matrix
// [[M, I, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]], whose first block row they are.
std::array<Matrix6, 4> phiFunctions(const Matrix6& m) {
  Eigen::Matrix<double, 24, 24> big = Eigen::Matrix<double, 24, 24>::Zero();
  big.block<6, 6>(0, 0) = m;
  for (Eigen::Index k = 0; k < 3; ++k) big.block<6, 6>(6 * k, 6 * (k + 1)).setIdentity();
  const Eigen::Matrix<double, 24, 24> exp = big.exp();
  return {exp.block<6, 6>(0, 0), exp.block<6, 6>(0, 6), exp.block<6, 6>(0, 12),
          exp.block<6, 6>(0, 18)};
}

std::shared_ptr<const ExponentialTable> makeExponentialTable(const std::array<double, 8>& key) {
  const double h = key[0], mass = key[1], ks = key[2], bs = key[3], pole = key[4];
  const double a0 = key[5], a1 = key[6];
  auto table = std::make_shared<ExponentialTable>();
  table->key = key;
  table->lowestSlope = key[7];
  for (std::size_t j = 0; j < kSlopes; ++j) {
    const double slope = key[7] * std::exp2(0.5 * static_cast<double>(j));
    table->slopes[j] = slope;
    Matrix6 l = Matrix6::Zero();
    l(0, 1) = 1.0;
    l(1, 0) = -ks / mass;
    l(1, 1) = -bs / mass;
    l(1, 2) = -slope / mass;
    l(1, 3) = -1.0 / mass;
    l(2, 1) = pole;
    l(2, 2) = -pole;
    l(4, 5) = 1.0;
    l(5, 0) = -ks;
    l(5, 4) = -a0;
    l(5, 5) = -a1;
    std::array<Matrix6, 4> full = phiFunctions(l * h);
    std::array<Matrix6, 4> half = phiFunctions(l * (0.5 * h));
    // Rows 0-3 do not see the lead-lag (L is block lower triangular); keep those zeros exact.
    for (auto* m : {&full, &half}) {
      for (Matrix6& phi : *m) phi.block<4, 2>(0, 4).setZero();
    }
    ExponentialCoefficients& c = table->at[j];
    c.e = rowMajor(full[0]);
    c.eHalf = rowMajor(half[0]);
    c.q = remainderColumns(0.5 * h * half[1]);
    c.w1 = remainderColumns(h * (full[1] - 3.0 * full[2] + 4.0 * full[3]));
    c.w2 = remainderColumns(2.0 * h * (full[2] - 2.0 * full[3]));
    c.w3 = remainderColumns(h * (4.0 * full[3] - full[2]));
  }
  return table;
}

// One table per linear part: the joint's two actuators and every simulator a diagnosis builds
// for the same rig share it (building one takes about a millisecond).
std::shared_ptr<const ExponentialTable> exponentialTable(const ActuatorConfig& config,
                                                         const LeadLagRealisation& leadLag,
                                                         double velocityPole) {
  const MechanicsConfig& m = config.mechanics;
  const std::array<double, 8> key = {config.samplePeriod / config.substeps,
                                     m.mass,
                                     m.sensorStiffness,
                                     m.sensorDamping,
                                     velocityPole,
                                     leadLag.a0,
                                     leadLag.a1,
                                     std::max(config.damping.linear, kLowestSlope)};
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const ExponentialTable>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  for (const auto& table : cache) {
    if (table->key == key) return table;
  }
  if (cache.size() >= 16) cache.erase(cache.begin());
  cache.push_back(makeExponentialTable(key));
  return cache.back();
}

// Index j of the largest grid slope D_0 2^(j/2) <= slope (0 below D_0 or for NaN, the last one
// above the grid): from the exponent and the leading mantissa bits of slope / D_0, no log.
std::size_t slopeIndex(double ratio) {
  if (!(ratio > 1.0)) return 0;
  std::uint64_t bits = 0;
  std::memcpy(&bits, &ratio, sizeof bits);
  const auto exponent = static_cast<std::size_t>((bits >> 52) - 1023);  // ratio > 1: >= 0
  constexpr std::uint64_t kMantissaSqrt2 = 0x6a09e667f3bcdULL;          // sqrt(2) = 1.6a09e...
  const std::size_t j = 2 * exponent + ((bits & 0xfffffffffffffULL) >= kMantissaSqrt2 ? 1 : 0);
  return std::min(j, kSlopes - 1);
}

}  // namespace

Actuator::Actuator(const ActuatorConfig& config, ForceLoop loop)
    : config_(validated(config)),
      loop_(loop),
      hysteresis_(config.hysteresis),
      valve_(makeValveFilter(config.valve)),
      fluid_(makeFluidFilter(config.fluid)),
      arx_(makeArxValveFilter(config.valve)),
      useArx_(config.asBuilt.arxLinearPart),
      delaySteps_(static_cast<int>(std::lround(config.asBuilt.loopDelay / config.samplePeriod))),
      driverAlpha_(
          config.asBuilt.driverBandwidthHz > 0.0
              ? 1.0 - std::exp(-kTwoPi * config.asBuilt.driverBandwidthHz * config.samplePeriod)
              : 0.0),
      lowFrequencyGain_(config.asBuilt.lowFrequencyGainRatio,
                        config.asBuilt.lowFrequencyGainCornerHz, config.samplePeriod,
                        config.asBuilt.lowFrequencyGainSpan),
      force_(config.force, config.supplyPressure),
      damping_(config.damping, config.supplyPressure),
      leadLag_(makeLeadLag(config.controller)),
      velocityPole_(kTwoPi * config.damping.velocityFilterHz),
      inverseMass_(1.0 / config.mechanics.mass) {
  nullPosition_ = force_.nullPosition();
  fluidDcGain_ = fluid_.dcGain();
  forceStepLimit_ = config.asBuilt.forceRateLimit * config.samplePeriod;
  slewStep_ = config.asBuilt.driverSlewRate * config.samplePeriod;
  fixtureCompliant_ = config.asBuilt.fixtureStiffnessPush > 0.0;
  // The table holds v_rel = v_p + x_s'; a compliant fixture scales x_s' by a factor held per
  // period (up to about 20 on a soft side), which it cannot: such an actuator integrates with RK4.
  if (config.integrator == ActuatorIntegrator::Exponential && !fixtureCompliant_) {
    exponential_ = exponentialTable(config_, leadLag_, velocityPole_);
  }
  reset();
}

void Actuator::reset(double pistonPosition) {
  const ControllerConfig& c = config_.controller;
  const double current =
      std::clamp(quantise(c.currentOffset, c.currentResolution), -c.currentLimit, c.currentLimit);
  hysteresis_.resetTo(current);
  delayLine_.fill(current);
  delayIndex_ = 0;
  driverCurrent_ = current;
  slewCurrent_ = current;
  const double xTilde = hysteresis_.output();
  valve_.reset(xTilde);
  arx_.reset(xTilde);
  const double xv = valve_.dcGain() * xTilde;
  lowFrequencyGain_.reset(xv - nullPosition_);
  const double fTilde = force_.force(seenOpening(xv));
  limitedForce_ = fTilde;
  fluid_.reset(fTilde);
  const double f = fluid_.dcGain() * fTilde;
  x_ = {f / config_.mechanics.sensorStiffness, 0.0, 0.0, 0.0, 0.0, 0.0};
  heldVelocityFactor_ = 1.0;
  fixtureDeflection_ = fixtureDeflection(config_.asBuilt, f);
  steps_ = 0;
  pistonPosition_ = pistonPosition;
  supplyPressure_ = config_.supplyPressure;
  noise_.seed(config_.sensors.seed);
  heldForce_ = f;
  heldCommand_ = 0.0;
  heldPistonVelocity_ = 0.0;
  heldCurve_ = damping_.curve(xv - nullPosition_);
}

template <class State>
void Actuator::derivatives(const State& x, std::size_t offset, State& dxdt) const {
  const MechanicsConfig& m = config_.mechanics;
  const double* xi = x.data() + offset;
  double* di = dxdt.data() + offset;
  const double relativeVelocity = heldPistonVelocity_ + heldVelocityFactor_ * xi[1];
  const double damping = heldCurve_.force(xi[2]);
  di[0] = xi[1];
  di[1] = (heldForce_ - damping - xi[3] - m.sensorStiffness * xi[0] - m.sensorDamping * xi[1]) *
          inverseMass_;
  di[2] = velocityPole_ * (relativeVelocity - xi[2]);
  di[3] =
      dahlFrictionRate(xi[3], relativeVelocity, config_.friction.sigma, config_.friction.coulomb);
  if (loop_ == ForceLoop::LeadLag) {
    const double error = heldCommand_ - m.sensorStiffness * xi[0];
    di[4] = xi[5];
    di[5] = -leadLag_.a0 * xi[4] - leadLag_.a1 * xi[5] + error;
  } else {
    di[4] = 0.0;
    di[5] = 0.0;
  }
}

void Actuator::remainder(const double* x, double slope, double damping, double* g) const {
  const double relativeVelocity = heldPistonVelocity_ + heldVelocityFactor_ * x[1];
  g[0] = (heldForce_ - damping + slope * x[2]) * inverseMass_;
  // (factor - 1) x_s' is exactly 0 with a rigid fixture: the filter's input is then v_p alone.
  g[1] = velocityPole_ * (heldPistonVelocity_ + (heldVelocityFactor_ - 1.0) * x[1]);
  g[2] = dahlFrictionRate(x[3], relativeVelocity, config_.friction.sigma, config_.friction.coulomb);
  g[3] = heldCommand_;
}

template <std::size_t Count>
void Actuator::exponentialSteps(const std::array<Actuator*, Count>& actuators) {
  // L's structure keeps the work small: rows 0-3 (x_s, x_s', v_f, F_f) do not depend on the
  // lead-lag states (columns 4, 5), and the remainder g reads only x_s', v_f and F_f; so the
  // stages need rows 0-3 (a) or 1-3 (b, c) and only the final update touches rows 4, 5. The
  // remainder's last entry (F_des, into the lead-lag) reaches rows 4 and 5 only.
  const int substeps = actuators[0]->config_.substeps;
  std::array<double, 2 * Count> leadLagStates{};
  for (std::size_t i = 0; i < Count; ++i) {
    leadLagStates[2 * i] = actuators[i]->x_[4];
    leadLagStates[2 * i + 1] = actuators[i]->x_[5];
  }
  for (int step = 0; step < substeps; ++step) {
    std::array<const ExponentialCoefficients*, Count> k{};
    std::array<double, Count> slope{};
    double x[Count][6], gx[Count][4], a[Count][4], ga[Count][4], b[Count][4], gb[Count][4];
    double c[Count][4], gc[Count][4], half[Count][4];
    for (std::size_t i = 0; i < Count; ++i) {
      Actuator& act = *actuators[i];
      std::copy(act.x_.begin(), act.x_.end(), x[i]);
      // The grid slope at or below the damping's slope at the step's start.
      double localSlope = 0.0;
      const double damping = act.heldCurve_.force(x[i][2], &localSlope);
      const ExponentialTable& table = *act.exponential_;
      const std::size_t j = slopeIndex(localSlope / table.lowestSlope);
      k[i] = &table.at[j];
      slope[i] = table.slopes[j];
      act.remainder(x[i], slope[i], damping, gx[i]);
    }
    // a = E_2 x + Q g(x), rows 0-3 (E_2 x kept for b).
    for (std::size_t i = 0; i < Count; ++i) {
      const double* e2 = k[i]->eHalf.data();
      const double* q = k[i]->q.data();
      for (std::size_t r = 0; r < 4; ++r) {
        const double* row = e2 + 6 * r;
        half[i][r] = (row[0] * x[i][0] + row[1] * x[i][1]) + (row[2] * x[i][2] + row[3] * x[i][3]);
        const double* qr = q + 4 * r;
        a[i][r] = half[i][r] + ((qr[0] * gx[i][0] + qr[1] * gx[i][1]) + qr[2] * gx[i][2]);
      }
      actuators[i]->remainder(a[i], slope[i], actuators[i]->heldCurve_.force(a[i][2]), ga[i]);
    }
    // b = E_2 x + Q g(a), rows 1-3.
    for (std::size_t i = 0; i < Count; ++i) {
      const double* q = k[i]->q.data();
      b[i][0] = 0.0;
      for (std::size_t r = 1; r < 4; ++r) {
        const double* qr = q + 4 * r;
        b[i][r] = half[i][r] + ((qr[0] * ga[i][0] + qr[1] * ga[i][1]) + qr[2] * ga[i][2]);
      }
      actuators[i]->remainder(b[i], slope[i], actuators[i]->heldCurve_.force(b[i][2]), gb[i]);
    }
    // c = E_2 a + Q (2 g(b) - g(x)), rows 1-3.
    for (std::size_t i = 0; i < Count; ++i) {
      const double* e2 = k[i]->eHalf.data();
      const double* q = k[i]->q.data();
      const double d0 = 2.0 * gb[i][0] - gx[i][0];
      const double d1 = 2.0 * gb[i][1] - gx[i][1];
      const double d2 = 2.0 * gb[i][2] - gx[i][2];
      c[i][0] = 0.0;
      for (std::size_t r = 1; r < 4; ++r) {
        const double* row = e2 + 6 * r;
        const double* qr = q + 4 * r;
        c[i][r] = ((row[0] * a[i][0] + row[1] * a[i][1]) + (row[2] * a[i][2] + row[3] * a[i][3])) +
                  ((qr[0] * d0 + qr[1] * d1) + qr[2] * d2);
      }
      actuators[i]->remainder(c[i], slope[i], actuators[i]->heldCurve_.force(c[i][2]), gc[i]);
    }
    // x+ = E x + W_1 g(x) + W_2 (g(a) + g(b)) + W_3 g(c), every row.
    for (std::size_t i = 0; i < Count; ++i) {
      const double* e = k[i]->e.data();
      const double* w1 = k[i]->w1.data();
      const double* w2 = k[i]->w2.data();
      const double* w3 = k[i]->w3.data();
      double sum[4];
      for (std::size_t r = 0; r < 4; ++r) sum[r] = ga[i][r] + gb[i][r];
      double* out = actuators[i]->x_.data();
      for (std::size_t r = 0; r < 6; ++r) {
        const double* row = e + 6 * r;
        double linear =
            (row[0] * x[i][0] + row[1] * x[i][1]) + (row[2] * x[i][2] + row[3] * x[i][3]);
        if (r >= 4) linear += row[4] * x[i][4] + row[5] * x[i][5];
        const std::size_t o = 4 * r;
        double rest = ((w1[o] * gx[i][0] + w1[o + 1] * gx[i][1]) + w1[o + 2] * gx[i][2]) +
                      ((w2[o] * sum[0] + w2[o + 1] * sum[1]) + w2[o + 2] * sum[2]) +
                      ((w3[o] * gc[i][0] + w3[o + 1] * gc[i][1]) + w3[o + 2] * gc[i][2]);
        if (r >= 4) rest += w1[o + 3] * gx[i][3] + w2[o + 3] * sum[3] + w3[o + 3] * gc[i][3];
        out[r] = linear + rest;
      }
    }
  }
  // The lead-lag states move only in lead-lag mode (as with RK4); the table always has them,
  // and they feed nothing else back within the step.
  for (std::size_t i = 0; i < Count; ++i) {
    if (actuators[i]->loop_ != ForceLoop::LeadLag) {
      actuators[i]->x_[4] = leadLagStates[2 * i];
      actuators[i]->x_[5] = leadLagStates[2 * i + 1];
    }
  }
}

double Actuator::seenOpening(double xv) {
  if (!lowFrequencyGain_.enabled()) return xv;
  return nullPosition_ + lowFrequencyGain_.step(xv - nullPosition_);
}

bool Actuator::isFinite(const ActuatorInput& input) {
  return std::isfinite(input.forceCommand) && std::isfinite(input.currentCommand) &&
         std::isfinite(input.pistonVelocity);
}

Status Actuator::beginStep(const ActuatorInput& input) {
  const ControllerConfig& c = config_.controller;
  const double ks = config_.mechanics.sensorStiffness;
  const double sensed = ks * x_[0];
  const double error = input.forceCommand - sensed;

  double current = c.currentOffset;
  switch (loop_) {
    case ForceLoop::OpenLoop:
      current += input.currentCommand;
      break;
    case ForceLoop::Proportional:
      current += c.ka * c.kf * error;
      break;
    case ForceLoop::LeadLag:
      current += c.ka * (leadLag_.c0 * x_[4] + leadLag_.c1 * x_[5] + leadLag_.d * error);
      break;
  }
  Status status = Status::Ok;
  if (std::abs(current) > c.currentLimit) status = Status::Saturated;
  current = std::clamp(
      quantise(std::clamp(current, -c.currentLimit, c.currentLimit), c.currentResolution),
      -c.currentLimit, c.currentLimit);

  if (delaySteps_ > 0) {
    // Ring buffer of delaySteps_ + 1 entries: write now, read what was written delaySteps_ ago.
    delayLine_[static_cast<std::size_t>(delayIndex_)] = current;
    delayIndex_ = (delayIndex_ + 1) % (delaySteps_ + 1);
    current = delayLine_[static_cast<std::size_t>(delayIndex_)];
  }
  if (driverAlpha_ > 0.0) {
    driverCurrent_ += driverAlpha_ * (current - driverCurrent_);
    current = driverCurrent_;
  }
  if (slewStep_ > 0.0) {
    // The driver's voltage limit: the coil current moves by at most S T per period.
    slewCurrent_ += std::clamp(current - slewCurrent_, -slewStep_, slewStep_);
    current = slewCurrent_;
  }

  const double xTilde = hysteresis_.update(current);
  const double xv = useArx_ ? arx_.step(xTilde) : valve_.step(xTilde);
  double fTilde = force_.force(seenOpening(xv), supplyPressure_);
  if (forceStepLimit_ > 0.0) {
    limitedForce_ += std::clamp(fTilde - limitedForce_, -forceStepLimit_, forceStepLimit_);
    fTilde = limitedForce_;
  }
  heldForce_ = useArx_ ? fluidDcGain_ * fTilde : fluid_.step(fTilde);
  heldCurve_ = damping_.curve(xv - nullPosition_, supplyPressure_);
  heldCommand_ = input.forceCommand;
  heldPistonVelocity_ = input.pistonVelocity;
  if (fixtureCompliant_) {
    // Quasi-static fixture: it carries the load-cell force, so x_f' = x_f'(F_s) k_s x_s'.
    heldVelocityFactor_ = 1.0 + ks * fixtureCompliance(config_.asBuilt, sensed);
  }
  stepCurrent_ = current;
  stepStaticPosition_ = xTilde;
  stepValvePosition_ = xv;
  stepStaticForce_ = fTilde;
  return status;
}

void Actuator::endStep(const ActuatorInput& input, ActuatorOutput* out) {
  // The exact Dahl flow never leaves [-F_c, F_c]; keep the discrete one there too.
  x_[3] = std::clamp(x_[3], -config_.friction.coulomb, config_.friction.coulomb);
  ++steps_;
  pistonPosition_ += input.pistonVelocity * config_.samplePeriod;

  const SensorConfig& s = config_.sensors;
  const double ks = config_.mechanics.sensorStiffness;
  out->time = time();
  out->deflection = x_[0];
  if (fixtureCompliant_) fixtureDeflection_ = fixtureDeflection(config_.asBuilt, ks * x_[0]);
  out->fixtureDeflection = fixtureDeflection_;
  out->sensedForce = ks * x_[0];
  double forceNoise = 0.0;
  double lengthNoise = 0.0;
  if (s.forceNoise > 0.0) forceNoise = s.forceNoise * noise_();
  if (s.lvdtNoise > 0.0) lengthNoise = s.lvdtNoise * noise_();
  out->measuredForce = quantise(out->sensedForce + forceNoise, s.forceResolution);
  out->measuredLength =
      quantise(pistonPosition_ + x_[0] + fixtureDeflection_ + lengthNoise, s.lvdtResolution);
  out->relativeVelocity = input.pistonVelocity + heldVelocityFactor_ * x_[1];
  out->dampingForce = heldCurve_.force(x_[2]);
  out->frictionForce = x_[3];
  out->hydraulicForce = heldForce_;
  out->forceOnLoad = heldForce_ - out->dampingForce - out->frictionForce;
  out->staticForce = stepStaticForce_;
  out->valveCurrent = stepCurrent_;
  out->valveStaticPosition = stepStaticPosition_;
  out->valvePosition = stepValvePosition_;
  out->pistonPosition = pistonPosition_;
  out->supplyPressure = supplyPressure_;
  const double v = out->relativeVelocity;
  out->supplyFlow = v > 0.0 ? config_.force.pushArea * v : -config_.force.pullArea * v;
}

Status Actuator::step(const ActuatorInput& input, ActuatorOutput* out) {
  if (out == nullptr || !isFinite(input)) return Status::InvalidInput;
  const Status status = beginStep(input);
  if (exponential_ != nullptr) {
    exponentialSteps<1>({this});
    endStep(input, out);
    return status;
  }
  const int substeps = rungeKuttaSubsteps(config_);
  const double dt = config_.samplePeriod / substeps;
  double t = time();
  auto system = [this](const ActuatorContinuousState& x, ActuatorContinuousState& dxdt, double) {
    derivatives(x, 0, dxdt);
  };
  for (int i = 0; i < substeps; ++i) {
    stepper_.do_step(system, x_, t, dt);
    t += dt;
  }
  endStep(input, out);
  return status;
}

std::array<Status, 2> Actuator::stepPair(Actuator& a, const ActuatorInput& inputA,
                                         ActuatorOutput* outA, Actuator& b,
                                         const ActuatorInput& inputB, ActuatorOutput* outB) {
  if (outA == nullptr || outB == nullptr || !isFinite(inputA) || !isFinite(inputB) ||
      a.config_.samplePeriod != b.config_.samplePeriod ||
      a.config_.substeps != b.config_.substeps ||
      rungeKuttaSubsteps(a.config_) != rungeKuttaSubsteps(b.config_) ||
      (a.exponential_ == nullptr) != (b.exponential_ == nullptr)) {
    const Status statusA = a.step(inputA, outA);
    return {statusA, b.step(inputB, outB)};
  }
  const std::array<Status, 2> status{a.beginStep(inputA), b.beginStep(inputB)};
  if (a.exponential_ != nullptr) {
    exponentialSteps<2>({&a, &b});
    a.endStep(inputA, outA);
    b.endStep(inputB, outB);
    return status;
  }
  const int substeps = rungeKuttaSubsteps(a.config_);
  const double dt = a.config_.samplePeriod / substeps;
#if defined(__SSE2__)
  {
    // The same runge_kutta4 as step(), with the two states in the lanes of SSE2 vectors (entry r
    // of a in the low lane, of b in the high one): odeint's algebra works entry by entry, so each
    // lane sees exactly the operations of its own 6-entry integration (pairRungeKutta4 above).
    const MechanicsConfig& ma = a.config_.mechanics;
    const MechanicsConfig& mb = b.config_.mechanics;
    const PairLanes lanesAB{
        lanes(a.heldPistonVelocity_, b.heldPistonVelocity_),
        lanes(a.heldVelocityFactor_, b.heldVelocityFactor_),
        lanes(a.heldCurve_.amplitude, b.heldCurve_.amplitude),
        lanes(a.heldCurve_.sharpness, b.heldCurve_.sharpness),
        lanes(a.heldCurve_.offset, b.heldCurve_.offset),
        lanes(a.heldCurve_.base, b.heldCurve_.base),
        lanes(a.heldCurve_.linear, b.heldCurve_.linear),
        lanes(a.heldForce_, b.heldForce_),
        lanes(ma.sensorStiffness, mb.sensorStiffness),
        lanes(ma.sensorDamping, mb.sensorDamping),
        lanes(a.inverseMass_, b.inverseMass_),
        lanes(a.velocityPole_, b.velocityPole_),
        lanes(a.config_.friction.sigma, b.config_.friction.sigma),
        lanes(a.config_.friction.coulomb, b.config_.friction.coulomb),
        lanes(a.heldCommand_, b.heldCommand_),
        lanes(-a.leadLag_.a0, -b.leadLag_.a0),
        lanes(a.leadLag_.a1, b.leadLag_.a1),
        _mm_castsi128_pd(_mm_set_epi64x(b.loop_ == ForceLoop::LeadLag ? -1 : 0,
                                        a.loop_ == ForceLoop::LeadLag ? -1 : 0))};
    __m128d x[6];
    for (std::size_t r = 0; r < 6; ++r) x[r] = lanes(a.x_[r], b.x_[r]);
    for (int i = 0; i < substeps; ++i) pairRungeKutta4(lanesAB, x, dt);
    for (std::size_t r = 0; r < 6; ++r) {
      _mm_storel_pd(&a.x_[r], x[r]);
      _mm_storeh_pd(&b.x_[r], x[r]);
    }
  }
#else
  // The same runge_kutta4 as step() on the two states side by side: odeint's algebra works entry
  // by entry, so each half sees exactly the operations of its own 6-entry integration.
  using PairState = std::array<double, 12>;
  double t = a.time();
  PairState x{};
  std::copy(a.x_.begin(), a.x_.end(), x.begin());
  std::copy(b.x_.begin(), b.x_.end(), x.begin() + 6);
  auto system = [&a, &b](const PairState& state, PairState& dxdt, double) {
    a.derivatives(state, 0, dxdt);
    b.derivatives(state, 6, dxdt);
  };
  boost::numeric::odeint::runge_kutta4<PairState> stepper;
  for (int i = 0; i < substeps; ++i) {
    stepper.do_step(system, x, t, dt);
    t += dt;
  }
  std::copy(x.begin(), x.begin() + 6, a.x_.begin());
  std::copy(x.begin() + 6, x.end(), b.x_.begin());
#endif
  a.endStep(inputA, outA);
  b.endStep(inputB, outB);
  return status;
}

Status Actuator::setSupplyPressure(double pressure) {
  if (!std::isfinite(pressure) || pressure < 0.0) return Status::InvalidInput;
  supplyPressure_ = pressure;
  return Status::Ok;
}

double restCurrentOffset(const ActuatorConfig& config) {
  std::string error;
  if (!config.isValid(&error)) throw std::invalid_argument(error);
  ValveHysteresis hysteresis(config.hysteresis);
  const ForceCharacteristic force(config.force, config.supplyPressure);
  const double target = force.nullPosition() / makeValveFilter(config.valve).dcGain();
  double low = -hysteresis.span();
  double high = hysteresis.span();
  for (int i = 0; i < 200 && high - low > 1e-12; ++i) {
    const double mid = 0.5 * (low + high);
    hysteresis.resetTo(mid);
    (hysteresis.output() > target ? high : low) = mid;
  }
  return 0.5 * (low + high);
}

}  // namespace rigbench::sim
