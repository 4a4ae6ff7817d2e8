#include "app/cli/calibrationCommands.h"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/cli/commandSupport.h"
#include "app/cli/textFormat.h"
#include "app/session/calibrationInUse.h"
#include "app/session/calibrationProcedures.h"
#include "app/session/kinematicCalibrationRun.h"
#include "app/session/rigBackends.h"
#include "core/calibration/kinematicCalibration.h"
#include "core/params/parameterFile.h"
#include "db/calibrationStore.h"
#include "db/runDatabase.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"

namespace rigbench::cli {

namespace {

using nlohmann::json;

// A calibration run that could not be fitted (as opposed to a database or rig fault).
struct RunFailed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

template <typename Body>
int guarded(const char* command, Body body) {
  return guardedCommand<RunFailed, kRunFailed>(command, body);
}

std::string databasePath(const std::string& requested) { return preparedDatabasePath(requested); }

std::vector<KinematicParameter> parseFixed(const std::string& text) {
  std::vector<KinematicParameter> fixed;
  std::stringstream in(text);
  std::string name;
  while (std::getline(in, name, ',')) {
    KinematicParameter p = KinematicParameter::R;
    if (!parseKinematicParameter(name, &p)) {
      throw std::invalid_argument("--fixed: '" + name +
                                  "' is no kinematic parameter: use k1, k2, r, rho10, rho20, psi");
    }
    fixed.push_back(p);
  }
  return fixed;
}

// -- calibrate kinematics ------------------------------------------------------------------------
struct CalibrateOptions {
  std::string db;
  std::string backend = "sim";
  std::string parameterFile;
  std::string rigAddress = "127.0.0.1:47800";
  std::string rig;  // rig name in the database; default: the backend's name
  int poses = 50;
  std::string fixed = "r,k2";
  double noise = 0.0;  // m; 0: from the LVDT resolution and noise of the parameter file
  double lowAngle = 0.05;
  double highAngle = 0.80;
  bool use = false;
  std::string name;
};

json settingsJson(const PoseProcedureSettings& p, const KinematicCalibrationSettings& f,
                  const std::string& backend) {
  json fixed = json::array();
  for (KinematicParameter q : f.fixed) fixed.push_back(kinematicParameterName(q));
  return {
      {"backend", backend},
      {"procedure",
       {{"poses", p.poses},
        {"low_angle_rad", p.lowAngle},
        {"high_angle_rad", p.highAngle},
        {"move_time_s", p.moveTime},
        {"dwell_time_s", p.dwellTime},
        {"samples_per_pose", p.samplesPerPose}}},
      {"fit",
       {{"fixed", fixed},
        {"weighting", f.weighting == LoopClosureWeighting::LengthNoise ? "length_noise" : "none"},
        {"length_noise_std_m", f.lengthNoiseStd},
        {"residual_ratio_limit", f.residualRatioLimit},
        {"length_std_limit_m", f.lengthStdLimit},
        {"angle_std_limit_rad", f.angleStdLimit}}}};
}

int runCalibrateKinematics(const CalibrateOptions& o) {
  return guarded("calibrate kinematics", [&] {
    // The rig file read once: the model the controller believes and the simulated rig.
    const std::shared_ptr<const app::RigModel> rigModel = app::loadRigModel(o.parameterFile);
    const sim::JointSimulatorConfig& model = *rigModel->simulator;
    const std::string rigName = o.rig.empty() ? o.backend : o.rig;
    const std::string path = databasePath(o.db);

    hw::Experiment base;
    base.backend = o.backend;
    base.law = sim::standardControlLaw(model, ControllerKind::Pd);
    base.loop.rateHz = 1.0 / model.controlPeriod;
    base.loop.asFastAsPossible = o.backend == "sim";
    std::optional<db::ParameterSetId> inUse;
    {
      db::RunDatabase database(path);
      db::CalibrationStore store(database);
      inUse = store.inUse(rigName);
      if (inUse) base.law.geometry = app::calibratedGeometry(store.get(*inUse), base.law.geometry);
    }

    app::KinematicCalibrationRunOptions options;
    options.procedure.poses = o.poses;
    options.procedure.lowAngle = o.lowAngle;
    options.procedure.highAngle = o.highAngle;
    options.fit.fixed = parseFixed(o.fixed);
    options.fit.lengthNoiseStd =
        o.noise > 0.0
            ? o.noise
            : app::averagedLengthNoise(model.actuator.sensors.lvdtResolution,
                                       model.sensors.lvdtNoise, options.procedure.samplesPerPose);
    options.session.databasePath = path;
    options.session.calibrationId = inUse;
    options.session.notes = "kinematic calibration, " + std::to_string(o.poses) + " poses";
    std::string error;
    if (!options.procedure.isValid(&error)) throw std::invalid_argument(error);
    if (!options.fit.isValid(&error)) throw std::invalid_argument(error);

    if (inUse) options.session.calibrationIds.push_back(*inUse);

    app::BackendOptions backendOptions;
    backendOptions.rig = rigModel;
    backendOptions.rigAddress = o.rigAddress;
    // The sensor calibrations in use correct the poses' lengths as they correct every run's.
    std::optional<app::AppliedSensorCalibrations> sensors;
    std::unique_ptr<RigInterface> rig = app::kinematicCalibrationRig(
        o.backend, backendOptions, rigName, &base, &options.session, &sensors);
    {
      db::RunDatabase database(path);
      options.session.rigId = database.findOrAddRig(rigName);
    }
    if (sensors) {
      std::cerr << "calibrate kinematics: " << app::calibrationsInUseText(options.session)
                << (sensors->note.empty() ? "" : "; " + sensors->note) << "\n";
    }
    std::cerr << "calibrate kinematics: " << o.poses << " poses over ["
              << formatNumber(o.lowAngle, 4) << ", " << formatNumber(o.highAngle, 4) << "] rad on "
              << rig->name() << ", fixed " << o.fixed << "\n";
    app::KinematicCalibrationRun run;
    try {
      run = app::runKinematicCalibration(base, *rig, options);
    } catch (const std::runtime_error& e) {
      throw RunFailed(e.what());
    }
    std::cout << "run          " << run.session.run << " (" << run.session.framesRecorded
              << " frames)\n";
    std::cout << run.fit.summary();
    std::cout << "residual per pose (m, as a length):";
    for (double r : run.fit.lengthResiduals) std::cout << " " << formatNumber(r, 3);
    std::cout << "\n";
    if (!run.fit.accepted) {
      std::cout << "not saved: the fit was refused\n";
      return kFitRefused;
    }
    db::RunDatabase database(path);
    db::CalibrationStore store(database);
    db::Calibration c;
    c.rig = rigName;
    c.procedure = "kinematic";
    c.name = o.name.empty() ? "kinematic " + db::nowIso8601().substr(0, 19) : o.name;
    const KinematicParameterVector values = toParameterVector(run.fit.fitted);
    for (int j = 0; j < kKinematicParameterCount; ++j) {
      const auto q = static_cast<KinematicParameter>(j);
      c.parameters.push_back({kinematicParameterName(q), kinematicParameterUnit(q), values(j),
                              run.fit.standardDeviation(j),
                              run.fit.fixed[static_cast<std::size_t>(j)]});
    }
    c.sourceRuns = {run.session.run};
    c.settingsJson = settingsJson(options.procedure, options.fit, o.backend).dump();
    c.verdict = run.fit.summary();
    const db::ParameterSetId id = store.add(c);
    std::cout << "saved        calibration " << id << " for rig '" << rigName << "'";
    if (o.use) {
      store.use(id);
      std::cout << ", now in use";
    }
    std::cout << "\n";
    return kOk;
  });
}

// -- calibrate sensors ---------------------------------------------------------------------------
struct SensorCalibrateOptions {
  std::string db;
  std::string backend = "sim";
  std::string parameterFile;
  std::string rigAddress = "127.0.0.1:47800";
  std::string rig;
  int actuator = 1;
  std::string name;
  bool use = false;
};

int runCalibrateSensors(const SensorCalibrateOptions& o) {
  return guarded("calibrate sensors", [&] {
    if (o.actuator != 1 && o.actuator != 2) {
      throw std::invalid_argument("--actuator " + std::to_string(o.actuator) + ": must be 1 or 2");
    }
    // The rig file read once: the model the controller believes and the simulated rig.
    const std::shared_ptr<const app::RigModel> rigModel = app::loadRigModel(o.parameterFile);
    const sim::JointSimulatorConfig& model = *rigModel->simulator;
    const std::string rigName = o.rig.empty() ? o.backend : o.rig;
    const std::string path = databasePath(o.db);
    hw::Experiment base;
    base.backend = o.backend;
    base.law = sim::standardControlLaw(model, ControllerKind::Pd);
    base.loop.rateHz = 1.0 / model.controlPeriod;
    app::SensorCalibrationRunOptions options;
    options.actuator = o.actuator - 1;
    options.run.session.databasePath = path;
    app::BackendOptions backendOptions;
    backendOptions.rig = rigModel;
    backendOptions.rigAddress = o.rigAddress;
    std::unique_ptr<RigInterface> rig = app::makeBackend(o.backend, backendOptions);
    app::SensorCalibrationRun r;
    try {
      r = app::runSensorCalibration(base, *rig, options);
    } catch (const std::runtime_error& e) {
      throw RunFailed(e.what());
    }
    auto line = [](const char* what, const identification::Estimate& e, const char* unit) {
      std::cout << "  " << what << ": " << formatNumber(e.value, 6) << " +- "
                << formatNumber(e.uncertainty, 2) << " " << unit << "\n";
    };
    std::cout << "calibrate sensors: actuator " << o.actuator << " on " << rig->name() << "\n";
    line("LVDT gain", r.lvdt.gain, "");
    line("LVDT offset", r.lvdt.offset, "m");
    line("load-cell offset", r.forceOffset, "N");
    line("load-cell stiffness k_s", r.stiffness.stiffness, "N/m");
    line("valve current trim", r.valveTrim.currentOffset, "A");
    std::cout << "  A14 residual at 0 N: " << formatNumber(r.residualBeforeN, 3) << " N with trim "
              << formatNumber(r.trimInUseA, 6) << " A, " << formatNumber(r.residualAfterN, 3)
              << " N after (target < 1 N)\n";
    if (r.run != 0) std::cout << "  k_s run: " << r.run << "\n";
    if (r.trimRuns.empty()) {
      std::cout << "  valve trim on the actuator model (no run database)\n";
    } else {
      std::cout << "  valve trim runs:";
      for (db::RunId id : r.trimRuns) std::cout << " " << id;
      std::cout << " (pistons locked, valve current commanded)\n";
      for (const app::ValveTrimStep& step : r.trimSteps) {
        std::cout << "    pass " << step.pass + 1 << "  " << formatNumber(step.currentA, 6)
                  << " A  force at rest " << formatNumber(step.forceN, 3) << " +- "
                  << formatNumber(step.stdN, 2) << " N\n";
      }
    }
    db::RunDatabase database(path);
    db::CalibrationStore store(database);
    db::Calibration c = app::toCalibration(r, options, rigName);
    c.name = o.name.empty() ? c.name + " " + db::nowIso8601().substr(0, 19) : o.name;
    const db::ParameterSetId id = store.add(c);
    std::cout << "saved        calibration " << id << " for rig '" << rigName << "'";
    if (o.use) {
      // In use for this actuator (kind sensors<i>): the kinematic calibration stays in use.
      store.use(id);
      std::cout << ", now in use (" << db::useKind(c) << ")";
    }
    std::cout << "\n";
    return kOk;
  });
}

// -- calibrations ------------------------------------------------------------------------------
struct CalibrationsOptions {
  std::string db;
  std::string rig;
  db::ParameterSetId id = 0;
  db::ParameterSetId against = 0;
  std::string output;
  std::string format = "json";
  bool json = false;
};

// The identified model of a calibration in an export format: "csv" (its frequency response, one
// row per coherent bin) or "arx" (the ARX coefficients as JSON).
std::string modelExport(const db::Calibration& c, const std::string& format) {
  const json model = json::parse(c.modelJson);
  if (format == "arx") {
    if (!model.contains("arx")) {
      throw std::invalid_argument("calibration " + std::to_string(c.id) + " (" + c.procedure +
                                  ") holds no ARX model: export it as json or csv");
    }
    return model.at("arx").dump(2);
  }
  if (!model.contains("response")) {
    throw std::invalid_argument("calibration " + std::to_string(c.id) + " (" + c.procedure +
                                ") holds no frequency response: export it as json");
  }
  std::ostringstream csv;
  csv.precision(10);
  csv << "frequency_hz,gain_db,phase_deg,coherence\n";
  for (const json& point : model.at("response")) {
    csv << point.at("frequency_hz").get<double>() << "," << point.at("gain_db").get<double>() << ","
        << point.at("phase_deg").get<double>() << "," << point.at("coherence").get<double>()
        << "\n";
  }
  std::string text = csv.str();
  text.pop_back();  // the caller ends the text
  return text;
}

int runList(const CalibrationsOptions& o) {
  return guarded("calibrations list", [&] {
    db::RunDatabase database(databasePath(o.db));
    db::CalibrationStore store(database);
    const auto all = store.list(o.rig.empty() ? std::nullopt : std::optional<std::string>(o.rig));
    std::printf("%6s  %-20s  %-16s  %-10s  %-8s  %-6s  %s\n", "id", "created", "rig", "procedure",
                "runs", "in use", "name");
    for (const db::Calibration& c : all) {
      std::string runs;
      for (db::RunId r : c.sourceRuns) runs += (runs.empty() ? "" : ",") + std::to_string(r);
      // One calibration of each kind is in use (the kinematic one, each actuator's sensors).
      const auto current = store.inUse(c.rig, db::useKind(c));
      std::printf("%6lld  %-20s  %-16s  %-10s  %-8s  %-6s  %s\n", static_cast<long long>(c.id),
                  c.createdAt.substr(0, 19).c_str(), c.rig.c_str(), c.procedure.c_str(),
                  runs.c_str(), current && *current == c.id ? "yes" : "", c.name.c_str());
    }
    std::printf("%zu calibration(s)\n", all.size());
    return kOk;
  });
}

int runShow(const CalibrationsOptions& o) {
  return guarded("calibrations show", [&] {
    db::RunDatabase database(databasePath(o.db));
    db::CalibrationStore store(database);
    if (o.json) {
      std::cout << store.exportJson(o.id) << "\n";
      return kOk;
    }
    const db::Calibration c = store.get(o.id);
    // The change against the calibration in use (or the one asked for with --against).
    std::optional<db::Calibration> reference;
    if (o.against != 0) {
      reference = store.get(o.against);
    } else if (const auto current = store.inUse(c.rig, db::useKind(c));
               current && *current != c.id) {
      reference = store.get(*current);
    }
    const auto current = store.inUse(c.rig, db::useKind(c));
    std::cout << "calibration  " << c.id << " '" << c.name << "' (" << c.procedure << ")"
              << (current && *current == c.id ? ", in use" : "") << "\nrig          " << c.rig
              << "\ncreated      " << c.createdAt << "\nfrom runs   ";
    for (db::RunId r : c.sourceRuns) std::cout << " " << r;
    std::cout << "\n\nparameter        value          std dev";
    if (reference) std::cout << "      change vs " << reference->id;
    std::cout << "\n";
    for (const db::CalibratedParameter& p : c.parameters) {
      std::printf("%-8s %14.9g %-3s", p.name.c_str(), p.value, p.unit.c_str());
      if (p.fixed) {
        std::printf("  (fixed)    ");
      } else {
        std::printf("  %11.3g", p.standardDeviation);
      }
      if (reference) {
        const db::CalibratedParameter* q = reference->find(p.name);
        if (q != nullptr) std::printf("  %12.3g", p.value - q->value);
      }
      std::printf("\n");
    }
    std::cout << "\nsettings     " << c.settingsJson << "\n";
    const json model = json::parse(c.modelJson);
    if (model.contains("response")) {
      std::cout << "model        frequency response, " << model.at("response").size()
                << " points (export --format csv)\n";
    }
    if (model.contains("arx")) {
      const json& arx = model.at("arx");
      std::cout << "model        ARX(na " << arx.at("na") << ", nb " << arx.at("nb") << ", nk "
                << arx.at("nk") << ") (export --format arx)\n";
    }
    std::cout << "\n" << c.verdict;
    return kOk;
  });
}

int runUse(const CalibrationsOptions& o) {
  return guarded("calibrations use", [&] {
    db::RunDatabase database(databasePath(o.db));
    db::CalibrationStore store(database);
    store.use(o.id);
    const db::Calibration c = store.get(o.id);
    std::cout << "calibration " << c.id << " is now in use on rig '" << c.rig << "' (kind "
              << db::useKind(c) << "; the other kinds in use stay in use)\n";
    return kOk;
  });
}

int runExport(const CalibrationsOptions& o) {
  return guarded("calibrations export", [&] {
    db::RunDatabase database(databasePath(o.db));
    db::CalibrationStore store(database);
    const std::string text =
        o.format == "json" ? store.exportJson(o.id) : modelExport(store.get(o.id), o.format);
    if (o.output.empty() || o.output == "-") {
      std::cout << text << "\n";
      return kOk;
    }
    std::ofstream file(o.output);
    file << text << "\n";
    if (!file) throw std::runtime_error("cannot write " + o.output);
    std::cout << "wrote " << o.output << "\n";
    return kOk;
  });
}

}  // namespace

void addCalibrationCommands(CLI::App& app) {
  CLI::App* calibrate =
      app.add_subcommand("calibrate", "Run a calibration procedure on a rig, fit and store it");
  calibrate->require_subcommand(1);
  auto k = std::make_shared<CalibrateOptions>();
  CLI::App* kin = calibrate->add_subcommand(
      "kinematics", "Autonomous kinematic calibration (thesis 3.3): poses, dwells, LM fit");
  kin->add_option("--db", k->db, "Run database (default: " + db::defaultDatabasePath(false) + ")");
  kin->add_option("--backend", k->backend, "Rig backend: sim, emulator, comedi");
  kin->add_option(
      "--params", k->parameterFile,
      "Rig parameter file (TOML; default RIGBENCH_PARAMETERS, else resources/rig.toml)");
  kin->add_option("--rig-address", k->rigAddress, "HOST:PORT of the rig emulator");
  kin->add_option("--rig", k->rig, "Rig name in the database (default: the backend's name)");
  kin->add_option("--poses", k->poses, "Number of poses M (default 50)");
  kin->add_option("--fixed", k->fixed, "Parameters held at their measured value (default r,k2)");
  kin->add_option("--noise", k->noise,
                  "Std of a dwell-averaged length, m (default: from the LVDT resolution/noise)");
  kin->add_option("--low-angle", k->lowAngle, "First pose, rad (> 0)");
  kin->add_option("--high-angle", k->highAngle, "Last pose, rad");
  kin->add_option("--name", k->name, "Name of the stored calibration");
  kin->add_flag("--use", k->use, "Put the calibration in use once saved");
  kin->callback([k]() { throw CLI::RuntimeError(runCalibrateKinematics(*k)); });

  auto sOpt = std::make_shared<SensorCalibrateOptions>();
  CLI::App* sensors = calibrate->add_subcommand(
      "sensors",
      "LVDT offset and gain from the stroke ends, load-cell offset and stiffness, valve trim "
      "(A14); needs a backend that can lock the piston and command the valve current (sim)");
  sensors->add_option("--db", sOpt->db,
                      "Run database (default: " + db::defaultDatabasePath(false) + ")");
  sensors->add_option("--backend", sOpt->backend, "Rig backend: sim (emulator, comedi: refused)");
  sensors->add_option(
      "--params", sOpt->parameterFile,
      "Rig parameter file (TOML; default RIGBENCH_PARAMETERS, else resources/rig.toml)");
  sensors->add_option("--rig-address", sOpt->rigAddress, "HOST:PORT of the rig emulator");
  sensors->add_option("--rig", sOpt->rig, "Rig name in the database (default: the backend's name)");
  sensors->add_option("--actuator", sOpt->actuator, "Actuator 1 or 2 (default 1)");
  sensors->add_option("--name", sOpt->name, "Name of the stored calibration");
  sensors->add_flag("--use", sOpt->use,
                    "Put it in use for its actuator once saved (the run corrects the readings)");
  sensors->callback([sOpt]() { throw CLI::RuntimeError(runCalibrateSensors(*sOpt)); });

  CLI::App* cals = app.add_subcommand("calibrations", "The stored calibrations and the one in use");
  cals->require_subcommand(1);
  auto o = std::make_shared<CalibrationsOptions>();
  const std::string dbHelp = "Run database (default: " + db::defaultDatabasePath(false) + ")";
  CLI::App* list = cals->add_subcommand("list", "List the calibrations");
  list->add_option("--db", o->db, dbHelp);
  list->add_option("--rig", o->rig, "Only this rig's");
  list->callback([o]() { throw CLI::RuntimeError(runList(*o)); });
  CLI::App* show = cals->add_subcommand("show", "Show a calibration and its change");
  show->add_option("--db", o->db, dbHelp);
  show->add_option("id", o->id, "Calibration id")->required();
  show->add_option("--against", o->against,
                   "Compare with this calibration (default: the one in use)");
  show->add_flag("--json", o->json, "As JSON");
  show->callback([o]() { throw CLI::RuntimeError(runShow(*o)); });
  CLI::App* use = cals->add_subcommand("use", "Put a calibration in use on its rig");
  use->add_option("--db", o->db, dbHelp);
  use->add_option("id", o->id, "Calibration id")->required();
  use->callback([o]() { throw CLI::RuntimeError(runUse(*o)); });
  CLI::App* exp = cals->add_subcommand(
      "export", "Write a calibration as JSON, or its identified model as CSV or ARX JSON");
  exp->add_option("--db", o->db, dbHelp);
  exp->add_option("id", o->id, "Calibration id")->required();
  exp->add_option("-o,--output", o->output, "File (default: standard output)");
  exp->add_option("--format", o->format,
                  "json (the whole calibration), csv (an identified frequency response) or arx "
                  "(an identified ARX model's coefficients)")
      ->check(CLI::IsMember({"json", "csv", "arx"}));
  exp->callback([o]() { throw CLI::RuntimeError(runExport(*o)); });
}

}  // namespace rigbench::cli
