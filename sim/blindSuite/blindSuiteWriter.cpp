#include "sim/blindSuite/blindSuiteWriter.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/params/parameterFile.h"
#include "hw/experiment.h"
#include "sim/actuatorConfig.h"
#include "sim/blindSuite/blindRandom.h"

namespace rigbench::diagnosis {

namespace {
using nlohmann::json;
namespace fs = std::filesystem;

std::size_t samplesOf(const BlindScenario& s, const BlindRun& run) {
  return static_cast<std::size_t>(std::llround(run.duration / s.nominal.controlPeriod)) + 1;
}

json geometryJson(const JointGeometry& g) {
  return {{"k1", g.k1},       {"k2", g.k2},       {"r", g.r},
          {"rho10", g.rho10}, {"rho20", g.rho20}, {"psi", g.psi}};
}

const char* forceLoopName(sim::ForceLoop loop) {
  switch (loop) {
    case sim::ForceLoop::Proportional:
      return "proportional";
    case sim::ForceLoop::LeadLag:
      return "lead_lag";
    default:
      return "open_loop";
  }
}

void writeJson(const json& j, const std::string& path) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out) throw std::runtime_error(path + ": cannot write");
}

json readJson(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON: " + e.what());
  }
}

/// RMS of a - b over the samples where both are finite.
double rmsGap(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    if (std::isfinite(a[k]) && std::isfinite(b[k])) {
      sum += (a[k] - b[k]) * (a[k] - b[k]);
      ++n;
    }
  }
  return n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n));
}
}  // namespace

db::RigLog blindRigLog(const BlindScenario& s, const BlindRun& run, const sim::RigLogSamples& x) {
  db::RigLog log;
  const JointControlLawConfig& law = s.law;
  auto& m = log.metadata;
  m["format"] = db::kRigLogFormat;
  m["sample_rate_hz"] = 1.0 / s.nominal.controlPeriod;
  m["rig"] = "RigBench blind-suite rig";
  m["notes"] = "blind suite scenario " + s.id + ", run " + run.name;
  m["controller"] = toString(law.controller);
  switch (law.controller) {
    case ControllerKind::Pd:
      m["gains"] = {{"kp", law.pd.gains.kp}, {"kd", law.pd.gains.kd}};
      m["feedforward"] = law.pd.feedforward;
      m["inertia_estimate"] = law.pd.inertiaEstimate;
      break;
    case ControllerKind::RobustPid:
      m["gains"] = {{"kp", law.pid.gains.kp}, {"kd", law.pid.gains.kd}, {"ki", law.pid.gains.ki}};
      m["feedforward"] = law.pid.feedforward;
      m["inertia_estimate"] = law.pid.inertiaEstimate;
      break;
    case ControllerKind::HInfLead:
      m["gains"] = {{"omegaA", law.hinf.spec.omegaA}};
      m["feedforward"] = law.hinf.feedforward;
      m["inertia_estimate"] = law.hinf.inertiaEstimate;
      break;
  }
  m["allocation"] = toString(law.allocation);
  m["preload_n"] = law.preloadN;
  m["nonlinear_fa_n"] = law.variableBandwidthFaN;
  m["kinematics"] = geometryJson(law.geometry);
  json forceLoop = {{"type", forceLoopName(s.nominal.forceLoop)}};
  if (s.nominal.forceLoop == sim::ForceLoop::Proportional) {
    forceLoop["kf"] = s.nominal.actuator.controller.kf;
  }
  m["force_loop"] = forceLoop;

  // The experiment JSON's keys, as db::exportRigLog writes a recorded run's.
  hw::Experiment e;
  e.name = s.id + "-" + run.name;
  e.backend = "sim";
  e.forceLoop = forceLoopName(s.nominal.forceLoop);
  e.law = law;
  e.trajectory = run.trajectory;
  e.loop.rateHz = 1.0 / s.nominal.controlPeriod;
  e.loop.duration = run.duration;
  e.loop.asFastAsPossible = true;
  // A sinusoid, chirp or PRBS run lasts as long as its excitation and ends in motion: a recorded
  // run, not one the workbench would start (its settle-margin rule is a pre-run check).
  e.checks.settleMargin = 0.0;
  std::string error;
  if (!e.isValid(&error)) {
    throw std::invalid_argument("blind scenario " + s.id + " run " + run.name + ": " + error);
  }
  const json experiment = json::parse(hw::toJson(e));
  for (const auto& [key, value] : experiment.items()) m[key] = value;

  const std::pair<const char*, const std::vector<double>*> columns[] = {
      {"t", &x.t},
      {"gamma_des", &x.gammaDes},
      {"gamma_des_dot", &x.gammaDesDot},
      {"gamma_des_ddot", &x.gammaDesDdot},
      {"f1_cmd", &x.f1Cmd},
      {"f2_cmd", &x.f2Cmd},
      {"lvdt1", &x.lvdt1},
      {"lvdt2", &x.lvdt2},
      {"fs1", &x.fs1},
      {"fs2", &x.fs2},
      {"gamma", &x.gamma},
      {"tau_cmd", &x.tauCmd},
      {"i1", &x.i1},
      {"i2", &x.i2},
      {"contact", &x.contact}};
  for (const auto& [name, values] : columns) {
    log.columnNames.push_back(name);
    log.columns.push_back(*values);
  }
  return log;
}

