#include "db/runDatabase.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fcntl.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>
#include <unistd.h>

#include "core/common/validation.h"

namespace rigbench::db {

namespace {

constexpr int kApplicationId = 0x52424442;  // "RBDB"

[[noreturn]] void throwSqlite(sqlite3* db, const std::string& path, const std::string& what) {
  throw std::runtime_error("run database " + path + ": " + what + ": " + sqlite3_errmsg(db));
}

/// One prepared statement, finalized on destruction.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& path, const std::string& sql, bool persistent)
      : db_(db), path_(path) {
    const unsigned flags = persistent ? SQLITE_PREPARE_PERSISTENT : 0;
    if (sqlite3_prepare_v3(db, sql.c_str(), -1, flags, &stmt_, nullptr) != SQLITE_OK) {
      throwSqlite(db, path, "cannot prepare '" + sql + "'");
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  sqlite3_stmt* get() const { return stmt_; }
  sqlite3* db() const { return db_; }
  const std::string& path() const { return path_; }

 private:
  sqlite3* db_;
  std::string path_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// One use of a statement: binds (1-based), steps, reads columns; resets the statement when it
/// goes out of scope, so no read snapshot is ever held open by an unfinished query.
class Query {
 public:
  explicit Query(Statement& s) : s_(s) {}
  ~Query() {
    sqlite3_reset(s_.get());
    sqlite3_clear_bindings(s_.get());
  }
  Query(const Query&) = delete;
  Query& operator=(const Query&) = delete;

  Query& bind(int i, std::int64_t v) { return check(sqlite3_bind_int64(s_.get(), i, v)); }
  Query& bind(int i, double v) { return check(sqlite3_bind_double(s_.get(), i, v)); }
  Query& bind(int i, const std::string& v) {
    return check(
        sqlite3_bind_text(s_.get(), i, v.data(), static_cast<int>(v.size()), SQLITE_TRANSIENT));
  }
  Query& bind(int i, const char* v) { return bind(i, std::string(v)); }
  Query& bind(int i, const std::optional<std::int64_t>& v) {
    return v ? bind(i, *v) : check(sqlite3_bind_null(s_.get(), i));
  }
  Query& bindNull(int i) { return check(sqlite3_bind_null(s_.get(), i)); }
  Query& bindBlob(int i, const void* data, std::size_t size) {
    return check(sqlite3_bind_blob64(s_.get(), i, data, size, SQLITE_STATIC));
  }

  /// Steps once: true when a row is available, false when done.
  bool step() {
    const int rc = sqlite3_step(s_.get());
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throwSqlite(s_.db(), s_.path(), std::string("executing '") + sqlite3_sql(s_.get()) + "'");
  }
  /// Steps a statement that returns no rows.
  void run() {
    while (step()) {
    }
  }

  bool isNull(int c) const { return sqlite3_column_type(s_.get(), c) == SQLITE_NULL; }
  std::int64_t int64(int c) const { return sqlite3_column_int64(s_.get(), c); }
  double real(int c) const { return sqlite3_column_double(s_.get(), c); }
  std::string text(int c) const {
    const auto* p = sqlite3_column_text(s_.get(), c);
    const int n = sqlite3_column_bytes(s_.get(), c);
    return p ? std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n))
             : std::string();
  }
  std::optional<std::int64_t> optionalInt64(int c) const {
    return isNull(c) ? std::nullopt : std::optional<std::int64_t>(int64(c));
  }
  const unsigned char* blob(int c, std::size_t* size) const {
    const void* p = sqlite3_column_blob(s_.get(), c);
    *size = static_cast<std::size_t>(sqlite3_column_bytes(s_.get(), c));
    return static_cast<const unsigned char*>(p);
  }

 private:
  Query& check(int rc) {
    if (rc != SQLITE_OK) throwSqlite(s_.db(), s_.path(), "cannot bind a parameter");
    return *this;
  }
  Statement& s_;
};

// Samples are stored as little-endian IEEE 754 doubles whatever the host's byte order.
void encodeLittleEndian(const double* values, std::size_t n, std::vector<unsigned char>& out) {
  out.resize(n * 8);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t bits;
    std::memcpy(&bits, &values[i], 8);
    for (int b = 0; b < 8; ++b)
      out[8 * i + static_cast<std::size_t>(b)] = static_cast<unsigned char>(bits >> (8 * b));
  }
}

void decodeLittleEndian(const unsigned char* bytes, std::size_t n, double* out) {
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t bits = 0;
    for (int b = 0; b < 8; ++b) {
      bits |= static_cast<std::uint64_t>(bytes[8 * i + static_cast<std::size_t>(b)]) << (8 * b);
    }
    std::memcpy(&out[i], &bits, 8);
  }
}

// --- schema ---------------------------------------------------------------------------------

// Version 1: the first schema. Tags were a comma-separated text column of runs.
const char* const kSchemaV1 = R"sql(
CREATE TABLE rigs(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  description TEXT NOT NULL DEFAULT '');
CREATE TABLE parameter_sets(
  id INTEGER PRIMARY KEY,
  rig_id INTEGER NOT NULL REFERENCES rigs(id) ON DELETE CASCADE,
  kind TEXT NOT NULL CHECK(kind IN ('model', 'calibration')),
  name TEXT NOT NULL,
  content TEXT NOT NULL,
  provenance TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL);
CREATE INDEX parameter_sets_rig ON parameter_sets(rig_id);
CREATE TABLE runs(
  id INTEGER PRIMARY KEY,
  rig_id INTEGER REFERENCES rigs(id),
  model_parameters_id INTEGER REFERENCES parameter_sets(id),
  calibration_id INTEGER REFERENCES parameter_sets(id),
  controller TEXT NOT NULL DEFAULT '',
  config_json TEXT NOT NULL DEFAULT '{}',
  backend TEXT NOT NULL DEFAULT '',
  software_version TEXT NOT NULL DEFAULT '',
  started_at TEXT NOT NULL,
  ended_at TEXT,
  sample_rate_hz REAL NOT NULL,
  status TEXT NOT NULL
    CHECK(status IN ('recording', 'completed', 'aborted', 'tripped', 'interrupted')),
  trip_reason TEXT NOT NULL DEFAULT '',
  statistics_json TEXT NOT NULL DEFAULT '{}',
  notes TEXT NOT NULL DEFAULT '',
  tags TEXT NOT NULL DEFAULT '');
CREATE INDEX runs_started ON runs(started_at);
CREATE TABLE channels(
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  unit TEXT NOT NULL DEFAULT '',
  rate_hz REAL NOT NULL,
  UNIQUE(run_id, position),
  UNIQUE(run_id, name));
