#include "core/diagnosis/localisation.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "core/common/validation.h"
#include "core/diagnosis/fitMetrics.h"
#include "core/diagnosis/measurementFloor.h"
#include "core/diagnosis/modelSelection.h"

namespace rigbench::diagnosis {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The p-th quantile (p in [0, 1]) of the finite values, NaN if there are none.
double quantile(const std::vector<double>& values, double p) {
  std::vector<double> finite;
  finite.reserve(values.size());
  for (double v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.empty()) return kNaN;
  const auto index =
      static_cast<std::size_t>(std::lround(p * static_cast<double>(finite.size() - 1)));
  std::nth_element(finite.begin(), finite.begin() + static_cast<std::ptrdiff_t>(index),
                   finite.end());
  return finite[index];
}

std::vector<double> absolute(const std::vector<double>& v) {
  std::vector<double> a(v.size());
  std::transform(v.begin(), v.end(), a.begin(), [](double x) { return std::abs(x); });
  return a;
}

// Least-squares slope of x over a centred window of 2h + 1 samples (truncated symmetrically at
// the ends) [unit of x per s]; NaN where the window holds a missing sample.
std::vector<double> leastSquaresSlope(const std::vector<double>& x, std::size_t h, double dt) {
  const std::size_t n = x.size();
  std::vector<double> slope(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t half = std::min({h, i, n - 1 - i});
    if (half == 0) continue;
    double num = 0.0;
    double den = 0.0;
    bool finite = true;
    for (std::size_t j = 1; j <= half && finite; ++j) {
      finite = std::isfinite(x[i + j]) && std::isfinite(x[i - j]);
      const double jd = static_cast<double>(j);
      num += jd * (x[i + j] - x[i - j]);
      den += 2.0 * jd * jd;
    }
    if (finite) slope[i] = num / (den * dt);
  }
  return slope;
}

// Shared bookkeeping of a set of samples: count, sum of e^2, and of the floor's variance.
struct EnergyTally {
  std::size_t samples = 0;
  double sumSquares = 0.0;
  double floorEnergy = 0.0;
  void add(double e, double floorVariance = 0.0) {
    if (!std::isfinite(e)) return;
    ++samples;
    sumSquares += e * e;
    floorEnergy += floorVariance;
  }
};

OperatingRegionBin scoreBin(std::string variable, double low, double high, const EnergyTally& tally,
                            double totalEnergy, const LocalisationOptions& options) {
  OperatingRegionBin bin;
  bin.variable = std::move(variable);
  bin.low = low;
  bin.high = high;
  bin.samples = tally.samples;
  bin.enoughSamples = tally.samples >= options.minBinSamples;
  if (!bin.enoughSamples) return bin;
  bin.residualRms = std::sqrt(tally.sumSquares / static_cast<double>(tally.samples));
  bin.ratioToFloor =
      tally.floorEnergy > 0.0 ? std::sqrt(tally.sumSquares / tally.floorEnergy) : 0.0;
  const double excess = tally.sumSquares - tally.floorEnergy;
  bin.score = totalEnergy > 0.0 ? std::max(0.0, excess) / totalEnergy : 0.0;
  bin.aboveFloor = bin.ratioToFloor > options.regionFactor;
  return bin;
}

// Equal-width bins of `variable` over [low, high] (values outside go to the outer bins).
void binContinuous(const std::string& name, const std::vector<double>& variable, double low,
                   double high, int bins, const std::vector<double>& e,
                   const std::vector<double>& floorVariance, double totalEnergy,
                   const LocalisationOptions& options, std::vector<OperatingRegionBin>& out) {
  if (!std::isfinite(low) || !std::isfinite(high) || !(high > low)) return;
  std::vector<EnergyTally> tallies(static_cast<std::size_t>(bins));
  const double width = (high - low) / bins;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (!std::isfinite(variable[i])) continue;
    const int b =
        std::clamp(static_cast<int>(std::floor((variable[i] - low) / width)), 0, bins - 1);
    tallies[static_cast<std::size_t>(b)].add(e[i], floorVariance[i]);
  }
  for (int b = 0; b < bins; ++b) {
    out.push_back(scoreBin(name, low + b * width, low + (b + 1) * width,
                           tallies[static_cast<std::size_t>(b)], totalEnergy, options));
  }
}

