#pragma once
/// @file measurementFloor.h
/// The floor below which no model can fit a measured channel: its white noise and, for a signal
/// read through an A/D converter or printed with few digits, its quantisation.

#include <vector>

namespace rigbench::diagnosis {

/// The quantisation step q of a signal whose values lie on a lattice (a 12-bit LVDT, a load cell,
/// a log printed with few digits), 0 when they do not. q is the smallest nonzero step between
/// consecutive finite samples, accepted when at least 90 % of the nonzero steps are integer
/// multiples of it (within 0.01 q) and there are at least 10 of them; in the signal's unit, >= 0.
/// Never throws (a signal too short or without steps gives 0).
double quantisationStep(const std::vector<double>& signal);

/// Standard deviation of the measurement error of a channel, in its unit: the larger of
/// noiseFloorSigma(signal) (white noise, fitMetrics.h) and q / sqrt(12), the error of rounding to
/// the step q = quantisationStep(signal). The max, not the root sum of squares: on a moving
/// quantised signal noiseFloorSigma already holds the rounding error; on a slow one it reads 0
/// and the step's q / sqrt(12) is what is left.
/// @throws std::invalid_argument as noiseFloorSigma (fewer than 8 differences).
double measurementFloorSigma(const std::vector<double>& signal);

}  // namespace rigbench::diagnosis