CREATE TABLE chunks(
  channel_id INTEGER NOT NULL REFERENCES channels(id) ON DELETE CASCADE,
  start_index INTEGER NOT NULL,
  count INTEGER NOT NULL,
  t_first REAL,
  t_last REAL,
  data BLOB NOT NULL,
  PRIMARY KEY(channel_id, start_index));
CREATE TABLE events(
  id INTEGER PRIMARY KEY,
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  t REAL NOT NULL,
  kind TEXT NOT NULL CHECK(kind IN ('contact', 'trip', 'mode_switch', 'annotation')),
  text TEXT NOT NULL DEFAULT '',
  payload_json TEXT NOT NULL DEFAULT '');
CREATE INDEX events_run ON events(run_id, t);
)sql";

}  // namespace

// --- implementation ---------------------------------------------------------------------------

struct RunDatabase::Impl {
  std::string path;
  DatabaseOptions options;
  sqlite3* db = nullptr;
  int version = 0;
  std::vector<RunId> recovered;
  std::map<std::string, std::unique_ptr<Statement>> statements;
  int lockFd = -1;
  std::set<RunId> lockedRuns;
  std::vector<unsigned char> blobScratch;

  ~Impl() {
    statements.clear();
    if (db != nullptr) sqlite3_close_v2(db);
    if (lockFd >= 0) ::close(lockFd);
  }

  bool isPrivate() const { return path.empty() || path == ":memory:"; }

  void exec(const std::string& sql) {
    char* message = nullptr;
    if (sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
      const std::string text = message ? message : "unknown error";
      sqlite3_free(message);
      throw std::runtime_error("run database " + path + ": " + text);
    }
  }

  /// A cached prepared statement (prepared once per connection).
  Statement& cached(const std::string& sql) {
    auto it = statements.find(sql);
    if (it == statements.end()) {
      it = statements.emplace(sql, std::make_unique<Statement>(db, path, sql, true)).first;
    }
    return *it->second;
  }

  std::int64_t scalarInt(const std::string& sql) {
    Query q(cached(sql));
    return q.step() ? q.int64(0) : 0;
  }