// Two bins, value 0 and value 1, of a 0/1 indicator (NaN: sample left out).
void binIndicator(const std::string& name, const std::vector<double>& indicator,
                  const std::vector<double>& e, const std::vector<double>& floorVariance,
                  double totalEnergy, const LocalisationOptions& options,
                  std::vector<OperatingRegionBin>& out) {
  EnergyTally off;
  EnergyTally on;
  for (std::size_t i = 0; i < e.size(); ++i) {
    if (!std::isfinite(indicator[i])) continue;
    (indicator[i] > 0.5 ? on : off).add(e[i], floorVariance[i]);
  }
  out.push_back(scoreBin(name, 0.0, 0.0, off, totalEnergy, options));
  out.push_back(scoreBin(name, 1.0, 1.0, on, totalEnergy, options));
}

// The operating-region variables of a run, computed once for all channels.
struct RegionVariables {
  std::vector<double> angle;
  std::vector<double> velocity;
  std::vector<double> force;     // empty if fs1 or fs2 is not measured
  std::vector<double> highFlow;  // empty if i1 or i2 is missing
  std::vector<double> contact;   // empty if missing
  double angleLow = kNaN, angleHigh = kNaN, velocityMax = kNaN, forceMax = kNaN;
};

RegionVariables regionVariables(const LocalisationInput& input, double fs,
                                const LocalisationOptions& options) {
  RegionVariables r;
  r.angle = input.measured.at("gamma");
  const auto h =
      static_cast<std::size_t>(std::max(1L, std::lround(0.5 * options.velocityWindowSeconds * fs)));
  r.velocity = leastSquaresSlope(r.angle, h, 1.0 / fs);
  r.angleLow = quantile(r.angle, 0.01);
  r.angleHigh = quantile(r.angle, 0.99);
  r.velocityMax = quantile(absolute(r.velocity), 0.99);
  const auto fs1 = input.measured.find("fs1");
  const auto fs2 = input.measured.find("fs2");
  if (fs1 != input.measured.end() && fs2 != input.measured.end()) {
    r.force.resize(r.angle.size());
    for (std::size_t i = 0; i < r.force.size(); ++i) {
      r.force[i] = 0.5 * (std::abs(fs1->second[i]) + std::abs(fs2->second[i]));
    }
    r.forceMax = quantile(r.force, 0.99);
  }
  if (!input.i1.empty() && !input.i2.empty()) {
    const double high1 = options.highFlowFraction * quantile(absolute(input.i1), 0.99);
    const double high2 = options.highFlowFraction * quantile(absolute(input.i2), 0.99);
    r.highFlow.resize(r.angle.size());
    for (std::size_t i = 0; i < r.highFlow.size(); ++i) {
      const bool finite = std::isfinite(input.i1[i]) && std::isfinite(input.i2[i]);
      r.highFlow[i] =
          !finite ? kNaN
                  : ((std::abs(input.i1[i]) > high1 && std::abs(input.i2[i]) > high2) ? 1.0 : 0.0);
    }
  }
  r.contact = input.contact;
  return r;
}

std::vector<OperatingRegionBin> binRegions(const RegionVariables& r, const std::vector<double>& e,
                                           const std::vector<double>& floorVariance,
                                           double totalEnergy, const LocalisationOptions& options) {
  std::vector<OperatingRegionBin> bins;
  binContinuous("angle", r.angle, r.angleLow, r.angleHigh, options.angleBins, e, floorVariance,
                totalEnergy, options, bins);
  binContinuous("velocity", r.velocity, -r.velocityMax, r.velocityMax, options.velocityBins, e,
                floorVariance, totalEnergy, options, bins);
  if (!r.force.empty()) {
    binContinuous("force", r.force, 0.0, r.forceMax, options.forceBins, e, floorVariance,
                  totalEnergy, options, bins);
  }
  if (!r.highFlow.empty())
    binIndicator("high_flow", r.highFlow, e, floorVariance, totalEnergy, options, bins);
  if (!r.contact.empty())
    binIndicator("contact", r.contact, e, floorVariance, totalEnergy, options, bins);
  return bins;
}

void requireLength(const std::vector<double>& v, std::size_t n, const std::string& what,
                   bool optional) {
  if (optional && v.empty()) return;
  if (v.size() != n) {
    std::ostringstream out;
    out << "localise: " << what << " has " << v.size() << " samples, t has " << n
        << ": they must be the same length";
    throw std::invalid_argument(out.str());
  }
}

}  // namespace

