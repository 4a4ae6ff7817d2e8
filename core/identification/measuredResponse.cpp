#include "core/identification/measuredResponse.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace rigbench::identification {

namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Frequency where a quantity going from va (at fa) to vb (at fb) crosses `level`, linear in
// log f.
double crossing(double fa, double va, double fb, double vb, double level) {
  const double s = (level - va) / (vb - va);
  return std::exp(std::log(fa) + s * (std::log(fb) - std::log(fa)));
}
}  // namespace

std::vector<std::size_t> coherentBins(const diagnosis::FrequencyResponseEstimate& estimate,
                                      double minCoherence) {
  double largest = 0.0;
  for (double s : estimate.inputDensity) largest = std::max(largest, s);
  std::vector<std::size_t> bins;
  for (std::size_t k = 0; k < estimate.frequencyHz.size(); ++k) {
    const bool excited = k < estimate.inputDensity.size() &&
                         estimate.inputDensity[k] >= kExcitedInputShare * largest &&
                         estimate.inputDensity[k] > 0.0;
    if (estimate.frequencyHz[k] > 0.0 && excited && estimate.coherence[k] >= minCoherence) {
      bins.push_back(k);
    }
  }
  return bins;
}

double measuredBandwidthHz(const diagnosis::FrequencyResponseEstimate& estimate,
                           double attenuationDb, double referenceHz, double minCoherence) {
  const std::vector<std::size_t> bins = coherentBins(estimate, minCoherence);
  if (bins.size() < 2) return kNaN;
  std::size_t ref = 0;
  for (std::size_t i = 1; i < bins.size(); ++i) {
    if (std::abs(estimate.frequencyHz[bins[i]] - referenceHz) <
        std::abs(estimate.frequencyHz[bins[ref]] - referenceHz)) {
      ref = i;
    }
  }
  const double levelDb = 20.0 * std::log10(std::abs(estimate.response[bins[ref]])) - attenuationDb;
  for (std::size_t i = ref + 1; i < bins.size(); ++i) {
    const double db = 20.0 * std::log10(std::abs(estimate.response[bins[i]]));
    if (db < levelDb) {
      const double prev = 20.0 * std::log10(std::abs(estimate.response[bins[i - 1]]));
      return crossing(estimate.frequencyHz[bins[i - 1]], prev, estimate.frequencyHz[bins[i]], db,
                      levelDb);
    }
  }
  return kInf;
}

MeasuredMargins loopMargins(const std::vector<double>& frequencyHz,
                            const std::vector<std::complex<double>>& loop) {
  if (frequencyHz.size() != loop.size() || loop.size() < 2) {
    throw std::invalid_argument("loop margins: need at least two points with one frequency each (" +
                                std::to_string(frequencyHz.size()) + " frequencies, " +
                                std::to_string(loop.size()) + " responses)");
  }
  // Principal phase in (-360, 0]: a measured loop's phase is noisy where |L| is large (T near 1),
  // so unwrapping point to point can slip by 360 deg; the loops here lag (integrators, delays).
  std::vector<double> phaseDeg(loop.size());
  std::vector<double> magDb(loop.size());
  for (std::size_t k = 0; k < loop.size(); ++k) {
    magDb[k] = 20.0 * std::log10(std::abs(loop[k]));
    double p = std::arg(loop[k]) * 180.0 / kPi;
    if (p > 0.0) p -= 360.0;
    phaseDeg[k] = p;
  }
  MeasuredMargins m{kNaN, kInf, kNaN, kInf};
  std::size_t from = 1;
  for (std::size_t k = 1; k < loop.size(); ++k) {
    if (magDb[k - 1] >= 0.0 && magDb[k] < 0.0) {
      m.gainCrossoverHz = crossing(frequencyHz[k - 1], magDb[k - 1], frequencyHz[k], magDb[k], 0.0);
      const double s = (0.0 - magDb[k - 1]) / (magDb[k] - magDb[k - 1]);
      m.phaseMarginDeg = 180.0 + phaseDeg[k - 1] + s * (phaseDeg[k] - phaseDeg[k - 1]);
      from = k;
      break;
    }
  }
  // The phase crossover that bounds a gain increase: the first at or above the gain crossover
  // (below it, where |L| >> 1, the phase of a measured L hovers about -180 deg in the noise).
  for (std::size_t k = from; k < loop.size(); ++k) {
    if (phaseDeg[k - 1] > -180.0 && phaseDeg[k] <= -180.0 &&
        phaseDeg[k - 1] - phaseDeg[k] < 180.0) {
      m.phaseCrossoverHz =
          crossing(frequencyHz[k - 1], phaseDeg[k - 1], frequencyHz[k], phaseDeg[k], -180.0);
      const double s = (-180.0 - phaseDeg[k - 1]) / (phaseDeg[k] - phaseDeg[k - 1]);
      m.gainMarginDb = -(magDb[k - 1] + s * (magDb[k] - magDb[k - 1]));
      break;
    }
  }
  return m;
}

LoopFromClosedLoop loopFromClosedLoop(const diagnosis::FrequencyResponseEstimate& closedLoop,
                                      double minCoherence) {
  const std::vector<std::size_t> bins = coherentBins(closedLoop, minCoherence);
  if (bins.size() < 2) {
    throw std::invalid_argument("loop from closed loop: " + std::to_string(bins.size()) +
                                " bins reach coherence " + std::to_string(minCoherence) +
                                "; need at least two (excite more, or average more segments)");
  }
  LoopFromClosedLoop r;
  for (std::size_t k : bins) {
    const std::complex<double> t = closedLoop.response[k];
    r.frequencyHz.push_back(closedLoop.frequencyHz[k]);
    r.loop.push_back(t / (1.0 - t));
  }
  r.margins = loopMargins(r.frequencyHz, r.loop);
  return r;
}

}  // namespace rigbench::identification