  // Recording locks: one byte per run id in <path>-recording.lock, held with open-file-description
  // locks, which the kernel drops when the descriptor closes or the process dies (even SIGKILL).
  bool lockFile() {
    if (isPrivate()) return false;
    if (lockFd < 0) {
      lockFd = ::open((path + "-recording.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
      if (lockFd < 0) {
        throw std::runtime_error("run database " + path + ": cannot open " + path +
                                 "-recording.lock: " + std::strerror(errno));
      }
    }
    return true;
  }
  bool setLock(RunId run, short type) {
    if (!lockFile()) return true;
    struct flock fl {};
    fl.l_type = type;
    fl.l_whence = SEEK_SET;
    fl.l_start = static_cast<off_t>(run);
    fl.l_len = 1;
    return ::fcntl(lockFd, F_OFD_SETLK, &fl) == 0;
  }

  void checkIdentity();  // throws for a file that is not a run database; writes nothing
  void checkIntact();    // throws for a damaged file (quick_check); writes nothing
  void migrateAndRecover();
  void markInterruptedRuns();
  std::vector<std::int64_t> channelIds(RunId run);
  std::int64_t channelId(RunId run, const std::string& name);
  std::uint64_t storedEnd(std::int64_t channelId);
  std::vector<double> readRange(std::int64_t channelId, std::uint64_t first, std::uint64_t count);
  void requireRun(RunId run);
};

namespace {

/// Version 2: tags move from a comma-separated column of runs to their own table (searchable
/// with an index, any character allowed in a tag); indexes for the rig and controller filters.
void migrateToV2(sqlite3* db, const std::string& path,
                 const std::function<void(const std::string&)>& exec) {
  exec(
      "CREATE TABLE run_tags(run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE, "
      "tag TEXT NOT NULL, PRIMARY KEY(run_id, tag)) WITHOUT ROWID;"
      "CREATE INDEX runs_rig ON runs(rig_id);"
      "CREATE INDEX runs_controller ON runs(controller);");
  std::vector<std::pair<RunId, std::string>> tags;
  {
    Statement s(db, path, "SELECT id, tags FROM runs WHERE tags <> ''", false);
    Query q(s);
    while (q.step()) {
      std::stringstream list(q.text(1));
      std::string tag;
      while (std::getline(list, tag, ',')) {
        const auto b = tag.find_first_not_of(' ');
        const auto e = tag.find_last_not_of(' ');
        if (b != std::string::npos) tags.emplace_back(q.int64(0), tag.substr(b, e - b + 1));
      }
    }
  }
  Statement insert(db, path, "INSERT OR IGNORE INTO run_tags(run_id, tag) VALUES (?, ?)", false);
  for (const auto& [run, tag] : tags) {
    Query q(insert);
    q.bind(1, run).bind(2, tag).run();
  }
  exec("ALTER TABLE runs DROP COLUMN tags;");
}

/// Version 3: events may be parameter changes made while armed (kind 'parameter_change'). SQLite
/// cannot alter a CHECK constraint, so the events table is rebuilt with its rows and index.
void migrateToV3(const std::function<void(const std::string&)>& exec) {
  exec(
      "CREATE TABLE events_v3("
      "id INTEGER PRIMARY KEY, "
      "run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE, "
      "t REAL NOT NULL, "
      "kind TEXT NOT NULL CHECK(kind IN "
      "('contact', 'trip', 'mode_switch', 'annotation', 'parameter_change')), "
      "text TEXT NOT NULL DEFAULT '', "
      "payload_json TEXT NOT NULL DEFAULT '');"
      "INSERT INTO events_v3(id, run_id, t, kind, text, payload_json) "
      "SELECT id, run_id, t, kind, text, payload_json FROM events;"
      "DROP TABLE events;"
      "ALTER TABLE events_v3 RENAME TO events;"
      "CREATE INDEX events_run ON events(run_id, t);");
}

/// Version 4: a run may be 'refused' (a start refused before anything moved: the design check,
/// the start position, the link handshake) and an event may be a 'refusal' (the reason the
/// operator was given). Both CHECK constraints change, so runs and events are rebuilt with their
/// rows and indexes. Runs is the parent of every other run table: the caller turns foreign keys
/// off around the migration (dropping the old table would otherwise cascade to its children) and
/// checks them before the commit.
void migrateToV4(const std::function<void(const std::string&)>& exec) {
  exec(
      "CREATE TABLE runs_v4("
      "id INTEGER PRIMARY KEY, "
      "rig_id INTEGER REFERENCES rigs(id), "
      "model_parameters_id INTEGER REFERENCES parameter_sets(id), "
      "calibration_id INTEGER REFERENCES parameter_sets(id), "
      "controller TEXT NOT NULL DEFAULT '', "
      "config_json TEXT NOT NULL DEFAULT '{}', "
      "backend TEXT NOT NULL DEFAULT '', "
      "software_version TEXT NOT NULL DEFAULT '', "
      "started_at TEXT NOT NULL, "
      "ended_at TEXT, "
      "sample_rate_hz REAL NOT NULL, "
      "status TEXT NOT NULL CHECK(status IN "
      "('recording', 'completed', 'aborted', 'tripped', 'interrupted', 'refused')), "
      "trip_reason TEXT NOT NULL DEFAULT '', "
      "statistics_json TEXT NOT NULL DEFAULT '{}', "
      "notes TEXT NOT NULL DEFAULT '');"
      "INSERT INTO runs_v4(id, rig_id, model_parameters_id, calibration_id, controller, "
      "config_json, backend, software_version, started_at, ended_at, sample_rate_hz, status, "
      "trip_reason, statistics_json, notes) "
      "SELECT id, rig_id, model_parameters_id, calibration_id, controller, config_json, backend, "
      "software_version, started_at, ended_at, sample_rate_hz, status, trip_reason, "
      "statistics_json, notes FROM runs;"
      "DROP TABLE runs;"
      "ALTER TABLE runs_v4 RENAME TO runs;"
      "CREATE INDEX runs_started ON runs(started_at);"
      "CREATE INDEX runs_rig ON runs(rig_id);"
      "CREATE INDEX runs_controller ON runs(controller);"
      "CREATE TABLE events_v4("
      "id INTEGER PRIMARY KEY, "
      "run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE, "
      "t REAL NOT NULL, "
      "kind TEXT NOT NULL CHECK(kind IN "
      "('contact', 'trip', 'mode_switch', 'annotation', 'parameter_change', 'refusal')), "
      "text TEXT NOT NULL DEFAULT '', "
      "payload_json TEXT NOT NULL DEFAULT '');"
      "INSERT INTO events_v4(id, run_id, t, kind, text, payload_json) "
      "SELECT id, run_id, t, kind, text, payload_json FROM events;"
      "DROP TABLE events;"
      "ALTER TABLE events_v4 RENAME TO events;"
      "CREATE INDEX events_run ON events(run_id, t);");
}

/// Version 5: every run says which source revision of the program made it (git describe at
/// configure time; '' for runs recorded before). A new column with a default: no rebuild.
void migrateToV5(const std::function<void(const std::string&)>& exec) {
  exec("ALTER TABLE runs ADD COLUMN source_revision TEXT NOT NULL DEFAULT ''");
}

}  // namespace

void RunDatabase::Impl::checkIdentity() {
  // Reads only: a file that is not a run database is refused before anything writes to it.
  const int fileVersion = static_cast<int>(scalarInt("PRAGMA user_version"));
  const auto applicationId = scalarInt("PRAGMA application_id");
  if (fileVersion > kSchemaVersion) {
    throw std::runtime_error("run database " + path + ": schema version " +
                             std::to_string(fileVersion) + " is newer than this program's " +
                             std::to_string(kSchemaVersion) +
                             "; open it with a newer RigBench (the file was not changed)");
  }
  if (fileVersion > 0 && applicationId != kApplicationId) {
    throw std::runtime_error("run database " + path +
                             ": not a RigBench run database (application_id " +
                             std::to_string(applicationId) + "; the file was not changed)");
  }
  if (fileVersion == 0 && scalarInt("SELECT count(*) FROM sqlite_schema") > 0) {
    throw std::runtime_error("run database " + path +
                             ": not a RigBench run database (tables present, user_version 0; "
                             "the file was not changed)");
  }
}

void RunDatabase::Impl::checkIntact() {
  std::string verdict;
  try {
    Query q(cached("PRAGMA quick_check(1)"));
    verdict = q.step() ? q.text(0) : "no answer";
  } catch (const std::runtime_error&) {
    verdict = sqlite3_errmsg(db);  // e.g. "database disk image is malformed"
  }
  if (verdict != "ok") {
    throw std::runtime_error("run database " + path +
                             ": the file is damaged (SQLite quick_check: " + verdict +
                             "); nothing was written. Restore it from a backup, or salvage it "
                             "with the sqlite3 shell's .recover");
  }
}

void RunDatabase::Impl::migrateAndRecover() {
  int fileVersion = static_cast<int>(scalarInt("PRAGMA user_version"));
  if (fileVersion < kSchemaVersion) {
    if (options.readOnly) {
      throw std::runtime_error("run database " + path + ": schema version " +
                               std::to_string(fileVersion) + " needs an upgrade to " +
                               std::to_string(kSchemaVersion) + "; open it read-write once");
    }
    // Ordered migrations, all in one transaction: a failure leaves the file as it was. Foreign
    // keys are off while tables are rebuilt (the pragma cannot change inside a transaction) and
    // checked before the commit.
    statements.clear();
    exec("PRAGMA foreign_keys = OFF");
    exec("BEGIN IMMEDIATE");
    try {
      fileVersion = static_cast<int>(scalarInt("PRAGMA user_version"));  // re-read under lock
      auto run = [this](const std::string& sql) { exec(sql); };
      if (fileVersion < 1) exec(kSchemaV1);
      if (fileVersion < 2) migrateToV2(db, path, run);
      if (fileVersion < 3) migrateToV3(run);
      if (fileVersion < 4) migrateToV4(run);
      if (fileVersion < 5) migrateToV5(run);
      {
        Statement check(db, path, "PRAGMA foreign_key_check", false);
        Query q(check);
        if (q.step()) {
          throw std::runtime_error("run database " + path + ": upgrade to schema version " +
                                   std::to_string(kSchemaVersion) +
                                   " left a broken reference in table " + q.text(0) +
                                   " (the file was not changed)");
        }
      }
      exec("PRAGMA application_id = " + std::to_string(kApplicationId));
      exec("PRAGMA user_version = " + std::to_string(kSchemaVersion));
      exec("COMMIT");
    } catch (...) {
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      statements.clear();
      sqlite3_exec(db, "PRAGMA foreign_keys = ON", nullptr, nullptr, nullptr);
      throw;
    }
    statements.clear();  // the schema changed
    exec("PRAGMA foreign_keys = ON");
  }
  version = kSchemaVersion;
  if (!options.readOnly && !isPrivate()) markInterruptedRuns();
}

void RunDatabase::Impl::markInterruptedRuns() {
  exec("BEGIN IMMEDIATE");
  try {
    std::vector<RunId> candidates;
    {
      Query q(cached("SELECT id FROM runs WHERE status = 'recording'"));
      while (q.step()) candidates.push_back(q.int64(0));
    }
    for (RunId run : candidates) {
      if (!setLock(run, F_WRLCK)) continue;  // its recorder is alive
      setLock(run, F_UNLCK);
      Query q(
          cached("UPDATE runs SET status = 'interrupted', trip_reason = ? "
                 "WHERE id = ? AND status = 'recording'"));
      q.bind(1, "recording ended without finishing (process died); found at " + nowIso8601())
          .bind(2, run)
          .run();
      recovered.push_back(run);
    }
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<std::int64_t> RunDatabase::Impl::channelIds(RunId run) {
  std::vector<std::int64_t> ids;
  Query q(cached("SELECT id FROM channels WHERE run_id = ? ORDER BY position"));
  q.bind(1, run);
  while (q.step()) ids.push_back(q.int64(0));
  return ids;
}

std::int64_t RunDatabase::Impl::channelId(RunId run, const std::string& name) {
  Query q(cached("SELECT id FROM channels WHERE run_id = ? AND name = ?"));
  q.bind(1, run).bind(2, name);
  if (!q.step()) {
    requireRun(run);
    throw std::out_of_range("run " + std::to_string(run) + " has no channel '" + name + "'");
  }
  return q.int64(0);
}

std::uint64_t RunDatabase::Impl::storedEnd(std::int64_t channel) {
  Query q(
      cached("SELECT start_index + count FROM chunks WHERE channel_id = ? "
             "ORDER BY start_index DESC LIMIT 1"));
  q.bind(1, channel);
  return q.step() ? static_cast<std::uint64_t>(q.int64(0)) : 0;
}

std::vector<double> RunDatabase::Impl::readRange(std::int64_t channel, std::uint64_t first,
                                                 std::uint64_t count) {
  const std::uint64_t end = std::min(first + count, storedEnd(channel));
  if (end <= first) return {};
  std::vector<double> out(end - first, std::numeric_limits<double>::quiet_NaN());
  // Start at the last chunk that begins at or before `first`, then walk forward by the primary key.
  Query q(
      cached("SELECT start_index, count, data FROM chunks WHERE channel_id = ?1 AND start_index >= "
             "COALESCE((SELECT start_index FROM chunks WHERE channel_id = ?1 AND start_index <= ?2 "
             "ORDER BY start_index DESC LIMIT 1), 0) AND start_index < ?3 ORDER BY start_index"));
  q.bind(1, channel)
      .bind(2, static_cast<std::int64_t>(first))
      .bind(3, static_cast<std::int64_t>(end));
  std::vector<double> chunk;
  while (q.step()) {
    const auto start = static_cast<std::uint64_t>(q.int64(0));
    const auto n = static_cast<std::uint64_t>(q.int64(1));
    std::size_t bytes = 0;
    const unsigned char* data = q.blob(2, &bytes);
    if (bytes != n * 8) {
      throw std::runtime_error("run database " + path + ": chunk at sample " +
                               std::to_string(start) + " of channel id " + std::to_string(channel) +
                               " holds " + std::to_string(bytes) + " bytes, expected " +
                               std::to_string(n * 8));
    }
    chunk.resize(n);
    decodeLittleEndian(data, n, chunk.data());
    const std::uint64_t from = std::max(start, first);
    const std::uint64_t to = std::min(start + n, end);
    for (std::uint64_t i = from; i < to; ++i) out[i - first] = chunk[i - start];
  }
  return out;
}

void RunDatabase::Impl::requireRun(RunId run) {
  Query q(cached("SELECT 1 FROM runs WHERE id = ?"));
  q.bind(1, run);
  if (!q.step()) throw std::out_of_range("run " + std::to_string(run) + " does not exist");
}

// --- default location ---------------------------------------------------------------------------

std::string defaultDatabasePath(bool createDirectory) {
  const char* xdg = std::getenv("XDG_DATA_HOME");
  const char* home = std::getenv("HOME");
  std::filesystem::path base;
  if (xdg != nullptr && *xdg != '\0') {
    base = xdg;
  } else if (home != nullptr && *home != '\0') {
    base = std::filesystem::path(home) / ".local" / "share";
  } else {
    throw std::runtime_error("default run database: neither XDG_DATA_HOME nor HOME is set");
  }
  const std::filesystem::path dir = base / "rigbench";
  if (createDirectory) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec) {
      throw std::runtime_error("default run database: cannot create " + dir.string() + ": " +
                               ec.message());
    }
  }
  return (dir / "runs.db").string();
}

// --- options
// --------------------------------------------------------------------------------------

bool DatabaseOptions::isValid(std::string* error) const {
  Validator v("DatabaseOptions");
  v.require(busyTimeoutMs >= 0, "busyTimeoutMs", busyTimeoutMs, "must be >= 0")
      .require(chunkSamples >= 1 && chunkSamples <= 1000000, "chunkSamples",
               static_cast<double>(chunkSamples), "must lie in [1, 1000000]");
  return v.report(error);
}

// --- RunDatabase --------------------------------------------------------------------------------

RunDatabase::RunDatabase(const std::string& path, const DatabaseOptions& options)
    : impl_(std::make_unique<Impl>()) {
  std::string error;
  if (!options.isValid(&error)) throw std::invalid_argument(error);
  impl_->path = path;
  impl_->options = options;
  const int flags =
      options.readOnly ? SQLITE_OPEN_READONLY : (SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(path.c_str(), &impl_->db, flags | SQLITE_OPEN_NOMUTEX, nullptr) !=
      SQLITE_OK) {
    const std::string message = impl_->db ? sqlite3_errmsg(impl_->db) : "out of memory";
    throw std::runtime_error("run database " + path + ": cannot open: " + message);
  }
  sqlite3_extended_result_codes(impl_->db, 1);
  sqlite3_busy_timeout(impl_->db, options.busyTimeoutMs);
  impl_->exec("PRAGMA foreign_keys = ON");
  impl_->checkIdentity();  // before the WAL switch, which writes the file's header
  if (options.checkIntegrity) impl_->checkIntact();
  if (!options.readOnly && !impl_->isPrivate()) {
    Query q(impl_->cached("PRAGMA journal_mode = WAL"));
    if (!q.step() || q.text(0) != "wal") {
      throw std::runtime_error("run database " + path + ": cannot switch to WAL journal mode");
    }
  }
  impl_->exec(options.synchronousFull ? "PRAGMA synchronous = FULL"
                                      : "PRAGMA synchronous = NORMAL");
  impl_->migrateAndRecover();
}

RunDatabase::~RunDatabase() = default;

const std::string& RunDatabase::path() const { return impl_->path; }
const DatabaseOptions& RunDatabase::options() const { return impl_->options; }
int RunDatabase::schemaVersion() const { return impl_->version; }
const std::vector<RunId>& RunDatabase::recoveredRuns() const { return impl_->recovered; }

RunDatabase::Transaction::Transaction(RunDatabase& db, Journal journal) : db_(db) {
  Impl& impl = *db_.impl_;
  if (journal == Journal::RollbackForBulkAppend && !impl.options.readOnly && !impl.isPrivate() &&
      sqlite3_get_autocommit(impl.db) != 0) {
    // SQLite refuses to leave WAL mode while another connection has the file open; then the
    // answer is still "wal" (or SQLITE_BUSY) and the transaction simply uses the WAL.
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(impl.db, "PRAGMA journal_mode = DELETE", -1, &statement, nullptr) ==
        SQLITE_OK) {
      if (sqlite3_step(statement) == SQLITE_ROW) {
        const auto* mode = sqlite3_column_text(statement, 0);
        switched_ = mode && std::strcmp(reinterpret_cast<const char*>(mode), "delete") == 0;
      }
    }
    sqlite3_finalize(statement);
  }
  try {
    impl.exec("BEGIN IMMEDIATE");
  } catch (...) {
    restoreWal();
    throw;
  }
}
RunDatabase::Transaction::~Transaction() {
  if (!done_) sqlite3_exec(db_.impl_->db, "ROLLBACK", nullptr, nullptr, nullptr);
  restoreWal();
}
void RunDatabase::Transaction::commit() {
  db_.impl_->exec("COMMIT");
  done_ = true;
  restoreWal();
}
void RunDatabase::Transaction::restoreWal() {
  if (!switched_) return;
  switched_ = false;
  // Best effort: should another connection hold the file now, the next open switches it back.
  sqlite3_exec(db_.impl_->db, "PRAGMA journal_mode = WAL", nullptr, nullptr, nullptr);
}

namespace {
/// Runs f inside the caller's open transaction, or inside a new one.
template <typename F>
void inTransaction(RunDatabase& db, sqlite3* handle, F&& f) {
  if (sqlite3_get_autocommit(handle) == 0) {
    f();
    return;
  }
  RunDatabase::Transaction tx(db);
  f();
  tx.commit();
}
}  // namespace

// --- rigs and parameter sets ----------------------------------------------------------------

RigId RunDatabase::addRig(const std::string& name, const std::string& description) {
  if (name.empty()) throw std::invalid_argument("Rig.name = '': must not be empty");
  if (findRig(name)) {
    throw std::invalid_argument("Rig.name = '" + name + "': a rig of this name exists already");
  }
  Query q(impl_->cached("INSERT INTO rigs(name, description) VALUES (?, ?)"));
  q.bind(1, name).bind(2, description).run();
  return sqlite3_last_insert_rowid(impl_->db);
}

std::optional<Rig> RunDatabase::findRig(const std::string& name) const {
  Query q(impl_->cached("SELECT id, name, description FROM rigs WHERE name = ?"));
  q.bind(1, name);
  if (!q.step()) return std::nullopt;
  return Rig{q.int64(0), q.text(1), q.text(2)};
}

RigId RunDatabase::findOrAddRig(const std::string& name) {
  if (auto rig = findRig(name)) return rig->id;
  return addRig(name);
}

std::vector<Rig> RunDatabase::rigs() const {
  std::vector<Rig> out;
  Query q(impl_->cached("SELECT id, name, description FROM rigs ORDER BY id"));
  while (q.step()) out.push_back(Rig{q.int64(0), q.text(1), q.text(2)});
  return out;
}

ParameterSetId RunDatabase::addParameterSet(const ParameterSet& set) {
  if (set.name.empty()) throw std::invalid_argument("ParameterSet.name = '': must not be empty");
  {
    Query q(impl_->cached("SELECT 1 FROM rigs WHERE id = ?"));
    q.bind(1, set.rigId);
    if (!q.step()) {
      throw std::invalid_argument("ParameterSet.rigId = " + std::to_string(set.rigId) +
                                  ": no such rig");
    }
  }
  Query q(impl_->cached(
      "INSERT INTO parameter_sets(rig_id, kind, name, content, provenance, created_at) "
      "VALUES (?, ?, ?, ?, ?, ?)"));
  q.bind(1, set.rigId)
      .bind(2, toString(set.kind))
      .bind(3, set.name)
      .bind(4, set.content)
      .bind(5, set.provenance)
      .bind(6, set.createdAt.empty() ? nowIso8601() : set.createdAt)
      .run();
  return sqlite3_last_insert_rowid(impl_->db);
}

namespace {
const char* const kParameterSetColumns =
    "SELECT id, rig_id, kind, name, content, provenance, created_at FROM parameter_sets ";
ParameterSet parameterSetFromRow(const Query& q) {
  ParameterSet s;
  s.id = q.int64(0);
  s.rigId = q.int64(1);
  s.kind = parameterSetKindFromString(q.text(2));
  s.name = q.text(3);
  s.content = q.text(4);
  s.provenance = q.text(5);
  s.createdAt = q.text(6);
  return s;
}
}  // namespace

ParameterSet RunDatabase::parameterSet(ParameterSetId id) const {
  Query q(impl_->cached(std::string(kParameterSetColumns) + "WHERE id = ?"));
  q.bind(1, id);
  if (!q.step()) {
    throw std::out_of_range("parameter set " + std::to_string(id) + " does not exist");
  }
  return parameterSetFromRow(q);
}

std::vector<ParameterSet> RunDatabase::parameterSets(RigId rig,
                                                     std::optional<ParameterSetKind> kind) const {
  Query q(impl_->cached(std::string(kParameterSetColumns) +
                        "WHERE rig_id = ?1 AND (?2 IS NULL OR kind = ?2) ORDER BY id"));
  q.bind(1, rig);
  if (kind) q.bind(2, toString(*kind));
  std::vector<ParameterSet> out;
  while (q.step()) out.push_back(parameterSetFromRow(q));
  return out;
}

// --- writing runs -------------------------------------------------------------------------------

RunId RunDatabase::createRun(const RunSpec& spec, const std::vector<ChannelSpec>& channels) {
  Validator v("RunSpec");
  v.positive("sampleRateHz", spec.sampleRateHz);
  v.throwIfInvalid();
  if (!storedJsonIsParsable(spec.configJson)) {
    throw std::invalid_argument("RunSpec.configJson = '" + spec.configJson.substr(0, 80) +
                                "...': nested deeper than " + std::to_string(kMaxStoredJsonDepth) +
                                " levels");
  }
  if (!nlohmann::json::accept(spec.configJson)) {
    throw std::invalid_argument("RunSpec.configJson = '" + spec.configJson.substr(0, 80) +
                                "': must be valid JSON");
  }
  if (channels.empty() || channels[0].name != "t" || channels[0].unit != "s") {
    throw std::invalid_argument("channels[0] = '" +
                                (channels.empty() ? std::string() : channels[0].name) +
                                "': the first channel must be the time, named 't' with unit 's'");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const ChannelSpec& c = channels[i];
    const std::string where = "channels[" + std::to_string(i) + "]";
    if (c.name.empty()) throw std::invalid_argument(where + ".name = '': must not be empty");
    if (!names.insert(c.name).second) {
      throw std::invalid_argument(where + ".name = '" + c.name + "': names must be unique");
    }
    if (!(c.rateHz >= 0.0) || !std::isfinite(c.rateHz)) {
      throw std::invalid_argument(where + ".rateHz = " + std::to_string(c.rateHz) +
                                  ": must be finite and >= 0 (0: the run's rate)");
    }
  }
  for (const auto& [field, id] : {std::pair<const char*, std::optional<std::int64_t>>{
                                      "modelParametersId", spec.modelParametersId},
                                  {"calibrationId", spec.calibrationId}}) {
    if (!id) continue;
    Query q(impl_->cached("SELECT 1 FROM parameter_sets WHERE id = ?"));
    q.bind(1, *id);
    if (!q.step()) {
      throw std::invalid_argument(std::string("RunSpec.") + field + " = " + std::to_string(*id) +
                                  ": no such parameter set");
    }
  }
  if (spec.rigId) {
    Query q(impl_->cached("SELECT 1 FROM rigs WHERE id = ?"));
    q.bind(1, *spec.rigId);
    if (!q.step()) {
      throw std::invalid_argument("RunSpec.rigId = " + std::to_string(*spec.rigId) +
                                  ": no such rig");
    }
  }

  RunId run = 0;
  inTransaction(*this, impl_->db, [&] {
    {
      Query q(impl_->cached(
          "INSERT INTO runs(rig_id, model_parameters_id, calibration_id, controller, config_json, "
          "backend, software_version, source_revision, started_at, sample_rate_hz, status, notes) "
          "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, 'recording', ?)"));
      q.bind(1, spec.rigId)
          .bind(2, spec.modelParametersId)
          .bind(3, spec.calibrationId)
          .bind(4, spec.controller)
          .bind(5, spec.configJson)
          .bind(6, spec.backend)
          .bind(7, spec.softwareVersion)
          .bind(8, spec.sourceRevision)
          .bind(9, spec.startedAt.empty() ? nowIso8601() : spec.startedAt)
          .bind(10, spec.sampleRateHz)
          .bind(11, spec.notes)
          .run();
    }
    run = sqlite3_last_insert_rowid(impl_->db);
    for (std::size_t i = 0; i < channels.size(); ++i) {
      Query q(impl_->cached(
          "INSERT INTO channels(run_id, position, name, unit, rate_hz) VALUES (?, ?, ?, ?, ?)"));
      q.bind(1, run)
          .bind(2, static_cast<std::int64_t>(i))
          .bind(3, channels[i].name)
          .bind(4, channels[i].unit)
          .bind(5, channels[i].rateHz > 0.0 ? channels[i].rateHz : spec.sampleRateHz)
          .run();
    }
    for (const std::string& tag : spec.tags) {
      if (tag.empty()) throw std::invalid_argument("RunSpec.tags: a tag must not be empty");
      Query q(impl_->cached("INSERT OR IGNORE INTO run_tags(run_id, tag) VALUES (?, ?)"));
      q.bind(1, run).bind(2, tag).run();
    }
    // Taken before the commit, so no other connection can see this run 'recording' unlocked.
    if (!impl_->setLock(run, F_WRLCK)) {
      throw std::runtime_error("run database " + impl_->path + ": cannot lock new run " +
                               std::to_string(run));
    }
    impl_->lockedRuns.insert(run);
  });
  return run;
}

void RunDatabase::appendSamples(RunId run, std::uint64_t firstIndex, std::size_t count,
                                const std::vector<const double*>& columns) {
  const std::vector<std::int64_t> ids = impl_->channelIds(run);
  if (ids.empty()) impl_->requireRun(run);
  if (columns.size() != ids.size()) {
    throw std::invalid_argument("appendSamples: " + std::to_string(columns.size()) +
                                " columns given, run " + std::to_string(run) + " has " +
                                std::to_string(ids.size()) + " channels");
  }
  if (count == 0) return;
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(columns[0][i])) {
      throw std::invalid_argument("appendSamples: t[" + std::to_string(firstIndex + i) +
                                  "] = " + std::to_string(columns[0][i]) + ": must be finite");
    }
  }
  inTransaction(*this, impl_->db, [&] {
    const std::uint64_t end = impl_->storedEnd(ids[0]);
    if (firstIndex < end) {
      throw std::invalid_argument("appendSamples: firstIndex = " + std::to_string(firstIndex) +
                                  ": overlaps the " + std::to_string(end) +
                                  " samples stored already");
    }
    const std::size_t chunk = impl_->options.chunkSamples;
    Statement& insert = impl_->cached(
        "INSERT INTO chunks(channel_id, start_index, count, t_first, t_last, data) "
        "VALUES (?, ?, ?, ?, ?, ?)");
    for (std::size_t start = 0; start < count; start += chunk) {
      const std::size_t n = std::min(chunk, count - start);
      const auto [tMin, tMax] = std::minmax_element(columns[0] + start, columns[0] + start + n);
      for (std::size_t c = 0; c < ids.size(); ++c) {
        encodeLittleEndian(columns[c] + start, n, impl_->blobScratch);
        Query q(insert);
        q.bind(1, ids[c])
            .bind(2, static_cast<std::int64_t>(firstIndex + start))
            .bind(3, static_cast<std::int64_t>(n))
            .bind(4, *tMin)
            .bind(5, *tMax)
            .bindBlob(6, impl_->blobScratch.data(), impl_->blobScratch.size())
            .run();
      }
    }
  });
}