bool LocalisationOptions::isValid(std::string* error) const {
  Validator v("LocalisationOptions");
  v.require(channelFactor > 1.0 && std::isfinite(channelFactor), "channelFactor", channelFactor,
            "must be finite and > 1");
  v.require(confidence > 0.0 && confidence < 1.0, "confidence", confidence, "must lie in (0, 1)");
  v.positive("windowSeconds", windowSeconds);
  v.require(windowFactor > 1.0 && std::isfinite(windowFactor), "windowFactor", windowFactor,
            "must be finite and > 1");
  v.require(segmentLength == 0 || (segmentLength >= 8 && segmentLength % 2 == 0), "segmentLength",
            static_cast<double>(segmentLength), "must be 0 (automatic) or even and >= 8");
  v.require(bandFactor > 1.0 && std::isfinite(bandFactor), "bandFactor", bandFactor,
            "must be finite and > 1");
  v.positive("frfMagnitudeDb", frfMagnitudeDb);
  v.positive("frfPhaseDeg", frfPhaseDeg);
  v.require(frfCoherence > 0.0 && frfCoherence < 1.0, "frfCoherence", frfCoherence,
            "must lie in (0, 1)");
  v.require(angleBins >= 1, "angleBins", angleBins, "must be >= 1");
  v.require(velocityBins >= 2 && velocityBins % 2 == 0, "velocityBins", velocityBins,
            "must be even and >= 2 (0 rad/s is a bin edge)");
  v.require(forceBins >= 1, "forceBins", forceBins, "must be >= 1");
  v.require(highFlowFraction > 0.0 && highFlowFraction < 1.0, "highFlowFraction", highFlowFraction,
            "must lie in (0, 1)");
  v.require(minBinSamples >= 10, "minBinSamples", static_cast<double>(minBinSamples),
            "must be >= 10");
  v.require(regionFactor > 1.0 && std::isfinite(regionFactor), "regionFactor", regionFactor,
            "must be finite and > 1");
  v.positive("velocityWindowSeconds", velocityWindowSeconds);
  return v.report(error);
}

const ChannelResidualReport* LocalisationReport::channel(const std::string& name) const {
  for (const ChannelResidualReport& c : channels) {
    if (c.channel == name) return &c;
  }
  return nullptr;
}

std::vector<double> movingRms(const std::vector<double>& e, std::size_t window) {
  if (window < 1) throw std::invalid_argument("movingRms: window = 0: must be >= 1 sample");
  const std::size_t n = e.size();
  // Prefix sums of e^2 and of the finite-sample count.
  std::vector<double> sum(n + 1, 0.0);
  std::vector<std::size_t> count(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const bool finite = std::isfinite(e[i]);
    sum[i + 1] = sum[i] + (finite ? e[i] * e[i] : 0.0);
    count[i + 1] = count[i] + (finite ? 1 : 0);
  }
  const std::size_t before = (window - 1) / 2;
  const std::size_t after = window - 1 - before;
  std::vector<double> rms(n, kNaN);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i >= before ? i - before : 0;
    const std::size_t hi = std::min(n, i + after + 1);
    const std::size_t c = count[hi] - count[lo];
    if (c > 0) rms[i] = std::sqrt(std::max(0.0, sum[hi] - sum[lo]) / static_cast<double>(c));
  }
  return rms;
}

std::vector<TimeWindow> findTimeWindows(const std::vector<double>& t, const std::vector<double>& e,
                                        double floorSigma, double windowSeconds, double factor) {
  if (!(floorSigma > 0.0)) {
    std::ostringstream out;
    out << "findTimeWindows: floorSigma = " << floorSigma << ": must be > 0";
    throw std::invalid_argument(out.str());
  }
  return findTimeWindows(t, e, std::vector<double>(e.size(), floorSigma * floorSigma),
                         windowSeconds, factor);
}

