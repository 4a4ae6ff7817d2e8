#include "db/calibrationStore.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include <nlohmann/json.hpp>
#include <sqlite3.h>

namespace rigbench::db {

namespace {

constexpr const char* kSchema = "rigbench-calibration/1";

void check(sqlite3* db, int rc, const std::string& what) {
  if (rc != SQLITE_OK && rc != SQLITE_DONE && rc != SQLITE_ROW) {
    throw std::runtime_error("calibration store: " + what + ": " + sqlite3_errmsg(db));
  }
}

// One prepared statement, finalised on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    check(db, sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr), sql);
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& bind(int i, std::int64_t v) {
    check(db_, sqlite3_bind_int64(stmt_, i, v), "bind");
    return *this;
  }
  Statement& bind(int i, const std::string& v) {
    check(db_, sqlite3_bind_text(stmt_, i, v.c_str(), -1, SQLITE_TRANSIENT), "bind");
    return *this;
  }
  bool step() {
    const int rc = sqlite3_step(stmt_);
    check(db_, rc, "step");
    return rc == SQLITE_ROW;
  }
  std::int64_t integer(int column) const { return sqlite3_column_int64(stmt_, column); }
  sqlite3_stmt* handle() const { return stmt_; }
  std::string text(int column) const {
    const unsigned char* t = sqlite3_column_text(stmt_, column);
    return t != nullptr ? reinterpret_cast<const char*>(t) : "";
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

nlohmann::json toJsonValue(const Calibration& c) {
  nlohmann::json parameters = nlohmann::json::array();
  for (const CalibratedParameter& p : c.parameters) {
    parameters.push_back({{"name", p.name},
                          {"unit", p.unit},
                          {"value", p.value},
                          {"std", p.standardDeviation},
                          {"fixed", p.fixed}});
  }
  nlohmann::json j = {
      {"schema", kSchema},           {"rig", c.rig},
      {"procedure", c.procedure},    {"parameters", parameters},
      {"source_runs", c.sourceRuns}, {"settings", nlohmann::json::parse(c.settingsJson)},
      {"verdict", c.verdict}};
  // Only calibrations with a model carry the key: the content of the others is as before.
  const nlohmann::json model = nlohmann::json::parse(c.modelJson);
  if (!model.empty()) j["model"] = model;
  return j;
}

Calibration fromParameterSet(const ParameterSet& set, const std::string& rigName) {
  Calibration c;
  c.id = set.id;
  c.name = set.name;
  c.createdAt = set.createdAt;
  c.rig = rigName;
  const nlohmann::json j = nlohmann::json::parse(set.content);
  c.procedure = j.at("procedure").get<std::string>();
  for (const auto& p : j.at("parameters")) {
    c.parameters.push_back({p.at("name").get<std::string>(), p.at("unit").get<std::string>(),
                            p.at("value").get<double>(), p.at("std").get<double>(),
                            p.at("fixed").get<bool>()});
  }
  c.sourceRuns = j.at("source_runs").get<std::vector<RunId>>();
  c.settingsJson = j.at("settings").dump();
  if (j.contains("verdict")) c.verdict = j.at("verdict").get<std::string>();
  if (j.contains("model")) c.modelJson = j.at("model").dump();
  return canonicalCalibration(std::move(c));
}

}  // namespace

Calibration canonicalCalibration(Calibration c) {
  if (c.procedure != "sensors") return c;
  // The wizard's first form named each parameter after its actuator.
  int actuator = 0;
  for (int i = 1; i <= 2 && actuator == 0; ++i) {
    const std::string n = std::to_string(i);
    for (const char* stem : {"lvdt#_gain", "lvdt#_offset", "force#_offset", "ks#",
                             "valve#_current_offset"}) {
      std::string name = stem;
      name.replace(name.find('#'), 1, n);
      if (c.find(name) != nullptr) actuator = i;
    }
  }
  nlohmann::json settings = nlohmann::json::parse(c.settingsJson, nullptr, false);
  if (!settings.is_object()) return c;  // add() refuses it, naming the settings
  if (actuator == 0 && settings.contains("actuator") &&
      settings["actuator"].is_number_integer()) {
    actuator = settings["actuator"].get<int>();
  }
  if (actuator != 1 && actuator != 2) return c;  // no actuator to name: left as it is
  const std::string n = std::to_string(actuator);
  const std::pair<std::string, std::string> names[] = {
      {"lvdt" + n + "_gain", "lvdt_gain"},
      {"lvdt" + n + "_offset", "lvdt_offset"},
      {"force" + n + "_offset", "force_offset"},
      {"ks" + n, "load_cell_stiffness"},
      {"valve" + n + "_current_offset", "valve_current_offset"}};
  for (CalibratedParameter& p : c.parameters) {
    for (const auto& [from, to] : names) {
      if (p.name == from) p.name = to;
    }
    if (p.name == "lvdt_gain" && p.unit == "m/m") p.unit = "";
  }
  if (!settings.contains("actuator")) settings["actuator"] = actuator;
  c.settingsJson = settings.dump();
  c.procedure = kSensorCalibrationProcedure;
  return c;
}

std::string useKind(const Calibration& calibration) {
  const std::string& p = calibration.procedure;
  if (p == "sensors" || p == kSensorCalibrationProcedure) {
    // The wizard's first form named its parameters by actuator (lvdt1_gain); the one form's
    // settings say which actuator (1-based).
    for (const char* actuator : {"1", "2"}) {
      if (calibration.find(std::string("lvdt") + actuator + "_gain") != nullptr) {
        return std::string("sensors") + actuator;
      }
    }
    const nlohmann::json settings = nlohmann::json::parse(calibration.settingsJson, nullptr, false);
    if (settings.is_object() && settings.contains("actuator") &&
        settings["actuator"].is_number_integer()) {
      const int actuator = settings["actuator"].get<int>();
      if (actuator == 1 || actuator == 2) return "sensors" + std::to_string(actuator);
    }
    return "sensors";
  }
  return p;
}

const CalibratedParameter* Calibration::find(const std::string& parameterName) const {
  for (const CalibratedParameter& p : parameters) {
    if (p.name == parameterName) return &p;
  }
  return nullptr;
}

struct CalibrationStore::Impl {
  sqlite3* db = nullptr;

