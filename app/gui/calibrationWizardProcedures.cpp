#include "app/gui/calibrationWizardProcedures.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "app/session/calibrationInUse.h"
#include "app/session/calibrationProcedures.h"
#include "core/params/parameterFile.h"
#include "db/runDatabase.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"

namespace rigbench::app {

namespace {

using nlohmann::json;

std::string parameterFileOf(const WizardRig& rig) {
  return rig.model ? rig.model->path : rigFilePath(rig.parameterFile);
}

// The model the controller believes: the workbench's rig model as loaded (no file is read), else
// the parameter file.
sim::JointSimulatorConfig believedModelOf(const WizardRig& rig) {
  if (rig.model) {
    if (!rig.model->simulator) {
      throw std::invalid_argument("the rig model of " + rig.model->path +
                                  " holds no simulator configuration (use loadRigModel())");
    }
    return *rig.model->simulator;
  }
  return sim::loadJointSimulatorConfig(parameterFileOf(rig));
}

hw::Experiment baseExperiment(const WizardRig& rig, const sim::JointSimulatorConfig& model,
                              const JointGeometry& geometry) {
  hw::Experiment e;
  e.backend = rig.backend;
  e.law = sim::standardControlLaw(model, ControllerKind::Pd);
  e.law.geometry = geometry;
  e.loop.rateHz = 1.0 / model.controlPeriod;
  e.loop.asFastAsPossible = rig.backend == "sim";
  e.loop.realtimePriority = false;
  e.loop.lockMemory = false;
  return e;
}

std::string databaseOf(const WizardRig& rig) {
  if (rig.databasePath.empty()) {
    throw std::invalid_argument("no run database: the calibration is stored in one");
  }
  return rig.databasePath;
}

}  // namespace

// -- SessionSwitch
// ---------------------------------------------------------------------------------

void SessionSwitch::attach(ExperimentSession* session) {
  std::lock_guard<std::mutex> lock(mutex_);
  session_ = session;
  if (session_ == nullptr) return;
  if (stop_) session_->emergencyStop();
  if (abort_) session_->abort();
}

void SessionSwitch::abort() {
  std::lock_guard<std::mutex> lock(mutex_);
  abort_ = true;
  if (session_ != nullptr) session_->abort();
}

void SessionSwitch::emergencyStop() {
  std::lock_guard<std::mutex> lock(mutex_);
  stop_ = true;
  if (session_ != nullptr) session_->emergencyStop();
}

bool SessionSwitch::abortRequested() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return abort_;
}

bool SessionSwitch::emergencyStopRequested() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stop_;
}

// -- kinematic calibration ------------------------------------------------------------------------

PoseProcedureSettings KinematicWizardSettings::procedure() const {
  PoseProcedureSettings p;
  p.poses = poses;
  p.samplesPerPose = samplesPerPose;
  p.lowAngle = lowAngle;
  p.highAngle = highAngle;
  return p;
}

std::vector<KinematicParameter> KinematicWizardSettings::fixed() const {
  if (fixK2) return {KinematicParameter::R, KinematicParameter::K2};
  return {KinematicParameter::R};
}

bool KinematicWizardSettings::isValid(std::string* error) const {
  std::string why;
  if (procedure().isValid(&why)) return true;
  if (error != nullptr) *error = "settings: " + why;
  return false;
}

KinematicWizardStart prepareKinematicWizard(const WizardRig& rig,
                                            const KinematicWizardSettings& settings) {
  std::string error;
  if (!settings.isValid(&error)) throw std::invalid_argument(error);
  const std::string params = parameterFileOf(rig);
  const sim::JointSimulatorConfig model = believedModelOf(rig);
  KinematicWizardStart start;
  start.inUse = model.geometry;
  start.inUseName = "parameter file " + params;
  {
    db::RunDatabase database(databaseOf(rig));
    db::CalibrationStore store(database);
    start.inUseId = store.inUse(rig.resolvedRigName());
    if (start.inUseId) {
      const db::Calibration c = store.get(*start.inUseId);
      start.inUse = calibratedGeometry(c, model.geometry);
      start.inUseName = "calibration " + std::to_string(c.id) + " '" + c.name + "'";
    }
    for (const char* kind : {"sensors1", "sensors2"}) {
      if (const auto id = store.inUse(rig.resolvedRigName(), kind)) {
        start.sensorsInUse += (start.sensorsInUse.empty() ? "" : ", ") +
                              std::string("calibration ") + std::to_string(*id) + " (" + kind + ")";
      }
    }
  }
  start.lengthNoiseStd = averagedLengthNoise(model.actuator.sensors.lvdtResolution,
                                             model.sensors.lvdtNoise, settings.samplesPerPose);
  PoseProcedureSettings procedure = settings.procedure();
  procedure.sampleRateHz = 1.0 / model.controlPeriod;
  start.expectedDurationS = planPoses(procedure).duration;
  return start;
}