std::vector<TimeWindow> findTimeWindows(const std::vector<double>& t, const std::vector<double>& e,
                                        const std::vector<double>& floorVariance,
                                        double windowSeconds, double factor) {
  if (t.size() != e.size() || t.size() < 2 || floorVariance.size() != e.size()) {
    throw std::invalid_argument(
        "findTimeWindows: t, e and floorVariance must have the same length, >= 2");
  }
  const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  const auto window = static_cast<std::size_t>(std::max(1L, std::lround(windowSeconds / dt)));
  const std::vector<double> rms = movingRms(e, window);
  // The floor over the same windows: the moving mean of its variance.
  std::vector<double> floorRoot(floorVariance.size());
  for (std::size_t i = 0; i < floorRoot.size(); ++i) {
    if (!(floorVariance[i] > 0.0)) {
      std::ostringstream out;
      out << "findTimeWindows: floorVariance[" << i << "] = " << floorVariance[i]
          << ": must be > 0";
      throw std::invalid_argument(out.str());
    }
    floorRoot[i] = std::sqrt(floorVariance[i]);
  }
  const std::vector<double> floorRms = movingRms(floorRoot, window);
  double total = 0.0;
  for (double v : e) {
    if (std::isfinite(v)) total += v * v;
  }

  // Runs of window centres above the threshold, as index ranges [first, last].
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  for (std::size_t i = 0; i < rms.size(); ++i) {
    if (!(rms[i] > factor * floorRms[i])) continue;
    if (!runs.empty() && i - runs.back().second <= window) {
      runs.back().second = i;  // less than one window from the last: the same stretch
    } else {
      runs.emplace_back(i, i);
    }
  }
  std::vector<TimeWindow> windows;
  for (const auto& [first, last] : runs) {
    TimeWindow w;
    w.start = t[first];
    w.end = t[last];
    EnergyTally tally;
    double floorEnergy = 0.0;
    for (std::size_t i = first; i <= last; ++i) {
      if (std::isfinite(e[i])) floorEnergy += floorVariance[i];
      tally.add(e[i]);
      if (std::isfinite(rms[i])) w.peakRatio = std::max(w.peakRatio, rms[i] / floorRms[i]);
    }
    if (tally.samples > 0) {
      w.rmsRatio = std::sqrt(tally.sumSquares / floorEnergy);
      w.score = total > 0.0 ? std::max(0.0, tally.sumSquares - floorEnergy) / total : 0.0;
    }
    windows.push_back(w);
  }
  std::sort(windows.begin(), windows.end(),
            [](const TimeWindow& a, const TimeWindow& b) { return a.score > b.score; });
  return windows;
}

std::vector<FrequencyBand> findFrequencyBands(const PowerSpectrum& psd, double floorDensity,
                                              double factor) {
  if (!(floorDensity > 0.0)) {
    std::ostringstream out;
    out << "findFrequencyBands: floorDensity = " << floorDensity << ": must be > 0";
    throw std::invalid_argument(out.str());
  }
  return findFrequencyBands(psd, std::vector<double>(psd.density.size(), floorDensity), factor);
}

std::vector<FrequencyBand> findFrequencyBands(const PowerSpectrum& psd,
                                              const std::vector<double>& floorDensity,
                                              double factor) {
  const std::size_t bins = psd.density.size();
  if (floorDensity.size() != bins) {
    throw std::invalid_argument(
        "findFrequencyBands: floorDensity must have one value per frequency of the spectrum");
  }
  for (std::size_t k = 1; k < bins; ++k) {
    if (!(floorDensity[k] > 0.0)) {
      std::ostringstream out;
      out << "findFrequencyBands: floorDensity[" << k << "] = " << floorDensity[k]
          << ": must be > 0";
      throw std::invalid_argument(out.str());
    }
  }
  const double df = psd.resolutionHz;
  double total = 0.0;
  for (double v : psd.density) total += v * df;
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  for (std::size_t k = 1; k < bins; ++k) {
    if (!(psd.density[k] > factor * floorDensity[k])) continue;
    if (!runs.empty() && k - runs.back().second <= 2) {
      runs.back().second = k;  // a single bin below does not split a band
    } else {
      runs.emplace_back(k, k);
    }
  }
  std::vector<FrequencyBand> bands;
  const double nyquist = psd.frequencyHz.empty() ? 0.0 : psd.frequencyHz.back();
  for (const auto& [first, last] : runs) {
    FrequencyBand b;
    b.fLowHz = std::max(0.0, psd.frequencyHz[first] - 0.5 * df);
    b.fHighHz = std::min(nyquist, psd.frequencyHz[last] + 0.5 * df);
    double energy = 0.0;
    double excess = 0.0;
    for (std::size_t k = first; k <= last; ++k) {
      energy += psd.density[k] * df;
      excess += std::max(0.0, psd.density[k] - floorDensity[k]) * df;
      if (psd.density[k] / floorDensity[k] > b.peakRatio) {
        b.peakRatio = psd.density[k] / floorDensity[k];
        b.peakHz = psd.frequencyHz[k];
      }
    }
    b.energyShare = total > 0.0 ? energy / total : 0.0;
    b.score = total > 0.0 ? excess / total : 0.0;
    bands.push_back(b);
  }
  std::sort(bands.begin(), bands.end(),
            [](const FrequencyBand& a, const FrequencyBand& b) { return a.score > b.score; });
  return bands;
}

