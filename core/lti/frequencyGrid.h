#pragma once
/// @file frequencyGrid.h
/// Internal helpers of the frequency analyses: the logarithmic search grid and 1-D root and
/// maximum refinement. Not part of the public API.

#include <complex>
#include <functional>
#include <vector>

#include "core/lti/frequencyAnalysis.h"

namespace rigbench::lti::detail {

/// Log-spaced frequencies covering grid's range, widened to 1e-3..1e3 times the loop's root
/// frequencies, capped at pi/T for discrete loops (pi/T is then the last point).
std::vector<double> searchGrid(const TransferFunction& loop, const FrequencyGrid& grid);

/// s = j w or z = exp(j w T).
std::complex<double> pointOnBoundary(const TransferFunction& tf, double omegaRadPerS);

/// A root of f in [a, b] (f(a), f(b) of opposite signs), by bisection in log w to ~1e-15 relative.
double bisectLog(const std::function<double(double)>& f, double a, double b);

/// The maximiser of f on [a, b] by golden-section search in log w (f unimodal there).
double maximiseLog(const std::function<double(double)>& f, double a, double b);

}  // namespace rigbench::lti::detail
