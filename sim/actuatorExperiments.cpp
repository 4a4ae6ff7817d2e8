#include "sim/actuatorExperiments.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>
#include <sstream>

#include "sim/targetTable.h"

namespace rigbench::sim {

namespace {
constexpr double kTwoPi = 6.283185307179586;

// Complex amplitude of harmonic h of frequency f in y (sampled at dt from t0): 2/N sum y e^-jwt.
std::complex<double> harmonic(const std::vector<double>& y, double dt, double t0, double f, int h) {
  std::complex<double> sum = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) {
    const double phase = kTwoPi * f * h * (t0 + static_cast<double>(k) * dt);
    sum += y[k] * std::complex<double>(std::cos(phase), -std::sin(phase));
  }
  return 2.0 * sum / static_cast<double>(y.size());
}

double mean(const std::vector<double>& y, std::size_t from) {
  if (from >= y.size()) return 0.0;
  return std::accumulate(y.begin() + static_cast<std::ptrdiff_t>(from), y.end(), 0.0) /
         static_cast<double>(y.size() - from);
}

struct SineRun {
  std::vector<double> stimulus;
  std::vector<double> force;
  double t0 = 0.0;  // time of the first recorded sample
  double dt = 0.0;
};

// Runs a sine stimulus; records whole cycles after settling.
SineRun runSine(const ActuatorConfig& config, ForceLoop loop, double amplitude, double f,
                double minCycles) {
  Actuator actuator(config, loop);
  const double dt = config.samplePeriod;
  const double period = 1.0 / f;
  const double settle = std::max(0.1, 2.0 * period);
  const double cycles = std::max(minCycles, std::ceil(0.1 * f));
  const auto settleSteps = static_cast<long>(std::ceil(settle / dt));
  const auto recordSteps = static_cast<long>(std::llround(cycles * period / dt));
  SineRun run;
  run.dt = dt;
  run.t0 = static_cast<double>(settleSteps) * dt;
  run.stimulus.reserve(static_cast<std::size_t>(recordSteps));
  run.force.reserve(static_cast<std::size_t>(recordSteps));
  ActuatorOutput out;
  for (long k = 0; k < settleSteps + recordSteps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const double u = amplitude * std::sin(kTwoPi * f * t);
    ActuatorInput in;
    if (loop == ForceLoop::OpenLoop) {
      in.currentCommand = u;
    } else {
      in.forceCommand = u;
    }
    actuator.step(in, &out);
    if (k >= settleSteps) {
      run.stimulus.push_back(u);
      // The force at the end of step k belongs to time t + dt.
      run.force.push_back(out.sensedForce);
    }
  }
  return run;
}

double bandAttenuation(double db) { return std::pow(10.0, -db / 20.0); }

std::string format(double value, int precision = 4) {
  std::ostringstream out;
  out.precision(precision);
  out << value;
  return out.str();
}

// Why a target misses when it does: the evidence behind each documented miss (docs/model.md,
// "Targets the model misses"). Only appended to targets that actually miss.
void explainMisses(std::vector<TargetResult>* results) {
  const char* phase =
      "the published linear blocks (G(z), D(z), load cell, zero-order hold) have -131 deg at "
      "95 Hz and reach -180 deg only near 185 Hz; the nonlinear blocks add at most about -20 deg "
      "without removing the loop gain, so the proportional loop's critical frequency stays near "
      "175 Hz (tried: hysteresis linear share 5-95 %, play thresholds 0.005-0.06 A, damping "
      "sharpness 1-5 /(cm/s) and offsets -2 to -0.4 cm/s, underlap 2.2-3.2e-3 cm)";
  const char* leadLag =
      "raising the static loop gain enough (underlap 2.2e-3 cm gave about A7 4.2, A10 7.7 N) makes "
      "the "
      "lead-lag loop, whose high-frequency gain 6.75 exceeds the onset gain near 175 Hz, "
      "oscillate (A12 about 60 %, A13 fails); the chosen gain keeps A12/A13 in band";
  for (TargetResult& r : *results) {
    if (r.pass) continue;
    std::string why;
    if (r.id == "A4" || r.id == "A5" || r.id == "A8") why = phase;
    if (r.id == "A7" || r.id == "A10") why = std::string(leadLag) + "; " + phase;
    if (r.id == "A11") {
      why =
          "the lead-lag's direct term K_a 6.75 x 200 N = 1.76 A saturates the valve current, "
          "and F~ needs only about 3e-4 cm of the 7e-3 cm valve swing to reach 200 N, so the "
          "valve (8.3 ms time constant) gets there in about 1 ms; the hysteresis span (Fig. "
          "2.8b) and the F~ transition (Fig. 2.6) fix that ratio";
    }
    if (!why.empty()) r.note += (r.note.empty() ? "" : "; ") + std::string("MISS: ") + why;
  }
}
}  // namespace

