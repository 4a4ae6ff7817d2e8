#pragma once
/// @file recordedRun.h
/// A recorded run made ready for replay (issue 11): the measured channels on the control time
/// base, the logged reference, and the description of what ran (control law, force loop, initial
/// state) taken from the run's metadata. Sources: a rig-log CSV v1 file
/// (../shared/formats/rig-log-csv.md) or a run of the run database. Setup code: allocates, throws.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/control/jointControlLaw.h"
#include "db/rigLogCsv.h"
#include "sim/jointConfig.h"

namespace rigbench::diagnosis {

/// The force loop a run used, as its metadata says.
struct RecordedForceLoop {
  sim::ForceLoop type = sim::ForceLoop::LeadLag;
  std::optional<double> kf;  ///< proportional gain K_f when the metadata gives one
};

/// One run, ready to be replayed and compared.
struct RecordedRun {
  std::string name;            ///< file stem or "run <id>"
  std::string source;          ///< the file path or "<database>#<id>", for messages
  double samplePeriod = 1e-3;  ///< s, 1 / sample_rate_hz
  std::vector<double> t;       ///< s, as recorded
  std::vector<double> gammaDes, gammaDesDot, gammaDesDdot;  ///< reference (rad, rad/s, rad/s^2)
  /// Measured channels by rig-log column name (gamma, lvdt1, lvdt2, fs1, fs2, f1_cmd, f2_cmd,
  /// tau_cmd, i1, i2, contact; those present in the source; gamma is computed from the sensors
  /// when the source has none).
  std::map<std::string, std::vector<double>> measured;
  JointControlLawConfig law;    ///< the logged controller
  RecordedForceLoop forceLoop;  ///< the logged force loop
  double initialAngle = 0.0;    ///< rad, measured gamma at the first sample
  std::string excitation;       ///< trajectory kind when the metadata names it, else ""
  /// Where the replay description came from: "experiment" (law/forceLoop keys) or "documented".
  std::string metadataForm;
  std::vector<std::string> assumptions;  ///< defaults used for absent optional keys
  nlohmann::json metadata;               ///< the metadata as read

  std::size_t size() const { return t.size(); }
  double duration() const { return t.empty() ? 0.0 : t.back() - t.front(); }
  /// The measured channel, or nullptr.
  const std::vector<double>* channel(const std::string& name) const;
};

/// Shortest run accepted (s): shorter runs hold too little to fit or to estimate a noise floor.
inline constexpr double kMinimumRunSeconds = 0.5;

/// Builds a replayable run from a parsed rig log. `nominal` supplies the geometry, the control
/// period and the defaults (inertia estimate, kinematics) for absent optional keys.
/// @throws std::invalid_argument "<source>: cannot replay: metadata key '<key>' is missing (...)",
///   or naming the column / rule when the run is too short, has no reference, or its sample rate
///   differs from the simulator's control rate.
RecordedRun recordedRunFromRigLog(const db::RigLog& log, const std::string& source,
                                  const sim::JointSimulatorConfig& nominal);

/// Reads a rig-log CSV file. @throws std::runtime_error / db::RigLogError (unreadable or refused
/// file, message names it) and as recordedRunFromRigLog().
RecordedRun loadRecordedRunFile(const std::string& path, const sim::JointSimulatorConfig& nominal);

/// Reads run `id` of the run database at `databasePath` (opened read-only).
/// @throws std::runtime_error when the database cannot be opened or has no such run; as
///   recordedRunFromRigLog().
RecordedRun loadRecordedRunFromDatabase(const std::string& databasePath, long long id,
                                        const sim::JointSimulatorConfig& nominal);

/// Loads "RUN|FILE": an existing file path is read as rig-log CSV; a whole number is a database
/// id (needs `databasePath`, else db::defaultDatabasePath()).
RecordedRun loadRecordedRun(const std::string& spec, const std::string& databasePath,
                            const sim::JointSimulatorConfig& nominal);

/// The simulator configuration a run ran with: `nominal` with the run's force loop (and K_f).
sim::JointSimulatorConfig configForRun(const sim::JointSimulatorConfig& nominal,
                                       const RecordedRun& run);

}  // namespace rigbench::diagnosis