std::vector<std::string> KinematicWizardOutcome::saveRefusals() const {
  if (!fitted) return {error.empty() ? std::string("nothing was fitted") : error};
  std::vector<std::string> why = run.fit.refusals;
  if (!run.fit.converged && why.empty()) why.push_back("the fit did not converge");
  if (!run.fit.accepted && why.empty()) why.push_back("the fit was refused");
  return why;
}

KinematicWizardOutcome runKinematicWizard(const WizardRig& rig,
                                          const KinematicWizardSettings& settings,
                                          const std::function<void(double)>& progress,
                                          SessionSwitch& control) {
  KinematicWizardOutcome out;
  try {
    out.start = prepareKinematicWizard(rig, settings);
    const sim::JointSimulatorConfig model = believedModelOf(rig);
    hw::Experiment base = baseExperiment(rig, model, out.start.inUse);

    KinematicCalibrationRunOptions options;
    options.procedure = settings.procedure();
    options.fit.fixed = settings.fixed();
    options.fit.lengthNoiseStd = out.start.lengthNoiseStd;
    options.session.databasePath = databaseOf(rig);
    options.session.calibrationId = out.start.inUseId;
    options.session.notes =
        "kinematic calibration (wizard), " + std::to_string(settings.poses) + " poses";
    if (progress) {
      options.session.progress = [progress](double t, std::uint64_t) { progress(t); };
    }
    options.sessionControl = [&control](ExperimentSession* s) { control.attach(s); };
    // A lockstep simulator runs many times faster than SQLite commits: the recorder's ring holds
    // the whole run, so that a loaded machine drops no frame (a dropped dwell cannot be fitted).
    options.session.recorder.ringFrames = std::max<std::size_t>(
        options.session.recorder.ringFrames,
        static_cast<std::size_t>(1.2 * (out.start.expectedDurationS + 1.0) * base.loop.rateHz));
    {
      db::RunDatabase database(options.session.databasePath);
      options.session.rigId = database.findOrAddRig(rig.resolvedRigName());
    }
    if (control.abortRequested()) {
      throw std::runtime_error("cancelled before the run started; nothing was run or saved");
    }
    if (out.start.inUseId) options.session.calibrationIds.push_back(*out.start.inUseId);
    // The sensor calibrations in use correct the poses' lengths as they correct every run's.
    const std::unique_ptr<RigInterface> backend = kinematicCalibrationRig(
        rig.backend, rig.backendOptions, rig.resolvedRigName(), &base, &options.session);
    out.run = runKinematicCalibration(base, *backend, options);
    out.fitted = true;
  } catch (const std::exception& e) {
    out.fitted = false;
    out.error = e.what();
    // An abort has no reason of its own ("ended aborted: ; nothing was fitted").
    for (std::size_t at = out.error.find(": ;"); at != std::string::npos;
         at = out.error.find(": ;")) {
      out.error.erase(at, 2);
    }
    // Say who ended it: the procedure's message has no reason of its own for an abort.
    if (control.emergencyStopRequested()) {
      out.error = "emergency stop by the operator: " + out.error;
    } else if (control.abortRequested()) {
      out.error = "cancelled by the operator: " + out.error;
    }
  }
  return out;
}