std::int64_t RunDatabase::addEvent(RunId run, const Event& event) {
  if (!std::isfinite(event.timeS)) {
    throw std::invalid_argument("Event.timeS = " + std::to_string(event.timeS) +
                                ": must be finite");
  }
  if (!storedJsonIsParsable(event.payloadJson)) {
    throw std::invalid_argument("Event.payloadJson = '" + event.payloadJson.substr(0, 80) +
                                "...': nested deeper than " + std::to_string(kMaxStoredJsonDepth) +
                                " levels");
  }
  if (!event.payloadJson.empty() && !nlohmann::json::accept(event.payloadJson)) {
    throw std::invalid_argument("Event.payloadJson = '" + event.payloadJson.substr(0, 80) +
                                "': must be valid JSON or empty");
  }
  impl_->requireRun(run);
  Query q(impl_->cached(
      "INSERT INTO events(run_id, t, kind, text, payload_json) VALUES (?, ?, ?, ?, ?)"));
  q.bind(1, run)
      .bind(2, event.timeS)
      .bind(3, toString(event.kind))
      .bind(4, event.text)
      .bind(5, event.payloadJson)
      .run();
  return sqlite3_last_insert_rowid(impl_->db);
}

void RunDatabase::finishRun(RunId run, const RunOutcome& outcome) {
  if (outcome.status == RunStatus::Recording) {
    throw std::invalid_argument("RunOutcome.status = 'recording': a finished run needs an outcome");
  }
  impl_->requireRun(run);
  Query q(impl_->cached(
      "UPDATE runs SET status = ?, trip_reason = ?, statistics_json = ?, ended_at = ? "
      "WHERE id = ?"));
  q.bind(1, toString(outcome.status))
      .bind(2, outcome.tripReason)
      .bind(3, outcome.statistics.toJson())
      .bind(4, outcome.endedAt.empty() ? nowIso8601() : outcome.endedAt)
      .bind(5, run)
      .run();
  if (impl_->lockedRuns.erase(run) > 0) impl_->setLock(run, F_UNLCK);
}