std::vector<FrequencyResponseMismatch> compareFrequencyResponses(
    const FrequencyResponseEstimate& measured, const FrequencyResponseEstimate& simulated,
    double magnitudeDb, double phaseDeg, double coherence, std::size_t* coherentBins) {
  if (measured.frequencyHz != simulated.frequencyHz) {
    throw std::invalid_argument(
        "compareFrequencyResponses: the measured and simulated estimates are on different "
        "frequency grids (use the same sample rate and segment length)");
  }
  const std::size_t bins = measured.frequencyHz.size();
  std::vector<double> db(bins, 0.0);
  std::vector<double> deg(bins, 0.0);
  std::vector<bool> flagged(bins, false);
  std::size_t coherent = 0;
  for (std::size_t k = 1; k < bins; ++k) {
    const double c = std::min(measured.coherence[k], simulated.coherence[k]);
    if (!(c > coherence) || std::abs(simulated.response[k]) == 0.0 ||
        std::abs(measured.response[k]) == 0.0) {
      continue;
    }
    ++coherent;
    const std::complex<double> ratio = measured.response[k] / simulated.response[k];
    db[k] = 20.0 * std::log10(std::abs(ratio));
    deg[k] = std::arg(ratio) * 180.0 / kPi;
    flagged[k] = std::abs(db[k]) > magnitudeDb || std::abs(deg[k]) > phaseDeg;
  }
  if (coherentBins != nullptr) *coherentBins = coherent;
  std::vector<std::pair<std::size_t, std::size_t>> runs;
  for (std::size_t k = 1; k < bins; ++k) {
    if (!flagged[k]) continue;
    if (!runs.empty() && k - runs.back().second <= 2) {
      runs.back().second = k;
    } else {
      runs.emplace_back(k, k);
    }
  }
  std::vector<FrequencyResponseMismatch> mismatches;
  const double df = measured.resolutionHz;
  for (const auto& [first, last] : runs) {
    FrequencyResponseMismatch m;
    m.fLowHz = std::max(0.0, measured.frequencyHz[first] - 0.5 * df);
    m.fHighHz = measured.frequencyHz[last] + 0.5 * df;
    double coherenceSum = 0.0;
    for (std::size_t k = first; k <= last; ++k) {
      if (!flagged[k]) continue;
      ++m.bins;
      coherenceSum += std::min(measured.coherence[k], simulated.coherence[k]);
      if (std::abs(db[k]) > std::abs(m.worstMagnitudeDb)) m.worstMagnitudeDb = db[k];
      if (std::abs(deg[k]) > std::abs(m.worstPhaseDeg)) m.worstPhaseDeg = deg[k];
    }
    m.meanCoherence = coherenceSum / static_cast<double>(m.bins);
    mismatches.push_back(m);
  }
  return mismatches;
}

double residualEnergyBetween(const std::vector<double>& t, const std::vector<double>& e,
                             double start, double end) {
  if (t.size() != e.size()) {
    std::ostringstream out;
    out << "residualEnergyBetween: t has " << t.size() << " samples, e " << e.size()
        << ": they must be the same length";
    throw std::invalid_argument(out.str());
  }
  double energy = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] >= start && t[i] <= end && std::isfinite(e[i])) energy += e[i] * e[i];
  }
  return energy;
}

double bandPower(const PowerSpectrum& psd, double fLowHz, double fHighHz) {
  double power = 0.0;
  for (std::size_t k = 0; k < psd.density.size() && k < psd.frequencyHz.size(); ++k) {
    if (psd.frequencyHz[k] >= fLowHz && psd.frequencyHz[k] <= fHighHz) {
      power += psd.density[k] * psd.resolutionHz;
    }
  }
  return power;
}