sim::RigLogSamples simulateBlindRun(const BlindScenario& s, const BlindRun& run) {
  BlindRigChain chain = s.chain;
  chain.seed = run.noiseSeed;
  sim::JointSimulatorConfig plant = s.plant;
  plant.sensors.seed = run.noiseSeed;
  const auto trajectory = hw::makeTrajectory(run.trajectory);
  return runBlindRig(plant, chain, s.law, *trajectory, samplesOf(s, run),
                     trajectory->sample(0.0).position);
}

json blindDetectability(const BlindScenario& s, const BlindRun& run,
                        const sim::RigLogSamples& measured) {
  const auto trajectory = hw::makeTrajectory(run.trajectory);
  const std::size_t n = samplesOf(s, run);
  const double start = trajectory->sample(0.0).position;
  auto simulate = [&](const sim::JointSimulatorConfig& plant, std::uint64_t seed) {
    BlindRigChain chain = s.baseChain;
    chain.seed = seed;
    return runBlindRig(plant, chain, s.law, *trajectory, n, start);
  };
  sim::JointSimulatorConfig withoutEffect = s.plant;
  withoutEffect.effects = sim::UnmodelledEffectsConfig{};
  const sim::RigLogSamples nominalA = simulate(s.nominal, run.noiseSeed);
  const sim::RigLogSamples nominalB = simulate(s.nominal, blindSeed(run.noiseSeed, 1, 99));
  const sim::RigLogSamples offsetOnly = simulate(withoutEffect, run.noiseSeed);
  json total = json::object();
  json effect = json::object();
  auto channel = [&](const char* name, auto member) {
    const double noise = std::max(rmsGap(nominalA.*member, nominalB.*member), 1e-300);
    total[name] = rmsGap(measured.*member, nominalA.*member) / noise;
    effect[name] = rmsGap(measured.*member, offsetOnly.*member) / noise;
  };
  channel("gamma", &sim::RigLogSamples::gamma);
  channel("lvdt1", &sim::RigLogSamples::lvdt1);
  channel("lvdt2", &sim::RigLogSamples::lvdt2);
  channel("fs1", &sim::RigLogSamples::fs1);
  channel("fs2", &sim::RigLogSamples::fs2);
  return {{"run", run.name}, {"total", total}, {"effect", effect}};
}

json blindTruthJson(const BlindScenario& s, const json& detectability) {
  json truth{
      {"kind", toString(s.kind)},
      {"effects", s.effect.empty() ? json::array() : json::array({s.effect})},
      {"mechanism", s.mechanism.empty() ? json(nullptr) : json(s.mechanism)},
      {"magnitude", s.kind == BlindTruthKind::None ? json(nullptr) : json(toString(s.magnitude))},
      {"parameters", s.parameters},
      {"scoredParameters", s.scoredParameters}};
  json runs = json::array();
  for (const BlindRun& r : s.runs) {
    runs.push_back({{"name", r.name},
                    {"role", r.heldOut ? "heldOut" : "diagnosis"},
                    {"excitation", r.excitation},
                    {"duration", r.duration},
                    {"noiseSeed", r.noiseSeed},
                    {"redrawn", r.redrawn}});
  }
  json j{{"schema", kBlindTruthSchema},
         {"scenario", s.id},
         {"seed", s.seed},
         {"truth", truth},
         {"nominalOffsets", s.nominalOffsets},
         {"controller", s.controller},
         {"noise",
          {{"lvdtSigma", s.chain.lvdtNoise},
           {"lvdtPole", s.chain.lvdtNoisePole},
           {"simulatorLvdtSigma",
            s.plant.effects.lvdtNoise.enabled ? s.plant.effects.lvdtNoise.noise : 0.0},
           {"forceSigma", s.chain.forceNoise},
           {"lvdtResolution", s.chain.lvdtResolution},
           {"forceResolution", s.chain.forceResolution}}},
         {"heldOutOnlyExcitation", s.heldOutOnlyExcitation},
         {"runs", runs}};
  if (!detectability.is_null()) j["detectability"] = detectability;
  return j;
}