Record simulate(const ActuatorConfig& config, ForceLoop loop,
                const std::function<double(double)>& command, double duration) {
  Actuator actuator(config, loop);
  const double dt = config.samplePeriod;
  const auto steps = static_cast<long>(std::ceil(duration / dt));
  Record record;
  record.time.reserve(static_cast<std::size_t>(steps));
  record.command.reserve(static_cast<std::size_t>(steps));
  record.force.reserve(static_cast<std::size_t>(steps));
  ActuatorOutput out;
  for (long k = 0; k < steps; ++k) {
    const double u = command(static_cast<double>(k) * dt);
    ActuatorInput in;
    (loop == ForceLoop::OpenLoop ? in.currentCommand : in.forceCommand) = u;
    actuator.step(in, &out);
    record.time.push_back(out.time);
    record.command.push_back(u);
    record.force.push_back(out.sensedForce);
  }
  return record;
}

double staticForce(const ActuatorConfig& config, double currentCommand, double duration) {
  Actuator actuator(config, ForceLoop::OpenLoop);
  const auto steps = static_cast<long>(std::ceil(duration / config.samplePeriod));
  std::vector<double> force;
  force.reserve(static_cast<std::size_t>(steps));
  ActuatorInput in;
  in.currentCommand = currentCommand;
  ActuatorOutput out;
  for (long k = 0; k < steps; ++k) {
    actuator.step(in, &out);
    force.push_back(out.sensedForce);
  }
  return mean(force, force.size() * 4 / 5);
}

double sineGain(const ActuatorConfig& config, ForceLoop loop, double amplitude,
                double frequencyHz) {
  const SineRun run = runSine(config, loop, amplitude, frequencyHz, 4.0);
  const auto in = harmonic(run.stimulus, run.dt, run.t0, frequencyHz, 1);
  const auto out = harmonic(run.force, run.dt, run.t0 + run.dt, frequencyHz, 1);
  return std::abs(out) / std::abs(in);
}

double bandwidth(const ActuatorConfig& config, ForceLoop loop, double amplitude,
                 double attenuationDb, double referenceHz, double maxHz) {
  const double threshold =
      sineGain(config, loop, amplitude, referenceHz) * bandAttenuation(attenuationDb);
  double low = referenceHz;
  double high = maxHz;
  bool found = false;
  for (double f = referenceHz * 1.25; f <= maxHz * 1.0001; f *= 1.25) {
    if (sineGain(config, loop, amplitude, f) < threshold) {
      high = f;
      found = true;
      break;
    }
    low = f;
  }
  if (!found) return maxHz;
  while (high / low > 1.005) {
    const double mid = std::sqrt(low * high);
    (sineGain(config, loop, amplitude, mid) < threshold ? high : low) = mid;
  }
  return std::sqrt(low * high);
}