// --- editing
// --------------------------------------------------------------------------------------

void RunDatabase::setNotes(RunId run, const std::string& notes) {
  impl_->requireRun(run);
  Query q(impl_->cached("UPDATE runs SET notes = ? WHERE id = ?"));
  q.bind(1, notes).bind(2, run).run();
}

void RunDatabase::addTag(RunId run, const std::string& tag) {
  if (tag.empty()) throw std::invalid_argument("tag = '': must not be empty");
  impl_->requireRun(run);
  Query q(impl_->cached("INSERT OR IGNORE INTO run_tags(run_id, tag) VALUES (?, ?)"));
  q.bind(1, run).bind(2, tag).run();
}

void RunDatabase::removeTag(RunId run, const std::string& tag) {
  Query q(impl_->cached("DELETE FROM run_tags WHERE run_id = ? AND tag = ?"));
  q.bind(1, run).bind(2, tag).run();
}

std::int64_t RunDatabase::annotate(RunId run, double timeS, const std::string& text) {
  Event e;
  e.timeS = timeS;
  e.kind = EventKind::Annotation;
  e.text = text;
  return addEvent(run, e);
}

void RunDatabase::deleteRun(RunId run) {
  impl_->requireRun(run);
  // A run being recorded is refused: deleting it would lose every sample the recorder still
  // writes. Its recorder holds the run's byte of the recording lock (here or in another process).
  bool recording = false;
  {
    Query q(impl_->cached("SELECT status = 'recording' FROM runs WHERE id = ?"));
    q.bind(1, run);
    recording = q.step() && q.int64(0) != 0;
  }
  // The connection that records it (it holds the lock) may drop its own run.
  if (recording && impl_->lockedRuns.count(run) == 0) {
    if (!impl_->setLock(run, F_WRLCK)) {
      throw std::runtime_error("run " + std::to_string(run) +
                               " is being recorded; stop the run before deleting it");
    }
    impl_->setLock(run, F_UNLCK);  // its recorder is gone: a stale 'recording' run may go
  }
  inTransaction(*this, impl_->db, [&] {
    Query q(impl_->cached("DELETE FROM runs WHERE id = ?"));
    q.bind(1, run).run();
  });
  if (impl_->lockedRuns.erase(run) > 0) impl_->setLock(run, F_UNLCK);
}

