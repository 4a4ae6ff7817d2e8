#pragma once
/// @file measuredResponse.h
/// Figures read off a measured frequency response (the H1 estimate with coherence of
/// core/diagnosis/spectralEstimates.h): bandwidth, and the stability margins of the loop behind a
/// measured closed loop. Only bins whose coherence reaches `minCoherence` are read; between two
/// such neighbouring bins, crossings are interpolated linearly in log frequency.

#include <complex>
#include <cstddef>
#include <vector>

#include "core/diagnosis/spectralEstimates.h"

namespace rigbench::identification {

/// Input density below this share of the largest marks a bin as not excited: with a periodic
/// excitation (a multisine over whole periods) the coherence of a noise-free record is 1 on every
/// bin, excited or not, so coherence alone cannot tell.
inline constexpr double kExcitedInputShare = 1e-6;

/// Bins of `estimate` with frequency > 0, input density >= kExcitedInputShare times the largest,
/// and coherence >= minCoherence, ascending.
std::vector<std::size_t> coherentBins(const diagnosis::FrequencyResponseEstimate& estimate,
                                      double minCoherence);

/// First frequency above referenceHz where |H| falls attenuationDb below |H| at the coherent bin
/// nearest referenceHz [Hz]. +inf if it never does over the coherent bins; NaN if fewer than two
/// coherent bins.
double measuredBandwidthHz(const diagnosis::FrequencyResponseEstimate& estimate,
                           double attenuationDb, double referenceHz, double minCoherence = 0.9);

/// Margins of a loop L read off its sampled response.
struct MeasuredMargins {
  double gainCrossoverHz;  ///< first |L| = 1 crossing downwards [Hz]; NaN if none
  double phaseMarginDeg;   ///< 180 + arg L there [deg]; +inf if no crossing
  /// first crossing of the phase through -180 deg at or above the gain crossover; NaN if none
  double phaseCrossoverHz;
  double gainMarginDb;  ///< -20 log10 |L| there [dB]; +inf if no crossing
};

/// Margins of the sampled loop response `loop` at ascending frequencies `frequencyHz`, its phase
/// taken in (-360, 0] (a lagging loop: integrators, lags and delays, up to -360 deg).
/// @throws std::invalid_argument for different lengths or fewer than two points.
MeasuredMargins loopMargins(const std::vector<double>& frequencyHz,
                            const std::vector<std::complex<double>>& loop);

/// Loop L = T / (1 - T) behind a unity-feedback closed loop T measured from reference to output,
/// over its coherent bins, and its margins.
struct LoopFromClosedLoop {
  std::vector<double> frequencyHz;
  std::vector<std::complex<double>> loop;
  MeasuredMargins margins;
};
/// @throws std::invalid_argument if fewer than two bins are coherent.
LoopFromClosedLoop loopFromClosedLoop(const diagnosis::FrequencyResponseEstimate& closedLoop,
                                      double minCoherence = 0.9);

}  // namespace rigbench::identification
