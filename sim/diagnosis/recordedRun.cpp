#include "sim/diagnosis/recordedRun.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "core/kinematics/jointKinematics.h"
#include "db/rigLogTransfer.h"
#include "db/runDatabase.h"
#include "hw/experiment.h"

namespace rigbench::diagnosis {

namespace {

using nlohmann::json;

[[noreturn]] void refuse(const std::string& source, const std::string& what) {
  throw std::invalid_argument(source + ": cannot replay: " + what);
}

[[noreturn]] void missingKey(const std::string& source, const std::string& key,
                             const std::string& why) {
  refuse(source, "metadata key '" + key + "' is missing (" + why + ")");
}

double numberOf(const json& value, const std::string& source, const std::string& key) {
  if (value.is_number()) return value.get<double>();
  if (value.is_string()) {
    try {
      std::size_t used = 0;
      const double x = std::stod(value.get<std::string>(), &used);
      if (used == value.get<std::string>().size()) return x;
    } catch (const std::exception&) {
    }
  }
  refuse(source, "metadata key '" + key + "' must be a number, found " + value.dump());
}

bool boolOf(const json& value, const std::string& source, const std::string& key) {
  if (value.is_boolean()) return value.get<bool>();
  if (value.is_string()) {
    const std::string s = value.get<std::string>();
    if (s == "true" || s == "1" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "0" || s == "no" || s == "off") return false;
  }
  if (value.is_number()) return value.get<double>() != 0.0;
  refuse(source, "metadata key '" + key + "' must be true or false, found " + value.dump());
}

std::string textOf(const json& value) {
  return value.is_string() ? value.get<std::string>() : value.dump();
}

/// A value of a JSON object by one of several spellings, or nullptr.
const json* member(const json& object, std::initializer_list<const char*> names) {
  if (!object.is_object()) return nullptr;
  for (const char* n : names) {
    const auto it = object.find(n);
    if (it != object.end()) return &*it;
  }
  return nullptr;
}

sim::ForceLoop forceLoopFromName(const std::string& name, const std::string& source,
                                 const std::string& key) {
  if (name == "lead_lag" || name == "leadlag" || name == "lead-lag") return sim::ForceLoop::LeadLag;
  if (name == "proportional") return sim::ForceLoop::Proportional;
  if (name == "open_loop") return sim::ForceLoop::OpenLoop;
  refuse(source, "metadata key '" + key + "' = '" + name +
                     "' must be one of lead_lag, proportional, open_loop");
}

/// The experiment JSON form (hw/experiment.h keys at the top level of the metadata).
void fromExperimentKeys(const json& md, const std::string& source, RecordedRun* run) {
  json experiment = json::object();
  experiment["schema"] = hw::kExperimentSchema;
  for (const char* key :
       {"name", "backend", "forceLoop", "duration", "law", "trajectory", "loop", "limits"}) {
    if (md.contains(key)) experiment[key] = md.at(key);
  }
  if (!md.contains("forceLoop")) {
    missingKey(source, "forceLoop", "the experiment form has 'law' but no force-loop type");
  }
  hw::Experiment e;
  try {
    e = hw::experimentFromJson(experiment.dump());
  } catch (const std::exception& ex) {
    refuse(source, std::string("the experiment metadata is malformed: ") + ex.what());
  }
  run->law = e.law;
  run->forceLoop.type = forceLoopFromName(e.forceLoop, source, "forceLoop");
  if (const json* kf = member(md, {"kf"})) run->forceLoop.kf = numberOf(*kf, source, "kf");
  if (const json* fl = member(md, {"force_loop"}); fl != nullptr && fl->is_object()) {
    if (const json* kf = member(*fl, {"kf"})) {
      run->forceLoop.kf = numberOf(*kf, source, "force_loop.kf");
    }
  }
  if (md.contains("trajectory") && md["trajectory"].is_object() &&
      md["trajectory"].contains("kind")) {
    run->excitation = textOf(md["trajectory"]["kind"]);
  }
  run->metadataForm = "experiment";
}

/// The documented keys of rig-log-csv.md.
void fromDocumentedKeys(const json& md, const std::string& source,
                        const sim::JointSimulatorConfig& nominal, RecordedRun* run) {
  JointControlLawConfig law;
  law.geometry = nominal.geometry;
  const json* controller = member(md, {"controller"});
  if (controller == nullptr) {
    missingKey(source, "controller",
               "neither the experiment key 'law' nor the documented key 'controller' says "
               "which controller ran");
  }
  const std::string kind = textOf(*controller);
  const json* gains = member(md, {"gains"});
  if (gains == nullptr) missingKey(source, "gains", "the " + kind + " controller's gains");
  if (!gains->is_object()) refuse(source, "metadata key 'gains' must be a JSON object");
  auto gain = [&](std::initializer_list<const char*> names, const std::string& label) {
    const json* g = member(*gains, names);
    if (g == nullptr) missingKey(source, "gains." + label, "a gain of the " + kind + " controller");
    return numberOf(*g, source, "gains." + label);
  };
  bool feedforward = true;
  if (const json* ff = member(md, {"feedforward"})) {
    feedforward = boolOf(*ff, source, "feedforward");
  } else {
    run->assumptions.push_back("feedforward = true (key 'feedforward' absent)");
  }
  double inertiaEstimate = nominal.inertia;
  if (const json* ie = member(md, {"inertia_estimate"})) {
    inertiaEstimate = numberOf(*ie, source, "inertia_estimate");
  } else {
    run->assumptions.push_back("inertia_estimate = nominal inertia (key absent)");
  }
  if (kind == "pd") {
    law.controller = ControllerKind::Pd;
    law.pd.gains.kp = gain({"kp", "Kp"}, "kp");
    law.pd.gains.kd = gain({"kd", "Kd"}, "kd");
    law.pd.feedforward = feedforward;
    law.pd.inertiaEstimate = inertiaEstimate;
  } else if (kind == "pid") {
    law.controller = ControllerKind::RobustPid;
    law.pid.gains.kp = gain({"kp", "Kp"}, "kp");
    law.pid.gains.kd = gain({"kd", "Kd"}, "kd");
    law.pid.gains.ki = gain({"ki", "Ki"}, "ki");
    if (const json* v = member(*gains, {"integralTorqueLimit", "integral_torque_limit"})) {
      law.pid.integralTorqueLimit = numberOf(*v, source, "gains.integralTorqueLimit");
    }
    if (const json* v = member(*gains, {"torqueLimit", "torque_limit"})) {
      law.pid.torqueLimit = numberOf(*v, source, "gains.torqueLimit");
    }
    law.pid.feedforward = feedforward;
    law.pid.inertiaEstimate = inertiaEstimate;
    law.pid.sampleTime = nominal.controlPeriod;
  } else if (kind == "hinf") {
    law.controller = ControllerKind::HInfLead;
    law.hinf.spec.omegaA = gain({"omegaA", "wa", "omega_a"}, "wa");
    law.hinf.feedforward = feedforward;
    law.hinf.inertiaEstimate = inertiaEstimate;
    law.hinf.sampleTime = nominal.controlPeriod;
  } else {
    refuse(source, "metadata key 'controller' = '" + kind +
                       "' is not a position controller the simulator can replay (pd, pid, hinf)");
  }
  law.velocity.sampleTime = nominal.controlPeriod;
  if (const json* a = member(md, {"allocation"})) {
    const std::string name = textOf(*a);
    if (name == "min_2norm") {
      law.allocation = AllocationKind::MinimumTwoNorm;
    } else if (name == "min_infnorm") {
      law.allocation = AllocationKind::MinimumInfinityNorm;
    } else {
      refuse(source, "metadata key 'allocation' = '" + name + "' must be min_2norm or min_infnorm");
    }
  } else {
    run->assumptions.push_back("allocation = min_2norm (key absent)");
  }
  if (const json* p = member(md, {"preload_n"})) law.preloadN = numberOf(*p, source, "preload_n");
  if (const json* f = member(md, {"nonlinear_fa_n"})) {
    law.variableBandwidthFaN = numberOf(*f, source, "nonlinear_fa_n");
  }
  if (const json* k = member(md, {"kinematics"})) {
    if (!k->is_object()) refuse(source, "metadata key 'kinematics' must be a JSON object");
    auto field = [&](const char* name, double* into) {
      if (const json* v = member(*k, {name})) {
        *into = numberOf(*v, source, std::string("kinematics.") + name);
      } else {
        missingKey(source, std::string("kinematics.") + name, "a kinematic parameter");
      }
    };
    field("k1", &law.geometry.k1);
    field("k2", &law.geometry.k2);
    field("r", &law.geometry.r);
    field("rho10", &law.geometry.rho10);
    field("rho20", &law.geometry.rho20);
    field("psi", &law.geometry.psi);
  } else {
    run->assumptions.push_back("kinematics = the parameter file's [geometry] (key absent)");
  }
  const json* fl = member(md, {"force_loop"});
  if (fl == nullptr) missingKey(source, "force_loop", "which analog force loop ran");
  if (fl->is_object()) {
    const json* type = member(*fl, {"type"});
    if (type == nullptr) missingKey(source, "force_loop.type", "lead_lag or proportional");
    run->forceLoop.type = forceLoopFromName(textOf(*type), source, "force_loop.type");
    if (const json* kf = member(*fl, {"kf"})) {
      run->forceLoop.kf = numberOf(*kf, source, "force_loop.kf");
    }
  } else {
    run->forceLoop.type = forceLoopFromName(textOf(*fl), source, "force_loop");
  }
  if (const json* tr = member(md, {"trajectory", "excitation"})) {
    run->excitation = tr->is_object() && tr->contains("kind") ? textOf((*tr)["kind"]) : textOf(*tr);
  }
  run->law = law;
  run->metadataForm = "documented";
}

}  // namespace

const std::vector<double>* RecordedRun::channel(const std::string& channelName) const {
  const auto it = measured.find(channelName);
  return it == measured.end() ? nullptr : &it->second;
}

RecordedRun recordedRunFromRigLog(const db::RigLog& log, const std::string& source,
                                  const sim::JointSimulatorConfig& nominal) {
  RecordedRun run;
  run.source = source;
  run.name = std::filesystem::path(source).stem().string();
  json md = json::object();
  for (const auto& [key, value] : log.metadata) md[key] = value;
  run.metadata = md;

  const double rate = log.sampleRateHz();
  run.samplePeriod = 1.0 / rate;
  if (std::abs(run.samplePeriod - nominal.controlPeriod) > 1e-6 * nominal.controlPeriod + 1e-9) {
    refuse(source, "sample_rate_hz = " + std::to_string(rate) +
                       " differs from the simulator's control rate " +
                       std::to_string(1.0 / nominal.controlPeriod) +
                       " Hz (rows must be control ticks)");
  }
  const std::vector<double>* t = log.column("t");
  if (t == nullptr || t->size() < 2) refuse(source, "the run has fewer than 2 rows");
  run.t = *t;
  if (run.duration() < kMinimumRunSeconds) {
    refuse(source, "the run is too short: " + std::to_string(run.duration()) + " s, at least " +
                       std::to_string(kMinimumRunSeconds) + " s are needed");
  }
  for (const char* name : {"gamma_des", "gamma_des_dot", "gamma_des_ddot"}) {
    const std::vector<double>* c = log.column(name);
    if (c == nullptr) {
      refuse(source, std::string("column '") + name +
                         "' is missing (a closed-loop replay needs the logged reference)");
    }
    for (std::size_t k = 0; k < c->size(); ++k) {
      if (!std::isfinite((*c)[k])) {
        refuse(source, std::string("column '") + name + "' is empty or not finite at row " +
                           std::to_string(k + 1) + " (t = " + std::to_string(run.t[k]) + " s)");
      }
    }
  }
  run.gammaDes = *log.column("gamma_des");
  run.gammaDesDot = *log.column("gamma_des_dot");
  run.gammaDesDdot = *log.column("gamma_des_ddot");
  for (const char* name : {"gamma", "lvdt1", "lvdt2", "fs1", "fs2", "f1_cmd", "f2_cmd", "tau_cmd",
                           "i1", "i2", "contact"}) {
    const std::vector<double>* c = log.column(name);
    if (c == nullptr) continue;
    bool any = false;
    for (double v : *c) any = any || std::isfinite(v);
    if (any) run.measured[name] = *c;
  }
  for (const char* name : {"lvdt1", "lvdt2", "fs1", "fs2"}) {
    if (run.channel(name) == nullptr) {
      refuse(source, std::string("column '") + name + "' holds no value");
    }
  }

  if (md.contains("law")) {
    fromExperimentKeys(md, source, &run);
  } else {
    fromDocumentedKeys(md, source, nominal, &run);
  }
  std::string error;
  if (!run.law.isValid(&error)) refuse(source, "the logged controller is invalid: " + error);

  // gamma from the sensors, as the controller computes it, when the log has none.
  if (run.channel("gamma") == nullptr) {
    std::vector<double> gamma(run.size(), std::numeric_limits<double>::quiet_NaN());
    const auto& l1 = run.measured["lvdt1"];
    const auto& l2 = run.measured["lvdt2"];
    const auto& f1 = run.measured["fs1"];
    const auto& f2 = run.measured["fs2"];
    for (std::size_t k = 0; k < run.size(); ++k) {
      const Eigen::Vector2d rho =
          measuredLengths(run.law.geometry, Eigen::Vector2d(l1[k], l2[k]),
                          Eigen::Vector2d(f1[k], f2[k]), run.law.velocity.loadCellStiffness);
      DirectKinematicsResult dk;
      if (directKinematics(run.law.geometry, rho, &dk) == Status::Ok) gamma[k] = dk.gamma;
    }
    run.measured["gamma"] = gamma;
  }
  const double g0 = run.measured["gamma"].front();
  if (!std::isfinite(g0)) refuse(source, "the measured angle at the first row is not finite");
  run.initialAngle = g0;
  return run;
}

RecordedRun loadRecordedRunFile(const std::string& path, const sim::JointSimulatorConfig& nominal) {
  if (!std::filesystem::is_regular_file(path)) {
    throw std::runtime_error(path + ": no such rig-log file");
  }
  const db::RigLog log = db::readRigLogFile(path);
  return recordedRunFromRigLog(log, path, nominal);
}

RecordedRun loadRecordedRunFromDatabase(const std::string& databasePath, long long id,
                                        const sim::JointSimulatorConfig& nominal) {
  db::DatabaseOptions options;
  options.readOnly = true;
  db::RunDatabase database(databasePath, options);
  db::RigLog log;
  try {
    log = db::exportRigLog(database, id);
  } catch (const std::exception& e) {
    throw std::runtime_error(databasePath + ": run " + std::to_string(id) + ": " + e.what());
  }
  RecordedRun run = recordedRunFromRigLog(log, databasePath + "#" + std::to_string(id), nominal);
  run.name = "run " + std::to_string(id);
  return run;
}

RecordedRun loadRecordedRun(const std::string& spec, const std::string& databasePath,
                            const sim::JointSimulatorConfig& nominal) {
  if (std::filesystem::exists(spec)) return loadRecordedRunFile(spec, nominal);
  const bool isId = !spec.empty() && spec.find_first_not_of("0123456789") == std::string::npos;
  if (!isId) throw std::runtime_error(spec + ": no such rig-log file (nor a database run id)");
  const std::string path = databasePath.empty() ? db::defaultDatabasePath(false) : databasePath;
  return loadRecordedRunFromDatabase(path, std::stoll(spec), nominal);
}

sim::JointSimulatorConfig configForRun(const sim::JointSimulatorConfig& nominal,
                                       const RecordedRun& run) {
  sim::JointSimulatorConfig c = nominal;
  c.forceLoop = run.forceLoop.type;
  if (run.forceLoop.kf) c.actuator.controller.kf = *run.forceLoop.kf;
  return c;
}

}  // namespace rigbench::diagnosis
