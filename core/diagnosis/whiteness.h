#pragma once
/// @file whiteness.h
/// Is a residual white? Its normalised autocorrelation, the share of lags outside the 95 % band
/// of a white sequence, and the Ljung-Box portmanteau test.
///
/// Non-finite samples (NaN) are left out: the mean and the lag products use only the samples (and
/// the pairs) where the values are finite; N counts the finite samples.

#include <cstddef>
#include <vector>

namespace rigbench::diagnosis {

/// The whiteness of one residual.
struct WhitenessResult {
  /// r[k] for k = 0 .. maxLag: r[k] = sum_i (e_i - m)(e_{i+k} - m) / sum_i (e_i - m)^2 (the biased
  /// estimator, so |r[k]| <= 1 and r[0] = 1); m the mean of the finite samples.
  std::vector<double> autocorrelation;
  int maxLag = 0;                ///< L, the largest lag examined (>= 1)
  std::size_t samples = 0;       ///< N, finite samples
  double band = 0.0;             ///< 1.96 / sqrt(N): 95 % band of r[k], k >= 1, of a white sequence
  double fractionOutside = 0.0;  ///< share of the lags 1..L with |r[k]| > band, in [0, 1]
  /// Ljung-Box Q = N (N + 2) sum_{k=1..L} r[k]^2 / (N - k); chi-square with `degreesOfFreedom`
  /// degrees of freedom for a white sequence.
  double ljungBoxQ = 0.0;
  int degreesOfFreedom = 0;  ///< L minus the fitted parameters the caller declared, >= 1
  double pValue = 1.0;       ///< P(chi2(dof) >= Q): small means "not white"

  /// White at significance alpha (in (0, 1), e.g. 0.05): the Ljung-Box test does not reject.
  bool isWhite(double alpha = 0.05) const { return pValue >= alpha; }
};

/// A default largest lag for N samples: min(20, N / 5), at least 1 (Box-Jenkins' rule of thumb;
/// enough lags to see a mode of a few tens of Hz at 1 kHz, few enough to keep the test's power).
int defaultWhitenessLag(std::size_t samples);

/// Whiteness of `residual` up to lag `maxLag`.
/// @param fittedParameters parameters fitted to produce the residual (ARMA orders in the classic
///        use), subtracted from the degrees of freedom; 0 for an output-error residual.
/// @throws std::invalid_argument if maxLag < 1, fittedParameters < 0, maxLag - fittedParameters
///         < 1, fewer than maxLag + 2 finite samples, or a residual that is constant.
WhitenessResult whiteness(const std::vector<double>& residual, int maxLag,
                          int fittedParameters = 0);

/// Upper tail P(chi2(dof) >= x) of the chi-square distribution (Boost.Math); 1 for x <= 0.
/// @throws std::invalid_argument if dof <= 0 or x is NaN.
double chiSquareUpperTail(double x, double dof);

}  // namespace rigbench::diagnosis
