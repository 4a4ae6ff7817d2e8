#include "sim/diagnosis/diagnosisEngine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <mutex>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <time.h>

#include "core/diagnosis/colouredNoiseLevel.h"
#include "core/diagnosis/fitMetrics.h"
#include "core/diagnosis/modelSelection.h"
#include "sim/diagnosis/boundedSimplex.h"

namespace rigbench::diagnosis {

namespace {

using Clock = std::chrono::steady_clock;

/// CPU time of the calling thread (s): the share spent simulating is measured in CPU time, so
/// that other processes on the machine do not count.
double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Catalogue entries combined into one candidate, and how its unit vector splits among them.
struct Composite {
  std::vector<const CandidateSpec*> parts;
  int dims() const {
    int n = 0;
    for (const auto* p : parts) n += static_cast<int>(p->fitted.size());
    return n;
  }
  std::string name() const {
    std::string s;
    for (const auto* p : parts) s += (s.empty() ? "" : "+") + p->name;
    return s.empty() ? "none" : s;
  }
};

double valueOf(const FittedParameter& p, double u) {
  u = std::clamp(u, 0.0, 1.0);
  if (p.logScale) return p.low * std::pow(p.high / p.low, u);
  return p.low + u * (p.high - p.low);
}

double unitSlope(const FittedParameter& p, double u) {  // d value / d u
  if (p.logScale) return valueOf(p, u) * std::log(p.high / p.low);
  return p.high - p.low;
}

sim::JointSimulatorConfig configFor(const Composite& c, const std::vector<double>& u,
                                    const sim::JointSimulatorConfig& base) {
  sim::JointSimulatorConfig cfg = base;
  std::size_t offset = 0;
  for (const auto* part : c.parts) {
    std::vector<double> values;
    for (const auto& p : part->fitted) values.push_back(valueOf(p, u.at(offset++)));
    if (part->name == "nominal") {
      applyNominal(*part, values, base, &cfg);
    } else {
      applyEffect(*part, values, &cfg);
    }
  }
  return cfg;
}

/// Reported parameters of a composite at u ("nominal.inertia" as the absolute value).
std::map<std::string, double> parametersFor(const Composite& c, const std::vector<double>& u,
                                            const sim::JointSimulatorConfig& base) {
  std::map<std::string, double> out;
  std::size_t offset = 0;
  for (const auto* part : c.parts) {
    for (const auto& p : part->fitted) {
      const double v = valueOf(p, u.at(offset++));
      if (part->name == "nominal") {
        out["nominal." + p.key] = v * nominalBaseValue(p.key, base);
      } else {
        out[part->name + "." + p.key] = v;
      }
    }
  }
  return out;
}

std::vector<std::string> parameterKeys(const Composite& c) {
  std::vector<std::string> keys;
  for (const auto* part : c.parts) {
    for (const auto& p : part->fitted) keys.push_back(part->name + "." + p.key);
  }
  return keys;
}

struct RunData {
  const RecordedRun* run = nullptr;
  bool heldOut = false;
  sim::JointSimulatorConfig base;
  std::vector<std::string> channels;
  std::vector<double> weights;
  std::vector<double> floors;
  /// Per channel, the measured channel's white-noise variance (the floor's "own" part) and the
  /// guard below which no floor goes: a model's own floor is made by the same rule.
  std::vector<double> ownNoise2, floorGuard2;
  std::size_t index = 0;  ///< among the engine's runs (the twin's noise seed)
  std::size_t skip = 0;
  std::size_t fitSamples = 0;
  double effectiveSamples = 1.0;  ///< of the whole run
  double fitEffectiveSamples = 1.0;
  ChannelMap nominal;  ///< nominal replay, whole run
  ChannelMap twin;     ///< the same with another noise seed (the replay floor)
  double lvdtNoiseMeasured = 0.0;
  double lvdtNoiseSimulated = 0.0;
};

double variance(const std::vector<double>& x) {
  double s = 0.0, s2 = 0.0;
  std::size_t n = 0;
  for (double v : x) {
    if (!std::isfinite(v)) continue;
    s += v;
    s2 += v * v;
    ++n;
  }
  if (n < 2) return 0.0;
  const double m = s / static_cast<double>(n);
  return std::max(0.0, s2 / static_cast<double>(n) - m * m);
}

double safeNoiseFloor(const std::vector<double>& x) {
  try {
    return noiseFloorSigma(x);
  } catch (const std::exception&) {
    return 0.0;
  }
}

/// The LVDT noise level: the marginal level of a possibly coloured noise (colouredNoiseLevel.h),
/// which a white-noise model must reproduce; 0 when it cannot be estimated.
double safeNoiseLevel(const std::vector<double>& x) {
  try {
    return colouredNoiseLevel(x).sigma;
  } catch (const std::exception&) {
    return 0.0;
  }
}

/// Residual energy of a run over its floors, over samples [skip, n). With `modelFloors` (a
/// model's own floors, each >= the nominal one, modelFloorsOf()) each channel's term is the
/// Gaussian log-likelihood form mean(r^2) / s_m^2 + ln(s_m^2 / s_0^2): a model that carries more
/// noise round the loop than the nominal one (a soft mount: blind s005 of seed 2, fs1's replay
/// spread 13 times the nominal one) is judged against the spread it predicts, and charged for
/// it, so that claiming a larger spread than the residual shows does not pay.
double runEnergy(const RunData& d, const ChannelMap& simulated, std::size_t n,
                 const std::vector<double>* modelFloors = nullptr) {
  double total = 0.0, weights = 0.0;
  for (std::size_t c = 0; c < d.channels.size(); ++c) {
    const std::vector<double>& m = d.run->measured.at(d.channels[c]);
    const std::vector<double>& s = simulated.at(d.channels[c]);
    const std::size_t end = std::min({n, m.size(), s.size()});
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t k = d.skip; k < end; ++k) {
      const double r = m[k] - s[k];
      if (std::isfinite(r)) {
        sum += r * r;
        ++count;
      }
    }
    if (count == 0) continue;
    double e = sum / static_cast<double>(count) / (d.floors[c] * d.floors[c]);
    if (modelFloors != nullptr) {
      const double ratio2 = std::pow((*modelFloors)[c] / d.floors[c], 2);
      e = e / ratio2 + std::log(ratio2);
    }
    total += d.weights[c] * e;
    weights += d.weights[c];
  }
  // A replay that went unstable (NaN angle) counts as a very bad fit, not as no data.
  if (!(weights > 0.0)) return 1e12;
  return total / weights;
}

/// A model's own floors on a run (the nominal floors' rule, docs/diagnosis.md section 2, on the
/// model's replay `a` and its twin `b` with the nominal twin's noise seed), over samples
/// [skip, n); never below the nominal floors, so that a model as noisy as the nominal one is
/// judged exactly as before.
std::vector<double> modelFloorsOf(const RunData& d, const ChannelMap& a, const ChannelMap& b,
                                  std::size_t n) {
  std::vector<double> floors(d.channels.size());
  for (std::size_t c = 0; c < d.channels.size(); ++c) {
    const std::vector<double>& x = a.at(d.channels[c]);
    const std::vector<double>& y = b.at(d.channels[c]);
    const std::size_t end = std::min({n, x.size(), y.size()});
    std::vector<double> diff;
    diff.reserve(end > d.skip ? end - d.skip : 0);
    for (std::size_t k = d.skip; k < end; ++k) diff.push_back(x[k] - y[k]);
    const double pair = variance(diff) / 2.0;
    const double floor2 = std::max(pair + std::max(d.ownNoise2[c], pair), d.floorGuard2[c]);
    floors[c] = std::max(d.floors[c], std::sqrt(floor2));
  }
  return floors;
}

/// The model floors of a candidate at points already visited by one fit: the replay spread is a
/// smooth property of the model, so a point within `radius` (unit box, largest coordinate
/// difference) of a visited one takes its floors instead of simulating a twin again.
struct SpreadCache {
  double radius = 0.2;
  std::vector<std::vector<double>> points;
  std::vector<std::map<const RunData*, std::vector<double>>> floors;
  const std::map<const RunData*, std::vector<double>>* near(const std::vector<double>& u) const {
    const std::map<const RunData*, std::vector<double>>* best = nullptr;
    double closest = radius;
    for (std::size_t i = 0; i < points.size(); ++i) {
      double d = 0.0;
      for (std::size_t j = 0; j < u.size(); ++j) d = std::max(d, std::abs(u[j] - points[i][j]));
      if (d <= closest) {
        closest = d;
        best = &floors[i];
      }
    }
    return best;
  }
};

struct Fitted {
  Composite composite;
  std::vector<double> unit;
  double fitEnergy = 0.0;
  int evaluations = 0;
  bool noiseFit = false;
  // Held-out evaluation.
  bool heldOutDone = false;
  double heldOutEnergy = kNaN;
  double heldOutNominalFloorsEnergy = kNaN;  ///< the same replays against the nominal floors
  double heldOutNrmse = kNaN;
  std::vector<std::vector<double>> foldUnits;  ///< LORO: fitted without run i
  std::map<std::string, double> uncertainty;
  std::string uncertaintyMethod;
  double criterion = 0.0;
};

class Engine {
 public:
  Engine(const std::vector<RecordedRun>& diagnosis, const std::vector<RecordedRun>& heldOut,
         const sim::JointSimulatorConfig& nominal, const EffectsCatalogue& catalogue,
         const DiagnosisOptions& options)
      : nominal_(nominal), catalogue_(catalogue), o_(options) {
    for (const auto& r : diagnosis) runs_.push_back(prepare(r, false));
    for (const auto& r : heldOut) runs_.push_back(prepare(r, true));
    given_ = !heldOut.empty();
  }

