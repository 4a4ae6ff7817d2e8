#include "app/session/calibrationInUse.h"

#include <filesystem>
#include <stdexcept>

#include "core/calibration/loopClosure.h"
#include "db/runDatabase.h"

namespace rigbench::app {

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
  const std::string& path = options->databasePath;
  std::error_code ec;
  // No database yet: no calibration can be in use (and opening would create the file).
  if (path.empty() || !std::filesystem::exists(path, ec)) return std::nullopt;
  const std::string rig = rigName.empty() ? experiment->backend : rigName;
  db::RunDatabase database(path);
  db::CalibrationStore store(database);
  const std::optional<db::ParameterSetId> id = store.inUse(rig);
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
  options->rigId = database.findOrAddRig(rig);
  return calibration;
}

}  // namespace rigbench::app