db::ParameterSetId saveKinematicCalibration(const WizardRig& rig,
                                            const KinematicWizardSettings& settings,
                                            const KinematicWizardOutcome& outcome,
                                            const std::string& name, bool use) {
  const std::vector<std::string> refusals = outcome.saveRefusals();
  if (!outcome.fitted || !outcome.run.fit.accepted) {
    std::string text = "not saved:";
    for (const std::string& r : refusals) text += " " + r + ";";
    throw std::logic_error(text);
  }
  const KinematicCalibrationResult& fit = outcome.run.fit;
  db::Calibration c;
  c.rig = rig.resolvedRigName();
  c.procedure = "kinematic";
  c.name = name.empty() ? "kinematic " + db::nowIso8601().substr(0, 19) : name;
  const KinematicParameterVector values = toParameterVector(fit.fitted);
  for (int j = 0; j < kKinematicParameterCount; ++j) {
    const auto q = static_cast<KinematicParameter>(j);
    c.parameters.push_back({kinematicParameterName(q), kinematicParameterUnit(q), values(j),
                            fit.standardDeviation(j), fit.fixed[static_cast<std::size_t>(j)]});
  }
  c.sourceRuns = {outcome.run.session.run};
  json fixed = json::array();
  for (KinematicParameter q : settings.fixed()) fixed.push_back(kinematicParameterName(q));
  c.settingsJson = json{{"backend", rig.backend},
                        {"via", "workbench wizard"},
                        {"procedure",
                         {{"poses", settings.poses},
                          {"low_angle_rad", settings.lowAngle},
                          {"high_angle_rad", settings.highAngle},
                          {"samples_per_pose", settings.samplesPerPose}}},
                        {"fit",
                         {{"fixed", fixed},
                          {"weighting", "length_noise"},
                          {"length_noise_std_m", outcome.start.lengthNoiseStd}}}}
                       .dump();
  c.verdict = fit.summary();
  db::RunDatabase database(databaseOf(rig));
  db::CalibrationStore store(database);
  const db::ParameterSetId id = store.add(c);
  if (use) store.use(id);
  return id;
}

void useCalibration(const WizardRig& rig, db::ParameterSetId id) {
  db::RunDatabase database(databaseOf(rig));
  db::CalibrationStore store(database);
  store.use(id);
}

std::vector<db::Calibration> storedCalibrations(const WizardRig& rig) {
  db::RunDatabase database(databaseOf(rig));
  db::CalibrationStore store(database);
  return store.list(rig.resolvedRigName());
}

std::string calibrationsInUseReport(const WizardRig& rig) {
  const std::string name = rig.resolvedRigName();
  std::ostringstream out;
  std::vector<db::CalibrationUse> uses;
  std::vector<db::Calibration> calibrations;
  std::error_code ec;
  if (!rig.databasePath.empty() && std::filesystem::exists(rig.databasePath, ec)) {
    db::RunDatabase database(rig.databasePath);
    db::CalibrationStore store(database);
    uses = store.allInUse(name);
    for (const db::CalibrationUse& u : uses) calibrations.push_back(store.get(u.calibration));
  }
  if (uses.empty()) {
    out << "No calibration is in use on rig '" << name
        << "': the controller runs with the parameter file's values.";
    return out.str();
  }
  out << "In use on rig '" << name << "' (one of each kind; every run records them):";
  out.precision(7);
  for (std::size_t k = 0; k < uses.size(); ++k) {
    const db::Calibration& c = calibrations[k];
    // ISO 8601 UTC to the second, with a space for the T.
    auto when = [](std::string iso) {
      iso = iso.substr(0, 19);
      if (iso.size() > 10 && iso[10] == 'T') iso[10] = ' ';
      return iso;
    };
    out << "\n\n"
        << uses[k].kind << ": calibration " << c.id << " '" << c.name << "' (made "
        << when(c.createdAt) << " UTC, in use since " << when(uses[k].since) << " UTC)";
    for (const db::CalibratedParameter& p : c.parameters) {
      out << "\n    " << p.name << " = " << p.value << (p.unit.empty() ? "" : " ") << p.unit;
      if (p.fixed) {
        out << " (fixed)";
      } else if (p.standardDeviation > 0.0) {
        out << " +- " << p.standardDeviation << (p.unit.empty() ? "" : " ") << p.unit;
      }
    }
  }
  return out.str();
}

// -- sensor calibration and valve trim ----------------------------------------------------------

bool SensorWizardSettings::isValid(std::string* error) const {
  std::ostringstream why;
  if (actuator != 1 && actuator != 2) {
    why << "actuator = " << actuator << ": must be 1 or 2";
  } else if (!(extendedLengthM > retractedLengthM)) {
    why << "extended stroke end = " << extendedLengthM << " m: must exceed the retracted end ("
        << retractedLengthM << " m)";
  } else if (samplesPerPose < 2) {
    why << "samples per stroke end = " << samplesPerPose << ": must be >= 2";
  } else if (!(testForceN > 0.0) || !std::isfinite(testForceN)) {
    why << "test force = " << testForceN << " N: must be > 0";
  } else {
    return true;
  }
  if (error != nullptr) *error = "settings: " + why.str();
  return false;
}