namespace {
/// The first sample at which a logged channel is not finite or the arm left the LVDTs' range,
/// or samples.size() when none.
std::size_t firstDiverged(const sim::RigLogSamples& x) {
  for (std::size_t k = 0; k < x.size(); ++k) {
    for (const std::vector<double>* c :
         {&x.lvdt1, &x.lvdt2, &x.fs1, &x.fs2, &x.f1Cmd, &x.f2Cmd, &x.gamma, &x.gammaTrue}) {
      if (!std::isfinite((*c)[k])) return k;
    }
    if (std::abs(x.lvdt1[k]) > 0.05 || std::abs(x.lvdt2[k]) > 0.05) return k;
  }
  return x.size();
}
}  // namespace

BlindScenarioFiles writeBlindScenario(const BlindScenario& drawn, const std::string& dir,
                                      bool detectability) {
  // A run the simulator cannot finish (non-finite values) is drawn again with another
  // excitation of its type; truth.json counts how often (runs[].redrawn).
  BlindScenario s = drawn;
  std::vector<sim::RigLogSamples> simulated;
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    BlindRun& run = s.runs[i];
    for (;;) {
      sim::RigLogSamples x = simulateBlindRun(s, run);
      const std::size_t bad = firstDiverged(x);
      if (bad == x.size()) {
        simulated.push_back(std::move(x));
        break;
      }
      if (run.redrawn >= 10) {
        throw std::runtime_error(
            "blind scenario " + s.id + " run " + run.name + " (" + run.excitation + ", " +
            (s.effect.empty() ? "no effect" : s.effect) + "): the simulation diverges at t = " +
            std::to_string(static_cast<double>(bad) * s.nominal.controlPeriod) +
            " s in 11 excitations of this type");
      }
      run = redrawBlindRun(s, run,
                           blindSeed(s.seed, 1000 + i, static_cast<std::uint64_t>(run.redrawn)));
    }
  }
  const fs::path runDir = fs::path(dir) / "runs" / s.id;
  const fs::path truthDir = fs::path(dir) / "truth" / s.id;
  fs::create_directories(runDir);
  fs::create_directories(truthDir);
  BlindScenarioFiles files;
  files.id = s.id;
  json perRun = json::array();
  for (std::size_t i = 0; i < s.runs.size(); ++i) {
    const BlindRun& run = s.runs[i];
    const sim::RigLogSamples& x = simulated[i];
    const std::string path = (runDir / (run.name + ".csv")).string();
    db::writeRigLogFile(blindRigLog(s, run, x), path);
    (run.heldOut ? files.heldOut : files.diagnosis).push_back(path);
    if (detectability) perRun.push_back(blindDetectability(s, run, x));
  }
  json d = nullptr;
  if (detectability) {
    // The summary: the median over runs of the largest channel ratio.
    std::vector<double> total;
    std::vector<double> effect;
    for (const json& r : perRun) {
      double t = 0.0;
      double e = 0.0;
      for (const auto& [k, v] : r["total"].items()) t = std::max(t, v.get<double>());
      for (const auto& [k, v] : r["effect"].items()) e = std::max(e, v.get<double>());
      total.push_back(t);
      effect.push_back(e);
    }
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v.empty() ? 0.0 : v[v.size() / 2];
    };
    d = {{"about",
          "RMS gap / RMS of noise alone per channel; total: against the rig file's model, "
          "effect: against the rig without its effect"},
         {"medianTotal", median(total)},
         {"medianEffect", median(effect)},
         {"runs", perRun}};
  }
  files.truth = (truthDir / "truth.json").string();
  writeJson(blindTruthJson(s, d), files.truth);
  return files;
}

BlindNominalModel loadBlindNominalModel(const std::string& path) {
  BlindNominalModel m;
  m.path = path.empty() ? sim::defaultRigFile() : path;
  m.text = readParameterFileText(m.path);
  m.config = sim::parseJointSimulatorConfig(m.text, m.path);
  m.limits = loadActuatorLimits(ParameterFile::parse(m.text, m.path));
  return m;
}