Oscillation freeOscillation(const ActuatorConfig& config, double kf, double duration) {
  ActuatorConfig c = config;
  c.controller.kf = kf;
  Actuator actuator(c, ForceLoop::Proportional);
  const double dt = c.samplePeriod;
  const auto steps = static_cast<long>(std::ceil(duration / dt));
  const auto window = static_cast<long>(std::llround(0.2 / dt));
  std::vector<double> force;
  force.reserve(static_cast<std::size_t>(steps));
  ActuatorOutput out;
  for (long k = 0; k < steps; ++k) {
    ActuatorInput in;
    in.forceCommand = static_cast<double>(k) * dt < 0.005 ? 20.0 : 0.0;
    actuator.step(in, &out);
    force.push_back(out.sensedForce);
  }
  auto rmsOf = [&](long from, long to, double* meanOut) {
    double m = 0.0;
    for (long k = from; k < to; ++k) m += force[static_cast<std::size_t>(k)];
    m /= static_cast<double>(to - from);
    double s = 0.0;
    for (long k = from; k < to; ++k) {
      const double d = force[static_cast<std::size_t>(k)] - m;
      s += d * d;
    }
    if (meanOut != nullptr) *meanOut = m;
    return std::sqrt(s / static_cast<double>(to - from));
  };
  Oscillation result;
  double lastMean = 0.0;
  result.rms = rmsOf(steps - window, steps, &lastMean);
  result.earlierRms = rmsOf(steps - 2 * window, steps - window, nullptr);
  int crossings = 0;
  for (long k = steps - window + 1; k < steps; ++k) {
    const double a = force[static_cast<std::size_t>(k - 1)] - lastMean;
    const double b = force[static_cast<std::size_t>(k)] - lastMean;
    if ((a < 0.0) != (b < 0.0)) ++crossings;
  }
  result.frequencyHz = 0.5 * crossings / 0.2;
  result.sustained = result.rms > 1.0 && result.rms >= 0.8 * result.earlierRms;
  return result;
}

LimitCycleOnset limitCycleOnset(const ActuatorConfig& config, double kfLow, double kfHigh) {
  double below = kfLow;
  double above = -1.0;
  for (double kf = kfLow; kf <= kfHigh + 1e-9; kf += 0.05) {
    if (freeOscillation(config, kf).sustained) {
      above = kf;
      break;
    }
    below = kf;
  }
  if (above < 0.0) return {kfHigh + 1.0, 0.0};
  while (above - below > 0.005) {
    const double mid = 0.5 * (below + above);
    (freeOscillation(config, mid).sustained ? above : below) = mid;
  }
  return {above, freeOscillation(config, above).frequencyHz};
}

StepMetrics forceStep(const ActuatorConfig& config, ForceLoop loop, double stepN, double duration) {
  const double dt = config.samplePeriod;
  const double stepTime = 0.05;
  StepMetrics m;
  m.record = simulate(
      config, loop, [&](double t) { return t >= stepTime ? stepN : 0.0; }, duration);
  const auto& f = m.record.force;
  const auto& t = m.record.time;
  const double final = mean(f, f.size() - static_cast<std::size_t>(std::llround(0.1 / dt)));
  m.steadyStateError = stepN - final;
  double t10 = -1.0;
  double t90 = -1.0;
  double peak = 0.0;
  double lastOutside = stepTime;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (t[k] < stepTime) continue;
    const double y = f[k] / final;
    if (t10 < 0.0 && y >= 0.1) t10 = t[k];
    if (t90 < 0.0 && y >= 0.9) t90 = t[k];
    peak = std::max(peak, y);
    if (std::abs(y - 1.0) > 0.05) lastOutside = t[k];
  }
  m.riseTime = (t10 >= 0.0 && t90 >= 0.0) ? t90 - t10 : duration;
  m.overshoot = std::max(0.0, peak - 1.0);
  m.settlingTime = lastOutside - stepTime;
  return m;
}

double zeroCommandResidual(const ActuatorConfig& config) {
  Actuator actuator(config, ForceLoop::LeadLag);
  const double dt = config.samplePeriod;
  const auto steps = static_cast<long>(std::llround(0.8 / dt));
  const auto last = static_cast<long>(std::llround(0.1 / dt));
  double sum = 0.0;
  ActuatorOutput out;
  for (long k = 0; k < steps; ++k) {
    ActuatorInput in;
    in.forceCommand = static_cast<double>(k) * dt < 0.3 ? 200.0 : 0.0;
    actuator.step(in, &out);
    if (k >= steps - last) sum += out.sensedForce;
  }
  return std::abs(sum / static_cast<double>(last));
}

double lowFrequencyError(const ActuatorConfig& config, double amplitude, double frequencyHz) {
  Actuator actuator(config, ForceLoop::Proportional);
  const double dt = config.samplePeriod;
  const auto cycle = static_cast<long>(std::llround(1.0 / (frequencyHz * dt)));
  double worst = 0.0;
  ActuatorOutput out;
  for (long k = 0; k < 2 * cycle; ++k) {
    ActuatorInput in;
    in.forceCommand = amplitude * std::sin(kTwoPi * frequencyHz * static_cast<double>(k) * dt);
    actuator.step(in, &out);
    const double next =
        amplitude * std::sin(kTwoPi * frequencyHz * static_cast<double>(k + 1) * dt);
    if (k >= cycle) worst = std::max(worst, std::abs(next - out.sensedForce));
  }
  return worst;
}