SensorWizardOutcome runSensorWizard(const WizardRig& rig, const SensorWizardSettings& settings,
                                    const std::atomic<bool>* cancel) {
  const auto cancelled = [cancel] { return cancel != nullptr && cancel->load(); };
  SensorWizardOutcome out;
  try {
    std::string error;
    if (!settings.isValid(&error)) throw std::invalid_argument(error);
    // calib-path's session procedure on the backend (the simulated rig: the others cannot switch
    // the supply pressure off or lock the piston, and it says so).
    const sim::JointSimulatorConfig believed = believedModelOf(rig);
    SensorCalibrationRunOptions options;
    options.actuator = settings.actuator - 1;
    options.retractedLength = settings.retractedLengthM;
    options.extendedLength = settings.extendedLengthM;
    options.samplesPerPose = static_cast<std::size_t>(settings.samplesPerPose);
    const double f = settings.testForceN;
    options.testForcesN = {-f, -0.5 * f, 0.0, 0.5 * f, f};
    options.run.session.databasePath = databaseOf(rig);
    // Cancel reaches the recorded locked-piston run through its session (aborted at its next
    // tick, recorded as aborted), not only the steps between the tests.
    options.run.control.cancel = cancel;
    const std::unique_ptr<RigInterface> backend = makeBackend(rig.backend, rig.backendOptions);
    SensorCalibrationRun r =
        runSensorCalibration(baseExperiment(rig, believed, believed.geometry), *backend, options);
    if (cancelled()) {
      throw std::runtime_error("cancelled by the operator; nothing was saved");
    }
    // An LVDT that does not follow the stroke (frozen, disconnected) still gives a line through
    // two readings: say so rather than store a gain near 0.
    const double gain = r.lvdt.gain.value;
    if (!(gain > 0.5 && gain < 2.0)) {
      std::ostringstream why;
      why << "the LVDT of actuator " << settings.actuator << " did not follow the stroke: it read "
          << r.lvdt.retractedReading.value * 1e3 << " mm at the retracted stop and "
          << r.lvdt.extendedReading.value * 1e3 << " mm at the extended stop, "
          << (r.lvdt.extendedReading.value - r.lvdt.retractedReading.value) * 1e3 << " mm for a "
          << (settings.extendedLengthM - settings.retractedLengthM) * 1e3 << " mm stroke (gain "
          << gain << ", expected near 1): a frozen, disconnected or mis-wired LVDT?";
      throw std::runtime_error(why.str());
    }
    // The locked-piston line's uncertainty is its scatter; an LVDT quieter than one count keeps
    // up to half a count of quantisation error in each force level's average (it does not
    // average out, as in averagedLengthNoise), which the scatter does not show: add it.
    {
      const double q = believed.actuator.sensors.lvdtResolution / gain;
      double mean = 0.0;
      for (double level : options.testForcesN) mean += level;
      mean /= static_cast<double>(options.testForcesN.size());
      double spread = 0.0;
      for (double level : options.testForcesN) spread += (level - mean) * (level - mean);
      const double slope = r.stiffness.line.slope;
      const double slopeQ = q / std::sqrt(12.0) / std::sqrt(spread);
      const double ksQ = slopeQ / (slope * slope);
      r.stiffness.stiffness.uncertainty = std::hypot(r.stiffness.stiffness.uncertainty, ksQ);
    }
    if (cancelled()) {
      throw std::runtime_error("cancelled by the operator; nothing was saved");
    }
    // The values in use: the sensor calibration in use for this actuator, else the parameter
    // file's.
    // Named as the command line stores them (db::kSensorCalibrationProcedure): one form.
    const std::string n = std::to_string(settings.actuator);
    std::vector<SensorWizardValue> values = {
        {"lvdt_gain", "LVDT gain", "", r.lvdt.gain.value, r.lvdt.gain.uncertainty, 1.0},
        {"lvdt_offset", "LVDT offset", "m", r.lvdt.offset.value, r.lvdt.offset.uncertainty, 0.0},
        {"force_offset", "Load-cell offset", "N", r.forceOffset.value, r.forceOffset.uncertainty,
         0.0},
        {"load_cell_stiffness", "Load-cell stiffness k_s", "N/m", r.stiffness.stiffness.value,
         r.stiffness.stiffness.uncertainty, believed.actuator.mechanics.sensorStiffness},
        {"valve_current_offset", "Valve current trim", "A", r.valveTrim.currentOffset.value,
         r.valveTrim.currentOffset.uncertainty, r.trimInUseA}};
    out.inUseName = "parameter file " + parameterFileOf(rig);
    db::Calibration last;
    bool haveLast = false;
    {
      db::RunDatabase database(databaseOf(rig));
      db::CalibrationStore store(database);
      if (const auto id = store.inUse(rig.resolvedRigName(), "sensors" + n)) {
        last = store.get(*id);
        haveLast = true;
      }
    }
    if (haveLast) {
      out.inUseName = "calibration " + std::to_string(last.id) + " '" + last.name + "'";
      for (SensorWizardValue& v : values) {
        if (const db::CalibratedParameter* p = last.find(v.name)) v.inUse = p->value;
      }
    }
    out.values = values;
    out.residualBeforeN = r.residualBeforeN;
    out.residualAfterN = r.residualAfterN;
    out.run = r.run;
    out.trimRuns = r.trimRuns;
    out.trimSteps = r.trimSteps;
    std::ostringstream m;
    m.precision(6);
    m << "Actuator " << settings.actuator
      << ", supply pressure off (on the simulated actuator model: the rig interface has no "
         "pressure-off state): LVDT reading "
      << r.lvdt.retractedReading.value * 1e3 << " mm at the retracted stop ("
      << settings.retractedLengthM * 1e3 << " mm), " << r.lvdt.extendedReading.value * 1e3
      << " mm at the extended stop (" << settings.extendedLengthM * 1e3 << " mm), "
      << settings.samplesPerPose << " readings each; load cell " << r.forceOffset.value
      << " N at zero load.\nLocked piston"
      << (r.run != 0 ? " (recorded run " + std::to_string(r.run) + ")" : std::string()) << ": "
      << options.testForcesN.size() << " force levels up to +-" << f
      << " N, length against force slope " << r.stiffness.line.slope << " m/N (residual "
      << r.stiffness.line.residualSigma << " m).\nValve trim";
    if (r.trimRuns.empty()) {
      m << " (on the actuator model, a fresh actuator per current)";
    } else {
      m << " (pistons locked, valve current commanded: recorded run";
      m << (r.trimRuns.size() > 1 ? "s" : "");
      for (std::size_t k = 0; k < r.trimRuns.size(); ++k) {
        m << (k == 0 ? " " : ", ") << r.trimRuns[k];
      }
      m << ")";
    }
    m << ": force at rest against current, slope " << r.valveTrim.line.slope
      << " N/A; force at rest with zero command " << r.residualBeforeN
      << " N with the trim in use, " << r.residualAfterN << " N with the fitted trim (A14).";
    // Per step, pass by pass: what the line was fitted to.
    for (std::size_t k = 0; k < r.trimSteps.size(); ++k) {
      const ValveTrimStep& step = r.trimSteps[k];
      if (k == 0 || r.trimSteps[k - 1].pass != step.pass) {
        m << (k == 0 ? "\n" : ";\n") << "Force at rest, pass " << step.pass + 1
          << (step.pass == 0 ? " (about the trim in use): " : " (about its root): ");
      } else {
        m << ", ";
      }
      m << step.currentA * 1e3 << " mA " << step.forceN << " N";
    }
    if (!r.trimSteps.empty()) m << ".";
    out.measured = m.str();
    out.fitted = true;
  } catch (const std::exception& e) {
    out.fitted = false;
    out.error = e.what();
  }
  return out;
}

