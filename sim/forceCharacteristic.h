#pragma once
/// @file forceCharacteristic.h
/// Static hydraulic force on the locked piston against valve position, from the orifice-area
/// model of eq. 2.1-2.8:
///   P1 = P~s a1^2/(a1^2 + a2^2), P2 = P~s a3^2/(a3^2 + a4^2), F~ = A1 P1 - A2 P2,
/// with the orifice areas (per unit port width) a1 = a4 = clamp(u + x, 0, 2u),
/// a2 = a3 = clamp(u - x, 0, 2u), x = x_v - centre, u the underlap.

#include "sim/actuatorConfig.h"

namespace rigbench::sim {

class ForceCharacteristic {
 public:
  /// @param supplyPressure Pa, > 0 (P~s = stallPressureRatio * supplyPressure).
  /// @throws std::invalid_argument if a field is out of range (names it).
  ForceCharacteristic(const ForceCharacteristicConfig& config, double supplyPressure);

  /// F~(x_v) in N for a valve position in m, at the supply pressure given at construction.
  /// @note real-time safe: no allocation, no locks, no I/O.
  double force(double valvePosition) const;
  /// F~(x_v) in N at the supply pressure `supplyPressure` (Pa, >= 0): eq. 2.8 with
  /// P~s = stallPressureRatio * supplyPressure, so the force scales linearly with it.
  /// @note real-time safe: no allocation, no locks, no I/O.
  double force(double valvePosition, double supplyPressure) const;

  /// Normalised chamber pressures P1/P~s and P2/P~s at x_v (each in [0, 1]).
  void chamberPressures(double valvePosition, double* p1, double* p2) const;

  double maxPush() const;  ///< N, A1 P~s (x_v >= centre + u)
  double maxPull() const;  ///< N, -A2 P~s (x_v <= centre - u)
  /// The valve position (m) where F~ = 0 (bisection to 1e-15 m; inside centre +- u).
  double nullPosition() const;

 private:
  ForceCharacteristicConfig config_;
  double stallPressure_ = 0.0;  // Pa, P~s at the construction supply pressure
};

}  // namespace rigbench::sim