double sineDistortion(const ActuatorConfig& config, double amplitude, double frequencyHz) {
  const SineRun run = runSine(config, ForceLoop::Proportional, amplitude, frequencyHz, 8.0);
  const double fundamental = std::abs(harmonic(run.force, run.dt, run.t0 + run.dt, frequencyHz, 1));
  double harmonics = 0.0;
  for (int h = 2; h <= 10; ++h) {
    harmonics += std::norm(harmonic(run.force, run.dt, run.t0 + run.dt, frequencyHz, h));
  }
  return std::sqrt(harmonics) / fundamental;
}

DampingCheck checkDampingCurves(const ActuatorConfig& config) {
  const HydraulicDamping damping(config.damping, config.supplyPressure);
  const DampingConfig& d = config.damping;
  DampingCheck check;
  check.topCurveAt35 = damping.force(0.0, 0.035);
  check.monotoneInVelocity = true;
  check.decreasingInOpening = true;
  check.odd = true;
  for (std::size_t i = 0; i < d.knotCount; ++i) {
    double previous = 0.0;
    for (int k = 1; k <= 350; ++k) {
      const double v = 1e-4 * k;  // 0.01 cm/s steps up to 3.5 cm/s
      const double f = damping.force(d.openings[i], v);
      if (!(f > previous)) check.monotoneInVelocity = false;
      if (std::abs(f + damping.force(d.openings[i], -v)) > 1e-9 * std::abs(f)) check.odd = false;
      if (i > 0 && f > damping.force(d.openings[i - 1], v)) check.decreasingInOpening = false;
      previous = f;
    }
  }
  return check;
}

HysteresisCheck checkHysteresis(const ActuatorConfig& config) {
  ValveHysteresis h(config.hysteresis);
  const double span = h.span();
  HysteresisCheck check;
  check.loopWidth = h.descendingBranch(0.0) - h.ascendingBranch(0.0);
  check.minorLoopsInside = true;
  check.minorLoopsClose = true;
  // Round-off allowance: 1e-12 of the loop's position range.
  const double tolerance = 1e-12 * (h.ascendingBranch(span) - h.ascendingBranch(-span));
  // Walk: saturate low, then nested reversals; every visited point must lie inside the loop.
  auto visit = [&](double from, double to) {
    const int n = 200;
    for (int k = 1; k <= n; ++k) {
      const double i = from + (to - from) * k / n;
      const double x = h.update(i);
      if (x < h.ascendingBranch(i) - tolerance || x > h.descendingBranch(i) + tolerance) {
        check.minorLoopsInside = false;
      }
    }
    return h.output();
  };
  visit(0.0, -span);
  visit(-span, span);
  visit(span, -span);
  // Minor loops (approach, reversal a, reversal b): arrive at a moving away from b, go to b and
  // back; with return-point memory the state at a is restored exactly. The third and fourth lie
  // inside the second (nested minor loops).
  const double loops[][3] = {{-0.9, 0.6, -0.2},
                             {0.9, -0.5, 0.3},
                             {-0.5, 0.1, -0.3},
                             {0.1, -0.25, 0.0},
                             {-1.0, -0.1, -0.8}};
  double previous = -span;
  for (const auto& l : loops) {
    visit(previous, l[0] * span);
    const double atA = visit(l[0] * span, l[1] * span);
    visit(l[1] * span, l[2] * span);
    const double back = visit(l[2] * span, l[1] * span);
    if (std::abs(back - atA) > tolerance) check.minorLoopsClose = false;
    previous = l[1] * span;
  }
  return check;
}

