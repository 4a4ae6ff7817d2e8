#pragma once
// Calibrations as the tests store them: a kinematic calibration and a sensor calibration in the
// one form (db::kSensorCalibrationProcedure), stored and put in use in a run database file.
#include <string>
#include <vector>

#include "db/calibrationStore.h"
#include "db/runDatabase.h"

namespace rigbench::test {

/// A kinematic calibration of `rig` holding `parameters` (k1, r, ... in m and rad).
inline db::Calibration kinematicCalibration(const std::string& rig, const std::string& name,
                                            std::vector<db::CalibratedParameter> parameters) {
  db::Calibration c;
  c.rig = rig;
  c.name = name;
  c.procedure = "kinematic";
  c.parameters = std::move(parameters);
  return c;
}

/// A sensor calibration of actuator `actuator` (1 or 2) of `rig` holding `parameters`
/// (lvdt_gain, lvdt_offset [m], force_offset [N], load_cell_stiffness [N/m],
/// valve_current_offset [A]), as the wizard and the command line store one.
inline db::Calibration sensorCalibration(const std::string& rig, const std::string& name,
                                         int actuator,
                                         std::vector<db::CalibratedParameter> parameters) {
  db::Calibration c;
  c.rig = rig;
  c.name = name;
  c.procedure = db::kSensorCalibrationProcedure;
  c.parameters = std::move(parameters);
  c.settingsJson = "{\"actuator\": " + std::to_string(actuator) + "}";
  return c;
}

/// Stores each calibration in the run database at `path` and puts it in use, in order.
/// @return their ids, in order.
inline std::vector<db::ParameterSetId> storeAndUse(const std::string& path,
                                                   const std::vector<db::Calibration>& calibrations) {
  db::RunDatabase database(path);
  db::CalibrationStore store(database);
  std::vector<db::ParameterSetId> ids;
  for (const db::Calibration& c : calibrations) {
    ids.push_back(store.add(c));
    store.use(ids.back());
  }
  return ids;
}

}  // namespace rigbench::test
