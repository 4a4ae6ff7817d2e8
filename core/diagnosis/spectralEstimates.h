#pragma once
/// @file spectralEstimates.h
/// Averaged-periodogram (Welch) estimates by FFTW: the power spectral density of a signal, the
/// cross spectrum of two, and the H1 frequency-response estimate with its magnitude-squared
/// coherence.
///
/// Conventions: segments of `segmentLength` samples, Hann window by default (periodic, w[n] = 0.5 -
/// 0.5 cos(2 pi n / M)), `overlap` between segments (0.5 by default), each segment's mean removed;
/// one-sided densities on the M/2 + 1 frequencies k fs / M (k = 0 .. M/2), in unit^2/Hz, bins 1 ..
/// M/2 - 1 doubled so that sum_k S[k] df = the windowed power (Parseval). A segment that contains a
/// non-finite sample is left out. Thread-safe (FFTW's planner is serialised internally).

#include <complex>
#include <cstddef>
#include <string>
#include <vector>

namespace rigbench::diagnosis {

/// Window applied to each segment.
enum class SpectralWindow {
  Hann,  ///< the default: for random or non-periodic signals
  /// No window: for a periodic excitation (a multisine) whose period is the segment length, where
  /// each segment holds whole periods and there is no leakage to window away (with 0 overlap,
  /// each segment is exactly one period's DFT).
  Rectangular,
};

/// How a Welch estimate cuts and windows the signal.
struct WelchOptions {
  double sampleRateHz = 1000.0;      ///< fs [Hz], > 0
  std::size_t segmentLength = 1024;  ///< M samples per segment, even, >= 8
  double overlap = 0.5;              ///< share of a segment shared with the next, in [0, 0.95]
  SpectralWindow window = SpectralWindow::Hann;

  bool isValid(std::string* error) const;
};

/// Segment length for n samples: the largest power of two <= n / 4.5, so that a 50 % overlap
/// gives at least 8 segments (about 16 degrees of freedom per bin), clamped to [16, 4096]; n >= 16.
/// @throws std::invalid_argument if n < 16.
std::size_t defaultSegmentLength(std::size_t samples);

/// One-sided power spectral density.
struct PowerSpectrum {
  std::vector<double> frequencyHz;  ///< k fs / M, k = 0 .. M/2
  std::vector<double> density;      ///< [unit^2/Hz], >= 0, one per frequency
  double resolutionHz = 0.0;        ///< df = fs / M
  std::size_t segments = 0;         ///< segments averaged (>= 1)
};

/// One-sided cross spectrum S_xy = 2 E[conj(X) Y] / (fs sum w^2) (bins 0 and M/2 not doubled).
struct CrossSpectrum {
  std::vector<double> frequencyHz;
  std::vector<std::complex<double>> density;  ///< [unit_x unit_y / Hz]
  double resolutionHz = 0.0;
  std::size_t segments = 0;
};

/// H1 estimate of the frequency response from u to y: H = S_uy / S_uu, and the magnitude-squared
/// coherence C = |S_uy|^2 / (S_uu S_yy) in [0, 1] (1: y is a linear, noise-free response to u).
/// Where S_uu = 0 (no excitation) H is 0 and C is 0.
struct FrequencyResponseEstimate {
  std::vector<double> frequencyHz;
  std::vector<std::complex<double>> response;  ///< [unit_y / unit_u]
  std::vector<double> coherence;               ///< in [0, 1]
  std::vector<double> inputDensity;            ///< S_uu [unit_u^2/Hz]
  double resolutionHz = 0.0;
  std::size_t segments = 0;
};

/// Welch PSD of x.
/// @throws std::invalid_argument if !options.isValid() or no segment of finite samples fits.
PowerSpectrum welchPowerSpectrum(const std::vector<double>& x, const WelchOptions& options);

/// Welch cross spectrum of x and y (the same length; a segment is used when both are finite).
/// @throws std::invalid_argument as welchPowerSpectrum, or for different lengths.
CrossSpectrum welchCrossSpectrum(const std::vector<double>& x, const std::vector<double>& y,
                                 const WelchOptions& options);

/// H1 frequency response and coherence from input u to output y.
/// @throws as welchCrossSpectrum.
FrequencyResponseEstimate estimateFrequencyResponse(const std::vector<double>& u,
                                                    const std::vector<double>& y,
                                                    const WelchOptions& options);

}  // namespace rigbench::diagnosis
