#pragma once
/// @file frequencyAnalysis.h
/// Stability margins, bandwidths and peaks of a loop L (continuous or discrete) under unity
/// negative feedback: S = 1/(1 + L), T = L/(1 + L). Definitions in docs/lti.md.

#include <complex>
#include <vector>

#include "core/lti/transferFunction.h"

namespace rigbench::lti {

/// One crossing of the phase through -180 deg (mod 360).
struct GainMarginPoint {
  double gain;              ///< 1 / |L| there (linear)
  double gainDb;            ///< 20 log10(gain)
  double frequencyRadPerS;  ///< [rad/s]
  bool lower;               ///< gain < 1: the loop goes unstable if its gain is REDUCED by it
};

struct Margins {
  /// Binding gain margin (the crossing whose margin is closest to 1 in dB, as MATLAB/Octave
  /// margin() report it); +inf when the phase never crosses -180 deg.
  double gainMargin;
  double gainMarginDb;
  double phaseCrossoverRadPerS;                 ///< [rad/s], NaN if none
  bool gainMarginIsLower;                       ///< see GainMarginPoint::lower
  std::vector<GainMarginPoint> allGainMargins;  ///< every crossing, by increasing frequency
  /// Smallest phase margin over all |L| = 1 crossings, in (-180, 180]; +inf if none.
  double phaseMarginDeg;
  double gainCrossoverRadPerS;  ///< [rad/s] of that crossing, NaN if none
};

/// Search range and density of the frequency grid; refined crossings are exact to ~1e-12.
struct FrequencyGrid {
  double minRadPerS = 1e-4;  ///< extended down if the loop has slower roots
  double maxRadPerS = 1e5;   ///< extended up for faster roots; capped at pi/T for discrete loops
  int pointsPerDecade = 200;
};

/// @throws std::invalid_argument for a bad grid.
Margins margins(const TransferFunction& loop, const FrequencyGrid& grid = {});

/// Phase of L(jw) (or L(exp(jwT))) in degrees, continuous in w: the sum of the angles of its
/// zero and pole factors, so a double integrator starts at -180 deg.
double unwrappedPhaseDeg(const TransferFunction& loop, double omegaRadPerS);

std::complex<double> sensitivity(const TransferFunction& loop, double omegaRadPerS);
std::complex<double> complementary(const TransferFunction& loop, double omegaRadPerS);

/// -3 dB closed-loop bandwidth: the first frequency at which |T| drops below |T(0)| / sqrt(2)
/// (MATLAB/Octave bandwidth() of T). +inf if it never does (within the grid), NaN if T(0) = 0.
double closedLoopBandwidth(const TransferFunction& loop, const FrequencyGrid& grid = {});
/// The first frequency at which |S| rises to 1/sqrt(2) (+inf if never).
double sensitivityBandwidth(const TransferFunction& loop, const FrequencyGrid& grid = {});

struct Peak {
  double value;
  double frequencyRadPerS;  ///< [rad/s]; +inf when the supremum is approached as w -> inf
};

/// Ms = sup |S(jw)|.
Peak sensitivityPeak(const TransferFunction& loop, const FrequencyGrid& grid = {});
/// Mt = sup |T(jw)|.
Peak complementaryPeak(const TransferFunction& loop, const FrequencyGrid& grid = {});

}  // namespace rigbench::lti