// --- reading ------------------------------------------------------------------------------------

namespace {
const char* const kRunColumns =
    "SELECT r.id, r.rig_id, r.model_parameters_id, r.calibration_id, r.controller, "
    "r.config_json, r.backend, r.software_version, r.started_at, r.ended_at, r.sample_rate_hz, "
    "r.status, r.trip_reason, r.statistics_json, r.notes, COALESCE(g.name, ''), "
    "(SELECT COALESCE(SUM(c.count), 0) FROM chunks c JOIN channels ch ON c.channel_id = ch.id "
    " WHERE ch.run_id = r.id AND ch.position = 0), r.source_revision "
    "FROM runs r LEFT JOIN rigs g ON g.id = r.rig_id ";

RunInfo runFromRow(const Query& q) {
  RunInfo r;
  r.id = q.int64(0);
  r.spec.rigId = q.optionalInt64(1);
  r.spec.modelParametersId = q.optionalInt64(2);
  r.spec.calibrationId = q.optionalInt64(3);
  r.spec.controller = q.text(4);
  r.spec.configJson = q.text(5);
  r.spec.backend = q.text(6);
  r.spec.softwareVersion = q.text(7);
  r.spec.startedAt = q.text(8);
  r.endedAt = q.text(9);
  r.spec.sampleRateHz = q.real(10);
  r.status = runStatusFromString(q.text(11));
  r.tripReason = q.text(12);
  r.statistics = RunStatistics::fromJson(q.text(13));
  r.spec.notes = q.text(14);
  r.rigName = q.text(15);
  r.sampleCount = static_cast<std::uint64_t>(q.int64(16));
  r.spec.sourceRevision = q.text(17);
  return r;
}
}  // namespace

