#pragma once
/// @file modelSelection.h
/// Choosing between candidate models fitted by output-error simulation: an information criterion
/// that charges for parameters, with the residual's effective number of independent samples, and
/// a paired comparison of held-out NRMSEs across runs that gives the verdict its confidence.

#include <cstdint>
#include <string>
#include <vector>

namespace rigbench::diagnosis {

/// Effective number of independent samples of a residual: N_eff = N / (1 + 2 sum_{k=1..K}
/// (1 - k/N) r[k]), r the residual's normalised autocorrelation (whiteness.h) and K the lag before
/// the first r[k] <= 0 (at most maxLag; Geyer's initial positive sequence, simplified). An
/// output-error residual is smooth, so its N samples carry far fewer than N independent pieces of
/// information; counting all N would make every extra parameter look worth its price.
/// In [1, N]; white noise gives about N, an AR(1) residual with pole a about N (1 - a) / (1 + a).
/// @throws std::invalid_argument as whiteness() (maxLag < 1, too few samples, a constant residual).
double effectiveSampleCount(const std::vector<double>& residual, int maxLag = 200);

/// One channel's contribution to a criterion.
struct ChannelFitTerm {
  double meanSquaredError = 0.0;  ///< V_c = sum e^2 / N_c over the channel's samples, > 0, in
                                  ///  the channel's unit^2 (the unit cancels in differences)
  double effectiveSamples = 0.0;  ///< N_eff,c (effectiveSampleCount), > 0
};

/// Gaussian output-error information criteria, channels independent:
///   -2 log L = sum_c N_eff,c ln V_c (+ a constant equal for all models on the same data),
///   AIC  = -2 log L + 2 k,
///   AICc = AIC + 2 k (k + 1) / (N - k - 1)   (N = sum_c N_eff,c; +inf when N <= k + 1),
///   BIC  = -2 log L + k ln N.
/// k counts the fitted parameters (of the effect and of any nominal refit). Only differences
/// between models fitted to the same runs and channels mean anything; smaller is better.
struct InformationCriterion {
  double logLikelihoodTerm = 0.0;  ///< sum_c N_eff,c ln V_c
  double aic = 0.0;
  double aicc = 0.0;
  double bic = 0.0;
  double effectiveSamples = 0.0;  ///< N
  int parameters = 0;             ///< k
};

/// @throws std::invalid_argument for no channels, a V_c or N_eff,c that is not finite and > 0, or
///         parameters < 0 (naming the channel index and value).
InformationCriterion informationCriterion(const std::vector<ChannelFitTerm>& channels,
                                          int parameters);

/// Akaike weights of models with criteria c_i (any of AIC, AICc, BIC, the same for all):
/// w_i = exp(-(c_i - min c) / 2) / sum_j exp(-(c_j - min c) / 2); sum to 1. The relative
/// likelihood of each model being the best of the set.
/// @throws std::invalid_argument if empty or any criterion is NaN (+inf gives weight 0).
std::vector<double> akaikeWeights(const std::vector<double>& criteria);

/// How a paired comparison counts and resamples.
struct PairedComparisonOptions {
  /// A run counts as improved when after < (1 - minimumRelativeImprovement) before; in [0, 1).
  double minimumRelativeImprovement = 0.0;
  double confidenceLevel = 0.95;  ///< of the bootstrap interval, in (0, 1)
  int bootstrapResamples = 2000;  ///< >= 100
  std::uint64_t seed = 1;         ///< of the bootstrap's generator (results are reproducible)

  bool isValid(std::string* error) const;
};

/// Paired comparison of per-run held-out NRMSEs before (nominal) and after (a candidate).
/// d_i = 1 - after_i / before_i is run i's relative improvement (shrink).
struct PairedComparison {
  std::size_t runs = 0;
  std::size_t improved = 0;    ///< runs with d_i > minimumRelativeImprovement
  std::size_t worsened = 0;    ///< runs with d_i < 0
  double shareImproved = 0.0;  ///< improved / runs
  double shrink = 0.0;         ///< 1 - sum after / sum before (the pooled shrink)
  double medianShrink = 0.0;   ///< median of d_i
  double meanShrink = 0.0;     ///< mean of d_i
  /// One-sided sign test: P(X >= improved), X ~ Binomial(runs without a tie, 1/2), ties
  /// (after == before) left out. With n runs the smallest possible value is 2^-n (0.0625 for 4).
  double signTestPValue = 1.0;
  double bootstrapLow = 0.0;  ///< percentile bootstrap interval of meanShrink at confidenceLevel
  double bootstrapHigh = 0.0;
  /// Share of bootstrap resamples whose mean d is > 0: a confidence in [0, 1] that the candidate
  /// improves held-out runs drawn like these. Crude for a handful of runs: it cannot see beyond
  /// the runs it has (all runs improved gives 1).
  double probabilityImproved = 0.0;
};

/// @throws std::invalid_argument for different lengths, no runs, a before_i that is not finite
///         and > 0 or an after_i not finite and >= 0 (naming the run index), or invalid options.
PairedComparison comparePaired(const std::vector<double>& before, const std::vector<double>& after,
                               const PairedComparisonOptions& options = {});

}  // namespace rigbench::diagnosis
