#pragma once
/// @file calibrationStore.h
/// Calibrations in the run database: a calibration is a parameter set of kind `calibration`
/// (db::ParameterSet) whose content is JSON holding the fitted values with their uncertainties,
/// the runs it was computed from, the procedure and its settings, its verdict and when and on
/// which rig it was made. The store's two tables (created on first use, beside the run database's
/// own schema): `calibration_use` says which calibration of each kind each rig uses, with the
/// history of changes; `run_calibrations` which calibrations each run ran with.
/// docs/calibration.md "Storage".

#include <optional>
#include <string>
#include <vector>

#include "db/runDatabase.h"
#include "db/runTypes.h"

namespace rigbench::db {

/// One calibrated parameter.
struct CalibratedParameter {
  std::string name;                ///< e.g. "k1"
  std::string unit;                ///< e.g. "m", "rad"
  double value = 0.0;              ///< in unit
  double standardDeviation = 0.0;  ///< in unit; 0 for a fixed parameter
  bool fixed = false;              ///< held at its measured value during the fit
};

/// A stored calibration.
struct Calibration {
  ParameterSetId id = 0;  ///< 0 until stored
  std::string rig;        ///< the rig's name (added to the database when new)
  std::string name;       ///< e.g. "kinematic 2026-12-17T03:40:00Z"
  std::string procedure;  ///< e.g. "kinematic" (section 3.3)
  std::vector<CalibratedParameter> parameters;
  std::vector<RunId> sourceRuns;    ///< the recorded runs it was computed from
  std::string settingsJson = "{}";  ///< the procedure's and the fit's settings, a JSON object
  std::string verdict;              ///< the fit's report (residual, condition, verdict)
  std::string createdAt;            ///< ISO 8601 (UTC); now when left empty on add()
  /// The identified model behind the values, a JSON object, for export: e.g. "response" (a list
  /// of {frequency_hz, gain_db, phase_deg, coherence}) or "arx" ({na, nb, nk, a, b, ...}).
  /// "{}" for a calibration that has none.
  std::string modelJson = "{}";

  /// The parameter of this name, or nullptr.
  const CalibratedParameter* find(const std::string& parameterName) const;
};

/// The one procedure name of a sensor calibration, from the workbench's wizard and from
/// `rigbench-cli calibrate sensors` alike: parameters lvdt_gain, lvdt_offset [m], force_offset
/// [N], load_cell_stiffness [N/m], valve_current_offset [A] (those measured), settings.actuator
/// 1 or 2.
inline constexpr const char* kSensorCalibrationProcedure = "sensor_calibration";

/// `calibration` in the one form of a sensor calibration: the wizard's first form (procedure
/// "sensors", parameters lvdt<i>_gain, lvdt<i>_offset, force<i>_offset, ks<i>,
/// valve<i>_current_offset) becomes procedure kSensorCalibrationProcedure with the command line's
/// names and settings.actuator = i (kept when it says one already); anything else is returned as
/// it is. CalibrationStore::add() stores this form, and every calibration read is read in it: a
/// calibration stored in the first form keeps its stored text (its record) and reads the same as
/// one stored now.
Calibration canonicalCalibration(Calibration calibration);

/// The kind of use of a calibration: one calibration of each kind is in use on a rig at a time.
/// "kinematic" (procedure kinematic); "sensors1" / "sensors2" for the sensor calibration of
/// actuator 1 / 2 (procedure "sensor_calibration" with settings.actuator = i; the wizard's first
/// form, procedure "sensors" with parameters lvdt<i>_..., is read as that: canonicalCalibration()); any other procedure is its own kind (e.g. "actuator_identification").
std::string useKind(const Calibration& calibration);

/// A calibration a run ran with, as the run's details name it.
struct RunCalibration {
  ParameterSetId id = 0;
  std::string kind;       ///< useKind(), as recorded with the run
  std::string name;       ///< the calibration's name
  std::string procedure;  ///< e.g. "kinematic", "sensor_calibration"
};

/// A change of the calibration in use.
struct CalibrationUse {
  std::string rig;
  ParameterSetId calibration = 0;
  std::string since;  ///< ISO 8601 (UTC)
  std::string kind;   ///< useKind() of the calibration
};

/// Reads and writes calibrations of one run database. Not thread-safe (as RunDatabase).
class CalibrationStore {
 public:
  /// @param database an open, writable run database on a file (not ":memory:": the store keeps
  ///   its own connection to the same file).
  /// Creates the store's tables when absent and upgrades a `calibration_use` of the first
  /// version (one calibration in use per rig, no kind column) in one transaction: each row gets
  /// its calibration's kind, so the last use of each kind is in use after the upgrade.
  /// @throws std::invalid_argument for an in-memory database; std::runtime_error from SQLite.
  explicit CalibrationStore(RunDatabase& database);
  ~CalibrationStore();
  CalibrationStore(const CalibrationStore&) = delete;
  CalibrationStore& operator=(const CalibrationStore&) = delete;

  /// Stores a calibration; returns its id. Nothing is marked in use.
  /// @throws std::invalid_argument for an empty rig, name or procedure, no parameters, a
  ///   non-finite value or a negative or non-finite standard deviation (naming the parameter),
  ///   settings that are not a JSON object, or an unknown source run.
  ParameterSetId add(const Calibration& calibration);
  /// @throws std::out_of_range ("calibration 7 does not exist") for an unknown id or a parameter
  ///   set that is not a calibration.
  Calibration get(ParameterSetId id) const;
  /// Every calibration, oldest first; of one rig when `rig` is given.
  std::vector<Calibration> list(const std::optional<std::string>& rig = {}) const;
  /// Makes `id` the calibration of its kind (useKind) in use on its rig (also to go back to an
  /// earlier one); the calibrations of other kinds in use stay in use.
  /// @throws std::out_of_range for an unknown id.
  void use(ParameterSetId id);
  /// The calibration of `kind` in use on `rig`, if any.
  std::optional<ParameterSetId> inUse(const std::string& rig,
                                      const std::string& kind = "kinematic") const;
  /// Every calibration in use on `rig`, one per kind, ordered by kind.
  std::vector<CalibrationUse> allInUse(const std::string& rig) const;
  /// The changes of the calibrations in use on `rig`, every kind, oldest first.
  std::vector<CalibrationUse> history(const std::string& rig) const;

  /// Records that run `run` ran with the calibrations `ids` (each kept once).
  /// @throws std::out_of_range for an unknown run or calibration.
  void recordRun(RunId run, const std::vector<ParameterSetId>& ids);
  /// The calibrations run `run` ran with, by id (empty for a run recorded without any, or before
  /// the table existed: then the run's calibration_id is the one it ran with).
  std::vector<ParameterSetId> runCalibrations(RunId run) const;
  /// The calibrations run `run` ran with, ordered by kind, each with its kind, name and
  /// procedure (for `rigbench-cli show` and the run browser): runCalibrations(), or, for a run
  /// recorded before run_calibrations existed (none there), the run's calibration_id alone.
  /// @throws std::out_of_range for an unknown run.
  std::vector<RunCalibration> runCalibrationDetails(RunId run) const;
  /// The calibration as the JSON its parameter set stores (schema rigbench-calibration/1) with
  /// its id and whether it is in use.
  std::string exportJson(ParameterSetId id) const;

 private:
  struct Impl;
  RunDatabase& database_;
  Impl* impl_;
};

}  // namespace rigbench::db