  DiagnosisResult run();
  /// modelResidualEnergy(): the floors, then `model` on every run.
  ModelResidualEnergy energyOfModel(const sim::JointSimulatorConfig& model);

 private:
  /// Run i's nominal replay, its twin and its floors (docs/diagnosis.md section 2).
  void prepareFloors(std::size_t i);
  void progress(const std::string& line) const {
    if (o_.progress) o_.progress(line);
  }
  void checkCancel() const {
    if (o_.cancel != nullptr && o_.cancel->load()) throw DiagnosisCancelled();
  }

  ChannelMap simulate(const sim::JointSimulatorConfig& cfg, const RecordedRun& run,
                      std::size_t samples) {
    checkCancel();
    const double start = threadCpuSeconds();
    ChannelMap out = replayRun(cfg, run, samples);
    account(start, static_cast<double>(samples == 0 ? run.size() : samples) * cfg.controlPeriod);
    return out;
  }
  void account(double startCpu, double simulated) {
    simNanos_ += static_cast<long long>((threadCpuSeconds() - startCpu) * 1e9);
    ++simulations_;
    std::lock_guard<std::mutex> lock(mutex_);
    simulated_ += simulated;
  }

  RunData prepare(const RecordedRun& r, bool heldOut);
  /// Mean residual energy of `composite` at u over runs (fit length or whole), against the
  /// model's own floors (runEnergy) unless `ownFloors` is false (the nominal floors: the LVDT
  /// noise level's fit, whose noise is judged by its level). `cache`: reuse the floors of
  /// nearby points of the same fit (SpreadCache); nullptr: a twin replay at u itself.
  double energy(const Composite& c, const std::vector<double>& u,
                const std::vector<const RunData*>& runs, bool fitLength, bool ownFloors = true,
                SpreadCache* cache = nullptr) {
    const bool twin = ownFloors && !c.parts.empty();
    const std::map<const RunData*, std::vector<double>>* cached =
        twin && cache != nullptr ? cache->near(u) : nullptr;
    if (cached != nullptr) {
      for (const RunData* d : runs) {
        if (cached->count(d) == 0) cached = nullptr;
        if (cached == nullptr) break;
      }
    }
    std::map<const RunData*, std::vector<double>> computed;
    double total = 0.0;
    for (const RunData* d : runs) {
      const std::size_t n = fitLength ? d->fitSamples : d->run->size();
      const sim::JointSimulatorConfig cfg = configFor(c, u, d->base);
      const ChannelMap a = simulate(cfg, *d->run, n);
      if (!twin) {
        total += runEnergy(*d, a, n);
        continue;
      }
      if (cached != nullptr) {
        total += runEnergy(*d, a, n, &cached->at(d));
        continue;
      }
      sim::JointSimulatorConfig other = cfg;
      other.sensors.seed = o_.floorSeed + d->index;
      std::vector<double> floors = modelFloorsOf(*d, a, simulate(other, *d->run, n), n);
      total += runEnergy(*d, a, n, &floors);
      computed.emplace(d, std::move(floors));
    }
    if (twin && cache != nullptr && cached == nullptr) {
      cache->points.push_back(u);
      cache->floors.push_back(std::move(computed));
    }
    return total / static_cast<double>(runs.size());
  }
  std::vector<const RunData*> fitRuns(int leaveOut = -1) const {
    std::vector<const RunData*> out;
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      if (!runs_[i].heldOut && static_cast<int>(i) != leaveOut) out.push_back(&runs_[i]);
    }
    return out;
  }
  std::vector<const RunData*> heldRuns() const {
    std::vector<const RunData*> out;
    for (const auto& d : runs_) {
      if (d.heldOut) out.push_back(&d);
    }
    return out;
  }
  Fitted fit(const Composite& c, std::vector<double> start, int budget, double radius,
             const std::vector<const RunData*>& runs, bool scanStart = false);
  Fitted fitNoise(const CandidateSpec& spec);
  void parallel(std::size_t count, const std::function<void(std::size_t)>& work);
  void evaluateHeldOut(Fitted* f);
  /// Energy of a candidate's replay `simulated` (at u) of a whole run, against its own floors.
  double heldOutRunEnergy(const Fitted& f, const RunData& d, const std::vector<double>& u,
                          const ChannelMap& simulated);
  void curvature(Fitted* f);
  double nrmseOf(const RunData& d, const ChannelMap& sim) const;