std::vector<TargetResult> runActuatorTargets(const ActuatorConfig& config) {
  std::vector<TargetResult> results;
  // What each value is, its band and the pass rule are the target table's (targetTable.h).
  const TargetTable& table = TargetTable::standard();
  auto add = [&](const std::string& id, double value, const std::string& note,
                 std::vector<TargetMeasure> measures = {}) {
    TargetResult r;
    r.id = id;
    r.value = value;
    r.note = note;
    r.measures = std::move(measures);
    table.judge(&r);
    results.push_back(std::move(r));
  };
  const double limit = config.controller.currentLimit;
  add("A1", staticForce(config, 2.0 * limit), "open loop, current saturated at +limit");
  add("A2", staticForce(config, -2.0 * limit), "open loop, current saturated at -limit");
  add("A3", bandwidth(config, ForceLoop::OpenLoop, 0.02, 3.0),
      "-3 dB against 2 Hz, small signal: 0.02 A current sinusoid about the trim");
  const double bw120 = bandwidth(config, ForceLoop::Proportional, 120.0, 3.0);
  add("A4", bw120, "K_f = 2.44, against the 2 Hz gain");
  add("A5", bandwidth(config, ForceLoop::Proportional, 20.0, 6.0),
      "K_f = 2.44, against the 2 Hz gain");
  {
    const double amplitudes[] = {20.0, 30.0, 120.0, 220.0, 510.0};
    std::ostringstream note;
    note << "-3 dB bandwidths (Hz) at 20/30/120/220/510 N:";
    double previous = 1e9;
    int increases = 0;
    for (double a : amplitudes) {
      const double bw = a == 120.0 ? bw120 : bandwidth(config, ForceLoop::Proportional, a, 3.0);
      note << ' ' << format(bw);
      // Bandwidths are resolved to 0.5 %: a rise within 1 % counts as equal.
      if (bw > previous * 1.01) ++increases;
      previous = bw;
    }
    note << "; a rise above 1 % counts as an increase";
    add("A6", increases, note.str());
  }
  const LimitCycleOnset onset = limitCycleOnset(config);
  add("A7", onset.kf,
      "free response after a 20 N, 5 ms pulse; sustained = RMS > 1 N and not decaying");
  add("A8", onset.frequencyHz, "zero crossings over the last 0.2 s at the onset gain");
  {
    const Oscillation nominal = freeOscillation(config, config.controller.kf);
    add("A9", nominal.sustained ? 1.0 : 0.0,
        "RMS over the last 0.2 s: " + format(nominal.rms) + " N");
  }
  const StepMetrics step = forceStep(config, ForceLoop::LeadLag, 200.0);
  add("A10", step.steadyStateError, "mean over 0.45-0.55 s after the step");
  add("A11", step.riseTime, "");
  add("A12", 100.0 * step.overshoot, "of the final value");
  add("A13", step.settlingTime, "");
  add("A14", zeroCommandResidual(config),
      "after a 200 N command, 0.4-0.5 s after returning to 0 N");
  add("A15", lowFrequencyError(config, 100.0, 0.5), "second cycle");
  {
    const double thd20 = sineDistortion(config, 500.0, 20.0);
    const double thd63 = sineDistortion(config, 200.0, 63.0);
    add("A16", 100.0 * std::max(thd20, thd63),
        "20 Hz: " + format(100.0 * thd20) + " %, 63 Hz: " + format(100.0 * thd63) + " %");
  }
  {
    const DampingCheck d = checkDampingCurves(config);
    add("A17", d.topCurveAt35,
        std::string("monotone in v_p: ") + (d.monotoneInVelocity ? "yes" : "no") +
            ", decreasing in x_v: " + (d.decreasingInOpening ? "yes" : "no") +
            ", odd: " + (d.odd ? "yes" : "no"),
        {{"monotoneInVelocity", d.monotoneInVelocity ? 1.0 : 0.0},
         {"decreasingInOpening", d.decreasingInOpening ? 1.0 : 0.0},
         {"odd", d.odd ? 1.0 : 0.0}});
  }
  {
    const HysteresisCheck h = checkHysteresis(config);
    add("A18", h.loopWidth,
        std::string("minor loops inside: ") + (h.minorLoopsInside ? "yes" : "no") +
            ", close: " + (h.minorLoopsClose ? "yes" : "no"),
        {{"minorLoopsInside", h.minorLoopsInside ? 1.0 : 0.0},
         {"minorLoopsClose", h.minorLoopsClose ? 1.0 : 0.0}});
  }
  explainMisses(&results);
  return results;
}

}  // namespace rigbench::sim
