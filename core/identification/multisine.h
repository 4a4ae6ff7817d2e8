#pragma once
/// @file multisine.h
/// Periodic multisine excitation: equal-amplitude sines on every DFT bin of one period inside a
/// frequency band, Schroeder phases (low crest factor), scaled to a peak amplitude. A whole number
/// of periods analysed with a segment of one period puts all the power on the excited bins.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace rigbench::identification {

struct MultisineOptions {
  double sampleRateHz = 1000.0;      ///< fs [Hz], > 0
  std::size_t periodSamples = 1024;  ///< P samples per period, >= 8
  double minHz = 1.0;                ///< lowest excited frequency [Hz], > 0
  double maxHz = 100.0;              ///< highest [Hz], in [minHz, fs / 2)
  double peakAmplitude = 1.0;        ///< largest |u| over a period (signal unit), > 0
  /// 0: Schroeder phases. Otherwise the seed of phases drawn uniformly in [0, 2 pi): a random-phase
  /// multisine, one realisation of many whose average response is the best linear approximation
  /// of a nonlinear plant (its distortions then show as lost coherence instead of as a biased,
  /// ragged response).
  std::uint64_t randomPhaseSeed = 0;

  /// At least one bin k fs / P must lie in [minHz, maxHz]. Never throws.
  bool isValid(std::string* error) const;
};

struct Multisine {
  std::vector<double> period;         ///< one period, P samples, max |u| = peakAmplitude
  std::vector<std::size_t> bins;      ///< excited DFT bins k (frequency k fs / P)
  std::vector<double> frequenciesHz;  ///< k fs / P for each excited bin
  std::vector<double> phases;         ///< phi of each excited bin [rad]
  double scale = 0.0;                 ///< c: the amplitude of each sine
};

/// The multisine as a function of continuous time t [s] (period P / fs) and its first two
/// derivatives, u(t) = c sum cos(2 pi f_k t + phi_k): equal to period[n] at t = n / fs.
struct MultisineSample {
  double value = 0.0;
  double rate = 0.0;          ///< du/dt [unit/s]
  double acceleration = 0.0;  ///< d2u/dt2 [unit/s^2]
};
MultisineSample multisineAt(const Multisine& m, double t);

/// u[n] = c sum_k cos(2 pi k n / P + phi_k), phi_k = -pi k (k - 1) / K over the K excited bins
/// (Schroeder) or random (randomPhaseSeed != 0), c chosen so that max |u| = peakAmplitude.
/// @throws std::invalid_argument if !options.isValid().
Multisine makeMultisine(const MultisineOptions& options);

/// `periods` whole periods of `m` one after the other.
std::vector<double> repeatPeriods(const Multisine& m, std::size_t periods);

}  // namespace rigbench::identification