db::ParameterSetId saveSensorCalibration(const WizardRig& rig, const SensorWizardSettings& settings,
                                         const SensorWizardOutcome& outcome,
                                         const std::string& name, bool use) {
  if (!outcome.fitted) {
    throw std::logic_error("not saved: " +
                           (outcome.error.empty() ? "nothing was fitted" : outcome.error));
  }
  db::Calibration c;
  c.rig = rig.resolvedRigName();
  c.procedure = db::kSensorCalibrationProcedure;
  c.name = name.empty() ? "sensors " + std::to_string(settings.actuator) + " " +
                              db::nowIso8601().substr(0, 19)
                        : name;
  for (const SensorWizardValue& v : outcome.values) {
    c.parameters.push_back({v.name, v.unit, v.value, v.uncertainty, false});
  }
  if (outcome.run != 0) c.sourceRuns = {outcome.run};
  for (db::RunId r : outcome.trimRuns) c.sourceRuns.push_back(r);
  c.settingsJson = json{{"backend", rig.backend},
                        {"via", "workbench wizard"},
                        {"actuator", settings.actuator},
                        {"retracted_length_m", settings.retractedLengthM},
                        {"extended_length_m", settings.extendedLengthM},
                        {"samples_per_pose", settings.samplesPerPose},
                        {"test_force_n", settings.testForceN}}
                       .dump();
  c.verdict = outcome.measured;
  db::RunDatabase database(databaseOf(rig));
  db::CalibrationStore store(database);
  const db::ParameterSetId id = store.add(c);
  if (use) store.use(id);
  return id;
}

}  // namespace rigbench::app
