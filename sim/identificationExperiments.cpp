#include "sim/identificationExperiments.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/common/validation.h"
#include "core/identification/multisine.h"
#include "core/lti/frequencyAnalysis.h"
#include "core/lti/transferFunction.h"
#include "core/trajectory/prbs.h"
#include "sim/jointExperiments.h"
#include "sim/linearBlocks.h"
#include "sim/replay.h"

namespace rigbench::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;

void removeMean(std::vector<double>* x) {
  double m = 0.0;
  for (double v : *x) m += v;
  m /= static_cast<double>(x->size());
  for (double& v : *x) v -= m;
}

double degrees(std::complex<double> z) { return std::arg(z) * 180.0 / kPi; }

// Unwraps `next` (deg) against `previous` (deg).
double unwrap(double previous, double next) {
  while (next - previous > 180.0) next -= 360.0;
  while (next - previous < -180.0) next += 360.0;
  return next;
}

// The desired angle offset + multisine, with exact derivatives; at rest at the offset before 0.
class MultisineTrajectory final : public Trajectory {
 public:
  MultisineTrajectory(double offset, identification::Multisine m, double duration)
      : offset_(offset), m_(std::move(m)), duration_(duration) {}
  TrajectorySample sample(double t) const noexcept override {
    if (t < 0.0) return {offset_ + m_.period.front(), 0.0, 0.0};
    const identification::MultisineSample s = identification::multisineAt(m_, t);
    return {offset_ + s.value, s.rate, s.acceleration};
  }
  double duration() const override { return duration_; }

 private:
  double offset_;
  identification::Multisine m_;
  double duration_;
};

identification::Multisine realisation(identification::MultisineOptions o, std::size_t index,
                                      std::size_t count) {
  o.randomPhaseSeed = count == 1 ? 0 : index + 1;
  return identification::makeMultisine(o);
}

diagnosis::WelchOptions wholePeriods(double fs, std::size_t period) {
  diagnosis::WelchOptions o{fs, period, 0.0};
  o.window = diagnosis::SpectralWindow::Rectangular;
  return o;
}

void throwIfInvalid(bool ok, const std::string& error) {
  if (!ok) throw std::invalid_argument(error);
}
}  // namespace

identification::ArxModel thesisActuatorArx() {
  identification::ArxModel m;
  m.orders = {10, 8, 3};
  m.a = {-0.4223, -0.3765, -0.2802, -0.1959, 0.1930, 0.2234, -0.0532, -0.0051, -0.0903, 0.0394};
  m.b = {-0.0997, 0.1360, 0.0258, -0.1094, 0.4047, 0.1323, 0.4253, 0.7851};
  m.sampleTime = 2e-4;
  return m;
}

std::complex<double> linearBlocksRelativeResponse(const ActuatorConfig& config,
                                                  double frequencyHz) {
  const ValveFilter g = makeValveFilter(config.valve);
  const FluidFilter d = makeFluidFilter(config.fluid);
  const std::complex<double> z = std::polar(1.0, 2.0 * kPi * frequencyHz * config.samplePeriod);
  const double ks = config.mechanics.sensorStiffness;
  const std::complex<double> h =
      g.response(z) * d.response(z) * ks * loadCellResponse(config.mechanics, frequencyHz);
  const double dc = g.dcGain() * d.dcGain();
  return h / dc;
}

bool ActuatorIdentificationOptions::isValid(std::string* error) const {
  Validator v("ActuatorIdentificationOptions");
  v.positive("amplitudeA", amplitudeA);
  v.require(registerLength >= 4 && registerLength <= 20, "registerLength", registerLength,
            "must lie in [4, 20]");
  v.nonNegative("settleS", settleS);
  v.positive("durationS", durationS);
  v.finite("pistonPosition", pistonPosition);
  std::string searchError;
  if (!search.isValid(&searchError)) v.require(false, "search", 0.0, searchError);
  return v.report(error);
}

