#include "core/identification/multisine.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "core/common/validation.h"

namespace rigbench::identification {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

bool MultisineOptions::isValid(std::string* error) const {
  Validator v("MultisineOptions");
  v.positive("sampleRateHz", sampleRateHz);
  v.require(periodSamples >= 8, "periodSamples", static_cast<double>(periodSamples),
            "must be >= 8");
  v.positive("minHz", minHz);
  v.positive("peakAmplitude", peakAmplitude);
  if (v.ok()) {
    v.require(maxHz >= minHz && maxHz < sampleRateHz / 2.0, "maxHz", maxHz,
              "must lie in [minHz, sampleRateHz / 2)");
  }
  if (v.ok()) {
    const double df = sampleRateHz / static_cast<double>(periodSamples);
    const double first = std::ceil(minHz / df - 1e-9);
    v.require(first * df <= maxHz * (1.0 + 1e-12), "minHz", minHz,
              "the band [minHz, maxHz] holds no frequency k sampleRateHz / periodSamples; "
              "widen it or lengthen the period");
  }
  return v.report(error);
}

Multisine makeMultisine(const MultisineOptions& options) {
  std::string error;
  if (!options.isValid(&error)) throw std::invalid_argument(error);
  const double df = options.sampleRateHz / static_cast<double>(options.periodSamples);
  Multisine m;
  for (std::size_t k = 1; k < options.periodSamples / 2; ++k) {
    const double f = static_cast<double>(k) * df;
    if (f >= options.minHz * (1.0 - 1e-12) && f <= options.maxHz * (1.0 + 1e-12)) {
      m.bins.push_back(k);
      m.frequenciesHz.push_back(f);
    }
  }
  const auto count = static_cast<double>(m.bins.size());
  m.period.assign(options.periodSamples, 0.0);
  std::mt19937_64 rng(options.randomPhaseSeed);
  std::uniform_real_distribution<double> uniform(0.0, 2.0 * kPi);
  for (std::size_t i = 0; i < m.bins.size(); ++i) {
    const double kk = static_cast<double>(i + 1);
    const double phase =
        options.randomPhaseSeed == 0 ? -kPi * kk * (kk - 1.0) / count : uniform(rng);
    m.phases.push_back(phase);
    const double w =
        2.0 * kPi * static_cast<double>(m.bins[i]) / static_cast<double>(options.periodSamples);
    for (std::size_t n = 0; n < options.periodSamples; ++n) {
      m.period[n] += std::cos(w * static_cast<double>(n) + phase);
    }
  }
  double peak = 0.0;
  for (double v : m.period) peak = std::max(peak, std::abs(v));
  m.scale = options.peakAmplitude / peak;
  for (double& v : m.period) v *= m.scale;
  return m;
}

MultisineSample multisineAt(const Multisine& m, double t) {
  MultisineSample s;
  for (std::size_t i = 0; i < m.frequenciesHz.size(); ++i) {
    const double w = 2.0 * kPi * m.frequenciesHz[i];
    const double phase = w * t + m.phases[i];
    s.value += m.scale * std::cos(phase);
    s.rate -= m.scale * w * std::sin(phase);
    s.acceleration -= m.scale * w * w * std::cos(phase);
  }
  return s;
}

std::vector<double> repeatPeriods(const Multisine& m, std::size_t periods) {
  std::vector<double> u;
  u.reserve(m.period.size() * periods);
  for (std::size_t p = 0; p < periods; ++p) u.insert(u.end(), m.period.begin(), m.period.end());
  return u;
}

}  // namespace rigbench::identification