std::vector<BlindScenarioFiles> writeBlindSuite(
    const BlindSuiteOptions& options, const std::string& dir,
    const std::function<void(const BlindScenarioFiles&, int, int)>& progress) {
  const BlindNominalModel model = loadBlindNominalModel(options.rigFile);
  const BlindBounds bounds = BlindBounds::load(
      options.catalogueFile.empty() ? defaultCatalogueFile() : options.catalogueFile);
  const sim::JointSimulatorConfig& nominal = model.config;
  const ActuatorLimits& limits = model.limits;
  const std::vector<BlindScenarioRequest> plan =
      options.only.empty() ? planBlindSuite(options.scenarios, options.seed) : options.only;
  if (plan.empty()) throw std::invalid_argument("blind suite: no scenarios to write");
  fs::create_directories(dir);
  {
    // The text that was validated, not the file again (it may have changed since).
    std::ofstream rig(fs::path(dir) / "rig.toml", std::ios::binary | std::ios::trunc);
    rig << model.text;
    if (!rig) throw std::runtime_error((fs::path(dir) / "rig.toml").string() + ": cannot write");
  }

  std::vector<BlindScenarioFiles> all;
  json scenarios = json::array();
  const auto count = static_cast<int>(plan.size());
  for (int i = 0; i < count; ++i) {
    char id[16];
    std::snprintf(id, sizeof id, "s%03d", i);
    const BlindScenario s = drawBlindScenario(
        plan[static_cast<std::size_t>(i)], blindSeed(options.seed, static_cast<std::uint64_t>(i)),
        id, nominal, limits, bounds);
    BlindScenarioFiles f = writeBlindScenario(s, dir, options.detectability);
    auto relative = [&](const std::vector<std::string>& paths) {
      json a = json::array();
      for (const std::string& p : paths) a.push_back(fs::relative(p, dir).string());
      return a;
    };
    scenarios.push_back({{"id", f.id},
                         {"diagnosis", relative(f.diagnosis)},
                         {"heldOut", relative(f.heldOut)},
                         {"truth", fs::relative(f.truth, dir).string()}});
    if (progress) progress(f, i, count);
    all.push_back(std::move(f));
  }
  writeJson({{"schema", kBlindSuiteSchema},
             {"seed", options.seed},
             {"params", "rig.toml"},
             {"bounds", bounds.source()},
             {"scenarios", scenarios}},
            (fs::path(dir) / "suite.json").string());
  return all;
}

std::vector<BlindScenarioFiles> readBlindSuite(const std::string& dir) {
  const std::string path = (fs::path(dir) / "suite.json").string();
  const json j = readJson(path);
  const auto schema = j.is_object() ? j.find("schema") : j.end();
  if (!j.is_object() || schema == j.end() || *schema != kBlindSuiteSchema) {
    throw std::runtime_error(path + ": schema is not " + std::string(kBlindSuiteSchema));
  }
  std::vector<BlindScenarioFiles> all;
  try {
    for (const json& s : j.at("scenarios")) {
      BlindScenarioFiles f;
      f.id = s.at("id").get<std::string>();
      for (const json& p : s.at("diagnosis"))
        f.diagnosis.push_back((fs::path(dir) / p.get<std::string>()).string());
      for (const json& p : s.at("heldOut"))
        f.heldOut.push_back((fs::path(dir) / p.get<std::string>()).string());
      f.truth = (fs::path(dir) / s.at("truth").get<std::string>()).string();
      all.push_back(std::move(f));
    }
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  return all;
}

BlindScenarioRequest parseBlindScenarioRequest(const std::string& text) {
  BlindScenarioRequest q;
  std::string rest = text;
  if (const auto at = rest.find('@'); at != std::string::npos) {
    const std::string how = rest.substr(at + 1);
    if (how != "alt" && how != "sim") {
      throw std::invalid_argument("scenario '" + text + "': '@" + how + "' is not @alt or @sim");
    }
    q.alternative = how == "alt" ? 1 : 0;
    rest = rest.substr(0, at);
  }
  std::string magnitude = "medium";
  if (const auto colon = rest.find(':'); colon != std::string::npos) {
    magnitude = rest.substr(colon + 1);
    rest = rest.substr(0, colon);
  }
  q.magnitude = blindMagnitudeFromString(magnitude);
  const auto& c = catalogueEffectNames();
  const auto& o = outOfCatalogueEffectNames();
  if (rest == "none") {
    q.kind = BlindTruthKind::None;
  } else if (std::find(c.begin(), c.end(), rest) != c.end()) {
    q.kind = BlindTruthKind::Effect;
    q.effect = rest;
  } else if (std::find(o.begin(), o.end(), rest) != o.end()) {
    q.kind = BlindTruthKind::OutOfCatalogue;
    q.effect = rest;
  } else {
    throw std::invalid_argument("scenario '" + text + "': '" + rest +
                                "' is neither none, a catalogue effect nor an out-of-catalogue "
                                "effect of the blind suite");
  }
  return q;
}

}  // namespace rigbench::diagnosis