ActuatorIdentification identifyLockedActuator(const ActuatorConfig& config,
                                              const ActuatorIdentificationOptions& options) {
  std::string error;
  throwIfInvalid(options.isValid(&error), error);
  throwIfInvalid(config.isValid(&error), error);
  const double dt = config.samplePeriod;
  const Prbs prbs(0.0, options.amplitudeA, dt, options.registerLength, options.seed,
                  options.settleS + options.durationS);
  Actuator actuator(config, ForceLoop::OpenLoop);
  actuator.reset(options.pistonPosition);
  ActuatorOutput out;
  // The PRBS runs through the settling time too: its start moves the hysteresis to the centre of
  // the minor loops it then traces, a slow drift of the force that is not the linear response.
  const auto settle = static_cast<std::size_t>(std::llround(options.settleS / dt));
  const auto n = static_cast<std::size_t>(std::llround(options.durationS / dt));
  ActuatorIdentification r;
  r.sampleTime = dt;
  r.current.reserve(n);
  r.force.reserve(n);
  for (std::size_t k = 0; k < settle + n; ++k) {
    ActuatorInput in;
    in.currentCommand = options.amplitudeA * prbs.bit(k);
    actuator.step(in, &out);
    if (k < settle) continue;
    r.current.push_back(in.currentCommand);
    // The force at the end of period k: the response to the current held over it.
    r.force.push_back(out.measuredForce);
  }
  removeMean(&r.current);
  removeMean(&r.force);

  std::vector<identification::ArxOrders> candidates = options.candidates;
  if (candidates.empty()) {
    for (int na = 2; na <= 10; na += 2) {
      for (int nb = 2; nb <= 8; nb += 2) {
        for (int nk = 1; nk <= 4; ++nk) candidates.push_back({na, nb, nk});
      }
    }
  }
  r.selection = identification::selectArxOrders(r.current, r.force, candidates, dt, options.search);
  r.measured = diagnosis::estimateFrequencyResponse(
      r.current, r.force,
      {1.0 / dt, std::min<std::size_t>(2048, diagnosis::defaultSegmentLength(n)), 0.5});

  const identification::ArxModel& model = r.selection.chosen.model;
  const identification::ArxModel thesis = thesisActuatorArx();
  const double dcId = model.staticGain();
  const double dcThesis = thesis.staticGain();
  double phId = 0.0, phLin = 0.0, phTh = 0.0;
  bool first = true;
  for (double f = 1.0; f <= 500.0 * 1.0001; f *= std::pow(10.0, 0.05)) {
    ResponseComparisonPoint p;
    p.frequencyHz = f;
    p.identified = model.response(f) / dcId;
    p.linearBlocks = linearBlocksRelativeResponse(config, f);
    p.thesisArx = thesis.response(f) / dcThesis;
    if (first) {
      phId = degrees(p.identified);
      phLin = degrees(p.linearBlocks);
      phTh = degrees(p.thesisArx);
      first = false;
    } else {
      phId = unwrap(phId, degrees(p.identified));
      phLin = unwrap(phLin, degrees(p.linearBlocks));
      phTh = unwrap(phTh, degrees(p.thesisArx));
    }
    r.comparison.push_back(p);
    if (f <= 185.0) {
      const double dev =
          20.0 * std::log10(std::abs(p.identified)) - 20.0 * std::log10(std::abs(p.linearBlocks));
      r.worstMagnitudeDeviationDb = std::max(r.worstMagnitudeDeviationDb, std::abs(dev));
    }
  }
  // Phases at 95 Hz exactly, unwrapped along a fine grid from 1 Hz.
  phId = degrees(model.response(1.0) / dcId);
  phLin = degrees(linearBlocksRelativeResponse(config, 1.0));
  phTh = degrees(thesis.response(1.0) / dcThesis);
  for (double f = 2.0; f <= 95.0; f += 1.0) {
    phId = unwrap(phId, degrees(model.response(f) / dcId));
    phLin = unwrap(phLin, degrees(linearBlocksRelativeResponse(config, f)));
    phTh = unwrap(phTh, degrees(thesis.response(f) / dcThesis));
  }
  r.identifiedPhaseAt95HzDeg = phId;
  r.linearBlocksPhaseAt95HzDeg = phLin;
  r.thesisArxPhaseAt95HzDeg = phTh;
  // A3 from the model: -3 dB against 2 Hz, on a 0.1 Hz grid.
  const double ref = std::abs(model.response(2.0));
  r.openLoopBandwidthHz = std::numeric_limits<double>::infinity();
  for (double f = 2.0; f <= 500.0; f += 0.1) {
    if (std::abs(model.response(f)) < ref / std::sqrt(2.0)) {
      r.openLoopBandwidthHz = f;
      break;
    }
  }
  return r;
}

bool ForceLoopIdentificationOptions::isValid(std::string* error) const {
  Validator v("ForceLoopIdentificationOptions");
  v.positive("peakAmplitudeN", peakAmplitudeN);
  v.positive("minHz", minHz);
  v.require(maxHz > minHz, "maxHz", maxHz, "must exceed minHz");
  v.require(periodSamples >= 64 && periodSamples % 2 == 0, "periodSamples",
            static_cast<double>(periodSamples), "must be even and >= 64");
  v.require(periods >= 1, "periods", static_cast<double>(periods), "must be >= 1");
  v.require(realisations >= 1, "realisations", static_cast<double>(realisations), "must be >= 1");
  v.positive("attenuationDb", attenuationDb);
  v.inRange("minCoherence", minCoherence, 0.0, 1.0);
  return v.report(error);
}

