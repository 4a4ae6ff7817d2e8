#pragma once
/// @file hydraulicDamping.h
/// Hydraulic damping force, eq. 2.13, with velocities in m/s:
///   F_d = (Ps/Pref) A(o) [tanh(s(o)(|v| + d(o))) - tanh(s(o) d(o))] sgn(v) + c v,
/// where o = |x_v - x_null| is the valve opening and A, s, d are monotone piecewise-cubic
/// (Fritsch-Carlson PCHIP) interpolants of their knot values, held constant beyond the last knot.

#include <array>
#include <cmath>
#include <cstddef>

#include "sim/actuatorConfig.h"
#include "sim/tableExp.h"

namespace rigbench::sim {

/// tanh(x) through one exponential: sgn(x) (1 - e) / (1 + e) with e = exp(-2|x|), exactly odd.
/// Absolute error below 1e-15 everywhere; about three times cheaper than glibc's std::tanh (which
/// goes through expm1), and the damping and the joint friction evaluate it in every derivative of
/// the integration. The exponential is tableExp (inline, within 2 ulp of std::exp; no libm call
/// in the integration's inner loop). From |x| >= 19 on it returns sgn(x) without the exp: there
/// e <= exp(-38) < 2^-54, so 1 - e and 1 + e both round to 1 and the quotient is exactly 1 (the
/// same bits as the formula; the joint friction's sign, |gamma'| / 1e-3 rad/s up to 1e3, is
/// saturated most of a run). @note real-time safe.
inline double tanhByExp(double x) {
  const double magnitude = std::abs(x);
  if (magnitude >= 19.0) return std::copysign(1.0, x);
  const double e = tableExp(-2.0 * magnitude);  // in (0, 1], argument in (-38, 0]
  return std::copysign((1.0 - e) / (1.0 + e), x);
}

/// Shape-preserving cubic Hermite interpolant over at most kMaxDampingKnots knots.
class MonotoneCubic {
 public:
  MonotoneCubic() = default;
  /// @param x strictly increasing knots; @param y values; n in [2, kMaxDampingKnots].
  MonotoneCubic(const std::array<double, kMaxDampingKnots>& x,
                const std::array<double, kMaxDampingKnots>& y, std::size_t n);
  /// Value at t (clamped to the knot range). @note real-time safe.
  double operator()(double t) const;

  /// Where t falls among the knots, with the cubic Hermite basis there: lets interpolants that
  /// share the knots evaluate at t from one search and one basis (HydraulicDamping::curve).
  struct Basis {
    std::size_t segment = 0;  ///< i: t in (x_i, x_i+1]
    int clamp = 0;            ///< -1: t <= first knot, +1: t >= last knot, 0 inside
    double h00 = 0.0, h10 = 0.0, h01 = 0.0, h11 = 0.0;  ///< h10, h11 include the knot spacing
  };
  /// @note real-time safe.
  Basis locate(double t) const;
  /// Value with a basis from locate() of an interpolant with the same knots: the same number as
  /// operator()(t). @note real-time safe.
  double operator()(const Basis& basis) const;

 private:
  std::size_t n_ = 0;
  std::array<double, kMaxDampingKnots> x_{};
  std::array<double, kMaxDampingKnots> y_{};
  std::array<double, kMaxDampingKnots> slope_{};
};

/// The damping curve family of one valve opening, ready to evaluate against velocity.
struct DampingCurve {
  double amplitude = 0.0;  ///< N (already scaled by Ps/Pref)
  double sharpness = 0.0;  ///< s/m
  double offset = 0.0;     ///< m/s
  double linear = 0.0;     ///< N s/m
  double base = 0.0;       ///< tanhByExp(sharpness * offset): the tanh term at v = 0 (hoisted)
  /// Fills `base` from sharpness and offset (call after setting them by hand).
  void prepare();
  /// F_d at velocity v (m/s), odd in v. @note real-time safe.
  double force(double velocity) const {
    // Inline: the actuator's RK4 evaluates it in every derivative.
    const double magnitude = std::abs(velocity);
    const double shaped = amplitude * (tanhByExp(sharpness * (magnitude + offset)) - base);
    const double sign = velocity > 0.0 ? 1.0 : (velocity < 0.0 ? -1.0 : 0.0);
    return shaped * sign + linear * velocity;
  }
  /// F_d at velocity v (m/s), the same number as force(v), and in `slope` its derivative
  /// dF_d/dv = A s (1 - tanh^2(s (|v| + d))) + c (N s/m, > 0; at v = 0 the limit from either
  /// side). @note real-time safe.
  double force(double velocity, double* slope) const {
    const double magnitude = std::abs(velocity);
    const double shape = tanhByExp(sharpness * (magnitude + offset));
    *slope = amplitude * sharpness * (1.0 - shape * shape) + linear;
    const double shaped = amplitude * (shape - base);
    const double sign = velocity > 0.0 ? 1.0 : (velocity < 0.0 ? -1.0 : 0.0);
    return shaped * sign + linear * velocity;
  }
};

class HydraulicDamping {
 public:
  /// @throws std::invalid_argument if the knots break DampingConfig's rules, or supplyPressure <=
  /// 0.
  HydraulicDamping(const DampingConfig& config, double supplyPressure);

  /// Curve for the valve opening |x_v - x_null| in m at the supply pressure given at construction.
  /// @note real-time safe.
  DampingCurve curve(double opening) const;
  /// Curve for the valve opening (m) at supply pressure `supplyPressure` (Pa, >= 0): the
  /// amplitude scales with supplyPressure / referencePressure. @note real-time safe.
  DampingCurve curve(double opening, double supplyPressure) const;
  /// F_d for opening (m) and velocity (m/s). @note real-time safe.
  double force(double opening, double velocity) const { return curve(opening).force(velocity); }

 private:
  double supplyPressure_ = 1.0;     // Pa, given at construction
  double referencePressure_ = 1.0;  // Pa, of the fitted amplitudes
  double linear_ = 0.0;
  MonotoneCubic amplitude_;
  MonotoneCubic sharpness_;
  MonotoneCubic offset_;
};

/// Modified Dahl friction (eq. 2.9, sign reconstructed): dF_f/dt = sigma (F_f - F_c sgn v)^2 v.
/// With v > 0 it relaxes to +F_c, with v < 0 to -F_c; [-F_c, F_c] is invariant.
/// @note real-time safe.
inline double dahlFrictionRate(double friction, double velocity, double sigma, double coulomb) {
  const double target = velocity > 0.0 ? coulomb : (velocity < 0.0 ? -coulomb : 0.0);
  const double gap = friction - target;
  return sigma * gap * gap * velocity;
}

}  // namespace rigbench::sim
