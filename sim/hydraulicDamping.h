#pragma once
/// @file hydraulicDamping.h
/// Hydraulic damping force, eq. 2.13, with velocities in m/s:
///   F_d = (Ps/Pref) A(o) [tanh(s(o)(|v| + d(o))) - tanh(s(o) d(o))] sgn(v) + c v,
/// where o = |x_v - x_null| is the valve opening and A, s, d are monotone piecewise-cubic
/// (Fritsch-Carlson PCHIP) interpolants of their knot values, held constant beyond the last knot.

#include <array>
#include <cstddef>

#include "sim/actuatorConfig.h"

namespace rigbench::sim {

/// Shape-preserving cubic Hermite interpolant over at most kMaxDampingKnots knots.
class MonotoneCubic {
 public:
  MonotoneCubic() = default;
  /// @param x strictly increasing knots; @param y values; n in [2, kMaxDampingKnots].
  MonotoneCubic(const std::array<double, kMaxDampingKnots>& x,
                const std::array<double, kMaxDampingKnots>& y, std::size_t n);
  /// Value at t (clamped to the knot range). @note real-time safe.
  double operator()(double t) const;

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
  /// F_d at velocity v (m/s), odd in v. @note real-time safe.
  double force(double velocity) const;
};

class HydraulicDamping {
 public:
  /// @throws std::invalid_argument if the knots break DampingConfig's rules, or supplyPressure <=
  /// 0.
  HydraulicDamping(const DampingConfig& config, double supplyPressure);

  /// Curve for the valve opening |x_v - x_null| in m. @note real-time safe.
  DampingCurve curve(double opening) const;
  /// F_d for opening (m) and velocity (m/s). @note real-time safe.
  double force(double opening, double velocity) const { return curve(opening).force(velocity); }

 private:
  double scale_ = 1.0;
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
