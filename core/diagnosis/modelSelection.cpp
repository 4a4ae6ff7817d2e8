#include "core/diagnosis/modelSelection.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

#include <boost/math/distributions/binomial.hpp>

#include "core/common/validation.h"
#include "core/diagnosis/whiteness.h"

namespace rigbench::diagnosis {
namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

double effectiveSampleCount(const std::vector<double>& residual, int maxLag) {
  if (maxLag < 1) {
    std::ostringstream out;
    out << "effectiveSampleCount: maxLag = " << maxLag << ": must be >= 1";
    throw std::invalid_argument(out.str());
  }
  std::size_t finite = 0;
  for (double v : residual) finite += std::isfinite(v) ? 1 : 0;
  // No more lags than the sequence can support; whiteness() refuses fewer than maxLag + 2.
  const int lags = std::max(1, std::min(maxLag, static_cast<int>(finite) - 2));
  const WhitenessResult w = whiteness(residual, lags);
  const double n = static_cast<double>(w.samples);
  double sum = 0.0;
  for (int k = 1; k <= lags; ++k) {
    const double rk = w.autocorrelation[static_cast<std::size_t>(k)];
    if (!(rk > 0.0)) break;
    sum += (1.0 - k / n) * rk;
  }
  return std::clamp(n / (1.0 + 2.0 * sum), 1.0, n);
}

InformationCriterion informationCriterion(const std::vector<ChannelFitTerm>& channels,
                                          int parameters) {
  if (channels.empty()) throw std::invalid_argument("informationCriterion: no channels");
  if (parameters < 0) {
    std::ostringstream out;
    out << "informationCriterion: parameters = " << parameters << ": must be >= 0";
    throw std::invalid_argument(out.str());
  }
  InformationCriterion ic;
  ic.parameters = parameters;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const ChannelFitTerm& term = channels[c];
    if (!(term.meanSquaredError > 0.0) || !std::isfinite(term.meanSquaredError) ||
        !(term.effectiveSamples > 0.0) || !std::isfinite(term.effectiveSamples)) {
      std::ostringstream out;
      out << "informationCriterion: channel " << c
          << " has meanSquaredError = " << term.meanSquaredError
          << " and effectiveSamples = " << term.effectiveSamples << ": both must be finite and > 0";
      throw std::invalid_argument(out.str());
    }
    ic.logLikelihoodTerm += term.effectiveSamples * std::log(term.meanSquaredError);
    ic.effectiveSamples += term.effectiveSamples;
  }
  const double k = parameters;
  const double n = ic.effectiveSamples;
  ic.aic = ic.logLikelihoodTerm + 2.0 * k;
  ic.aicc = n > k + 1.0 ? ic.aic + 2.0 * k * (k + 1.0) / (n - k - 1.0)
                        : std::numeric_limits<double>::infinity();
  ic.bic = ic.logLikelihoodTerm + k * std::log(n);
  return ic;
}

std::vector<double> akaikeWeights(const std::vector<double>& criteria) {
  if (criteria.empty()) throw std::invalid_argument("akaikeWeights: no models");
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < criteria.size(); ++i) {
    if (std::isnan(criteria[i])) {
      std::ostringstream out;
      out << "akaikeWeights: criterion " << i << " is NaN";
      throw std::invalid_argument(out.str());
    }
    best = std::min(best, criteria[i]);
  }
  std::vector<double> w(criteria.size(), 0.0);
  if (std::isinf(best)) {  // every model infinitely bad (or -inf): share equally among the best
    double count = 0.0;
    for (double c : criteria) count += (c == best) ? 1.0 : 0.0;
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = criteria[i] == best ? 1.0 / count : 0.0;
    return w;
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    w[i] = std::exp(-0.5 * (criteria[i] - best));
    sum += w[i];
  }
  for (double& v : w) v /= sum;
  return w;
}

bool PairedComparisonOptions::isValid(std::string* error) const {
  Validator v("PairedComparisonOptions");
  v.require(minimumRelativeImprovement >= 0.0 && minimumRelativeImprovement < 1.0,
            "minimumRelativeImprovement", minimumRelativeImprovement, "must lie in [0, 1)");
  v.require(confidenceLevel > 0.0 && confidenceLevel < 1.0, "confidenceLevel", confidenceLevel,
            "must lie in (0, 1)");
  v.require(bootstrapResamples >= 100, "bootstrapResamples", bootstrapResamples, "must be >= 100");
  return v.report(error);
}

PairedComparison comparePaired(const std::vector<double>& before, const std::vector<double>& after,
                               const PairedComparisonOptions& options) {
  std::string error;
  if (!options.isValid(&error)) throw std::invalid_argument(error);
  if (before.size() != after.size() || before.empty()) {
    std::ostringstream out;
    out << "comparePaired: " << before.size() << " NRMSEs before and " << after.size()
        << " after: they must be paired, one of each per run, at least one run";
    throw std::invalid_argument(out.str());
  }
  PairedComparison result;
  result.runs = before.size();
  std::vector<double> d(before.size());
  double sumBefore = 0.0;
  double sumAfter = 0.0;
  std::size_t ties = 0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (!(before[i] > 0.0) || !std::isfinite(before[i]) || !(after[i] >= 0.0) ||
        !std::isfinite(after[i])) {
      std::ostringstream out;
      out << "comparePaired: run " << i << " has NRMSE before = " << before[i]
          << " and after = " << after[i] << ": before must be finite and > 0, after >= 0";
      throw std::invalid_argument(out.str());
    }
    d[i] = 1.0 - after[i] / before[i];
    sumBefore += before[i];
    sumAfter += after[i];
    if (d[i] > options.minimumRelativeImprovement) ++result.improved;
    if (d[i] < 0.0) ++result.worsened;
    if (after[i] == before[i]) ++ties;
  }
  const double n = static_cast<double>(result.runs);
  result.shareImproved = static_cast<double>(result.improved) / n;
  result.shrink = 1.0 - sumAfter / sumBefore;
  result.medianShrink = median(d);
  double mean = 0.0;
  for (double v : d) mean += v / n;
  result.meanShrink = mean;

  const std::size_t trials = result.runs - ties;
  if (trials > 0 && result.improved > 0) {
    const boost::math::binomial_distribution<double> binomial(static_cast<double>(trials), 0.5);
    // P(X >= improved) = 1 - P(X <= improved - 1).
    const double successes = static_cast<double>(std::min(result.improved, trials));
    result.signTestPValue = boost::math::cdf(boost::math::complement(binomial, successes - 1.0));
  }

  std::mt19937_64 rng(options.seed);
  std::uniform_int_distribution<std::size_t> pick(0, result.runs - 1);
  std::vector<double> means(static_cast<std::size_t>(options.bootstrapResamples));
  std::size_t positive = 0;
  for (double& m : means) {
    double s = 0.0;
    for (std::size_t j = 0; j < result.runs; ++j) s += d[pick(rng)];
    m = s / n;
    if (m > 0.0) ++positive;
  }
  std::sort(means.begin(), means.end());
  const double tail = 0.5 * (1.0 - options.confidenceLevel);
  const auto at = [&](double p) {
    const auto index =
        static_cast<std::size_t>(std::lround(p * static_cast<double>(means.size() - 1)));
    return means[index];
  };
  result.bootstrapLow = at(tail);
  result.bootstrapHigh = at(1.0 - tail);
  result.probabilityImproved = static_cast<double>(positive) / static_cast<double>(means.size());
  return result;
}

}  // namespace rigbench::diagnosis
