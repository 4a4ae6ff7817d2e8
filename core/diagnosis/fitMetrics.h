#pragma once
/// @file fitMetrics.h
/// How well a simulated signal fits a measured one, and how far any fit can go: the white
/// measurement noise of a sampled signal, estimated from the data alone.
///
/// Non-finite samples (NaN: "not recorded" in a rig log) are skipped, never propagated.

#include <vector>

namespace rigbench::diagnosis {

/// NRMSE = ||y - yhat||_2 / ||y - mean(y)||_2 over the samples where both are finite (the mean is
/// taken over those samples too). 0 is a perfect fit, 1 is no better than the constant mean(y).
/// Dimensionless, >= 0, unbounded above.
/// @throws std::invalid_argument for different sizes, fewer than 2 finite pairs, or a constant y
///         (over the finite pairs).
double normalisedRmsError(const std::vector<double>& measured,
                          const std::vector<double>& simulated);

/// 100 (1 - NRMSE), the "fit %" of system identification (MATLAB's `compare`): 100 is a perfect
/// fit, 0 the mean, negative worse than the mean.
/// @throws as normalisedRmsError.
double fitPercent(const std::vector<double>& measured, const std::vector<double>& simulated);

/// Order k of the difference noiseFloorSigma takes. 3: a 3rd difference annihilates quadratics
/// exactly and attenuates a 10 Hz component at 1 kHz sampling by (2 sin(pi 10/1000))^3 = 2.5e-4
/// while it amplifies white noise by sqrt(20) = 4.5; and on a 12-bit quantised signal that moves
/// by more than about 0.3 step per sample its estimate stays within 0.8 to 1.15 times
/// sqrt(sigma^2 + q^2/12) (2nd and 4th differences range 0 to 2.1 times: their MAD of a
/// lattice-valued difference jumps between 0 and a whole step).
inline constexpr int kNoiseFloorDifferenceOrder = 3;

/// Standard deviation of the white measurement noise of a sampled signal, estimated from the data
/// alone, in the signal's unit: sigma = MAD(d) / (Phi^-1(3/4) sqrt(C(2k, k))), with
/// d the k-th difference (k = kNoiseFloorDifferenceOrder, only over runs of k + 1 consecutive
/// finite samples), MAD the median absolute deviation about the median, Phi^-1(3/4) = 0.67449 the
/// MAD of a unit Gaussian and C(2k, k) = 20 the white-noise variance gain of the k-th difference.
/// Insensitive to the smooth part of the signal (a polynomial of degree < k gives exactly 0, of
/// degree k a constant, which the median removes) and to the quantisation steps of a slow signal
/// (most differences are exactly 0, so is the median). On a quantised signal that moves faster
/// than that, the quantisation error is white-like and counts in the estimate (about
/// sqrt(sigma^2 + q^2/12)); with sigma = 0 it stays below the largest rounding error q/2 (tested
/// on 12-bit sines of 0.02 to 5 Hz at 1 kHz).
/// Assumes the samples are equally spaced; the result is >= 0.
/// @throws std::invalid_argument if fewer than 8 differences can be formed (a signal shorter than
///         k + 8 finite consecutive samples, in total).
double noiseFloorSigma(const std::vector<double>& signal);

}  // namespace rigbench::diagnosis