ForceLoopIdentification identifyForceLoop(const ActuatorConfig& config,
                                          const ForceLoopIdentificationOptions& options) {
  std::string error;
  throwIfInvalid(options.isValid(&error), error);
  throwIfInvalid(config.isValid(&error), error);
  const double fs = 1.0 / config.samplePeriod;
  const std::size_t p = options.periodSamples;
  std::vector<double> command;
  std::vector<double> force;
  for (std::size_t i = 0; i < options.realisations; ++i) {
    const identification::Multisine m = realisation(
        {fs, p, options.minHz, options.maxHz, options.peakAmplitudeN}, i, options.realisations);
    Actuator actuator(config, options.loop);
    ActuatorOutput out;
    for (std::size_t k = 0; k < (options.periods + 1) * p; ++k) {
      ActuatorInput in;
      const double u = m.period[k % p];
      (options.loop == ForceLoop::OpenLoop ? in.currentCommand : in.forceCommand) = u;
      actuator.step(in, &out);
      if (k >= p) {
        command.push_back(u);
        force.push_back(out.measuredForce);
      }
    }
  }
  ForceLoopIdentification r;
  r.measured = diagnosis::estimateFrequencyResponse(command, force, wholePeriods(fs, p));
  r.coherentBins = identification::coherentBins(r.measured, options.minCoherence).size();
  r.bandwidthHz = identification::measuredBandwidthHz(r.measured, options.attenuationDb,
                                                      options.minHz, options.minCoherence);
  if (options.loop != ForceLoop::OpenLoop) {
    r.loop = identification::loopFromClosedLoop(r.measured, options.minCoherence);
  }
  return r;
}

bool JointIdentificationOptions::isValid(std::string* error) const {
  Validator v("JointIdentificationOptions");
  v.finite("offsetRad", offsetRad);
  v.positive("peakAmplitudeRad", peakAmplitudeRad);
  v.positive("minHz", minHz);
  v.require(maxHz > minHz, "maxHz", maxHz, "must exceed minHz");
  v.require(periodSamples >= 64 && periodSamples % 2 == 0, "periodSamples",
            static_cast<double>(periodSamples), "must be even and >= 64");
  v.require(periods >= 1, "periods", static_cast<double>(periods), "must be >= 1");
  v.require(realisations >= 1, "realisations", static_cast<double>(realisations), "must be >= 1");
  v.inRange("minCoherence", minCoherence, 0.0, 1.0);
  return v.report(error);
}

JointIdentification identifyJoint(const JointSimulatorConfig& config,
                                  const JointIdentificationOptions& options) {
  std::string error;
  throwIfInvalid(options.isValid(&error), error);
  const double fs = 1.0 / config.controlPeriod;
  const std::size_t p = options.periodSamples;
  const std::size_t total = (options.periods + 1) * p;
  const JointControlLawConfig law = standardControlLaw(config, ControllerKind::Pd, 0.71, false);
  std::vector<double> in;
  std::vector<double> outAngle;
  for (std::size_t i = 0; i < options.realisations; ++i) {
    const identification::Multisine m = realisation(
        {fs, p, options.minHz, options.maxHz, options.peakAmplitudeRad}, i, options.realisations);
    const MultisineTrajectory trajectory(options.offsetRad, m,
                                         static_cast<double>(total) / fs + 1.0);
    const RigLogSamples run =
        runClosedLoop(config, law, trajectory, total, options.offsetRad + m.period.front());
    for (std::size_t k = p; k < run.size(); ++k) {
      in.push_back(run.gammaDes[k] - options.offsetRad);
      outAngle.push_back(run.gamma[k] - options.offsetRad);
    }
  }
  JointIdentification r;
  r.kp = law.pd.gains.kp;
  r.kd = law.pd.gains.kd;
  r.measured = diagnosis::estimateFrequencyResponse(in, outAngle, wholePeriods(fs, p));
  r.bandwidthHz =
      identification::measuredBandwidthHz(r.measured, 3.0103, options.minHz, options.minCoherence);
  for (std::size_t k : identification::coherentBins(r.measured, options.minCoherence)) {
    const double f = r.measured.frequencyHz[k];
    const std::complex<double> s(0.0, 2.0 * kPi * f);
    const std::complex<double> ideal = (r.kp + r.kd * s) / (s * s + r.kd * s + r.kp);
    const double dev = 20.0 * std::log10(std::abs(r.measured.response[k]) / std::abs(ideal));
    r.frequencyHz.push_back(f);
    r.deviationDb.push_back(dev);
    if (f <= 4.0) r.worstDeviationUpTo4HzDb = std::max(r.worstDeviationUpTo4HzDb, std::abs(dev));
  }
  r.loop = identification::loopFromClosedLoop(r.measured, options.minCoherence);
  const lti::TransferFunction loop({r.kp, r.kd}, {0.0, 0.0, 1.0});
  r.designBandwidthHz = lti::closedLoopBandwidth(loop) / (2.0 * kPi);
  const lti::Margins designed = lti::margins(loop);
  r.designPhaseMarginDeg = designed.phaseMarginDeg;
  r.designGainCrossoverHz = designed.gainCrossoverRadPerS / (2.0 * kPi);
  return r;
}

}  // namespace rigbench::sim
