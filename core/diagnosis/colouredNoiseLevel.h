#pragma once
/// @file colouredNoiseLevel.h
/// The marginal level of a measurement noise that may be slightly coloured (a first-order
/// autoregressive sequence, e.g. an LVDT's demodulator filter), from the data alone.
///
/// noiseFloorSigma (fitMetrics.h) assumes white noise: it reads the noise through its third
/// difference, which sees mostly the high frequencies, and so reads an AR(1) noise of pole a at
/// sqrt((20 - 30 a + 12 a^2 - 2 a^3) / 20) of its marginal level (0.66 at a = 0.45). The level of
/// a white-noise model that is to reproduce a coloured noise's variance is its marginal level.

#include <vector>

namespace rigbench::diagnosis {

/// Largest AR(1) pole colouredNoiseLevel accepts by default. Above it the third difference sees
/// too little of the noise (its variance gain falls from 20 at a = 0 to 4.2 at 0.7 and 1.3 at
/// 0.9), and a little low-frequency signal left in the differences would read as a large level.
inline constexpr double kMaxNoisePole = 0.7;

struct ColouredNoiseLevel {
  double sigma = 0.0;     ///< marginal standard deviation, in the signal's unit, >= 0
  double pole = 0.0;      ///< fitted AR(1) pole a in [0, maxPole] (0: white, or not estimated)
  double white = 0.0;     ///< noiseFloorSigma(signal), the white-noise reading
  bool coloured = false;  ///< the pole was estimated (see colouredNoiseLevel)
};

/// The marginal standard deviation of the noise of a sampled signal under an AR(1) model
/// n_t = a n_{t-1} + e_t, 0 <= a <= maxPole. From the third difference u of the signal (the
/// smooth part of the signal cancels, as in noiseFloorSigma), centred on its median and clipped
/// at 5 robust standard deviations (spikes, steps of the signal): its lag-1 and lag-2
/// autocorrelations, matched to those of the third difference of an AR(1) sequence (least
/// squares over a grid of a, step 0.005), give a; its variance divided by that sequence's
/// variance gain g0(a) = 20 - 30 a + 12 a^2 - 2 a^3 gives sigma^2. For white noise a is about 0
/// and sigma equals noiseFloorSigma within the sampling error.
///
/// When the signal is quantised (quantisationStep(signal) = q > 0) and the white reading is not
/// above q, the quantiser is not dithered: its error is a sawtooth, not a noise, and its
/// correlation would read as a pole. The white reading is returned then, unchanged
/// (`coloured` false). Non-finite samples are skipped (differences only over runs of 4 finite
/// samples). Assumes equally spaced samples.
/// @throws std::invalid_argument as noiseFloorSigma (fewer than 8 differences), or for a
///         maxPole outside [0, 0.95].
ColouredNoiseLevel colouredNoiseLevel(const std::vector<double>& signal,
                                      double maxPole = kMaxNoisePole);

}  // namespace rigbench::diagnosis
