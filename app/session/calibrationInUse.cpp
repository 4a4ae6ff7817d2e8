#include "app/session/calibrationInUse.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/calibration/loopClosure.h"
#include "db/runDatabase.h"

namespace rigbench::app {

namespace {

// The run database and its calibration store, open on one file.
struct StoreOnFile {
  explicit StoreOnFile(const std::string& path) : database(path), store(database) {}
  db::RunDatabase database;
  db::CalibrationStore store;
};

// The store of the database file at `path`; none without a file (no calibration can be in use,
// and opening would create it).
std::unique_ptr<StoreOnFile> openExisting(const std::string& path) {
  std::error_code ec;
  if (path.empty() || !std::filesystem::exists(path, ec)) return nullptr;
  return std::make_unique<StoreOnFile>(path);
}

void addId(std::vector<db::ParameterSetId>* ids, db::ParameterSetId id) {
  if (std::find(ids->begin(), ids->end(), id) == ids->end()) ids->push_back(id);
}

// A parameter's value by its name ("lvdt_gain"), or by the wizard's first name for it
// ("lvdt1_gain": a calibration built in memory; the store reads stored ones in the one form).
double valueOf(const db::Calibration& c, const std::string& indexed, const std::string& plain,
               double otherwise) {
  if (const db::CalibratedParameter* p = c.find(indexed)) return p->value;
  if (const db::CalibratedParameter* p = c.find(plain)) return p->value;
  return otherwise;
}

}  // namespace

JointGeometry calibratedGeometry(const db::Calibration& calibration, const JointGeometry& base) {
  KinematicParameterVector p = toParameterVector(base);
  for (int j = 0; j < kKinematicParameterCount; ++j) {
    const db::CalibratedParameter* q =
        calibration.find(kinematicParameterName(static_cast<KinematicParameter>(j)));
    if (q != nullptr) p(j) = q->value;
  }
  return toJointGeometry(p);
}

std::optional<db::Calibration> applyCalibrationInUse(hw::Experiment* experiment,
                                                     SessionOptions* options,
                                                     const std::string& rigName) {
  const std::unique_ptr<StoreOnFile> open = openExisting(options->databasePath);
  if (!open) return std::nullopt;
  const std::string rig = rigName.empty() ? experiment->backend : rigName;
  db::CalibrationStore& store = open->store;
  const std::optional<db::ParameterSetId> id = store.inUse(rig, "kinematic");
  if (!id) return std::nullopt;
  db::Calibration calibration = store.get(*id);
  if (calibration.procedure != "kinematic") return std::nullopt;
  const JointGeometry geometry = calibratedGeometry(calibration, experiment->law.geometry);
  std::string error;
  if (!geometry.isValid(&error)) {
    throw std::invalid_argument("calibration " + std::to_string(*id) + " in use on rig '" + rig +
                                "': " + error);
  }
  experiment->law.geometry = geometry;
  options->calibrationId = *id;
  addId(&options->calibrationIds, *id);
  options->rigId = open->database.findOrAddRig(rig);
  return calibration;
}

SensorCalibrationValues sensorCalibrationValues(const db::Calibration& calibration) {
  const std::string kind = db::useKind(calibration);
  if (kind != "sensors1" && kind != "sensors2") {
    throw std::invalid_argument("calibration " + std::to_string(calibration.id) + " ('" +
                                calibration.name + "', procedure " + calibration.procedure +
                                ") is no sensor calibration of actuator 1 or 2");
  }
  SensorCalibrationValues v;
  v.actuator = kind == "sensors1" ? 1 : 2;
  const std::string n = std::to_string(v.actuator);
  v.lvdtGain = valueOf(calibration, "lvdt" + n + "_gain", "lvdt_gain", 1.0);
  v.lvdtOffset = valueOf(calibration, "lvdt" + n + "_offset", "lvdt_offset", 0.0);
  v.forceOffset = valueOf(calibration, "force" + n + "_offset", "force_offset", 0.0);
  v.loadCellStiffness = valueOf(calibration, "ks" + n, "load_cell_stiffness", kNotMeasured);
  v.valveTrim =
      valueOf(calibration, "valve" + n + "_current_offset", "valve_current_offset", kNotMeasured);
  return v;
}

std::optional<AppliedSensorCalibrations> applySensorCalibrationsInUse(hw::Experiment* experiment,
                                                                      SessionOptions* options,
                                                                      BackendOptions* backend,
                                                                      const std::string& rigName) {
  const std::unique_ptr<StoreOnFile> open = openExisting(options->databasePath);
  if (!open) return std::nullopt;
  const std::string rig = rigName.empty() ? experiment->backend : rigName;
  db::CalibrationStore& store = open->store;
  AppliedSensorCalibrations out;
  std::ostringstream notes;
  for (const char* kind : {"sensors1", "sensors2"}) {
    const std::optional<db::ParameterSetId> id = store.inUse(rig, kind);
    if (!id) continue;
    const db::Calibration c = store.get(*id);
    const SensorCalibrationValues v = sensorCalibrationValues(c);
    const auto i = static_cast<std::size_t>(v.actuator - 1);
    out.correction.lvdtGain[i] = v.lvdtGain;
    out.correction.lvdtOffset[i] = v.lvdtOffset;
    out.correction.forceOffset[i] = v.forceOffset;
    if (std::isfinite(v.loadCellStiffness)) {
      if (!(v.loadCellStiffness > 0.0)) {
        throw std::invalid_argument("calibration " + std::to_string(*id) + " in use on rig '" +
                                    rig + "': k_s = " + std::to_string(v.loadCellStiffness) +
                                    " N/m: must be > 0");
      }
      experiment->law.velocity.loadCellStiffness(static_cast<Eigen::Index>(i)) =
          v.loadCellStiffness;
    }
    out.valveTrim[i] = v.valveTrim;
    out.calibrations.push_back(c);
  }
  if (out.calibrations.empty()) return std::nullopt;
  std::string error;
  if (!out.correction.isValid(&error)) {
    throw std::invalid_argument("the sensor calibrations in use on rig '" + rig + "': " + error);
  }
  if (!experiment->law.velocity.isValid(&error)) {
    throw std::invalid_argument("the sensor calibrations in use on rig '" + rig + "': " + error);
  }
  const bool trimmed = std::isfinite(out.valveTrim[0]) || std::isfinite(out.valveTrim[1]);
  if (trimmed && backend != nullptr && experiment->backend == "sim") {
    for (std::size_t i = 0; i < 2; ++i) {
      if (std::abs(out.valveTrim[i]) >= 1.0) {
        throw std::invalid_argument("the sensor calibration of actuator " + std::to_string(i + 1) +
                                    " in use on rig '" + rig + "': valve trim " +
                                    std::to_string(out.valveTrim[i]) + " A: must be below 1 A");
      }
    }
    backend->valveCurrentTrim = out.valveTrim;
  } else if (trimmed) {
    // A real rig's trim is an analog setting of its valve amplifiers: say what to set.
    notes << "the '" << experiment->backend << "' backend cannot set the valve trim: set it on "
          << "the valve amplifiers (";
    for (std::size_t i = 0; i < 2; ++i) {
      if (!std::isfinite(out.valveTrim[i])) continue;
      notes << (i == 1 && std::isfinite(out.valveTrim[0]) ? ", " : "") << "actuator " << i + 1
            << " " << out.valveTrim[i] << " A";
    }
    notes << ")";
    out.valveTrim = {kNotMeasured, kNotMeasured};
  }
  out.note = notes.str();
  for (const db::Calibration& c : out.calibrations) addId(&options->calibrationIds, c.id);
  options->rigId = open->database.findOrAddRig(rig);
  return out;
}

std::unique_ptr<RigInterface> withSensorCorrection(
    std::unique_ptr<RigInterface> backend,
    const std::optional<AppliedSensorCalibrations>& applied) {
  if (!applied || applied->correction.identity()) return backend;
  return std::make_unique<CorrectedRig>(std::move(backend), applied->correction);
}

const RigInterface& unwrappedBackend(const RigInterface& rig) {
  if (const auto* corrected = dynamic_cast<const CorrectedRig*>(&rig)) {
    return corrected->wrapped();
  }
  return rig;
}

std::string calibrationsInUseText(const SessionOptions& options) {
  if (options.calibrationIds.empty()) return "";
  std::ostringstream text;
  text << (options.calibrationIds.size() == 1 ? "with calibration " : "with calibrations ");
  try {
    db::RunDatabase database(options.databasePath);
    db::CalibrationStore store(database);
    for (std::size_t k = 0; k < options.calibrationIds.size(); ++k) {
      const db::ParameterSetId id = options.calibrationIds[k];
      text << (k == 0 ? "" : ", ") << id << " (" << db::useKind(store.get(id)) << ")";
    }
  } catch (const std::exception&) {
    // The ids alone: the status line does not need the kinds.
    text.str("");
    text << "with calibrations";
    for (db::ParameterSetId id : options.calibrationIds) text << " " << id;
  }
  return text.str();
}

void recordRunCalibrations(const std::string& path, db::RunId run,
                           const std::vector<db::ParameterSetId>& ids) {
  if (path.empty() || run == 0 || ids.empty()) return;
  db::RunDatabase database(path);
  db::CalibrationStore store(database);
  store.recordRun(run, ids);
}

}  // namespace rigbench::app