  void exec(const char* sql) {
    char* error = nullptr;
    if (sqlite3_exec(db, sql, nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string message = error != nullptr ? error : "unknown error";
      sqlite3_free(error);
      throw std::runtime_error(message);
    }
  }

  bool hasColumn(const char* table, const std::string& column) {
    Statement q(db, (std::string("PRAGMA table_info(") + table + ")").c_str());
    while (q.step()) {
      if (q.text(1) == column) return true;
    }
    return false;
  }

  bool upToDate() {
    Statement tables(db,
                     "SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name IN "
                     "('calibration_use', 'run_calibrations')");
    if (!tables.step() || tables.integer(0) != 2 || !hasColumn("calibration_use", "kind")) {
      return false;
    }
    Statement untyped(db, "SELECT count(*) FROM calibration_use WHERE kind = ''");
    return untyped.step() && untyped.integer(0) == 0;
  }

  // The store's tables, in one transaction (another process may open the file at the same time).
  // Version 1 of calibration_use had no kind (one calibration in use per rig): each row gets its
  // calibration's kind, read from the parameter set it names.
  void createOrUpgrade(RunDatabase& database) {
    if (upToDate()) return;  // no write lock for a file that needs nothing
    exec("BEGIN IMMEDIATE");
    try {
      exec(
          "CREATE TABLE IF NOT EXISTS calibration_use("
          "  id INTEGER PRIMARY KEY,"
          "  rig_id INTEGER NOT NULL REFERENCES rigs(id),"
          "  parameter_set_id INTEGER NOT NULL REFERENCES parameter_sets(id),"
          "  since TEXT NOT NULL,"
          "  kind TEXT NOT NULL DEFAULT '');"
          "CREATE INDEX IF NOT EXISTS calibration_use_rig ON calibration_use(rig_id);"
          "CREATE TABLE IF NOT EXISTS run_calibrations("
          "  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,"
          "  parameter_set_id INTEGER NOT NULL REFERENCES parameter_sets(id),"
          "  kind TEXT NOT NULL,"
          "  PRIMARY KEY(run_id, parameter_set_id)) WITHOUT ROWID;");
      if (!hasColumn("calibration_use", "kind")) {
        exec("ALTER TABLE calibration_use ADD COLUMN kind TEXT NOT NULL DEFAULT ''");
      }
      std::vector<std::pair<std::int64_t, ParameterSetId>> untyped;
      {
        Statement q(db, "SELECT id, parameter_set_id FROM calibration_use WHERE kind = ''");
        while (q.step()) untyped.emplace_back(q.integer(0), q.integer(1));
      }
      for (const auto& [row, set] : untyped) {
        const std::string kind = useKind(fromParameterSet(database.parameterSet(set), ""));
        Statement update(db, "UPDATE calibration_use SET kind = ? WHERE id = ?");
        update.bind(1, kind).bind(2, row);
        update.step();
      }
      exec("COMMIT");
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      throw;
    }
  }
};

CalibrationStore::CalibrationStore(RunDatabase& database) : database_(database), impl_(new Impl) {
  if (database.path() == ":memory:" || database.path().empty()) {
    delete impl_;
    throw std::invalid_argument(
        "calibration store: the run database must be a file (an in-memory database cannot be "
        "shared with the store's connection)");
  }
  const int rc =
      sqlite3_open_v2(database.path().c_str(), &impl_->db, SQLITE_OPEN_READWRITE, nullptr);
  if (rc != SQLITE_OK) {
    const std::string message = impl_->db != nullptr ? sqlite3_errmsg(impl_->db) : "out of memory";
    sqlite3_close(impl_->db);
    delete impl_;
    throw std::runtime_error("calibration store: cannot open " + database.path() + ": " + message);
  }
  sqlite3_busy_timeout(impl_->db, database.options().busyTimeoutMs);
  try {
    impl_->createOrUpgrade(database_);
  } catch (const std::exception& e) {
    sqlite3_close(impl_->db);
    delete impl_;
    throw std::runtime_error("calibration store: cannot create or upgrade its tables in " +
                             database.path() + ": " + e.what());
  }
}

CalibrationStore::~CalibrationStore() {
  sqlite3_close(impl_->db);
  delete impl_;
}

ParameterSetId CalibrationStore::add(const Calibration& given) {
  // One form for every writer (canonicalCalibration): a sensor calibration is stored as the
  // command line stores it, whoever made it.
  const Calibration calibration = canonicalCalibration(given);
  if (calibration.rig.empty()) throw std::invalid_argument("calibration.rig: must not be empty");
  if (calibration.name.empty()) throw std::invalid_argument("calibration.name: must not be empty");
  if (calibration.procedure.empty()) {
    throw std::invalid_argument("calibration.procedure: must not be empty");
  }
  if (calibration.parameters.empty()) {
    throw std::invalid_argument("calibration.parameters: must hold at least one parameter");
  }
  for (const CalibratedParameter& p : calibration.parameters) {
    if (p.name.empty()) throw std::invalid_argument("calibration parameter: empty name");
    if (!std::isfinite(p.value)) {
      throw std::invalid_argument("calibration parameter " + p.name + " = " +
                                  std::to_string(p.value) + ": must be finite");
    }
    if (!(p.standardDeviation >= 0.0) || !std::isfinite(p.standardDeviation)) {
      throw std::invalid_argument("calibration parameter " + p.name + ": standard deviation " +
                                  std::to_string(p.standardDeviation) + " must be finite and >= 0");
    }
  }
  nlohmann::json settings;
  try {
    settings = nlohmann::json::parse(calibration.settingsJson);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("calibration.settings: not JSON: ") + e.what());
  }
  if (!settings.is_object()) {
    throw std::invalid_argument("calibration.settings: must be a JSON object");
  }
  nlohmann::json model;
  try {
    model = nlohmann::json::parse(calibration.modelJson);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("calibration.model: not JSON: ") + e.what());
  }
  if (!model.is_object()) throw std::invalid_argument("calibration.model: must be a JSON object");
  for (RunId run : calibration.sourceRuns) {
    try {
      database_.run(run);
    } catch (const std::out_of_range&) {
      throw std::invalid_argument("calibration.source_runs: run " + std::to_string(run) +
                                  " does not exist");
    }
  }
  ParameterSet set;
  set.rigId = database_.findOrAddRig(calibration.rig);
  set.kind = ParameterSetKind::Calibration;
  set.name = calibration.name;
  set.content = toJsonValue(calibration).dump(2);
  std::string provenance = calibration.procedure + " calibration from run";
  if (calibration.sourceRuns.size() != 1) provenance += "s";
  for (std::size_t i = 0; i < calibration.sourceRuns.size(); ++i) {
    provenance += (i == 0 ? " " : ", ") + std::to_string(calibration.sourceRuns[i]);
  }
  set.provenance = provenance;
  set.createdAt = calibration.createdAt;
  return database_.addParameterSet(set);
}

Calibration CalibrationStore::get(ParameterSetId id) const {
  ParameterSet set;
  try {
    set = database_.parameterSet(id);
  } catch (const std::out_of_range&) {
    throw std::out_of_range("calibration " + std::to_string(id) + " does not exist");
  }
  if (set.kind != ParameterSetKind::Calibration) {
    throw std::out_of_range("calibration " + std::to_string(id) +
                            " does not exist (parameter set " + std::to_string(id) +
                            " is a model parameter set)");
  }
  std::string rigName;
  for (const Rig& r : database_.rigs()) {
    if (r.id == set.rigId) rigName = r.name;
  }
  return fromParameterSet(set, rigName);
}

std::vector<Calibration> CalibrationStore::list(const std::optional<std::string>& rig) const {
  std::vector<Calibration> out;
  for (const Rig& r : database_.rigs()) {
    if (rig && r.name != *rig) continue;
    for (const ParameterSet& set : database_.parameterSets(r.id, ParameterSetKind::Calibration)) {
      out.push_back(fromParameterSet(set, r.name));
    }
  }
  std::sort(out.begin(), out.end(),
            [](const Calibration& a, const Calibration& b) { return a.id < b.id; });
  return out;
}

void CalibrationStore::use(ParameterSetId id) {
  const Calibration c = get(id);
  const std::optional<Rig> rig = database_.findRig(c.rig);
  Statement insert(impl_->db,
                   "INSERT INTO calibration_use(rig_id, parameter_set_id, since, kind) "
                   "VALUES (?, ?, ?, ?)");
  insert.bind(1, rig->id).bind(2, id).bind(3, nowIso8601()).bind(4, useKind(c));
  insert.step();
}

std::optional<ParameterSetId> CalibrationStore::inUse(const std::string& rig,
                                                      const std::string& kind) const {
  std::optional<ParameterSetId> current;
  for (const CalibrationUse& u : history(rig)) {
    if (u.kind == kind) current = u.calibration;
  }
  return current;
}

std::vector<CalibrationUse> CalibrationStore::allInUse(const std::string& rig) const {
  std::map<std::string, CalibrationUse> last;
  for (const CalibrationUse& u : history(rig)) last[u.kind] = u;
  std::vector<CalibrationUse> out;
  out.reserve(last.size());
  for (const auto& entry : last) out.push_back(entry.second);
  return out;
}

std::vector<CalibrationUse> CalibrationStore::history(const std::string& rig) const {
  std::vector<CalibrationUse> out;
  const std::optional<Rig> r = database_.findRig(rig);
  if (!r) return out;
  Statement q(impl_->db,
              "SELECT parameter_set_id, since, kind FROM calibration_use WHERE rig_id = ? "
              "ORDER BY id");
  q.bind(1, r->id);
  while (q.step()) out.push_back({rig, q.integer(0), q.text(1), q.text(2)});
  return out;
}

void CalibrationStore::recordRun(RunId run, const std::vector<ParameterSetId>& ids) {
  try {
    database_.run(run);
  } catch (const std::out_of_range&) {
    throw std::out_of_range("run " + std::to_string(run) + " does not exist");
  }
  std::vector<std::pair<ParameterSetId, std::string>> rows;
  for (ParameterSetId id : ids) rows.emplace_back(id, useKind(get(id)));  // throws for unknown
  Statement insert(impl_->db,
                   "INSERT OR IGNORE INTO run_calibrations(run_id, parameter_set_id, kind) "
                   "VALUES (?, ?, ?)");
  for (const auto& [id, kind] : rows) {
    sqlite3_reset(insert.handle());
    insert.bind(1, run).bind(2, id).bind(3, kind);
    insert.step();
  }
}

std::vector<ParameterSetId> CalibrationStore::runCalibrations(RunId run) const {
  std::vector<ParameterSetId> out;
  Statement q(impl_->db,
              "SELECT parameter_set_id FROM run_calibrations WHERE run_id = ? ORDER BY kind");
  q.bind(1, run);
  while (q.step()) out.push_back(q.integer(0));
  return out;
}

std::vector<RunCalibration> CalibrationStore::runCalibrationDetails(RunId run) const {
  const RunInfo info = database_.run(run);  // throws std::out_of_range for an unknown run
  std::vector<RunCalibration> out;
  Statement q(impl_->db,
              "SELECT parameter_set_id, kind FROM run_calibrations WHERE run_id = ? ORDER BY kind");
  q.bind(1, run);
  std::vector<std::pair<ParameterSetId, std::string>> rows;
  while (q.step()) rows.emplace_back(q.integer(0), q.text(1));
  if (rows.empty() && info.spec.calibrationId) rows.emplace_back(*info.spec.calibrationId, "");
  for (const auto& [id, kind] : rows) {
    RunCalibration r;
    r.id = id;
    r.kind = kind;
    try {
      const Calibration c = get(id);
      r.name = c.name;
      r.procedure = c.procedure;
      if (r.kind.empty()) r.kind = useKind(c);
    } catch (const std::out_of_range&) {
      // A calibration_id naming no calibration (written by something else): the id alone.
    }
    out.push_back(r);
  }
  return out;
}

std::string CalibrationStore::exportJson(ParameterSetId id) const {
  const Calibration c = get(id);
  nlohmann::json j = toJsonValue(c);
  j["id"] = c.id;
  j["name"] = c.name;
  j["created_at"] = c.createdAt;
  const std::optional<ParameterSetId> current = inUse(c.rig, useKind(c));
  j["in_use"] = current && *current == id;
  return j.dump(2);
}

}  // namespace rigbench::db
