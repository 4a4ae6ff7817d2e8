#include "app/session/calibrationProcedures.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <sstream>
#include <thread>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/common/validation.h"
#include "core/lti/frequencyAnalysis.h"
#include "core/lti/transferFunction.h"
#include "core/trajectory/step.h"
#include "db/runDatabase.h"
#include "hw/directCommand.h"
#include "hw/networkedRig.h"
#include "sim/identificationExperiments.h"
#include "sim/jointSimulator.h"
#include "sim/sensorCalibrationExperiments.h"
#include "sim/simulatedRig.h"

namespace rigbench::app {

namespace {

constexpr double kPi = 3.14159265358979323846;

void report(const ProcedureControl& control, const std::string& step, double fraction,
            double runTime = 0.0, double runDuration = 0.0) {
  if (control.fraction != nullptr) control.fraction->store(fraction);
  if (control.progress) control.progress({step, fraction, runTime, runDuration});
}

bool cancelled(const ProcedureControl& control) {
  return control.cancel != nullptr && control.cancel->load();
}

// The recorded channels of one run, read back from the database.
struct RecordedRun {
  std::vector<double> t, gammaDes, gamma, f1Cmd, f2Cmd, lvdt1, lvdt2, fs1, fs2, i1, i2;
};

// Longest run of missing samples bridged by interpolation (a wall-clock backend misses a frame
// now and then: the tick records NaN or nothing).
constexpr std::size_t kMaxBridgedSamples = 10;

// "the <what> run (run N) lost K stretches of more than 10 samples in the excitation (...)".
std::string lostStretchesText(const std::string& what, db::RunId run, std::size_t longGaps) {
  std::ostringstream text;
  text << "the " << what << " run (run " << run << ") lost " << longGaps
       << " stretches of more than " << kMaxBridgedSamples
       << " samples in the excitation (frames missed on the link or by the recorder)";
  return text.str();
}

// Puts every channel of `r` on the loop's tick grid (from the recorded times) and bridges gaps
// linearly: any gap outside the analysed window (the `count` ticks before the last `skipEnd`), up
// to kMaxBridgedSamples ticks inside it; a longer one inside stays NaN (counted in `longGaps`)
// and the spectral estimate skips the segments that hold it.
void onTickGrid(RecordedRun* r, double rateHz, std::size_t count, std::size_t skipEnd,
                std::size_t* longGaps) {
  if (r->t.empty()) return;
  const double t0 = r->t.front();
  const auto last = static_cast<std::size_t>(std::llround((r->t.back() - t0) * rateHz));
  const std::size_t windowEnd = last + 1 > skipEnd ? last + 1 - skipEnd : 0;
  const std::size_t windowBegin = windowEnd > count ? windowEnd - count : 0;
  std::vector<double>* channels[] = {&r->gammaDes, &r->gamma, &r->f1Cmd, &r->f2Cmd, &r->lvdt1,
                                     &r->lvdt2,    &r->fs1,   &r->fs2,   &r->i1,    &r->i2};
  for (std::vector<double>* c : channels) {
    std::vector<double> grid(last + 1, std::numeric_limits<double>::quiet_NaN());
    for (std::size_t k = 0; k < r->t.size() && k < c->size(); ++k) {
      const auto index = static_cast<std::size_t>(std::llround((r->t[k] - t0) * rateHz));
      if (index <= last) grid[index] = (*c)[k];
    }
    std::size_t k = 0;
    while (k < grid.size()) {
      if (std::isfinite(grid[k])) {
        ++k;
        continue;
      }
      std::size_t end = k;
      while (end < grid.size() && !std::isfinite(grid[end])) ++end;
      if (k == 0 || end == grid.size()) {
        // Missing at either end: hold the nearest value (the excitation window lies inside).
        const double hold = k == 0 ? (end < grid.size() ? grid[end] : 0.0) : grid[k - 1];
        for (std::size_t j = k; j < end; ++j) grid[j] = hold;
      } else if (end - k > kMaxBridgedSamples && end > windowBegin && k < windowEnd) {
        // Too long to bridge: left missing, so that the Welch segments holding it are skipped. A
        // missed frame misses every channel: counted once.
        if (c == channels[0]) ++*longGaps;
      } else {
        for (std::size_t j = k; j < end; ++j) {
          const double a = static_cast<double>(j - k + 1) / static_cast<double>(end - k + 1);
          grid[j] = (1.0 - a) * grid[k - 1] + a * grid[end];
        }
      }
      k = end;
    }
    *c = std::move(grid);
  }
}

// Runs `experiment` as a recorded run with progress and cancel; throws unless it completed. The
// fit share of the progress is the last 10 %.
SessionResult recordedRun(const hw::Experiment& experiment, RigInterface& rig,
                          const ProcedureOptions& options, const std::string& what) {
  if (options.session.databasePath.empty()) {
    throw std::invalid_argument(what + ": no run database given: the fit reads the recorded run");
  }
  std::string error;
  if (!experiment.isValid(&error)) throw std::invalid_argument(error);
  if (cancelled(options.control)) {
    throw ProcedureCancelled(what + ": cancelled before the run started; nothing was run", 0);
  }
  report(options.control, "checking", 0.0, 0.0, experiment.loop.duration);
  SessionOptions session = options.session;
  if (std::find(session.tags.begin(), session.tags.end(), "calibration") == session.tags.end()) {
    session.tags.push_back("calibration");
  }
  // A lockstep backend runs as fast as it can: on a loaded machine the recorder's writer falls
  // behind and its ring (8 s by default) overflows, losing frames the fit needs (seen: 13 s of a
  // 40 s chirp). Give it room for the whole run.
  if (rig.lockstep()) {
    const auto ticks =
        static_cast<std::size_t>(std::ceil(experiment.loop.duration * experiment.loop.rateHz));
    session.recorder.ringFrames = std::max(session.recorder.ringFrames, ticks + 8192);
  }
  const ProcedureControl control = options.control;
  const double duration = experiment.loop.duration;
  const auto outer = options.session.progress;
  session.progress = [control, duration, outer](double t, std::uint64_t ticks) {
    if (outer) outer(t, ticks);
    report(control, "running", 0.9 * std::clamp(t / duration, 0.0, 1.0), t, duration);
  };
  ExperimentSession runner(experiment, rig, session);
  // The cancel flag is watched every millisecond and forwarded to the session (the pump thread
  // hands it to the loop, which ends the run at its next tick): a lockstep run covers seconds of
  // run time per 0.1 s of wall time, too fast for the progress callback to catch.
  std::atomic<bool> finished{false};
  std::thread watcher;
  if (control.cancel != nullptr) {
    watcher = std::thread([&runner, &finished, control] {
      while (!finished.load()) {
        if (cancelled(control)) {
          runner.abort();
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
  }
  SessionResult result;
  try {
    result = runner.run();
  } catch (...) {
    finished.store(true);
    if (watcher.joinable()) watcher.join();
    throw;
  }
  finished.store(true);
  if (watcher.joinable()) watcher.join();
  if (cancelled(options.control)) {
    if (result.run == 0) {
      // Aborted while arming: nothing moved and nothing was recorded.
      throw ProcedureCancelled(what + ": cancelled before the run started; nothing was run", 0);
    }
    throw ProcedureCancelled(what + ": cancelled; the run (run " + std::to_string(result.run) +
                                 ") was aborted and nothing was fitted",
                             result.run);
  }
  if (result.result.outcome != hw::RunOutcome::Completed) {
    std::string reason =
        result.result.trip.tripped() ? hw::describe(result.result.trip) : result.result.warning;
    if (result.result.trip.tripped() && result.result.trip.what == hw::TripReason::SensorFrozen) {
      reason += " (a frozen sensor)";
    }
    throw std::runtime_error("the " + what + " run (run " + std::to_string(result.run) +
                             ") ended " + hw::toString(result.result.outcome) + ": " + reason +
                             "; nothing was fitted");
  }
  report(options.control, "fitting", 0.9, duration, duration);
  return result;
}

// H1 over the segments free of long gaps; at least four are needed.
diagnosis::FrequencyResponseEstimate estimate(const std::vector<double>& u,
                                              const std::vector<double>& y,
                                              const diagnosis::WelchOptions& welch,
                                              std::size_t longGaps, db::RunId run,
                                              const std::string& what) {
  const std::string lost = lostStretchesText(what, run, longGaps);
  diagnosis::FrequencyResponseEstimate e;
  try {
    e = diagnosis::estimateFrequencyResponse(u, y, welch);
  } catch (const std::invalid_argument& error) {
    throw std::runtime_error(lost + ": " + error.what() + "; nothing was fitted");
  }
  if (e.segments < 4) {
    throw std::runtime_error(lost + ": only " + std::to_string(e.segments) +
                             " whole segments are left, 4 are needed; nothing was fitted");
  }
  return e;
}

RecordedRun readBack(const std::string& path, db::RunId run) {
  db::DatabaseOptions readOnly;
  readOnly.readOnly = true;
  db::RunDatabase database(path, readOnly);
  RecordedRun r;
  r.t = database.readChannel(run, "t");
  r.gammaDes = database.readChannel(run, "gamma_des");
  r.gamma = database.readChannel(run, "gamma");
  r.f1Cmd = database.readChannel(run, "f1_cmd");
  r.f2Cmd = database.readChannel(run, "f2_cmd");
  r.lvdt1 = database.readChannel(run, "lvdt1");
  r.lvdt2 = database.readChannel(run, "lvdt2");
  r.fs1 = database.readChannel(run, "fs1");
  r.fs2 = database.readChannel(run, "fs2");
  r.i1 = database.readChannel(run, "i1");  // NaN where the backend does not measure them
  r.i2 = database.readChannel(run, "i2");
  return r;
}

// A sensor that read one value over a whole run that moved the joint is frozen (the supervisor
// catches most while running; this catches one frozen from the first sample).
void refuseFrozen(const RecordedRun& r, db::RunId run, const std::string& what) {
  const std::pair<const char*, const std::vector<double>*> channels[] = {
      {"lvdt1", &r.lvdt1}, {"lvdt2", &r.lvdt2}, {"fs1", &r.fs1}, {"fs2", &r.fs2}};
  for (const auto& [name, values] : channels) {
    double low = std::numeric_limits<double>::infinity();
    double high = -low;
    for (double v : *values) {
      if (!std::isfinite(v)) continue;
      low = std::min(low, v);
      high = std::max(high, v);
    }
    if (!(high > low)) {
      throw std::runtime_error("the " + what + " run (run " + std::to_string(run) + "): " + name +
                               " read the same value for the whole run: a frozen sensor; "
                               "nothing was fitted");
    }
  }
}

// The last `count` samples before the final `skipEnd` of `x`, minus `offset`.
std::vector<double> window(const std::vector<double>& x, std::size_t count, std::size_t skipEnd,
                           double offset) {
  const std::size_t end = x.size() > skipEnd ? x.size() - skipEnd : 0;
  const std::size_t begin = end > count ? end - count : 0;
  std::vector<double> out;
  out.reserve(end - begin);
  for (std::size_t k = begin; k < end; ++k) out.push_back(x[k] - offset);
  return out;
}

// The experiment of an excitation run. The supervisor stays as the base has it but for its
// oscillation band: an excitation near the closed-loop bandwidth swings the tracking error by up
// to |S| times its amplitude (|S| about 1.3 at the PD law's 8 Hz), which is the measurement, not
// a fault; the band is widened to twice the amplitude (measured on the simulated rig: 0.026 rad
// for a 0.02 rad chirp at 7.6 Hz). A real oscillation on top of it still trips.
hw::Experiment excitationExperiment(const hw::Experiment& base, const std::string& name,
                                    const hw::TrajectorySpec& trajectory, double duration) {
  hw::Experiment e = base;
  e.limits.oscillationAmplitude =
      std::max(base.limits.oscillationAmplitude, 2.0 * std::abs(trajectory.amplitude));
  e.name = name;
  e.trajectory = trajectory;
  e.loop.duration = duration + base.checks.settleMargin;
  e.loop.moveToStart = true;
  return e;
}

nlohmann::json responseJson(const diagnosis::FrequencyResponseEstimate& e, double minHz,
                            double maxHz) {
  nlohmann::json list = nlohmann::json::array();
  for (std::size_t k : identification::coherentBins(e, 0.0)) {
    const double f = e.frequencyHz[k];
    if (f < minHz || f > maxHz) continue;
    list.push_back({{"frequency_hz", f},
                    {"gain_db", 20.0 * std::log10(std::abs(e.response[k]))},
                    {"phase_deg", std::arg(e.response[k]) * 180.0 / kPi},
                    {"coherence", e.coherence[k]}});
  }
  return list;
}

// A figure as a stored parameter; a value that is not finite (no crossing) is left out.
void addFigure(db::Calibration* c, const std::string& name, const std::string& unit, double value,
               double deviation = 0.0) {
  if (!std::isfinite(value)) return;
  c->parameters.push_back({name, unit, value, std::isfinite(deviation) ? deviation : 0.0, false});
}

// A result to store: its rig, procedure, name and the recorded run it came from (none: 0).
db::Calibration storedResult(const std::string& rig, const std::string& procedure,
                             const std::string& name, db::RunId run) {
  db::Calibration c;
  c.rig = rig;
  c.procedure = procedure;
  c.name = name;
  if (run != 0) c.sourceRuns.push_back(run);
  return c;
}

void requirePd(const hw::Experiment& base, const std::string& what) {
  if (base.law.controller != ControllerKind::Pd) {
    throw std::invalid_argument(what + ": the base experiment's controller is " +
                                std::string(toString(base.law.controller)) +
                                ": the design curve is the PD law's, use pd");
  }
}

}  // namespace

// ----------------------------------------------------------------------------------------------

bool JointIdentificationRunOptions::isValid(std::string* error) const {
  Validator v("JointIdentificationRunOptions");
  v.finite("offsetRad", offsetRad);
  v.positive("amplitudeRad", amplitudeRad);
  v.positive("f0Hz", f0Hz);
  v.require(f1Hz > f0Hz, "f1Hz", f1Hz, "must exceed f0Hz");
  v.positive("chirpDurationS", chirpDurationS);
  v.require(segmentSamples >= 64 && segmentSamples % 2 == 0, "segmentSamples",
            static_cast<double>(segmentSamples), "must be even and >= 64");
  v.inRange("minCoherence", minCoherence, 0.0, 1.0);
  return v.report(error);
}

JointIdentificationRun runJointIdentification(const hw::Experiment& base, RigInterface& rig,
                                              const JointIdentificationRunOptions& options) {
  std::string error;
  if (!options.isValid(&error)) throw std::invalid_argument(error);
  requirePd(base, "joint identification");
  const double rate = base.loop.rateHz;
  if (!(options.f1Hz < 0.5 * rate)) {
    throw std::invalid_argument(
        "JointIdentificationRunOptions: f1Hz = " + std::to_string(options.f1Hz) +
        ": must lie below half the loop " + "rate (" + std::to_string(0.5 * rate) + " Hz)");
  }
  hw::TrajectorySpec chirp;
  chirp.kind = hw::TrajectoryKind::Chirp;
  chirp.offset = options.offsetRad;
  chirp.amplitude = options.amplitudeRad;
  chirp.f0Hz = options.f0Hz;
  chirp.f1Hz = options.f1Hz;
  chirp.duration = options.chirpDurationS;
  chirp.logarithmic = true;
  const hw::Experiment experiment =
      excitationExperiment(base,
                           "joint identification (chirp " + std::to_string(options.f0Hz) + "-" +
                               std::to_string(options.f1Hz) + " Hz)",
                           chirp, options.chirpDurationS);

  JointIdentificationRun out;
  out.session = recordedRun(experiment, rig, options.run, "joint identification");
  RecordedRun r = readBack(options.run.session.databasePath, out.session.run);
  refuseFrozen(r, out.session.run, "joint identification");
  const auto count = static_cast<std::size_t>(std::llround(options.chirpDurationS * rate));
  const auto settle = static_cast<std::size_t>(std::llround(base.checks.settleMargin * rate));
  std::size_t longGaps = 0;
  onTickGrid(&r, rate, count, settle, &longGaps);
  const std::vector<double> u = window(r.gammaDes, count, settle, options.offsetRad);
  const std::vector<double> y = window(r.gamma, count, settle, options.offsetRad);
  if (u.size() < 4 * options.segmentSamples) {
    throw std::runtime_error("the joint identification run (run " +
                             std::to_string(out.session.run) + ") holds " +
                             std::to_string(u.size()) + " samples of the chirp: fewer than 4 " +
                             "segments of " + std::to_string(options.segmentSamples));
  }
  diagnosis::WelchOptions welch;
  welch.sampleRateHz = rate;
  welch.segmentLength = options.segmentSamples;
  out.measured = estimate(u, y, welch, longGaps, out.session.run, "joint identification");

  const double kp = base.law.pd.gains.kp;
  const double kd = base.law.pd.gains.kd;
  for (std::size_t k : identification::coherentBins(out.measured, options.minCoherence)) {
    const double f = out.measured.frequencyHz[k];
    if (f < options.f0Hz || f > options.f1Hz) continue;
    const std::complex<double> s(0.0, 2.0 * kPi * f);
    const std::complex<double> ideal = (kp + kd * s) / (s * s + kd * s + kp);
    const double deviation = 20.0 * std::log10(std::abs(out.measured.response[k] / ideal));
    out.frequencyHz.push_back(f);
    out.deviationDb.push_back(deviation);
    if (f <= 4.0) {
      out.worstDeviationUpTo4HzDb = std::max(out.worstDeviationUpTo4HzDb, std::abs(deviation));
    }
  }
  if (out.frequencyHz.size() < 4) {
    throw std::runtime_error(
        "the joint identification run (run " + std::to_string(out.session.run) + "): only " +
        std::to_string(out.frequencyHz.size()) + " bins reach coherence " +
        std::to_string(options.minCoherence) +
        " (the arm did not follow the excitation, or the noise is too large); nothing was fitted");
  }
  out.bandwidthHz = identification::measuredBandwidthHz(out.measured, 3.0103, out.frequencyHz[0],
                                                        options.minCoherence);
  out.loop = identification::loopFromClosedLoop(out.measured, options.minCoherence);
  const lti::TransferFunction loop({kp, kd}, {0.0, 0.0, 1.0});
  out.designBandwidthHz = lti::closedLoopBandwidth(loop) / (2.0 * kPi);
  const lti::Margins designed = lti::margins(loop);
  out.designPhaseMarginDeg = designed.phaseMarginDeg;
  out.designGainCrossoverHz = designed.gainCrossoverRadPerS / (2.0 * kPi);
  report(options.run.control, "done", 1.0, experiment.loop.duration, experiment.loop.duration);
  return out;
}

// ----------------------------------------------------------------------------------------------

bool ForceLoopIdentificationRunOptions::isValid(std::string* error) const {
  Validator v("ForceLoopIdentificationRunOptions");
  v.finite("offsetRad", offsetRad);
  v.positive("amplitudeRad", amplitudeRad);
  v.positive("bitPeriodS", bitPeriodS);
  v.inRange("registerLength", registerLength, 4, 20);
  v.positive("durationS", durationS);
  v.require(segmentSamples >= 64 && segmentSamples % 2 == 0, "segmentSamples",
            static_cast<double>(segmentSamples), "must be even and >= 64");
  v.positive("maxHz", maxHz);
  v.positive("attenuationDb", attenuationDb);
  v.inRange("minCoherence", minCoherence, 0.0, 1.0);
  return v.report(error);
}

ForceLoopIdentificationRun runForceLoopIdentification(
    const hw::Experiment& base, RigInterface& rig,
    const ForceLoopIdentificationRunOptions& options) {
  std::string error;
  if (!options.isValid(&error)) throw std::invalid_argument(error);
  const double rate = base.loop.rateHz;
  if (!(options.maxHz < 0.5 * rate)) {
    throw std::invalid_argument(
        "ForceLoopIdentificationRunOptions: maxHz = " + std::to_string(options.maxHz) +
        ": must lie below half the " + "loop rate (" + std::to_string(0.5 * rate) + " Hz)");
  }
  if (!(options.bitPeriodS * rate >= 1.0 - 1e-9)) {
    throw std::invalid_argument(
        "ForceLoopIdentificationRunOptions: bitPeriodS = " + std::to_string(options.bitPeriodS) +
        " s: must be at least one loop period");
  }
  hw::TrajectorySpec prbs;
  prbs.kind = hw::TrajectoryKind::Prbs;
  prbs.offset = options.offsetRad;
  prbs.amplitude = options.amplitudeRad;
  prbs.bitPeriod = options.bitPeriodS;
  prbs.registerLength = options.registerLength;
  prbs.seed = options.seed;
  prbs.duration = options.durationS;
  const hw::Experiment experiment = excitationExperiment(
      base, "force-loop identification (PRBS on the angle)", prbs, options.durationS);

  ForceLoopIdentificationRun out;
  out.session = recordedRun(experiment, rig, options.run, "force-loop identification");
  RecordedRun r = readBack(options.run.session.databasePath, out.session.run);
  refuseFrozen(r, out.session.run, "force-loop identification");
  const auto count = static_cast<std::size_t>(std::llround(options.durationS * rate));
  const auto settle = static_cast<std::size_t>(std::llround(base.checks.settleMargin * rate));
  std::size_t longGaps = 0;
  onTickGrid(&r, rate, count, settle, &longGaps);
  diagnosis::WelchOptions welch;
  welch.sampleRateHz = rate;
  welch.segmentLength = options.segmentSamples;
  const std::vector<double>* commands[2] = {&r.f1Cmd, &r.f2Cmd};
  const std::vector<double>* forces[2] = {&r.fs1, &r.fs2};
  for (int i = 0; i < 2; ++i) {
    const std::vector<double> u = window(*commands[i], count, settle, 0.0);
    const std::vector<double> y = window(*forces[i], count, settle, 0.0);
    if (u.size() < 4 * options.segmentSamples) {
      throw std::runtime_error("the force-loop identification run (run " +
                               std::to_string(out.session.run) + ") holds too few samples");
    }
    diagnosis::FrequencyResponseEstimate e =
        estimate(u, y, welch, longGaps, out.session.run, "force-loop identification");
    // Keep the band up to maxHz: above it the PRBS has little power and the loop rate's
    // hold shapes the record.
    diagnosis::FrequencyResponseEstimate band;
    band.resolutionHz = e.resolutionHz;
    band.segments = e.segments;
    for (std::size_t k = 0; k < e.frequencyHz.size(); ++k) {
      if (e.frequencyHz[k] > options.maxHz) break;
      band.frequencyHz.push_back(e.frequencyHz[k]);
      band.response.push_back(e.response[k]);
      band.coherence.push_back(e.coherence[k]);
      band.inputDensity.push_back(e.inputDensity[k]);
    }
    out.measured[i] = band;
    const std::vector<std::size_t> coherent =
        identification::coherentBins(band, options.minCoherence);
    out.coherentBins[i] = coherent.size();
    if (coherent.size() < 4) {
      throw std::runtime_error(
          "the force-loop identification run (run " + std::to_string(out.session.run) +
          "): actuator " + std::to_string(i + 1) + " has only " + std::to_string(coherent.size()) +
          " bins at coherence " + std::to_string(options.minCoherence) + "; nothing was fitted");
    }
    out.bandwidthHz[i] = identification::measuredBandwidthHz(
        band, options.attenuationDb, band.frequencyHz[coherent.front()], options.minCoherence);
    out.loop[i] = identification::loopFromClosedLoop(band, options.minCoherence);
  }
  report(options.run.control, "done", 1.0, experiment.loop.duration, experiment.loop.duration);
  return out;
}

// ----------------------------------------------------------------------------------------------
// Actuator and sensors. The locked actuator runs through the rig interface's valve-current mode
// and piston lock, and so do the valve trim and the sensor calibration's k_s test. The stroke
// ends and the zero-load offset need the supply pressure switched off and the pistons held at
// their stroke ends, which RigInterface does not offer: the simulated rig runs those on its own
// actuator model (not as a recorded run); the other backends are refused.

namespace {

sim::SimulatedRig& simulatedRigOrRefuse(RigInterface& rig, const std::string& what,
                                        const std::string& needs) {
  auto* simulated = dynamic_cast<sim::SimulatedRig*>(&rig);
  if (simulated == nullptr) {
    throw std::runtime_error(what + " needs " + needs + ", which the '" + rig.name() +
                             "' backend's interface does not offer (docs/identification.md, "
                             "\"Sensor calibration: not yet through the rig interface\"); only "
                             "the simulated rig runs it");
  }
  return *simulated;
}

int checkedActuator(int actuator, const char* where) {
  if (actuator != 0 && actuator != 1) {
    throw std::invalid_argument(std::string(where) + ": actuator = " + std::to_string(actuator) +
                                ": must be 0 or 1");
  }
  return actuator;
}

}  // namespace

bool ActuatorIdentificationRunOptions::isValid(std::string* error) const {
  Validator v("ActuatorIdentificationRunOptions");
  v.require(actuator == 0 || actuator == 1, "actuator", actuator, "must be 0 or 1");
  v.require(std::isnan(trimA) || std::abs(trimA) < 1.0, "trimA", trimA,
            "must be NaN (the simulated rig's own) or a current below 1 A");
  v.positive("amplitudeA", amplitudeA);
  v.inRange("registerLength", registerLength, 4, 20);
  v.nonNegative("settleS", settleS);
  v.positive("durationS", durationS);
  return v.report(error);
}

namespace {

// The arm's angle now, as the base law measures it (the rig's handshake frame, or a plain read
// on a backend without one). A locked-piston run holds the arm there.
double restingAngle(const hw::Experiment& base, RigInterface& rig, const std::string& what) {
  std::string error;
  SensorFrame state;
  if (hw::linkHandshake(rig, &error, &state) != Status::Ok) {
    throw std::runtime_error(what + ": " + error);
  }
  if (state.sequence == 0 && rig.read(&state) != Status::Ok) {
    throw std::runtime_error(what + ": the '" + std::string(rig.name()) +
                             "' backend gave no sensor frame");
  }
  const Step still(0.0, 0.0, 0.0, 1.0);
  JointControlLaw law(base.law, still);
  law.reset(state);
  JointControlOutput at;
  law.step(state, &at);
  if (!std::isfinite(at.angle)) {
    throw std::runtime_error(what + ": the arm's angle cannot be measured (LVDTs " +
                             std::to_string(state.lvdt[0]) + ", " + std::to_string(state.lvdt[1]) +
                             " m)");
  }
  return at.angle;
}

// Holds the pistons for a procedure and releases them however it ends. A backend that cannot
// lock (real hardware) is accepted only when the operator confirmed the fixture.
class PistonLockGuard {
 public:
  PistonLockGuard(RigInterface& rig, bool fixtureConfirmed, const std::string& what) : rig_(rig) {
    std::string error;
    if (rig_.lockPistons(PistonLock{{true, true}}, &error) == Status::Ok) {
      locked_ = true;
    } else if (!fixtureConfirmed) {
      throw std::runtime_error(what + " needs the piston locked, and " + error +
                               "; nothing was run");
    }
  }
  ~PistonLockGuard() {
    if (locked_) rig_.lockPistons(PistonLock{}, nullptr);
  }
  PistonLockGuard(const PistonLockGuard&) = delete;
  PistonLockGuard& operator=(const PistonLockGuard&) = delete;

 private:
  RigInterface& rig_;
  bool locked_ = false;
};

// The experiment of a locked-piston run: the arm held at `angle` (the law's trajectory a
// constant), the actuators driven by `direct`, for the direct command's duration plus the settle
// margin; the supervisor as the base has it.
hw::Experiment lockedPistonExperiment(const hw::Experiment& base, const std::string& name,
                                      double angle, const hw::DirectCommand& direct) {
  hw::Experiment e = base;
  e.name = name;
  e.trajectory = hw::TrajectorySpec{};
  e.trajectory.kind = hw::TrajectoryKind::Step;
  e.trajectory.from = e.trajectory.to = angle;
  e.trajectory.duration = 0.1;
  e.loop.moveToStart = false;
  e.direct = direct;
  e.direct.enabled = true;
  e.loop.duration = std::max(direct.duration(), e.trajectory.duration) + base.checks.settleMargin;
  return e;
}

// A load cell or valve current that did not move while its actuator was excited: frozen, or a
// valve that does not answer.
void refuseStill(const std::vector<double>& values, const std::string& channel, db::RunId run,
                 const std::string& what) {
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    low = std::min(low, v);
    high = std::max(high, v);
  }
  if (!(high > low)) {
    throw std::runtime_error("the " + what + " run (run " + std::to_string(run) + "): " + channel +
                             " read the same value for the whole excitation: a frozen sensor; "
                             "nothing was fitted");
  }
}

}  // namespace

ActuatorIdentificationRun runActuatorIdentification(
    const hw::Experiment& base, RigInterface& rig,
    const ActuatorIdentificationRunOptions& options) {
  const std::string what = "locked-actuator identification";
  std::string error;
  if (!options.isValid(&error)) throw std::invalid_argument(error);
  const int index = checkedActuator(options.actuator, "ActuatorIdentificationRunOptions");
  if (cancelled(options.run.control)) {
    throw ProcedureCancelled("actuator identification: cancelled before it started", 0);
  }
  const double angle = restingAngle(base, rig, "the " + what);
  // Valve currents only where the backend can command them (known after the handshake).
  if (!(rig.valveCurrentLimit() > 0.0)) {
    throw std::runtime_error("the " + what +
                             " needs the valve current commanded directly (a PRBS about the "
                             "trim) with the piston locked, and " +
                             rig.valveCurrentMissing() + "; nothing was run");
  }
  double trim = options.trimA;
  if (!std::isfinite(trim)) {
    auto* simulated = dynamic_cast<sim::SimulatedRig*>(&rig);
    if (simulated == nullptr) {
      throw std::invalid_argument(
          "ActuatorIdentificationRunOptions: trimA is not given: the '" + std::string(rig.name()) +
          "' backend does not say its valve trim (give the sensor calibration's "
          "valve_current_offset, or the parameter file's)");
    }
    trim = simulated->simulator().actuator(index).config().controller.currentOffset;
  }
  const double period = 1.0 / base.loop.rateHz;
  hw::DirectCommand direct;
  direct.mode = CommandMode::ValveCurrent;
  direct.hold = {trim, trim};
  direct.actuator = index;
  direct.prbsAmplitude = options.amplitudeA;
  direct.prbsStartS = 0.0;
  // The PRBS runs through the settling time too (its start moves the hysteresis to the centre of
  // the minor loops it then traces); one bit per loop period.
  direct.prbsDuration = options.settleS + options.durationS;
  direct.prbsBitPeriod = period;
  direct.prbsRegister = options.registerLength;
  direct.prbsSeed = options.seed;
  direct.limit = std::min(base.limits.maxValveCurrent, rig.valveCurrentLimit());
  const hw::Experiment experiment = lockedPistonExperiment(
      base, "locked actuator " + std::to_string(index + 1) + " PRBS on the valve current", angle,
      direct);

  PistonLockGuard lock(rig, options.fixtureConfirmed, "the " + what);
  const SessionResult session = recordedRun(experiment, rig, options.run, what);
  RecordedRun r = readBack(options.run.session.databasePath, session.run);
  ActuatorIdentificationRun out;
  out.run = session.run;
  out.sampleTimeS = period;
  // The record on the tick grid (a wall-clock backend misses a frame now and then: gaps up to
  // kMaxBridgedSamples are bridged, a longer one inside the record refuses it): the commanded
  // current (the recorded direct command at each tick's run time) and the sensed force of the
  // excited actuator, after the settling time, means removed.
  const auto record = static_cast<std::size_t>(std::llround(options.durationS / period));
  const auto tail = static_cast<std::size_t>(
      std::llround((experiment.loop.duration - options.settleS - options.durationS) / period));
  const std::size_t first = static_cast<std::size_t>(std::llround(options.settleS / period));
  // An ARX simulation fit needs an unbroken record: a bridged sample is a made-up input and
  // output (on a loaded link the fit fell from 93 % to 33 % with a few bridged stretches).
  std::size_t missing = first + record + 1;
  if (!r.t.empty()) {
    std::vector<bool> seen(first + record + 1, false);
    const std::vector<double>& f = index == 0 ? r.fs1 : r.fs2;
    for (std::size_t k = 0; k < r.t.size() && k < f.size(); ++k) {
      const auto at = static_cast<std::size_t>(std::llround((r.t[k] - r.t.front()) / period));
      if (at >= first && at < seen.size() && std::isfinite(f[k]) && !seen[at]) {
        seen[at] = true;
        --missing;
      }
    }
    missing -= first;
  }
  std::size_t longGaps = 0;
  onTickGrid(&r, base.loop.rateHz, record, tail, &longGaps);
  if (missing > 0) {
    throw std::runtime_error("the " + what + " run (run " + std::to_string(session.run) +
                             ") lost " + std::to_string(missing) +
                             " samples of its excitation (frames missed on the link or by the "
                             "recorder): an ARX fit needs an unbroken record; nothing was fitted");
  }
  if (longGaps > 0) {
    throw std::runtime_error(lostStretchesText(what, session.run, longGaps) +
                             "; nothing was fitted");
  }
  const hw::DirectCommandSource source(experiment.direct);
  const std::vector<double>& force = index == 0 ? r.fs1 : r.fs2;
  const std::vector<double>& current = index == 0 ? r.i1 : r.i2;
  if (force.size() < first + record + 1) {
    throw std::runtime_error("the " + what + " run (run " + std::to_string(session.run) +
                             ") recorded " + std::to_string(force.size()) + " of its " +
                             std::to_string(first + record + 1) + " samples; nothing was fitted");
  }
  // The input: the valve current the rig measured where it does (on a link the card applies the
  // newest command at its own period, so the command's time is not the current's), else the
  // command. The frame of tick k + 1 carries the current held over the period the force of that
  // frame answers: u[k] = i[k + 1] keeps the ARX's one-sample delay as with the command.
  bool measured = current.size() >= first + record + 1;
  for (std::size_t k = first + 1; measured && k <= first + record; ++k) {
    measured = std::isfinite(current[k]);
  }
  std::vector<double> u, y;
  u.reserve(record);
  y.reserve(record);
  for (std::size_t k = first; k < first + record; ++k) {
    if (measured) {
      u.push_back(current[k + 1] - trim);
    } else {
      CommandFrame c;
      source.command(static_cast<double>(k) * period, &c);
      u.push_back(c.valveCurrent[static_cast<std::size_t>(index)] - trim);
    }
    y.push_back(force[k]);
  }
  out.inputMeasured = measured;
  refuseStill(y, index == 0 ? "fs1" : "fs2", session.run, what);
  auto removeMean = [](std::vector<double>* x) {
    double mean = 0.0;
    for (double v : *x) mean += v;
    mean /= static_cast<double>(x->size());
    for (double& v : *x) v -= mean;
  };
  removeMean(&u);
  removeMean(&y);
  std::vector<identification::ArxOrders> candidates = options.candidates;
  if (candidates.empty()) {
    for (int na = 2; na <= 10; na += 2) {
      for (int nb = 2; nb <= 8; nb += 2) {
        for (int nk = 1; nk <= 4; ++nk) candidates.push_back({na, nb, nk});
      }
    }
  }
  try {
    out.selection = identification::selectArxOrders(u, y, candidates, period);
    out.measured = diagnosis::estimateFrequencyResponse(
        u, y,
        {1.0 / period, std::min<std::size_t>(1024, diagnosis::defaultSegmentLength(u.size())),
         0.5});
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("the " + what + " run (run " + std::to_string(session.run) +
                             ") could not be fitted: " + e.what() + "; nothing was fitted");
  }
  // A3 from the model: -3 dB against 2 Hz, on a 0.1 Hz grid up to half the sample rate.
  const identification::ArxModel& model = out.selection.chosen.model;
  const double reference = std::abs(model.response(2.0));
  out.openLoopBandwidthHz = std::numeric_limits<double>::infinity();
  for (double f = 2.0; f < 0.5 / period; f += 0.1) {
    if (std::abs(model.response(f)) < reference / std::sqrt(2.0)) {
      out.openLoopBandwidthHz = f;
      break;
    }
  }
  report(options.run.control, "done", 1.0, experiment.loop.duration, experiment.loop.duration);
  return out;
}

namespace {

// The locked-piston force test as a recorded run on the rig: both pistons locked, the force
// levels on actuator `index` (the other at 0 N) through its analog loop, holdS each, an event at
// each level; the second half of each hold gives the calibrated LVDT length against the
// offset-free force, whose slope is 1 / k_s.
identification::StiffnessEstimate recordedStiffnessTest(
    const hw::Experiment& base, RigInterface& rig, const SensorCalibrationRunOptions& options,
    int index, const identification::LvdtCalibration& lvdt, double forceOffset, db::RunId* run) {
  const std::string what = "locked-piston force test";
  const double angle = restingAngle(base, rig, "the " + what);
  hw::DirectCommand direct;
  direct.mode = CommandMode::Force;
  direct.hold = {0.0, 0.0};
  direct.actuator = index;
  direct.levels = options.testForcesN;
  direct.levelHoldS = options.holdS;
  direct.limit = base.limits.maxForce;
  const std::string actuator = std::to_string(index + 1);
  hw::Experiment experiment = lockedPistonExperiment(
      base, "locked piston " + actuator + ": force levels for k_s", angle, direct);
  // The supervisor's frozen-LVDT evidence is the free joint's kinematics (one LVDT moving means
  // the other must); with the pistons locked each LVDT moves only by its own load cell's
  // deflection (3.7 counts per 250 N step), so the other one's stillness is no fault. A frozen
  // LVDT or load cell is refused below, from the recorded run.
  experiment.limits.frozenSamples = 0;
  PistonLockGuard lock(rig, false, "the " + what);
  const SessionResult session = recordedRun(experiment, rig, options.run, what);
  *run = session.run;
  const std::string& path = options.run.session.databasePath;
  {
    db::RunDatabase database(path);
    for (std::size_t k = 0; k < options.testForcesN.size(); ++k) {
      std::ostringstream text;
      text << "force level " << options.testForcesN[k] << " N on actuator " << actuator
           << ", pistons locked";
      database.annotate(session.run, static_cast<double>(k) * options.holdS, text.str());
    }
  }
  const RecordedRun r = readBack(path, session.run);
  const std::vector<double>& reading = index == 0 ? r.lvdt1 : r.lvdt2;
  const std::vector<double>& sensed = index == 0 ? r.fs1 : r.fs2;
  refuseStill(sensed, index == 0 ? "fs1" : "fs2", session.run, what);
  refuseStill(reading, index == 0 ? "lvdt1" : "lvdt2", session.run, what);
  std::vector<double> force;
  std::vector<double> length;
  const double t0 = r.t.empty() ? 0.0 : r.t.front();
  for (std::size_t k = 0; k < r.t.size() && k < reading.size() && k < sensed.size(); ++k) {
    const double t = r.t[k] - t0;
    const double level = std::floor(t / options.holdS);
    if (level >= static_cast<double>(options.testForcesN.size())) continue;
    if (t - level * options.holdS < 0.5 * options.holdS) continue;  // settling
    if (!std::isfinite(reading[k]) || !std::isfinite(sensed[k])) continue;
    force.push_back(sensed[k] - forceOffset);
    length.push_back((reading[k] - lvdt.offset.value) / lvdt.gain.value);
  }
  try {
    return identification::stiffnessFromLockedPiston(force, length);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error("the " + what + " run (run " + std::to_string(session.run) +
                             ") could not be fitted: " + e.what() + "; nothing was fitted");
  }
}

}  // namespace

bool ValveTrimRunOptions::isValid(std::string* error) const {
  Validator v("ValveTrimRunOptions");
  v.require(actuator == 0 || actuator == 1, "actuator", actuator, "must be 0 or 1");
  v.require(stepsA.size() >= 3, "stepsA", static_cast<double>(stepsA.size()),
            "needs at least 3 currents");
  for (double s : stepsA) v.require(std::abs(s) < 1.0, "stepsA", s, "must be below 1 A each");
  v.positive("holdS", holdS);
  v.require(approachA >= 0.0 && approachA < 1.0, "approachA", approachA, "must be in [0, 1) A");
  v.require(ditherA >= 0.0 && ditherA <= approachA, "ditherA", ditherA,
            "must be in [0, approachA]");
  v.require(ditherLevels <= 40, "ditherLevels", static_cast<double>(ditherLevels), "must be <= 40");
  v.finite("forceOffsetN", forceOffsetN);
  for (double t : trimInUseA) {
    v.require(std::isnan(t) || std::abs(t) < 1.0, "trimInUseA", t,
              "must be NaN (the simulated rig's own) or a current below 1 A");
  }
  v.require(std::isnan(currentResolutionA) || currentResolutionA >= 0.0, "currentResolutionA",
            currentResolutionA, "must be NaN (the simulated rig's) or >= 0");
  return v.report(error);
}

ValveTrimRun runValveTrim(const hw::Experiment& base, RigInterface& rig,
                          const ValveTrimRunOptions& options) {
  const std::string what = "valve trim";
  std::string error;
  if (!options.isValid(&error)) throw std::invalid_argument(error);
  const int index = checkedActuator(options.actuator, "ValveTrimRunOptions");
  if (options.run.session.databasePath.empty()) {
    throw std::invalid_argument(
        "valve trim: no run database given: the fit reads the recorded run");
  }
  if (cancelled(options.run.control)) {
    throw ProcedureCancelled("valve trim: cancelled before it started", 0);
  }
  const double angle = restingAngle(base, rig, "the " + what);
  if (!(rig.valveCurrentLimit() > 0.0)) {
    throw std::runtime_error("the " + what +
                             " needs the valve current commanded directly (steps about the trim) "
                             "with the pistons locked, and " +
                             rig.valveCurrentMissing() + "; nothing was run");
  }
  std::array<double, 2> trim = options.trimInUseA;
  double resolution = options.currentResolutionA;
  auto* simulated = dynamic_cast<sim::SimulatedRig*>(&rig);
  for (std::size_t i = 0; i < 2; ++i) {
    if (std::isfinite(trim[i])) continue;
    if (simulated == nullptr) {
      throw std::invalid_argument(
          "ValveTrimRunOptions: trimInUseA[" + std::to_string(i) + "] is not given: the '" +
          std::string(rig.name()) +
          "' backend does not say its valve trim (give the calibration's valve_current_offset, or "
          "the parameter file's)");
    }
    trim[i] =
        simulated->simulator().actuator(static_cast<int>(i)).config().controller.currentOffset;
  }
  if (!std::isfinite(resolution)) {
    resolution = simulated != nullptr
                     ? simulated->simulator().actuator(index).config().controller.currentResolution
                     : 0.0;
  }
  const auto i = static_cast<std::size_t>(index);
  const std::string actuator = std::to_string(index + 1);
  // Each step on a grid of tenth-hold levels: one approach level, the dither (pairs of a level
  // ditherA x (1 - j / n) above the step and one at it), then ten levels at the step.
  const double level = 0.1 * options.holdS;
  const std::size_t dither = options.ditherA > 0.0 ? options.ditherLevels : 0;
  const double leadS = static_cast<double>(1 + 2 * dither) * level;
  const double stepS = leadS + options.holdS;
  ValveTrimRun out;
  out.trimInUseA = trim[i];
  double centre = trim[i];
  const int passes = options.secondPass ? 2 : 1;
  for (int pass = 0; pass < passes; ++pass) {
    hw::DirectCommand direct;
    direct.mode = CommandMode::ValveCurrent;
    direct.hold = trim;
    direct.hold[i] = centre;
    direct.actuator = index;
    for (double s : options.stepsA) {
      direct.levels.push_back(s + options.approachA);
      for (std::size_t j = 0; j < dither; ++j) {
        direct.levels.push_back(
            s + options.ditherA * (1.0 - static_cast<double>(j) / static_cast<double>(dither)));
        direct.levels.push_back(s);
      }
      for (int k = 0; k < 10; ++k) direct.levels.push_back(s);
    }
    direct.levelHoldS = level;
    direct.limit = std::min(base.limits.maxValveCurrent, rig.valveCurrentLimit());
    std::ostringstream name;
    name << "locked pistons: valve " << actuator << " trim steps about " << centre << " A"
         << (pass == 0 ? " (the trim in use)" : " (the first pass's root)");
    hw::Experiment experiment = lockedPistonExperiment(base, name.str(), angle, direct);
    // As the k_s test: with the pistons locked the LVDTs stand still; a frozen load cell is
    // refused below from the recorded run.
    experiment.limits.frozenSamples = 0;
    PistonLockGuard lock(rig, options.fixtureConfirmed, "the " + what);
    const SessionResult session = recordedRun(experiment, rig, options.run, what);
    out.runs.push_back(session.run);
    const std::string& path = options.run.session.databasePath;
    {
      db::RunDatabase database(path);
      for (std::size_t k = 0; k < options.stepsA.size(); ++k) {
        std::ostringstream text;
        text << "trim step " << centre + options.stepsA[k] << " A on valve " << actuator
             << " (approached from " << options.approachA << " A above), pistons locked";
        database.annotate(session.run, static_cast<double>(k) * stepS, text.str());
      }
    }
    const RecordedRun r = readBack(path, session.run);
    const std::vector<double>& sensed = index == 0 ? r.fs1 : r.fs2;
    refuseStill(sensed, index == 0 ? "fs1" : "fs2", session.run, what);
    std::vector<double> currents;
    std::vector<double> forces;
    const double t0 = r.t.empty() ? 0.0 : r.t.front();
    for (std::size_t k = 0; k < options.stepsA.size(); ++k) {
      const double from = static_cast<double>(k) * stepS + leadS + 0.5 * options.holdS;
      const double to = static_cast<double>(k + 1) * stepS;
      ValveTrimStep step;
      step.pass = pass;
      step.currentA = centre + options.stepsA[k];
      const std::size_t begin = forces.size();
      double sum = 0.0;
      for (std::size_t n = 0; n < r.t.size() && n < sensed.size(); ++n) {
        const double t = r.t[n] - t0;
        if (t < from || t >= to || !std::isfinite(sensed[n])) continue;
        const double f = sensed[n] - options.forceOffsetN;
        currents.push_back(step.currentA);
        forces.push_back(f);
        sum += f;
        ++step.samples;
      }
      if (step.samples < 2) {
        throw std::runtime_error("the " + what + " run (run " + std::to_string(session.run) +
                                 ") recorded no force in the second half of step " +
                                 std::to_string(k + 1) + "; nothing was fitted");
      }
      const auto n = static_cast<double>(step.samples);
      step.forceN = sum / n;
      double squares = 0.0;  // about the mean: no cancellation on a still reading
      for (std::size_t m = begin; m < forces.size(); ++m) {
        squares += (forces[m] - step.forceN) * (forces[m] - step.forceN);
      }
      step.stdN = std::sqrt(squares / (n - 1.0));
      out.steps.push_back(step);
    }
    try {
      out.valveTrim = identification::valveTrimFromForces(currents, forces, resolution);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error("the " + what + " run (run " + std::to_string(session.run) +
                               ") could not be fitted: " + e.what() + "; nothing was fitted");
    }
    // The residual at the pass's centre: measured at its step 0 when it has one, else the line's.
    const identification::LineFit& line = out.valveTrim.line;
    double atCentre = line.slope * centre + line.intercept;
    for (const ValveTrimStep& s : out.steps) {
      if (s.pass == pass && s.currentA == centre) atCentre = s.forceN;
    }
    (pass == 0 ? out.residualBeforeN : out.residualAfterN) = std::abs(atCentre);
    centre = out.valveTrim.currentOffset.value;
    report(options.run.control, pass + 1 < passes ? "running" : "done",
           static_cast<double>(pass + 1) / passes);
  }
  return out;
}

bool SensorCalibrationRunOptions::isValid(std::string* error) const {
  Validator v("SensorCalibrationRunOptions");
  v.require(actuator == 0 || actuator == 1, "actuator", actuator, "must be 0 or 1");
  std::string inner;
  sim::SensorCalibrationOptions o;
  o.retractedLength = retractedLength;
  o.extendedLength = extendedLength;
  o.samplesPerPose = samplesPerPose;
  o.testForcesN = testForcesN;
  o.holdS = holdS;
  o.trimStepsA = trimStepsA;
  const bool ok = v.report(error);
  if (!o.isValid(&inner)) {
    if (error != nullptr) *error = (ok ? "" : *error + "; ") + inner;
    return false;
  }
  return ok;
}

SensorCalibrationRun runSensorCalibration(const hw::Experiment& base, RigInterface& rig,
                                          const SensorCalibrationRunOptions& options) {
  std::string error;
  if (!options.isValid(&error)) throw std::invalid_argument(error);
  const int index = checkedActuator(options.actuator, "SensorCalibrationRunOptions");
  sim::SimulatedRig& simulated = simulatedRigOrRefuse(
      rig, "the sensor calibration",
      "the supply pressure switched off, the piston held at its stroke ends and locked, and the "
      "valve current commanded directly");
  if (cancelled(options.run.control)) {
    throw ProcedureCancelled("sensor calibration: cancelled before it started", 0);
  }
  report(options.run.control, "running", 0.0);
  const sim::JointSimulatorConfig& joint = simulated.simulator().config();
  // The rig's sensor chain: the simulator's sensor errors of this actuator (when switched on).
  sim::SensorErrors errors;
  const sim::SensorErrorConfig& simulatedErrors = joint.effects.sensorErrors;
  if (simulatedErrors.enabled) {
    const auto i = static_cast<std::size_t>(index);
    if (simulatedErrors.forceGain[i] != 1.0) {
      throw std::runtime_error(
          "the sensor calibration finds the load cell's offset, not its gain "
          "(the simulated rig's force gain error is " +
          std::to_string(simulatedErrors.forceGain[i]) + "): switch that error off");
    }
    errors.lvdtGain = simulatedErrors.lvdtGain[i];
    errors.lvdtOffset = simulatedErrors.lvdtOffset[i];
    errors.forceOffset = simulatedErrors.forceOffset[i];
  }
  sim::SensorCalibrationOptions o;
  o.retractedLength = options.retractedLength;
  o.extendedLength = options.extendedLength;
  o.samplesPerPose = options.samplesPerPose;
  o.testForcesN = options.testForcesN;
  o.holdS = options.holdS;
  o.trimStepsA = options.trimStepsA;
  sim::SensorCalibrationResult c;
  try {
    c = sim::calibrateSensors(sim::jointActuatorConfig(joint, index), errors, o);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("the sensor calibration failed: ") + e.what() +
                             "; nothing was fitted");
  }
  if (cancelled(options.run.control)) {
    throw ProcedureCancelled("sensor calibration: cancelled; nothing is kept", 0);
  }
  SensorCalibrationRun out;
  out.lvdt = c.lvdt;
  out.forceOffset = c.forceOffset;
  out.stiffness = c.stiffness;
  // With a database the locked-piston test is a recorded run on the rig itself (the stroke ends
  // and the zero load need the supply pressure off, which the rig interface does not offer: those
  // stay on the simulated actuator model).
  if (!options.run.session.databasePath.empty()) {
    out.stiffness =
        recordedStiffnessTest(base, rig, options, index, c.lvdt, c.forceOffset.value, &out.run);
  }
  out.valveTrim = c.valveTrim;
  out.trimInUseA = c.trimInUseA;
  out.residualBeforeN = c.residualBeforeN;
  out.residualAfterN = c.residualAfterN;
  // With a database the valve trim is a recorded run on the rig too (the model's, a fresh
  // actuator per current, stays as the fallback without one).
  if (!options.run.session.databasePath.empty()) {
    ValveTrimRunOptions trim;
    trim.actuator = index;
    trim.stepsA = options.trimStepsA;
    trim.holdS = options.holdS;
    trim.forceOffsetN = c.forceOffset.value;
    trim.run = options.run;
    const ValveTrimRun t = runValveTrim(base, rig, trim);
    out.trimRuns = t.runs;
    out.trimRun = t.runs.empty() ? 0 : t.runs.back();
    out.trimSteps = t.steps;
    out.valveTrim = t.valveTrim;
    out.trimInUseA = t.trimInUseA;
    out.residualBeforeN = t.residualBeforeN;
    out.residualAfterN = t.residualAfterN;
  }
  report(options.run.control, "done", 1.0);
  return out;
}

bool RestForceRunOptions::isValid(std::string* error) const {
  Validator v("RestForceRunOptions");
  v.positive("holdS", holdS);
  return v.report(error);
}

RestForceRun runRestForceCheck(const hw::Experiment& base, RigInterface& rig,
                               const RestForceRunOptions& options) {
  const std::string what = "force-at-rest check";
  std::string error;
  if (!options.isValid(&error)) throw std::invalid_argument(error);
  if (cancelled(options.run.control)) {
    throw ProcedureCancelled("force-at-rest check: cancelled before it started", 0);
  }
  const double angle = restingAngle(base, rig, "the " + what);
  hw::DirectCommand direct;
  direct.mode = CommandMode::Force;
  direct.hold = {0.0, 0.0};
  direct.levels = {0.0};
  direct.levelHoldS = options.holdS;
  direct.limit = base.limits.maxForce;
  const hw::Experiment experiment =
      lockedPistonExperiment(base, "force at rest, zero command (A14)", angle, direct);
  PistonLockGuard lock(rig, options.fixtureConfirmed, "the " + what);
  const SessionResult session = recordedRun(experiment, rig, options.run, what);
  const RecordedRun r = readBack(options.run.session.databasePath, session.run);
  RestForceRun out;
  out.run = session.run;
  const double from = r.t.empty() ? 0.0 : r.t.front() + 0.5 * options.holdS;
  const double to = r.t.empty() ? 0.0 : r.t.front() + options.holdS;
  const std::vector<double>* forces[2] = {&r.fs1, &r.fs2};
  for (std::size_t i = 0; i < 2; ++i) {
    double sum = 0.0;
    double squares = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < r.t.size() && k < forces[i]->size(); ++k) {
      const double f = (*forces[i])[k];
      if (r.t[k] < from || r.t[k] > to || !std::isfinite(f)) continue;
      sum += f;
      squares += f * f;
      ++n;
    }
    if (n < 2) {
      throw std::runtime_error("the " + what + " run (run " + std::to_string(session.run) +
                               ") recorded no force of actuator " + std::to_string(i + 1) +
                               " in the second half of its hold; nothing was measured");
    }
    const double mean = sum / static_cast<double>(n);
    out.meanForceN[i] = mean;
    out.stdForceN[i] = std::sqrt(std::max(
        0.0, (squares - static_cast<double>(n) * mean * mean) / static_cast<double>(n - 1)));
    out.samples = n;
  }
  report(options.run.control, "done", 1.0, experiment.loop.duration, experiment.loop.duration);
  return out;
}

// ----------------------------------------------------------------------------------------------

db::Calibration toCalibration(const JointIdentificationRun& result,
                              const JointIdentificationRunOptions& options,
                              const std::string& rig) {
  db::Calibration c =
      storedResult(rig, "joint_identification", "joint identification", result.session.run);
  addFigure(&c, "bandwidth", "Hz", result.bandwidthHz);
  addFigure(&c, "design_bandwidth", "Hz", result.designBandwidthHz);
  addFigure(&c, "gain_crossover", "Hz", result.loop.margins.gainCrossoverHz);
  addFigure(&c, "phase_margin", "deg", result.loop.margins.phaseMarginDeg);
  addFigure(&c, "gain_margin", "dB", result.loop.margins.gainMarginDb);
  addFigure(&c, "design_phase_margin", "deg", result.designPhaseMarginDeg);
  addFigure(&c, "worst_deviation_up_to_4hz", "dB", result.worstDeviationUpTo4HzDb);
  c.settingsJson = nlohmann::json{{"excitation", "log chirp on gamma_des"},
                                  {"offset_rad", options.offsetRad},
                                  {"amplitude_rad", options.amplitudeRad},
                                  {"f0_hz", options.f0Hz},
                                  {"f1_hz", options.f1Hz},
                                  {"chirp_duration_s", options.chirpDurationS},
                                  {"segment_samples", options.segmentSamples},
                                  {"min_coherence", options.minCoherence},
                                  {"estimator", "H1, Welch, Hann, 50 % overlap"}}
                       .dump();
  std::ostringstream verdict;
  verdict << result.frequencyHz.size() << " coherent bins; worst gain deviation from the PD ideal "
          << "up to 4 Hz " << result.worstDeviationUpTo4HzDb << " dB (J11: <= 2 dB)";
  c.verdict = verdict.str();
  c.modelJson = nlohmann::json{
      {"response", responseJson(result.measured, options.f0Hz, options.f1Hz)},
      {"output", "gamma"},
      {"input",
       "gamma_des"}}.dump();
  return c;
}

db::Calibration toCalibration(const ForceLoopIdentificationRun& result,
                              const ForceLoopIdentificationRunOptions& options,
                              const std::string& rig) {
  db::Calibration c = storedResult(rig, "force_loop_identification", "force-loop identification",
                                   result.session.run);
  nlohmann::json responses = nlohmann::json::array();
  for (int i = 0; i < 2; ++i) {
    const std::string a = "actuator" + std::to_string(i + 1) + "_";
    addFigure(&c, a + "bandwidth", "Hz", result.bandwidthHz[i]);
    addFigure(&c, a + "coherent_bins", "", static_cast<double>(result.coherentBins[i]));
    // The response at the coherent bins nearest 100 and 200 Hz. In situ the arm moves with the
    // forces: L = T / (1 - T) is no loop of the rig's, so no margins are stored.
    const diagnosis::FrequencyResponseEstimate& e = result.measured[i];
    const std::vector<std::size_t> bins = identification::coherentBins(e, options.minCoherence);
    for (double at : {100.0, 200.0}) {
      if (bins.empty()) break;
      std::size_t best = bins.front();
      for (std::size_t k : bins) {
        if (std::abs(e.frequencyHz[k] - at) < std::abs(e.frequencyHz[best] - at)) best = k;
      }
      const std::string where = std::to_string(static_cast<int>(at)) + "hz";
      std::string gain = a;
      gain.append("gain_").append(where);
      std::string phase = a;
      phase.append("phase_").append(where);
      addFigure(&c, gain, "dB", 20.0 * std::log10(std::abs(e.response[best])));
      addFigure(&c, phase, "deg", std::arg(e.response[best]) * 180.0 / kPi);
    }
    responses.push_back(responseJson(result.measured[i], 0.0, options.maxHz));
  }
  c.settingsJson = nlohmann::json{{"excitation", "PRBS on gamma_des"},
                                  {"offset_rad", options.offsetRad},
                                  {"amplitude_rad", options.amplitudeRad},
                                  {"bit_period_s", options.bitPeriodS},
                                  {"register_length", options.registerLength},
                                  {"seed", options.seed},
                                  {"duration_s", options.durationS},
                                  {"segment_samples", options.segmentSamples},
                                  {"max_hz", options.maxHz},
                                  {"attenuation_db", options.attenuationDb},
                                  {"min_coherence", options.minCoherence}}
                       .dump();
  c.verdict = "in situ F_s / F_des of each actuator; " + std::to_string(result.coherentBins[0]) +
              " and " + std::to_string(result.coherentBins[1]) + " coherent bins";
  c.modelJson = nlohmann::json{
      {"response", responses[0]},
      {"response_actuator2", responses[1]},
      {"output", "fs1"},
      {"input",
       "f1_cmd"}}.dump();
  return c;
}

db::Calibration toCalibration(const ActuatorIdentificationRun& result,
                              const ActuatorIdentificationRunOptions& options,
                              const std::string& rig) {
  db::Calibration c =
      storedResult(rig, "actuator_identification",
                   "locked actuator " + std::to_string(options.actuator + 1) + " ARX", result.run);
  const identification::ArxFit& chosen = result.selection.chosen;
  const identification::ArxModel& m = chosen.model;
  addFigure(&c, "na", "", m.orders.na);
  addFigure(&c, "nb", "", m.orders.nb);
  addFigure(&c, "nk", "", m.orders.nk);
  addFigure(&c, "fit_estimation", "%", chosen.fitPercent);
  addFigure(&c, "fit_held_out", "%", result.selection.validationFitPercent);
  addFigure(&c, "static_gain", "N/A", m.staticGain());
  addFigure(&c, "open_loop_bandwidth", "Hz", result.openLoopBandwidthHz);
  c.settingsJson = nlohmann::json{{"excitation", "PRBS on the valve current, piston locked"},
                                  {"actuator", options.actuator + 1},
                                  {"amplitude_a", options.amplitudeA},
                                  {"register_length", options.registerLength},
                                  {"seed", options.seed},
                                  {"settle_s", options.settleS},
                                  {"duration_s", options.durationS},
                                  {"sample_time_s", result.sampleTimeS}}
                       .dump();
  c.verdict = "ARX(" + std::to_string(m.orders.na) + ", " + std::to_string(m.orders.nb) + ", " +
              std::to_string(m.orders.nk) + "), held-out fit " +
              std::to_string(result.selection.validationFitPercent) + " %";
  nlohmann::json poles = nlohmann::json::array();
  for (const auto& p : m.poles()) poles.push_back({p.real(), p.imag()});
  nlohmann::json zeros = nlohmann::json::array();
  for (const auto& z : m.zeros()) zeros.push_back({z.real(), z.imag()});
  c.modelJson = nlohmann::json{{"arx",
                                {{"na", m.orders.na},
                                 {"nb", m.orders.nb},
                                 {"nk", m.orders.nk},
                                 {"sample_time_s", result.sampleTimeS},
                                 {"a", m.a},
                                 {"b", m.b},
                                 {"parameter_std", chosen.parameterStdDev},
                                 {"fpe", chosen.finalPredictionError},
                                 {"aic", chosen.aic},
                                 {"poles", poles},
                                 {"zeros", zeros},
                                 {"input", "valve current [A]"},
                                 {"output", "sensed force [N]"}}},
                               {"response", responseJson(result.measured, 0.0, 500.0)}}
                    .dump();
  return c;
}

db::Calibration toCalibration(const SensorCalibrationRun& result,
                              const SensorCalibrationRunOptions& options, const std::string& rig) {
  db::Calibration c =
      storedResult(rig, db::kSensorCalibrationProcedure,
                   "sensors of actuator " + std::to_string(options.actuator + 1), result.run);
  for (db::RunId r : result.trimRuns) c.sourceRuns.push_back(r);
  addFigure(&c, "lvdt_gain", "", result.lvdt.gain.value, result.lvdt.gain.uncertainty);
  addFigure(&c, "lvdt_offset", "m", result.lvdt.offset.value, result.lvdt.offset.uncertainty);
  addFigure(&c, "force_offset", "N", result.forceOffset.value, result.forceOffset.uncertainty);
  addFigure(&c, "load_cell_stiffness", "N/m", result.stiffness.stiffness.value,
            result.stiffness.stiffness.uncertainty);
  addFigure(&c, "valve_current_offset", "A", result.valveTrim.currentOffset.value,
            result.valveTrim.currentOffset.uncertainty);
  nlohmann::json settings = nlohmann::json{{"actuator", options.actuator + 1},
                                           {"retracted_length_m", options.retractedLength},
                                           {"extended_length_m", options.extendedLength},
                                           {"samples_per_pose", options.samplesPerPose},
                                           {"test_forces_n", options.testForcesN},
                                           {"hold_s", options.holdS},
                                           {"trim_steps_a", options.trimStepsA}};
  if (!result.trimRuns.empty()) {
    // How the recorded trim ran (runValveTrim's defaults; the model's trim has none of these).
    const ValveTrimRunOptions trim;
    settings["trim"] = nlohmann::json{{"recorded", true},
                                      {"approach_a", trim.approachA},
                                      {"dither_a", trim.ditherA},
                                      {"dither_pairs", trim.ditherLevels},
                                      {"passes", result.trimRuns.size()}};
  }
  c.settingsJson = settings.dump();
  std::ostringstream verdict;
  verdict << "A14 residual " << result.residualBeforeN << " N with the trim in use ("
          << result.trimInUseA << " A), " << result.residualAfterN << " N with the fitted trim"
          << (result.trimRuns.empty() ? " (the model's lead-lag loop)"
                                      : " (open loop, measured on the recorded trim runs)");
  c.verdict = verdict.str();
  return c;
}

}  // namespace rigbench::app