LocalisationReport localise(const LocalisationInput& input, const LocalisationOptions& options) {
  std::string error;
  if (!options.isValid(&error)) throw std::invalid_argument(error);
  const std::size_t n = input.t.size();
  if (n < 64) {
    std::ostringstream out;
    out << "localise: the run has " << n << " samples: needs at least 64";
    throw std::invalid_argument(out.str());
  }
  std::vector<double> dts(n - 1);
  for (std::size_t i = 1; i < n; ++i) {
    dts[i - 1] = input.t[i] - input.t[i - 1];
    if (!(dts[i - 1] > 0.0)) {
      std::ostringstream out;
      out << "localise: t[" << i << "] = " << input.t[i] << " s does not follow t[" << i - 1
          << "] = " << input.t[i - 1] << " s: time must be strictly increasing";
      throw std::invalid_argument(out.str());
    }
  }
  for (const char* side : {"measured", "simulated"}) {
    const auto& channels = std::string(side) == "measured" ? input.measured : input.simulated;
    if (channels.find("gamma") == channels.end()) {
      throw std::invalid_argument(std::string("localise: the ") + side +
                                  " channels have no \"gamma\" (joint angle): it is required");
    }
    for (const auto& [name, samples] : channels) {
      requireLength(samples, n, std::string(side) + " channel \"" + name + "\"", false);
    }
  }
  requireLength(input.gammaDes, n, "gamma_des", true);
  requireLength(input.i1, n, "i1", true);
  requireLength(input.i2, n, "i2", true);
  requireLength(input.contact, n, "contact", true);

  LocalisationReport report;
  report.sampleRateHz = 1.0 / quantile(dts, 0.5);
  const double fs = report.sampleRateHz;
  const WelchOptions welch{
      fs, options.segmentLength != 0 ? options.segmentLength : defaultSegmentLength(n), 0.5};
  const RegionVariables regions = regionVariables(input, fs, options);
  const double chiSquareAlpha = 1.0 - options.confidence;

  for (const auto& [name, measured] : input.measured) {
    const auto simulatedIt = input.simulated.find(name);
    if (simulatedIt == input.simulated.end()) continue;
    const std::vector<double>& simulated = simulatedIt->second;
    ChannelResidualReport c;
    c.channel = name;
    std::vector<double> e(n);
    EnergyTally tally;
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      e[i] = measured[i] - simulated[i];  // NaN where either is missing
      if (std::isfinite(e[i])) sum += e[i];
      tally.add(e[i]);
    }
    c.samples = tally.samples;
    if (c.samples < 64) {
      std::ostringstream out;
      out << "localise: channel \"" << name << "\" has " << c.samples
          << " samples where both measured and simulated are finite: needs at least 64";
      throw std::invalid_argument(out.str());
    }
    const double count = static_cast<double>(c.samples);
    c.residualRms = std::sqrt(tally.sumSquares / count);
    c.residualMean = sum / count;
    c.measuredFloorSigma = measurementFloorSigma(measured);
    c.simulatedFloorSigma = measurementFloorSigma(simulated);
    const double whiteFloor = std::hypot(c.measuredFloorSigma, c.simulatedFloorSigma);
    c.measuredNoiseExceedsSimulated =
        c.measuredFloorSigma > options.channelFactor * c.simulatedFloorSigma;
    // A channel without any noise or rounding on either side (a noise-free replay of a
    // noise-free signal): the floor is the values' own rounding.
    const double minimumFloor = 1e-12 * std::max(std::abs(quantile(absolute(measured), 1.0)), 1.0);
    const double whiteVariance =
        std::max(whiteFloor, minimumFloor) * std::max(whiteFloor, minimumFloor);

    // The floor, sample by sample: the white measurement floor, or where a second replay with
    // other noise seeds is given, the local power of the difference of the two replays if larger
    // (the noise the closed loop propagates into its outputs, which a perfect model leaves too).
    std::vector<double> floorVariance(n, whiteVariance);
    std::vector<double> replayDifference;
    double chiSquareDof = count;
    const auto againIt = input.simulatedAgain.find(name);
    if (againIt != input.simulatedAgain.end()) {
      requireLength(againIt->second, n, "simulatedAgain channel \"" + name + "\"", false);
      replayDifference.resize(n);
      EnergyTally replay;
      for (std::size_t i = 0; i < n; ++i) {
        replayDifference[i] = againIt->second[i] - simulated[i];
        replay.add(replayDifference[i]);
      }
      if (replay.samples >= 64) {
        c.replayFloorSigma = std::sqrt(replay.sumSquares / static_cast<double>(replay.samples));
        const auto window =
            static_cast<std::size_t>(std::max(1L, std::lround(options.windowSeconds * fs)));
        const std::vector<double> local = movingRms(replayDifference, window);
        for (std::size_t i = 0; i < n; ++i) {
          if (std::isfinite(local[i]))
            floorVariance[i] = std::max(whiteVariance, local[i] * local[i]);
        }
        try {
          chiSquareDof = effectiveSampleCount(replayDifference);
        } catch (const std::invalid_argument&) {
          // An identical second replay (no noise at all): keep the white floor's N.
        }
      }
    }
    double floorEnergy = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(e[i])) floorEnergy += floorVariance[i];
    }
    c.floorSigma = std::sqrt(floorEnergy / count);
    c.ratioToFloor = c.residualRms / c.floorSigma;
    // sum e^2 / floor^2 ~ chi2(N) for white floor noise; a coloured floor has fewer independent
    // samples, N_eff of the replay difference, and the statistic scales with them.
    c.pValue = chiSquareUpperTail(chiSquareDof * c.ratioToFloor * c.ratioToFloor, chiSquareDof);
    c.significant = c.ratioToFloor > options.channelFactor && c.pValue < chiSquareAlpha;
    try {
      c.nrmse = normalisedRmsError(measured, simulated);
    } catch (const std::invalid_argument&) {
      c.nrmse = kNaN;  // a constant measured channel: documented as NaN
    }
    try {
      c.whiteness = whiteness(e, defaultWhitenessLag(c.samples));
    } catch (const std::invalid_argument&) {
      // A constant residual (an exact replay, or a pure offset) has no autocorrelation: leave the
      // default, an empty autocorrelation with p = 1.
    }
    c.windows =
        findTimeWindows(input.t, e, floorVariance, options.windowSeconds, options.windowFactor);
    try {
      c.residualSpectrum = welchPowerSpectrum(e, welch);
      c.floorDensity = 2.0 * whiteVariance / fs;
      c.floorSpectrum.assign(c.residualSpectrum.density.size(), c.floorDensity);
      if (c.replayFloorSigma > 0.0) {
        // Smoothed over +-4 bins: a single replay difference's periodogram scatters as much as
        // the residual's; averaging 9 bins makes the floor's own scatter small beside bandFactor.
        const PowerSpectrum replay = welchPowerSpectrum(replayDifference, welch);
        const std::size_t bins = replay.density.size();
        for (std::size_t k = 0; k < bins; ++k) {
          const std::size_t lo = k >= 4 ? k - 4 : 0;
          const std::size_t hi = std::min(bins - 1, k + 4);
          double mean = 0.0;
          for (std::size_t j = lo; j <= hi; ++j) mean += replay.density[j];
          mean /= static_cast<double>(hi - lo + 1);
          c.floorSpectrum[k] = std::max(c.floorDensity, mean);
        }
      }
    } catch (const std::invalid_argument& problem) {
      throw std::invalid_argument("localise: channel \"" + name + "\": " + problem.what());
    }
    c.bands = findFrequencyBands(c.residualSpectrum, c.floorSpectrum, options.bandFactor);
    c.regions = binRegions(regions, e, floorVariance, tally.sumSquares, options);
    report.channels.push_back(std::move(c));
  }

  if (!input.gammaDes.empty()) {
    const double low = quantile(input.gammaDes, 0.0);
    const double high = quantile(input.gammaDes, 1.0);
    if (high > low) {
      report.frequencyResponseCompared = true;
      report.measuredResponse =
          estimateFrequencyResponse(input.gammaDes, input.measured.at("gamma"), welch);
      report.simulatedResponse =
          estimateFrequencyResponse(input.gammaDes, input.simulated.at("gamma"), welch);
      report.responseMismatches = compareFrequencyResponses(
          report.measuredResponse, report.simulatedResponse, options.frfMagnitudeDb,
          options.frfPhaseDeg, options.frfCoherence, &report.coherentBins);
    }
  }
  return report;
}

}  // namespace rigbench::diagnosis
