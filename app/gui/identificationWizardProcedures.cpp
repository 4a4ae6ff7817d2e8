#include "app/gui/identificationWizardProcedures.h"

#include <cmath>
#include <exception>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "core/params/parameterFile.h"
#include "db/runDatabase.h"
#include "sim/actuator.h"
#include "sim/actuatorConfig.h"
#include "sim/identificationExperiments.h"
#include "sim/jointConfig.h"

namespace rigbench::app {

namespace {

using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

json number(double v) { return std::isfinite(v) ? json(v) : json(); }

json complexList(const std::vector<std::complex<double>>& z) {
  json list = json::array();
  for (const auto& v : z) list.push_back({v.real(), v.imag()});
  return list;
}

json marginsJson(const identification::MeasuredMargins& m) {
  return {{"gain_crossover_hz", number(m.gainCrossoverHz)},
          {"phase_margin_deg", number(m.phaseMarginDeg)},
          {"phase_crossover_hz", number(m.phaseCrossoverHz)},
          {"gain_margin_db", number(m.gainMarginDb)}};
}

std::vector<double> logGrid(double lowHz, double highHz, int points) {
  std::vector<double> f(static_cast<std::size_t>(points));
  for (int i = 0; i < points; ++i) {
    f[static_cast<std::size_t>(i)] =
        lowHz * std::pow(highHz / lowHz, static_cast<double>(i) / (points - 1));
  }
  return f;
}

SampledResponse measuredResponse(const std::string& name,
                                 const diagnosis::FrequencyResponseEstimate& e, double minCoherence,
                                 std::complex<double> scale = 1.0) {
  SampledResponse r;
  r.name = name;
  for (std::size_t i : identification::coherentBins(e, minCoherence)) {
    r.frequencyHz.push_back(e.frequencyHz[i]);
    r.response.push_back(e.response[i] / scale);
    r.coherence.push_back(e.coherence[i]);
  }
  return r;
}

// A model's response as an estimate (coherence 1 everywhere), for measuredBandwidthHz.
diagnosis::FrequencyResponseEstimate asEstimate(const SampledResponse& r) {
  diagnosis::FrequencyResponseEstimate e;
  e.frequencyHz = r.frequencyHz;
  e.response = r.response;
  e.coherence.assign(r.frequencyHz.size(), 1.0);
  e.inputDensity.assign(r.frequencyHz.size(), 1.0);
  return e;
}

SampledResponse closedLoopOf(const SampledResponse& loop, const std::string& name) {
  SampledResponse t;
  t.name = name;
  t.frequencyHz = loop.frequencyHz;
  for (const auto& l : loop.response) t.response.push_back(l / (1.0 + l));
  return t;
}

std::string rigFileOf(const WizardRig& rig) {
  return rig.backendOptions.rig ? rig.backendOptions.rig->path
                                : rigFilePath(rig.backendOptions.parameterFile);
}

// The simulated rig: the workbench's rig model as loaded (no file is read), else the file.
sim::JointSimulatorConfig simulatedRigOf(const WizardRig& rig) {
  if (rig.backendOptions.rig && rig.backendOptions.rig->simulator) {
    return *rig.backendOptions.rig->simulator;
  }
  return sim::loadJointSimulatorConfig(rigFileOf(rig));
}

}  // namespace

bool IdentificationWizardSettings::isValid(std::string* error) const {
  std::ostringstream why;
  if (!actuator && !forceLoop && !joint) {
    why << "nothing chosen: tick the actuator, the force loop or the joint";
  } else if (!(prbsAmplitudeA > 0.0) || !std::isfinite(prbsAmplitudeA)) {
    why << "PRBS amplitude = " << prbsAmplitudeA << " A: must be > 0";
  } else if (!(prbsDurationS > 0.0) || !std::isfinite(prbsDurationS)) {
    why << "PRBS record = " << prbsDurationS << " s: must be > 0";
  } else if (!(forcePeakN > 0.0) || !std::isfinite(forcePeakN)) {
    why << "force multisine peak = " << forcePeakN << " N: must be > 0";
  } else if (forceRealisations < 1) {
    why << "force realisations = " << forceRealisations << ": must be >= 1";
  } else if (!(jointPeakRad > 0.0) || !std::isfinite(jointPeakRad)) {
    why << "joint multisine peak = " << jointPeakRad << " rad: must be > 0";
  } else if (jointRealisations < 1) {
    why << "joint realisations = " << jointRealisations << ": must be >= 1";
  } else {
    return true;
  }
  if (error != nullptr) *error = "settings: " + why.str();
  return false;
}

IdentificationWizardOutcome runIdentificationWizard(
    const WizardRig& rig, const IdentificationWizardSettings& settings,
    const std::function<void(const std::string&)>& step, const std::function<bool()>& cancelled) {
  IdentificationWizardOutcome out;
  auto say = [&](const std::string& text) {
    if (step) step(text);
  };
  auto checkCancel = [&] {
    if (cancelled && cancelled()) {
      throw std::runtime_error("cancelled by the operator; nothing was saved");
    }
  };
  try {
    std::string error;
    if (!settings.isValid(&error)) throw std::invalid_argument(error);
    if (rig.backend != "sim") {
      throw std::invalid_argument("the identification runs on the simulated rig only (backend '" +
                                  rig.backend + "'): the rig-backend procedure is not built yet");
    }
    const sim::JointSimulatorConfig config = simulatedRigOf(rig);

    std::optional<identification::ArxModel> arx;
    if (settings.actuator) {
      say("Actuator, piston locked at mid-stroke: PRBS on the valve current, ARX order search");
      sim::ActuatorIdentificationOptions o;
      o.amplitudeA = settings.prbsAmplitudeA;
      o.durationS = settings.prbsDurationS;
      const sim::ActuatorIdentification a = sim::identifyLockedActuator(config.actuator, o);
      IdentifiedActuator r;
      r.selection = a.selection;
      const identification::ArxModel& m = a.selection.chosen.model;
      arx = m;
      r.measured = measuredResponse("measured (H1)", a.measured, 0.9, m.staticGain());
      r.identified.name = "ARX(" + std::to_string(m.orders.na) + ", " +
                          std::to_string(m.orders.nb) + ", " + std::to_string(m.orders.nk) + ")";
      r.linearBlocks.name = "model (simulator's linear blocks)";
      r.thesis.name = "thesis eq. 2.14";
      for (const sim::ResponseComparisonPoint& p : a.comparison) {
        for (SampledResponse* s : {&r.identified, &r.linearBlocks, &r.thesis}) {
          s->frequencyHz.push_back(p.frequencyHz);
        }
        r.identified.response.push_back(p.identified);
        r.linearBlocks.response.push_back(p.linearBlocks);
        r.thesis.response.push_back(p.thesisArx);
      }
      r.poles = m.poles();
      r.zeros = m.zeros();
      r.thesisPoles = sim::thesisActuatorArx().poles();
      r.openLoopBandwidthHz = a.openLoopBandwidthHz;
      std::ostringstream s;
      s.precision(4);
      s << r.identified.name << " at T = " << m.sampleTime * 1e3 << " ms: simulation fit "
        << a.selection.chosen.fitPercent << " % (estimation), " << a.selection.validationFitPercent
        << " % (held out), chosen of " << a.selection.candidates.size()
        << " candidate orders. Static gain " << m.staticGain() << " N/A. Open-loop -3 dB bandwidth "
        << a.openLoopBandwidthHz << " Hz (A3: 15-25 Hz). Phase at 95 Hz relative to DC: identified "
        << a.identifiedPhaseAt95HzDeg << " deg, model " << a.linearBlocksPhaseAt95HzDeg
        << " deg, eq. 2.14 " << a.thesisArxPhaseAt95HzDeg << " deg.";
      r.summary = s.str();
      out.actuator = r;
      checkCancel();
    }

    if (settings.forceLoop) {
      say("Force loop (proportional): multisine on the force command, H1 with coherence");
      sim::ForceLoopIdentificationOptions o;
      o.peakAmplitudeN = settings.forcePeakN;
      o.realisations = static_cast<std::size_t>(settings.forceRealisations);
      const sim::ForceLoopIdentification f = sim::identifyForceLoop(config.actuator, o);
      IdentifiedLoop r;
      std::ostringstream title;
      title << "Force loop F_s / F_des (proportional, " << settings.forcePeakN << " N multisine)";
      r.title = title.str();
      r.measured = measuredResponse("measured T (H1)", f.measured, o.minCoherence);
      r.measuredLoop.name = "measured L = T / (1 - T)";
      r.measuredLoop.frequencyHz = f.loop.frequencyHz;
      r.measuredLoop.response = f.loop.loop;
      r.measuredBandwidthHz = f.bandwidthHz;
      r.measuredMargins = f.loop.margins;
      if (arx) {
        // The model: the identified current-to-force ARX behind the proportional law
        // i_v = K_a K_f (F_des - F_s).
        const double gain = config.actuator.controller.ka * config.actuator.controller.kf;
        r.modelLoop.name = "model L = K_a K_f ARX";
        r.modelLoop.frequencyHz = logGrid(o.minHz, 0.95 / (2.0 * arx->sampleTime), 200);
        for (double hz : r.modelLoop.frequencyHz) {
          r.modelLoop.response.push_back(gain * arx->response(hz));
        }
        r.model = closedLoopOf(r.modelLoop, "model T");
      }
      r.designBandwidthHz = std::numeric_limits<double>::quiet_NaN();
      r.designBandwidthText = "A4: 80-130 Hz at -3 dB, 120 N";
      std::ostringstream s;
      s.precision(4);
      s << "Measured -3 dB bandwidth " << f.bandwidthHz << " Hz (" << r.designBandwidthText << "); "
        << f.coherentBins << " coherent bins; phase margin " << f.loop.margins.phaseMarginDeg
        << " deg at " << f.loop.margins.gainCrossoverHz << " Hz, gain margin "
        << f.loop.margins.gainMarginDb << " dB.";
      if (!r.model.empty()) {
        const double modelBandwidth =
            identification::measuredBandwidthHz(asEstimate(r.model), o.attenuationDb, o.minHz);
        const identification::MeasuredMargins mm =
            identification::loopMargins(r.modelLoop.frequencyHz, r.modelLoop.response);
        s << " Model: -3 dB at " << modelBandwidth << " Hz, phase margin " << mm.phaseMarginDeg
          << " deg at " << mm.gainCrossoverHz << " Hz.";
      }
      r.summary = s.str();
      out.forceLoop = r;
      checkCancel();
    }

    if (settings.joint) {
      say("Joint under PD: multisine on the desired angle, H1 with coherence");
      sim::JointIdentificationOptions o;
      o.peakAmplitudeRad = settings.jointPeakRad;
      o.realisations = static_cast<std::size_t>(settings.jointRealisations);
      const sim::JointIdentification j = sim::identifyJoint(config, o);
      IdentifiedLoop r;
      r.title = "Joint gamma / gamma_des (PD)";
      r.measured = measuredResponse("measured T (H1)", j.measured, o.minCoherence);
      r.measuredLoop.name = "measured L = T / (1 - T)";
      r.measuredLoop.frequencyHz = j.loop.frequencyHz;
      r.measuredLoop.response = j.loop.loop;
      r.measuredBandwidthHz = j.bandwidthHz;
      r.measuredMargins = j.loop.margins;
      // The design: the ideal PD loop L = (Kp + Kd s) / s^2 (J11).
      r.designLoop.name = "design L = (Kp + Kd s) / s^2";
      r.designLoop.frequencyHz = logGrid(0.5 * o.minHz, 4.0 * o.maxHz, 200);
      for (double hz : r.designLoop.frequencyHz) {
        const std::complex<double> s(0.0, 2.0 * kPi * hz);
        r.designLoop.response.push_back((j.kp + j.kd * s) / (s * s));
      }
      r.design = closedLoopOf(r.designLoop, "design T = (Kp + Kd s) / (s^2 + Kd s + Kp)");
      r.designBandwidthHz = j.designBandwidthHz;
      r.designMargins =
          identification::loopMargins(r.designLoop.frequencyHz, r.designLoop.response);
      std::ostringstream s;
      s.precision(4);
      s << "Kp " << j.kp << " 1/s^2, Kd " << j.kd << " 1/s. Measured -3 dB bandwidth "
        << j.bandwidthHz << " Hz, design " << j.designBandwidthHz << " Hz; phase margin "
        << j.loop.margins.phaseMarginDeg << " deg at " << j.loop.margins.gainCrossoverHz
        << " Hz, design " << j.designPhaseMarginDeg << " deg at " << j.designGainCrossoverHz
        << " Hz. Worst deviation from the design up to 4 Hz " << j.worstDeviationUpTo4HzDb
        << " dB (J11: within 2 dB).";
      r.summary = s.str();
      out.joint = r;
      checkCancel();
    }
    out.completed = true;
  } catch (const std::exception& e) {
    out = IdentificationWizardOutcome{};
    out.error = e.what();
  }
  return out;
}

std::string identifiedModelJson(const IdentificationWizardOutcome& outcome) {
  json j = {{"schema", "rigbench-identification/1"}};
  if (outcome.actuator) {
    const identification::ArxFit& fit = outcome.actuator->selection.chosen;
    const identification::ArxModel& m = fit.model;
    j["actuator_arx"] = {
        {"input", "valve current [A]"},
        {"output", "sensed force [N]"},
        {"sample_time_s", m.sampleTime},
        {"na", m.orders.na},
        {"nb", m.orders.nb},
        {"nk", m.orders.nk},
        {"a", m.a},
        {"b", m.b},
        {"parameter_std_dev", fit.parameterStdDev},
        {"static_gain_n_per_a", m.staticGain()},
        {"fit_percent_estimation", fit.fitPercent},
        {"fit_percent_validation", outcome.actuator->selection.validationFitPercent},
        {"open_loop_bandwidth_hz", number(outcome.actuator->openLoopBandwidthHz)},
        {"poles", complexList(outcome.actuator->poles)},
        {"zeros", complexList(outcome.actuator->zeros)}};
  }
  auto loop = [](const IdentifiedLoop& l) {
    json v = {
        {"title", l.title},
        {"bandwidth_hz",
         {{"measured", number(l.measuredBandwidthHz)}, {"design", number(l.designBandwidthHz)}}},
        {"design_bandwidth", l.designBandwidthText},
        {"margins", marginsJson(l.measuredMargins)}};
    if (l.designMargins) v["design_margins"] = marginsJson(*l.designMargins);
    return v;
  };
  if (outcome.forceLoop) j["force_loop"] = loop(*outcome.forceLoop);
  if (outcome.joint) j["joint"] = loop(*outcome.joint);
  return j.dump(2);
}

db::ParameterSetId saveIdentifiedModels(const WizardRig& rig,
                                        const IdentificationWizardSettings& settings,
                                        const IdentificationWizardOutcome& outcome,
                                        const std::string& name) {
  if (!outcome.completed) {
    throw std::logic_error("not saved: " + (outcome.error.empty()
                                                ? std::string("nothing was identified")
                                                : outcome.error));
  }
  if (rig.databasePath.empty()) throw std::invalid_argument("no run database to save into");
  db::RunDatabase database(rig.databasePath);
  db::ParameterSet set;
  set.rigId = database.findOrAddRig(rig.resolvedRigName());
  set.kind = db::ParameterSetKind::Model;
  set.name = name.empty() ? "identification " + db::nowIso8601().substr(0, 19) : name;
  set.content = identifiedModelJson(outcome);
  std::ostringstream provenance;
  provenance << "identification wizard on " << rig.backend << " (" << rigFileOf(rig) << "): PRBS "
             << settings.prbsAmplitudeA << " A for " << settings.prbsDurationS
             << " s, force multisine " << settings.forcePeakN << " N x "
             << settings.forceRealisations << ", joint multisine " << settings.jointPeakRad
             << " rad x " << settings.jointRealisations;
  set.provenance = provenance.str();
  return database.addParameterSet(set);
}

void exportResponsesCsv(const IdentificationWizardOutcome& outcome, const std::string& path) {
  std::ofstream csv(path);
  if (!csv) throw std::runtime_error("cannot write " + path);
  csv.precision(10);
  csv << "response,frequency_hz,magnitude_db,phase_deg,coherence\n";
  auto write = [&csv](const std::string& group, const SampledResponse& r) {
    for (std::size_t i = 0; i < r.frequencyHz.size(); ++i) {
      csv << '"' << group << ": " << r.name << "\"," << r.frequencyHz[i] << ","
          << 20.0 * std::log10(std::abs(r.response[i])) << ","
          << std::arg(r.response[i]) * 180.0 / kPi << ",";
      if (i < r.coherence.size()) csv << r.coherence[i];
      csv << "\n";
    }
  };
  if (outcome.actuator) {
    for (const SampledResponse* r : {&outcome.actuator->measured, &outcome.actuator->identified,
                                     &outcome.actuator->linearBlocks, &outcome.actuator->thesis}) {
      write("actuator", *r);
    }
  }
  for (const auto* l : {&outcome.forceLoop, &outcome.joint}) {
    if (!*l) continue;
    const std::string group = l == &outcome.forceLoop ? "force loop" : "joint";
    for (const SampledResponse* r : {&(*l)->measured, &(*l)->model, &(*l)->design}) {
      if (!r->empty()) write(group, *r);
    }
  }
  if (!csv) throw std::runtime_error("cannot write " + path);
}

void exportArxJson(const IdentificationWizardOutcome& outcome, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << identifiedModelJson(outcome) << "\n";
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace rigbench::app