  sim::JointSimulatorConfig nominal_;
  const EffectsCatalogue& catalogue_;
  DiagnosisOptions o_;
  std::vector<RunData> runs_;
  bool given_ = false;
  std::atomic<long long> simNanos_{0};
  std::atomic<long long> simulations_{0};
  double simulated_ = 0.0;
  std::mutex mutex_;
  double nEffFit_ = 1.0, nEffHeld_ = 1.0;
};

RunData Engine::prepare(const RecordedRun& r, bool heldOut) {
  RunData d;
  d.run = &r;
  d.heldOut = heldOut;
  d.base = configForRun(nominal_, r);
  d.skip = std::min(r.size() / 4,
                    static_cast<std::size_t>(std::lround(o_.skipSeconds / d.base.controlPeriod)));
  d.fitSamples = o_.fitSecondsPerRun > 0.0
                     ? std::min(r.size(), static_cast<std::size_t>(std::lround(
                                              o_.fitSecondsPerRun / d.base.controlPeriod)))
                     : r.size();
  d.fitSamples = std::max(d.fitSamples, std::min(r.size(), d.skip + 100));
  return d;
}

Fitted Engine::fit(const Composite& c, std::vector<double> start, int budget, double radius,
                   const std::vector<const RunData*>& runs, bool scanStart) {
  Fitted f;
  f.composite = c;
  SimplexOptions so;
  so.maxEvaluations = budget;
  so.scanStart = scanStart;
  so.localRadius = radius;
  if (radius > 0.0) so.initialStep = radius;
  bool cancelled = false;
  SpreadCache cache;
  const SimplexResult r = minimiseInUnitBox(
      [&](const std::vector<double>& u) {
        try {
          return energy(c, u, runs, true, true, &cache);
        } catch (const DiagnosisCancelled&) {
          cancelled = true;
          return kNaN;
        } catch (const std::invalid_argument&) {
          return 1e12;  // a corner the simulator refuses: a very bad point
        }
      },
      std::move(start), so);
  if (cancelled) throw DiagnosisCancelled();
  f.unit = r.x;
  f.fitEnergy = r.cost;
  f.evaluations = r.evaluations;
  if (!c.parts.empty() &&
      std::find(cache.points.begin(), cache.points.end(), f.unit) == cache.points.end()) {
    // The optimum's floors were borrowed from a nearby point: its energy with its own twin.
    try {
      f.fitEnergy = energy(c, f.unit, runs, true);
      ++f.evaluations;
    } catch (const std::invalid_argument&) {
      f.fitEnergy = 1e12;
    }
  }
  return f;
}

Fitted Engine::fitNoise(const CandidateSpec& spec) {
  // Match the LVDT white-noise level of the simulation to the measured one (bisection on the
  // unit scale of the catalogue's bounds), on the first second of the first diagnosis run.
  Fitted f;
  f.composite.parts = {&spec};
  f.noiseFit = true;
  const RunData& d = *fitRuns().front();
  std::vector<double> measured;
  for (const RunData* r : fitRuns()) measured.push_back(r->lvdtNoiseMeasured);
  std::nth_element(measured.begin(), measured.begin() + measured.size() / 2, measured.end());
  const double target = measured[measured.size() / 2];
  const std::size_t n = std::min(d.run->size(), d.skip + 1000);
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 9; ++i) {
    const double mid = 0.5 * (lo + hi);
    const ChannelMap s = simulate(configFor(f.composite, {mid}, d.base), *d.run, n);
    const double level = 0.5 * (safeNoiseLevel(s.at("lvdt1")) + safeNoiseLevel(s.at("lvdt2")));
    ++f.evaluations;
    (level < target ? lo : hi) = mid;
  }
  f.unit = {0.5 * (lo + hi)};
  f.fitEnergy = energy(f.composite, f.unit, fitRuns(), true, false);
  ++f.evaluations;
  return f;
}