RunInfo RunDatabase::run(RunId id) const {
  RunInfo r;
  {
    Query q(impl_->cached(std::string(kRunColumns) + "WHERE r.id = ?"));
    q.bind(1, id);
    if (!q.step()) throw std::out_of_range("run " + std::to_string(id) + " does not exist");
    r = runFromRow(q);
  }
  Query q(impl_->cached("SELECT tag FROM run_tags WHERE run_id = ? ORDER BY tag"));
  q.bind(1, id);
  while (q.step()) r.spec.tags.push_back(q.text(0));
  return r;
}

std::vector<RunInfo> RunDatabase::findRuns(const RunFilter& filter) const {
  // The SQL is assembled from fixed fragments only; every value is a bound parameter.
  std::string sql = std::string(kRunColumns) + "WHERE 1 = 1";
  std::vector<std::function<void(Query&, int)>> binders;
  auto add = [&](const char* clause, auto value) {
    sql += clause;
    binders.push_back([value](Query& q, int i) { q.bind(i, value); });
  };
  if (filter.startedFrom) add(" AND r.started_at >= ?", *filter.startedFrom);
  if (filter.startedTo) add(" AND r.started_at < ?", *filter.startedTo);
  if (filter.rigId) add(" AND r.rig_id = ?", *filter.rigId);
  if (filter.rigName) add(" AND g.name = ?", *filter.rigName);
  if (filter.controller) add(" AND r.controller = ?", *filter.controller);
  if (filter.status) add(" AND r.status = ?", std::string(toString(*filter.status)));
  for (const std::string& tag : filter.tags) {
    add(" AND EXISTS (SELECT 1 FROM run_tags t WHERE t.run_id = r.id AND t.tag = ?)", tag);
  }
  // instr() matches literally: '%', '_' and quotes in the text have no special meaning.
  if (filter.notesContain) add(" AND instr(lower(r.notes), lower(?)) > 0", *filter.notesContain);
  sql += " ORDER BY r.started_at DESC, r.id DESC";
  if (filter.limit > 0) add(" LIMIT ?", static_cast<std::int64_t>(filter.limit));

  std::vector<RunInfo> out;
  {
    Statement s(impl_->db, impl_->path, sql, false);
    Query q(s);
    for (std::size_t i = 0; i < binders.size(); ++i) binders[i](q, static_cast<int>(i + 1));
    while (q.step()) out.push_back(runFromRow(q));
  }
  for (RunInfo& r : out) {
    Query q(impl_->cached("SELECT tag FROM run_tags WHERE run_id = ? ORDER BY tag"));
    q.bind(1, r.id);
    while (q.step()) r.spec.tags.push_back(q.text(0));
  }
  return out;
}

