#pragma once
/// @file linearBlocks.h
/// The linear blocks of the actuator model built from their configuration: valve dynamics G(z),
/// fluid dynamics D(z), the analog lead-lag C(s) and the load-cell mechanics S(s).

#include <array>
#include <complex>

#include "sim/actuatorConfig.h"
#include "sim/discreteTransferFunction.h"

namespace rigbench::sim {

using ValveFilter = DiscreteTransferFunction<2>;
using FluidFilter = DiscreteTransferFunction<8>;
using ArxFilter = DiscreteTransferFunction<10>;

/// G(z) = g z / ((z - p1)(z - p2)) = g z^-1 / (1 - (p1 + p2) z^-1 + p1 p2 z^-2).
ValveFilter makeValveFilter(const ValveDynamicsConfig& config);

/// D(z) of FluidDynamicsConfig multiplied out to powers of z^-1 (order 8 with 2 delay poles;
/// lower total orders are padded with zeros).
/// @throws std::invalid_argument if the configured order exceeds 8.
FluidFilter makeFluidFilter(const FluidDynamicsConfig& config);

/// The tenth-order ARX model of eq. 2.14 (valve current to force, piston at mid-stroke, 5 kHz) in
/// the sign reading of the model sheet, B(z)/A(z) with b1 = b2 = 0, as printed (unnormalised).
ArxFilter makeArxModel();

/// The ARX model scaled to the DC gain of G(z): the alternative linear part that replaces
/// G(z) (and, with F = D(1) F~, D(z)) when AsBuiltEffectsConfig::arxLinearPart is on.
ArxFilter makeArxValveFilter(const ValveDynamicsConfig& valve);

/// Controllable-canonical state-space realisation of the lead-lag C(s):
/// x' = A x + B e, y = Cx x + D e, with x = (x1, x2), A = [0 1; -a0 -a1], B = (0, 1).
struct LeadLagRealisation {
  double a0 = 0.0, a1 = 0.0;  ///< monic denominator s^2 + a1 s + a0
  double c0 = 0.0, c1 = 0.0;  ///< output row on (x1, x2)
  double d = 0.0;             ///< direct feedthrough (high-frequency gain)

  /// C(j 2 pi f) of the realisation.
  std::complex<double> response(double frequencyHz) const;
};

/// Realises C(s) = K (tz1 s + 1)(tz2 s + 1) / ((tp1 s + 1)(tp2 s + 1)) of ControllerConfig.
LeadLagRealisation makeLeadLag(const ControllerConfig& config);

/// Load-cell deflection per force, S(j 2 pi f) = 1 / (m s^2 + b_s s + k_s) (m/N), eq. 2.12.
std::complex<double> loadCellResponse(const MechanicsConfig& config, double frequencyHz);

}  // namespace rigbench::sim