void Engine::parallel(std::size_t count, const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr error;
  std::mutex errorMutex;
  auto worker = [&]() {
    for (;;) {
      const std::size_t i = next++;
      if (i >= count) return;
      try {
        work(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(errorMutex);
        if (!error) error = std::current_exception();
        next = count;
      }
    }
  };
  const std::size_t threads =
      std::min<std::size_t>(count, static_cast<std::size_t>(std::max(1, o_.jobs)));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

double Engine::nrmseOf(const RunData& d, const ChannelMap& simulated) const {
  double total = 0.0;
  int count = 0;
  for (const auto& ch : d.channels) {
    std::vector<double> m(d.run->measured.at(ch).begin() + static_cast<std::ptrdiff_t>(d.skip),
                          d.run->measured.at(ch).end());
    std::vector<double> s(simulated.at(ch).begin() + static_cast<std::ptrdiff_t>(d.skip),
                          simulated.at(ch).end());
    s.resize(m.size(), kNaN);
    try {
      total += normalisedRmsError(m, s);
      ++count;
    } catch (const std::exception&) {
    }
  }
  return count == 0 ? kNaN : total / count;
}

double Engine::heldOutRunEnergy(const Fitted& f, const RunData& d, const std::vector<double>& u,
                                const ChannelMap& simulated) {
  const std::size_t n = d.run->size();
  if (f.noiseFit || f.composite.parts.empty()) return runEnergy(d, simulated, n);
  sim::JointSimulatorConfig other = configFor(f.composite, u, d.base);
  other.sensors.seed = o_.floorSeed + d.index;
  const std::vector<double> floors = modelFloorsOf(d, simulated, simulate(other, *d.run, 0), n);
  return runEnergy(d, simulated, n, &floors);
}

void Engine::evaluateHeldOut(Fitted* f) {
  const int k = f->composite.dims();
  if (given_) {
    double e = 0.0, raw = 0.0, nrmse = 0.0;
    for (const RunData* d : heldRuns()) {
      const ChannelMap s = simulate(configFor(f->composite, f->unit, d->base), *d->run, 0);
      e += heldOutRunEnergy(*f, *d, f->unit, s);
      raw += runEnergy(*d, s, d->run->size());
      nrmse += nrmseOf(*d, s);
    }
    f->heldOutEnergy = e / static_cast<double>(heldRuns().size());
    f->heldOutNominalFloorsEnergy = raw / static_cast<double>(heldRuns().size());
    f->heldOutNrmse = nrmse / static_cast<double>(heldRuns().size());
  } else {
    // Leave one run out: refit (warm start, local) without run i, predict run i.
    double e = 0.0, raw = 0.0, nrmse = 0.0;
    int folds = 0;
    f->foldUnits.assign(runs_.size(), f->unit);
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      if (runs_[i].heldOut) continue;
      std::vector<double> u = f->unit;
      if (k > 0 && !f->noiseFit) {
        u = fit(f->composite, f->unit, 2 * k + 4, 0.12, fitRuns(static_cast<int>(i))).unit;
      }
      f->foldUnits[i] = u;
      const ChannelMap s = simulate(configFor(f->composite, u, runs_[i].base), *runs_[i].run, 0);
      e += heldOutRunEnergy(*f, runs_[i], u, s);
      raw += runEnergy(runs_[i], s, runs_[i].run->size());
      nrmse += nrmseOf(runs_[i], s);
      ++folds;
    }
    f->heldOutEnergy = e / folds;
    f->heldOutNominalFloorsEnergy = raw / folds;
    f->heldOutNrmse = nrmse / folds;
    if (k > 0 && !f->noiseFit) {
      // Jackknife spread of the fold parameters.
      const std::vector<std::string> keys = parameterKeys(f->composite);
      std::map<std::string, std::vector<double>> values;
      for (std::size_t i = 0; i < runs_.size(); ++i) {
        if (runs_[i].heldOut) continue;
        for (const auto& [key, v] : parametersFor(f->composite, f->foldUnits[i], runs_[i].base)) {
          values[key].push_back(v);
        }
      }
      for (const auto& [key, vs] : values) {
        const double n = static_cast<double>(vs.size());
        const double mean = std::accumulate(vs.begin(), vs.end(), 0.0) / n;
        double ss = 0.0;
        for (double v : vs) ss += (v - mean) * (v - mean);
        f->uncertainty[key] = std::sqrt((n - 1.0) / n * ss);
      }
      f->uncertaintyMethod = "leave-one-run-out spread (jackknife)";
    }
  }
  f->heldOutDone = true;
}

void Engine::curvature(Fitted* f) {
  // sigma_u = sqrt(2 / (N_eff d2 ln J / du2)) from a central difference at the optimum.
  const int k = f->composite.dims();
  if (k == 0 || f->noiseFit || !f->uncertainty.empty()) return;
  const double h = 0.04;
  const double j0 = std::log(std::max(1e-12, f->fitEnergy));
  const auto keys = parameterKeys(f->composite);
  std::vector<const FittedParameter*> params;
  for (const auto* part : f->composite.parts) {
    for (const auto& p : part->fitted) params.push_back(&p);
  }
  for (int i = 0; i < k; ++i) {
    std::vector<double> up = f->unit, dn = f->unit;
    const auto ii = static_cast<std::size_t>(i);
    double hu = std::min(h, 1.0 - f->unit[ii]), hd = std::min(h, f->unit[ii]);
    if (hu < 1e-3 || hd < 1e-3) hu = hd = std::max(hu, hd);
    up[ii] = std::min(1.0, f->unit[ii] + hu);
    dn[ii] = std::max(0.0, f->unit[ii] - hd);
    const double ju = std::log(std::max(1e-12, energy(f->composite, up, fitRuns(), true)));
    const double jd = std::log(std::max(1e-12, energy(f->composite, dn, fitRuns(), true)));
    const double a = up[ii] - f->unit[ii], b = f->unit[ii] - dn[ii];
    double second = 0.0;
    if (a > 0 && b > 0) second = 2.0 * (ju * b + jd * a - j0 * (a + b)) / (a * b * (a + b));
    const double slope = unitSlope(*params[ii], f->unit[ii]);
    const double sigmaU = second > 0.0 ? std::sqrt(2.0 / (nEffFit_ * second)) : 0.5;
    double sigma = std::abs(slope) * std::min(0.5, sigmaU);
    if (f->composite.parts.size() > 0) {
      // nominal factors are reported as absolute values
      std::size_t offset = 0;
      for (const auto* part : f->composite.parts) {
        if (ii >= offset && ii < offset + part->fitted.size() && part->name == "nominal") {
          sigma *= nominalBaseValue(params[ii]->key, fitRuns().front()->base);
        }
        offset += part->fitted.size();
      }
    }
    f->uncertainty[keys[ii]] = sigma;
  }
  f->uncertaintyMethod = "curvature of the cost at the optimum";
}

void Engine::prepareFloors(std::size_t i) {
  RunData& d = runs_[i];
  d.index = i;
  d.nominal = simulate(d.base, *d.run, 0);
  sim::JointSimulatorConfig other = d.base;
  other.sensors.seed = o_.floorSeed + i;
  d.twin = simulate(other, *d.run, 0);
  const ChannelMap& twin = d.twin;
  std::vector<double> taus;
  for (const auto& [name, weight] : comparedChannels()) {
    const std::vector<double>* m = d.run->channel(name);
    if (m == nullptr) continue;
    std::size_t finite = 0;
    for (double v : *m) finite += std::isfinite(v) ? 1 : 0;
    if (finite < d.run->size() / 2) continue;
    std::vector<double> diff(d.run->size());
    std::vector<double> resid(d.run->size());
    for (std::size_t k = 0; k < diff.size(); ++k) {
      diff[k] = k < d.skip ? kNaN : d.nominal.at(name)[k] - twin.at(name)[k];
      resid[k] = k < d.skip ? kNaN : (*m)[k] - d.nominal.at(name)[k];
    }
    const double pair = variance(diff) / 2.0;
    const double own = std::pow(safeNoiseFloor(*m), 2);
    double floor2 = pair + std::max(own, pair);
    const double guard = 1e-4 * std::sqrt(variance(*m)) + 1e-12;
    floor2 = std::max(floor2, guard * guard);
    d.ownNoise2.push_back(own);
    d.floorGuard2.push_back(guard * guard);
    d.channels.push_back(name);
    d.weights.push_back(weight);
    d.floors.push_back(std::sqrt(floor2));
    try {
      taus.push_back(effectiveSampleCount(resid));
    } catch (const std::exception&) {
      taus.push_back(1.0);
    }
  }
  if (d.channels.empty()) {
    throw std::invalid_argument(d.run->source + ": no channel to compare");
  }
  // Effective independent samples of the run (median over its channels' residuals).
  std::nth_element(taus.begin(), taus.begin() + taus.size() / 2, taus.end());
  d.effectiveSamples = std::max(1.0, taus[taus.size() / 2]);
  d.fitEffectiveSamples = d.effectiveSamples * static_cast<double>(d.fitSamples - d.skip) /
                          static_cast<double>(d.run->size() - d.skip);
  d.lvdtNoiseMeasured = 0.5 * (safeNoiseLevel(d.run->measured.at("lvdt1")) +
                               safeNoiseLevel(d.run->measured.at("lvdt2")));
  d.lvdtNoiseSimulated =
      0.5 * (safeNoiseLevel(d.nominal.at("lvdt1")) + safeNoiseLevel(d.nominal.at("lvdt2")));
}

ModelResidualEnergy Engine::energyOfModel(const sim::JointSimulatorConfig& model) {
  parallel(runs_.size(), [&](std::size_t i) { prepareFloors(i); });
  ModelResidualEnergy out;
  for (const RunData& d : runs_) {
    const sim::JointSimulatorConfig cfg = configForRun(model, *d.run);
    const ChannelMap a = simulate(cfg, *d.run, 0);
    sim::JointSimulatorConfig other = cfg;
    other.sensors.seed = o_.floorSeed + d.index;
    const std::size_t n = d.run->size();
    const std::vector<double> floors = modelFloorsOf(d, a, simulate(other, *d.run, 0), n);
    out.againstNominalFloors += runEnergy(d, a, n) / static_cast<double>(runs_.size());
    out.againstOwnFloors += runEnergy(d, a, n, &floors) / static_cast<double>(runs_.size());
    out.nominal += runEnergy(d, d.nominal, n) / static_cast<double>(runs_.size());
  }
  return out;
}

DiagnosisResult Engine::run() {
  const auto started = Clock::now();
  const std::clock_t cpuStarted = std::clock();
  DiagnosisResult result;
  result.heldOutMode = given_ ? "given" : "leave-one-run-out";
  progress(std::string("diagnose: ") + std::to_string(fitRuns().size()) + " diagnosis runs, " +
           std::to_string(heldRuns().size()) + " held out" +
           (given_ ? "" : " (none given: holding out by run, leave-one-run-out)"));

  // 1. Nominal replays and residual floors (the nominal simulator against itself with another
  //    noise seed, and the measured channel's own white-noise level).
  parallel(runs_.size(), [&](std::size_t i) { prepareFloors(i); });
  result.channels = runs_.front().channels;
  nEffFit_ = 0.0;
  nEffHeld_ = 0.0;
  for (const RunData* d : fitRuns()) {
    nEffFit_ += d->fitEffectiveSamples;
    if (!given_) nEffHeld_ += d->effectiveSamples;
  }
  for (const RunData* d : heldRuns()) nEffHeld_ += d->effectiveSamples;
  nEffFit_ = std::max(nEffFit_, 2.0);
  nEffHeld_ = std::max(nEffHeld_, 2.0);
  result.effectiveSamples = nEffFit_;
  {
    double e = 0.0;
    for (const RunData* d : fitRuns()) e += runEnergy(*d, d->nominal, d->run->size());
    result.nominalFitEnergy = e / static_cast<double>(fitRuns().size());
    std::vector<const RunData*> held = given_ ? heldRuns() : fitRuns();
    e = 0.0;
    double nrmse = 0.0;
    for (const RunData* d : held) {
      e += runEnergy(*d, d->nominal, d->run->size());
      nrmse += nrmseOf(*d, d->nominal);
    }
    result.nominalHeldOutEnergy = e / static_cast<double>(held.size());
    result.heldOutNrmseBefore = nrmse / static_cast<double>(held.size());
  }
  progress("diagnose: nominal residual energy " + std::to_string(result.nominalFitEnergy) +
           " (diagnosis), " + std::to_string(result.nominalHeldOutEnergy) +
           " (held out); 1 = at the noise floor");

  // 2. Single candidates: the nominal refit first in the list, each effect.
  std::vector<Composite> singles;
  singles.push_back(Composite{{&catalogue_.nominal}});
  std::vector<const CandidateSpec*> chosen;
  for (const auto& e : catalogue_.effects) {
    if (o_.effects.empty() ||
        std::find(o_.effects.begin(), o_.effects.end(), e.name) != o_.effects.end()) {
      chosen.push_back(&e);
    }
  }
  for (const auto& name : o_.effects) {
    if (catalogue_.find(name) == nullptr) {
      throw std::invalid_argument("--effects: '" + name + "' is not in the catalogue " +
                                  catalogue_.path);
    }
  }
  for (const auto* e : chosen) singles.push_back(Composite{{e}});
  std::vector<Fitted> fitted(singles.size());
  std::atomic<int> done{0};
  parallel(singles.size(), [&](std::size_t i) {
    const Composite& c = singles[i];
    if (c.parts.front()->method == FitMethod::NoiseLevel) {
      fitted[i] = fitNoise(*c.parts.front());
    } else {
      const int k = c.dims();
      // Two parameters: a 3 x 3 scan of the box first (boundedSimplex.h): from the centre
      // alone the simplex stays in the basin it starts in (mount_compliance of blind s021,
      // seed 1: both stiffnesses at their bounds, fit energy 35, named as a pair with
      // backlash). Not above two: the centre is the natural start there (the nominal values,
      // zero sensor offsets) and an axial scan would cost 2 k + 1 fits of every run.
      const bool scan = k == 2;
      fitted[i] = fit(c, std::vector<double>(static_cast<std::size_t>(k), 0.5),
                      o_.budgetBase + o_.budgetPerParameter * k + (scan ? scanEvaluations(k) : 0),
                      0.0, fitRuns(), scan);
    }
    progress("diagnose: fitted " + c.name() + " (" + std::to_string(++done) + "/" +
             std::to_string(singles.size()) + "): energy " + std::to_string(fitted[i].fitEnergy) +
             ", " + std::to_string(fitted[i].evaluations) + " simulations");
  });

  // 3. Pairs among the best structural singles (and the nominal refit with the best effect).
  auto fitCriterion = [&](const Fitted& f) {
    return nEffFit_ * std::log(std::max(1e-12, f.fitEnergy)) +
           f.composite.dims() * std::log(nEffFit_);
  };
  std::vector<std::size_t> order;
  for (std::size_t i = 1; i < fitted.size(); ++i) {
    if (!fitted[i].noiseFit) order.push_back(i);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return fitCriterion(fitted[a]) < fitCriterion(fitted[b]);
  });
  // Polish: the simplex's budget often ends before it has converged (a residual energy of 18
  // floors^2 left by mount_compliance in blind s021 of seed 1, its push stiffness 28 % off). The
  // leading effect (two parameters or more) and the nominal refit, its competitor in the
  // verdict, get a second, local search from their optimum with the same budget again when the
  // effect leaves a gap above the `none` threshold; a polish that does not improve is dropped.
  {
    // One parameter: golden section has converged already. The refit is polished only with
    // the effect, so that the two stay on equal terms.
    std::vector<std::size_t> polish;
    if (!order.empty() && fitted[order.front()].composite.dims() >= 2 &&
        fitted[order.front()].fitEnergy > o_.noneThreshold) {
      polish.push_back(order.front());
      if (!fitted[0].noiseFit) polish.push_back(0);
    }
    parallel(polish.size(), [&](std::size_t j) {
      Fitted& f = fitted[polish[j]];
      const int k = f.composite.dims();
      if (k == 0 || !(f.fitEnergy > o_.noneThreshold)) return;
      Fitted again =
          fit(f.composite, f.unit, o_.budgetBase + o_.budgetPerParameter * k, 0.1, fitRuns());
      again.evaluations += f.evaluations;
      if (again.fitEnergy < f.fitEnergy) {
        progress("diagnose: polished " + f.composite.name() + ": energy " +
                 std::to_string(f.fitEnergy) + " -> " + std::to_string(again.fitEnergy));
        f = std::move(again);
      } else {
        f.evaluations = again.evaluations;
      }
    });
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return fitCriterion(fitted[a]) < fitCriterion(fitted[b]);
    });
  }
  const double bestSingleEnergy =
      order.empty() ? fitted[0].fitEnergy
                    : std::min(fitted[0].fitEnergy, fitted[order.front()].fitEnergy);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  if (bestSingleEnergy > o_.noneThreshold && !order.empty()) {
    pairs.emplace_back(0, order.front());
    const std::size_t top = std::min<std::size_t>(order.size(), o_.pairsFromTopSingles);
    for (std::size_t a = 0; a < top; ++a) {
      for (std::size_t b = a + 1; b < top; ++b) pairs.emplace_back(order[a], order[b]);
    }
  }
  std::vector<Fitted> pairFits(pairs.size());
  parallel(pairs.size(), [&](std::size_t i) {
    const Fitted& a = fitted[pairs[i].first];
    const Fitted& b = fitted[pairs[i].second];
    Composite c{{a.composite.parts.front(), b.composite.parts.front()}};
    std::vector<double> start = a.unit;
    start.insert(start.end(), b.unit.begin(), b.unit.end());
    const int k = c.dims();
    pairFits[i] = fit(c, start, o_.budgetBase + o_.budgetPerParameter * k / 2, 0.15, fitRuns());
    progress("diagnose: fitted pair " + c.name() + ": energy " +
             std::to_string(pairFits[i].fitEnergy));
  });
  for (auto& p : pairFits) fitted.push_back(std::move(p));
  Fitted none;
  none.fitEnergy = result.nominalFitEnergy;
  fitted.push_back(none);

  // 4. Held-out evaluation: every candidate on the given held-out runs; in leave-one-run-out
  //    mode, the best few by the fit criterion (always the nominal refit and no effect).
  std::vector<std::size_t> heldOrder(fitted.size());
  std::iota(heldOrder.begin(), heldOrder.end(), 0);
  std::sort(heldOrder.begin(), heldOrder.end(), [&](std::size_t a, std::size_t b) {
    return fitCriterion(fitted[a]) < fitCriterion(fitted[b]);
  });
  std::vector<std::size_t> toEvaluate;
  for (std::size_t i : heldOrder) {
    const bool always = i == 0 || fitted[i].composite.parts.empty() || fitted[i].noiseFit;
    if (given_ || always || static_cast<int>(toEvaluate.size()) < o_.heldOutCandidates + 2) {
      toEvaluate.push_back(i);
    }
  }
  progress("diagnose: held-out evaluation of " + std::to_string(toEvaluate.size()) +
           " candidates (" + result.heldOutMode + ")");
  parallel(toEvaluate.size(), [&](std::size_t j) { evaluateHeldOut(&fitted[toEvaluate[j]]); });

  for (auto& f : fitted) {
    const double e = f.heldOutDone ? f.heldOutEnergy : f.fitEnergy;
    f.criterion =
        nEffHeld_ * std::log(std::max(1e-12, e)) + f.composite.dims() * std::log(nEffFit_);
  }
  std::vector<std::size_t> ranked(fitted.size());
  std::iota(ranked.begin(), ranked.end(), 0);
  std::sort(ranked.begin(), ranked.end(), [&](std::size_t a, std::size_t b) {
    if (fitted[a].heldOutDone != fitted[b].heldOutDone) return fitted[a].heldOutDone;
    return fitted[a].criterion < fitted[b].criterion;
  });

  // 5. Verdict.
  // The explained fraction of the held-out gap above the floor. When the held-out runs hardly
  // show a gap (the effect is seen on a few diagnosis runs only, e.g. a fast PRBS) a held-out
  // fraction would divide by noise: the diagnosis runs' gap is judged instead, and the candidate
  // must not make the held-out runs worse.
  const double heldGap = result.nominalHeldOutEnergy - 1.0;
  const double fitGap = result.nominalFitEnergy - 1.0;
  auto explained = [&](const Fitted& f) {
    if (!f.heldOutDone) return 0.0;
    if (heldGap >= o_.significantGain) {
      const double own = (result.nominalHeldOutEnergy - f.heldOutEnergy) / heldGap;
      // A candidate judged against its own replay spread must also predict: a model that only
      // scatters widely (a very soft mount under a gap it does not make: blind s001 of seed 3,
      // 7774 -> 193 against its spread, 7786 against the nominal floors) explains nothing.
      if (!f.noiseFit && !f.composite.parts.empty()) {
        const double predicted =
            (result.nominalHeldOutEnergy - f.heldOutNominalFloorsEnergy) / heldGap;
        if (predicted < o_.predictedFraction) return std::min(own, predicted);
      }
      return own;
    }
    if (fitGap < o_.significantGain ||
        f.heldOutEnergy > result.nominalHeldOutEnergy + 0.5 * o_.significantGain) {
      return 0.0;
    }
    return (result.nominalFitEnergy - f.fitEnergy) / fitGap;
  };
  // A gap below the `none` threshold still counts when a candidate removes a significant part
  // of it on the held-out and on the diagnosis runs alike: the threshold allows for a floor
  // estimated too low, so it must not also hide what a fitted effect demonstrably predicts.
  auto significant = [&](const Fitted& f) {
    if (!f.heldOutDone || f.noiseFit || f.composite.parts.empty()) return false;
    const double heldGain = result.nominalHeldOutEnergy - f.heldOutEnergy;
    const double fitGain = result.nominalFitEnergy - f.fitEnergy;
    return heldGain >= o_.significantGain && fitGain >= o_.significantGain &&
           heldGain >= o_.explainedFraction * std::max(heldGap, 0.0);
  };
  const Fitted* nominalRefit = &fitted[0];
  const Fitted* bestStructural = nullptr;
  for (std::size_t i : ranked) {
    const Fitted& f = fitted[i];
    if (!f.heldOutDone || f.noiseFit || f.composite.parts.empty()) continue;
    if (bestStructural == nullptr) bestStructural = &f;
  }
  const Fitted* noiseFit = nullptr;
  for (const auto& f : fitted) {
    if (f.noiseFit) noiseFit = &f;
  }
  // A higher LVDT noise than the model's: its level measured against the nominal simulation's.
  double measuredNoise = 0.0, simulatedNoise = 0.0;
  for (const RunData* d : fitRuns()) {
    measuredNoise += d->lvdtNoiseMeasured;
    simulatedNoise += d->lvdtNoiseSimulated;
  }
  const double q = nominal_.actuator.sensors.lvdtResolution;
  result.lvdtNoiseRatio = measuredNoise / std::max(simulatedNoise, 0.3 * q * fitRuns().size());
  const bool noiseExcess = noiseFit != nullptr && result.lvdtNoiseRatio > o_.noiseExcessRatio;
  bool atFloor = std::max(result.nominalFitEnergy, result.nominalHeldOutEnergy) <= o_.noneThreshold;
  if (noiseExcess && !atFloor) {
    // The extra LVDT noise also travels round the loop into the forces and commands, coloured:
    // judge "at the floor" against floors made by the simulator with the fitted noise level.
    std::vector<double> energies(runs_.size());
    parallel(runs_.size(), [&](std::size_t i) {
      RunData d = runs_[i];
      sim::JointSimulatorConfig a = configFor(noiseFit->composite, noiseFit->unit, d.base);
      sim::JointSimulatorConfig b = a;
      b.sensors.seed = o_.floorSeed + 7 * i + 3;
      const ChannelMap sa = simulate(a, *d.run, 0), sb = simulate(b, *d.run, 0);
      for (std::size_t c = 0; c < d.channels.size(); ++c) {
        std::vector<double> diff(d.run->size(), kNaN);
        for (std::size_t k = d.skip; k < diff.size(); ++k) {
          diff[k] = sa.at(d.channels[c])[k] - sb.at(d.channels[c])[k];
        }
        const double pair = variance(diff) / 2.0;
        d.floors[c] = std::sqrt(std::max(d.floors[c] * d.floors[c], 2.0 * pair));
      }
      energies[i] = runEnergy(d, d.nominal, d.run->size());
    });
    double fitE = 0.0, heldE = 0.0;
    int fitN = 0, heldN = 0;
    for (std::size_t i = 0; i < runs_.size(); ++i) {
      if (!runs_[i].heldOut) {
        fitE += energies[i];
        ++fitN;
      }
      if (runs_[i].heldOut == given_) {
        heldE += energies[i];
        ++heldN;
      }
    }
    atFloor = std::max(fitE / fitN, heldE / heldN) <= o_.noneThreshold;
    progress("diagnose: LVDT noise " + std::to_string(result.lvdtNoiseRatio) +
             " x the model's; nominal residual energy against the noisy floor " +
             std::to_string(fitE / fitN) + " / " + std::to_string(heldE / heldN));
  }
  const Fitted* significantCandidate = nullptr;
  if (atFloor) {
    for (std::size_t i : ranked) {
      if (significant(fitted[i])) {
        significantCandidate = &fitted[i];
        break;
      }
    }
    if (significantCandidate != nullptr) {
      atFloor = false;
      progress("diagnose: the nominal residual is below the none threshold, but " +
               significantCandidate->composite.name() + " lowers it from " +
               std::to_string(result.nominalHeldOutEnergy) + " to " +
               std::to_string(significantCandidate->heldOutEnergy) + " on the held-out runs");
    }
  }
  Verdict& v = result.verdict;
  const Fitted* winner = nullptr;
  if (atFloor) {
    v.kind = "none";
    v.confidence = std::clamp(
        1.0 - 0.5 * (std::max(result.nominalFitEnergy, result.nominalHeldOutEnergy) - 1.0) /
                  (o_.noneThreshold - 1.0),
        0.5, 0.99);
    v.reason = "the nominal residual is at the noise floor (energy " +
               std::to_string(result.nominalHeldOutEnergy) + " held out, threshold " +
               std::to_string(o_.noneThreshold) + ")";
  } else if (bestStructural != nullptr) {
    const Fitted* best = bestStructural;
    bool effectNamed = std::find(best->composite.parts.begin(), best->composite.parts.end(),
                                 &catalogue_.nominal) == best->composite.parts.end() ||
                       best->composite.parts.size() > 1;
    if (effectNamed && nominalRefit->heldOutDone) {
      // Name an effect only when it explains what the nominal refit cannot.
      const double refitGap = nominalRefit->heldOutEnergy - 1.0;
      if (!(best->heldOutEnergy - 1.0 < (1.0 - o_.effectMargin) * refitGap)) {
        best = nominalRefit;
        effectNamed = false;
      }
    }
    const double phi = explained(*best);
    if (phi < o_.explainedFraction) {
      v.kind = "unexplained";
      v.confidence = std::clamp(1.0 - std::max(0.0, phi), 0.0, 1.0);
      v.reason = "the best candidate (" + best->composite.name() + ") removes only " +
                 std::to_string(static_cast<int>(std::round(100 * std::max(0.0, phi)))) +
                 " % of the held-out gap";
      const double ownFraction =
          heldGap >= o_.significantGain
              ? (result.nominalHeldOutEnergy - best->heldOutEnergy) / heldGap
              : 0.0;
      if (ownFraction >= o_.explainedFraction) {
        v.reason += " (against the spread of its own replays it would remove " +
                    std::to_string(static_cast<int>(std::round(100 * ownFraction))) +
                    " %, but its replays come no closer to the runs than the nominal model's)";
      }
    } else {
      winner = best;
      std::vector<std::string> effects;
      for (const auto* p : best->composite.parts) {
        if (p->name != "nominal") effects.push_back(p->name);
      }
      v.kind = effects.empty() ? "nominal" : effects.size() == 1 ? "effect" : "pair";
      v.effects = effects;
      // Confidence: how much of the gap it removes, times its weight against the runner-up.
      double sum = 0.0;
      for (const auto& f : fitted) {
        if (!f.heldOutDone || f.noiseFit || &f == best) continue;
        sum += std::exp(-std::min(50.0, (f.criterion - best->criterion) / 2.0));
      }
      const double weight = 1.0 / (1.0 + sum);
      v.confidence = std::clamp(std::min(1.0, phi) * weight, 0.0, 1.0);
      v.reason = best->composite.name() + " removes " +
                 std::to_string(static_cast<int>(std::round(100 * std::min(1.0, phi)))) +
                 " % of the held-out gap above the floor";
      // A parameter pinned at its bound: the truth may lie beyond the catalogue's range (an
      // error larger than the refit's tolerance, an effect in another form).
      std::vector<std::string> pinned;
      const std::vector<std::string> keys = parameterKeys(best->composite);
      for (std::size_t i = 0; i < best->unit.size() && i < keys.size(); ++i) {
        if (best->unit[i] < 0.01 || best->unit[i] > 0.99) pinned.push_back(keys[i]);
      }
      if (!pinned.empty()) {
        v.confidence *= 0.7;
        v.reason += "; at the bound of its range:";
        for (const auto& k : pinned) v.reason += " " + k;
        v.reason += " (the truth may lie beyond it)";
      }
    }
  }
  if (noiseExcess && (v.kind == "none" || v.kind == "effect" || v.kind == "nominal")) {
    const double conf =
        std::clamp((result.lvdtNoiseRatio - 1.0) / result.lvdtNoiseRatio, 0.5, 0.99);
    if (v.kind == "none") {
      v.kind = "effect";
      v.effects = {"lvdt_noise"};
      v.confidence = conf;
      v.reason = "the LVDT white-noise level is " + std::to_string(result.lvdtNoiseRatio) +
                 " times the model's; the residual is otherwise at the floor";
      winner = noiseFit;
    } else if (v.kind == "effect") {
      v.kind = "pair";
      v.effects.push_back("lvdt_noise");
      v.reason +=
          "; and the LVDT noise is " + std::to_string(result.lvdtNoiseRatio) + " times the model's";
    }
  }

  // 6. Uncertainty of the leading candidates (curvature where no fold spread exists).
  std::vector<Fitted*> leading;
  for (std::size_t i : ranked) {
    if (leading.size() < 3 && fitted[i].composite.dims() > 0 && !fitted[i].noiseFit) {
      leading.push_back(&fitted[i]);
    }
  }
  if (winner != nullptr && std::find(leading.begin(), leading.end(), winner) == leading.end()) {
    leading.push_back(const_cast<Fitted*>(winner));
  }
  parallel(leading.size(), [&](std::size_t i) { curvature(leading[i]); });

  // The augmented model: nominal + winner (+ the noise level when named with it).
  Composite augmentedComposite;
  std::vector<double> augmentedUnit;
  if (winner != nullptr) {
    augmentedComposite = winner->composite;
    augmentedUnit = winner->unit;
    if (v.kind == "pair" && winner != noiseFit && noiseFit != nullptr &&
        std::find(v.effects.begin(), v.effects.end(), "lvdt_noise") != v.effects.end()) {
      augmentedComposite.parts.push_back(noiseFit->composite.parts.front());
      augmentedUnit.push_back(noiseFit->unit.front());
    }
    v.parameters = parametersFor(augmentedComposite, augmentedUnit, runs_.front().base);
    for (const auto& [key, s] : winner->uncertainty) v.uncertainty[key] = s;
  }
  result.augmented = configFor(augmentedComposite, augmentedUnit, nominal_);

  // 7. Candidates for the report, ranked.
  int rank = 0;
  for (std::size_t i : ranked) {
    const Fitted& f = fitted[i];
    CandidateResult c;
    c.name = f.composite.name();
    for (const auto* p : f.composite.parts) {
      c.components.push_back(p->name);
      if (p->name != "nominal") c.effects.push_back(p->name);
    }
    c.parameters = parametersFor(f.composite, f.unit, runs_.front().base);
    c.uncertainty = f.uncertainty;
    c.uncertaintyMethod = f.uncertaintyMethod;
    c.unit = f.unit;
    c.parameterCount = f.composite.dims();
    c.evaluations = f.evaluations;
    c.fitEnergy = f.fitEnergy;
    c.heldOutEnergy = f.heldOutDone ? f.heldOutEnergy : kNaN;
    c.heldOutNrmse = f.heldOutDone ? f.heldOutNrmse : kNaN;
    c.heldOutNominalFloorsEnergy = f.heldOutDone ? f.heldOutNominalFloorsEnergy : kNaN;
    c.criterion = f.criterion;
    c.explained = explained(f);
    c.rank = ++rank;
    result.candidates.push_back(c);
  }

  // 8. Replays for the report and the before/after scores.
  progress("diagnose: final replays for the report");
  result.replays.resize(runs_.size());
  double afterNrmse = 0.0;
  int afterCount = 0;
  parallel(runs_.size(), [&](std::size_t i) {
    const RunData& d = runs_[i];
    RunReplays& r = result.replays[i];
    r.run = d.run;
    r.heldOut = d.heldOut;
    r.nominal = d.nominal;
    r.nominalTwin = d.twin;
    std::vector<double> u = augmentedUnit;
    if (winner != nullptr && !given_ && !d.heldOut && winner->foldUnits.size() == runs_.size()) {
      u = winner->foldUnits[i];  // the held-out prediction of this run
      if (augmentedUnit.size() > u.size()) u.push_back(augmentedUnit.back());
    }
    const sim::JointSimulatorConfig cfg = configFor(augmentedComposite, u, d.base);
    r.augmented = winner != nullptr ? simulate(cfg, *d.run, 0) : d.nominal;
    sim::JointSimulatorConfig twin = cfg;
    twin.sensors.seed = o_.floorSeed + i;  // as the nominal floor replay's
    r.augmentedTwin = winner != nullptr ? simulate(twin, *d.run, 0) : d.twin;
    const double start = threadCpuSeconds();
    r.nominalReinit = reinitialisedReplay(d.base, *d.run, o_.windowSeconds, o_.leadInSeconds);
    r.augmentedReinit = winner != nullptr
                            ? reinitialisedReplay(cfg, *d.run, o_.windowSeconds, o_.leadInSeconds)
                            : r.nominalReinit;
    account(start, d.run->duration() * (winner != nullptr ? 2.0 : 1.0));
    for (std::size_t c = 0; c < d.channels.size(); ++c) r.floors[d.channels[c]] = d.floors[c];
  });
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    const RunData& d = runs_[i];
    const RunReplays& r = result.replays[i];
    if (d.heldOut == given_) {
      afterNrmse += nrmseOf(d, r.augmented);
      ++afterCount;
    }
    for (std::size_t c = 0; c < d.channels.size(); ++c) {
      const std::string& ch = d.channels[c];
      ChannelScore s;
      s.run = d.run->name;
      s.channel = ch;
      s.heldOut = d.heldOut;
      s.floor = d.floors[c];
      std::vector<double> m(d.run->measured.at(ch).begin() + static_cast<std::ptrdiff_t>(d.skip),
                            d.run->measured.at(ch).end());
      auto tail = [&](const ChannelMap& map) {
        std::vector<double> x(map.at(ch).begin() + static_cast<std::ptrdiff_t>(d.skip),
                              map.at(ch).end());
        x.resize(m.size(), kNaN);
        return x;
      };
      const std::vector<double> before = tail(r.nominal), after = tail(r.augmented);
      try {
        s.nrmseBefore = normalisedRmsError(m, before);
        s.nrmseAfter = normalisedRmsError(m, after);
        s.fitBefore = fitPercent(m, before);
        s.fitAfter = fitPercent(m, after);
      } catch (const std::exception&) {
        s.nrmseBefore = s.nrmseAfter = s.fitBefore = s.fitAfter = kNaN;
      }
      RunData one = d;
      one.channels = {ch};
      one.weights = {1.0};
      one.floors = {d.floors[c]};
      s.energyBefore = runEnergy(one, r.nominal, d.run->size());
      s.energyAfter = runEnergy(one, r.augmented, d.run->size());
      result.scores.push_back(s);
    }
  }
  result.heldOutNrmseAfter = afterCount > 0 ? afterNrmse / afterCount : kNaN;
  result.heldOutShrink = result.heldOutNrmseBefore > 0.0
                             ? 1.0 - result.heldOutNrmseAfter / result.heldOutNrmseBefore
                             : 0.0;
  result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
  result.cpuSeconds = static_cast<double>(std::clock() - cpuStarted) / CLOCKS_PER_SEC;
  result.simulationSeconds = static_cast<double>(simNanos_.load()) * 1e-9;
  result.simulatedSeconds = simulated_;
  result.simulations = simulations_.load();
  progress("diagnose: verdict " + v.kind + " (" + v.reason + ")");
  return result;
}

}  // namespace