std::vector<ChannelSpec> RunDatabase::channels(RunId run) const {
  std::vector<ChannelSpec> out;
  {
    Query q(impl_->cached(
        "SELECT name, unit, rate_hz FROM channels WHERE run_id = ? ORDER BY position"));
    q.bind(1, run);
    while (q.step()) out.push_back(ChannelSpec{q.text(0), q.text(1), q.real(2)});
  }
  if (out.empty()) impl_->requireRun(run);
  return out;
}

std::vector<double> RunDatabase::readChannel(RunId run, const std::string& channel) const {
  const std::int64_t id = impl_->channelId(run, channel);
  return impl_->readRange(id, 0, impl_->storedEnd(id));
}

std::vector<double> RunDatabase::readChannel(RunId run, const std::string& channel,
                                             std::uint64_t firstIndex, std::uint64_t count) const {
  return impl_->readRange(impl_->channelId(run, channel), firstIndex, count);
}

DecimatedChannel RunDatabase::readDecimated(RunId run, const std::string& channel, double fromS,
                                            double toS, std::size_t buckets) const {
  if (buckets < 1 || !std::isfinite(fromS) || !std::isfinite(toS) || !(fromS < toS)) {
    std::ostringstream m;
    m << "readDecimated: buckets = " << buckets << ", fromS = " << fromS << ", toS = " << toS
      << ": need buckets >= 1 and finite fromS < toS";
    throw std::invalid_argument(m.str());
  }
  const std::int64_t valueId = impl_->channelId(run, channel);
  const std::int64_t timeId = impl_->channelIds(run).at(0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DecimatedChannel out;
  out.widthS = (toS - fromS) / static_cast<double>(buckets);
  out.bucketStartS.resize(buckets);
  for (std::size_t b = 0; b < buckets; ++b) {
    out.bucketStartS[b] = fromS + out.widthS * static_cast<double>(b);
  }
  out.min.assign(buckets, nan);
  out.max.assign(buckets, nan);
  out.count.assign(buckets, 0);

  // The time chunks that overlap [fromS, toS) give the sample indices; then only the value chunks
  // over those indices are read.
  std::vector<std::pair<std::uint64_t, double>> inRange;
  {
    Query q(impl_->cached(
        "SELECT start_index, count, data FROM chunks WHERE channel_id = ? AND t_last >= ? AND "
        "t_first < ? ORDER BY start_index"));
    q.bind(1, timeId).bind(2, fromS).bind(3, toS);
    std::vector<double> times;
    while (q.step()) {
      const auto start = static_cast<std::uint64_t>(q.int64(0));
      const auto n = static_cast<std::size_t>(q.int64(1));
      std::size_t bytes = 0;
      const unsigned char* data = q.blob(2, &bytes);
      if (bytes != n * 8) throw std::runtime_error("run database " + impl_->path + ": bad chunk");
      times.resize(n);
      decodeLittleEndian(data, n, times.data());
      for (std::size_t i = 0; i < n; ++i) {
        if (times[i] >= fromS && times[i] < toS) inRange.emplace_back(start + i, times[i]);
      }
    }
  }
  if (inRange.empty()) return out;
  const std::uint64_t first = inRange.front().first;
  const std::uint64_t last = inRange.back().first;
  const std::vector<double> values = impl_->readRange(valueId, first, last - first + 1);
  for (const auto& [index, t] : inRange) {
    auto b = static_cast<std::size_t>((t - fromS) / out.widthS);
    b = std::min(b, buckets - 1);
    ++out.count[b];
    const std::uint64_t k = index - first;
    if (k >= values.size() || std::isnan(values[k])) continue;
    const double v = values[k];
    if (std::isnan(out.min[b]) || v < out.min[b]) out.min[b] = v;
    if (std::isnan(out.max[b]) || v > out.max[b]) out.max[b] = v;
  }
  return out;
}

std::vector<Event> RunDatabase::events(RunId run) const {
  impl_->requireRun(run);
  std::vector<Event> out;
  Query q(impl_->cached(
      "SELECT id, t, kind, text, payload_json FROM events WHERE run_id = ? ORDER BY t, id"));
  q.bind(1, run);
  while (q.step()) {
    Event e;
    e.id = q.int64(0);
    e.timeS = q.real(1);
    e.kind = eventKindFromString(q.text(2));
    e.text = q.text(3);
    e.payloadJson = q.text(4);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace rigbench::db