const std::vector<std::pair<std::string, double>>& comparedChannels() {
  static const std::vector<std::pair<std::string, double>> channels = {
      {"gamma", 1.0},  {"lvdt1", 0.5},  {"lvdt2", 0.5}, {"fs1", 0.5}, {"fs2", 0.5},
      {"f1_cmd", 0.5}, {"f2_cmd", 0.5}, {"i1", 0.5},    {"i2", 0.5}};
  return channels;
}

DiagnosisResult diagnose(const std::vector<RecordedRun>& diagnosis,
                         const std::vector<RecordedRun>& heldOut,
                         const sim::JointSimulatorConfig& nominal,
                         const EffectsCatalogue& catalogue, const DiagnosisOptions& options) {
  if (diagnosis.empty()) throw std::invalid_argument("diagnose: no diagnosis runs given (--on)");
  if (heldOut.empty() && diagnosis.size() < 2) {
    throw std::invalid_argument(
        "diagnose: one diagnosis run and no held-out run: leave-one-run-out needs at least 2 "
        "runs (give --held-out or more --on runs)");
  }
  Engine engine(diagnosis, heldOut, nominal, catalogue, options);
  return engine.run();
}

ModelResidualEnergy modelResidualEnergy(const std::vector<RecordedRun>& runs,
                                        const sim::JointSimulatorConfig& nominal,
                                        const sim::JointSimulatorConfig& model,
                                        const DiagnosisOptions& options) {
  if (runs.empty()) throw std::invalid_argument("modelResidualEnergy: no runs");
  static const EffectsCatalogue noCatalogue;
  Engine engine(runs, {}, nominal, noCatalogue, options);
  return engine.energyOfModel(model);
}

}  // namespace rigbench::diagnosis
