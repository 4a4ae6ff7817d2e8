#pragma once
/// @file runDatabase.h
/// The experiment database: one SQLite file holding rigs, parameter sets, runs, their channels,
/// samples and events. See docs/database.md for the schema and the reasons behind it.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "db/runTypes.h"

namespace rigbench::db {

/// The default database file: $XDG_DATA_HOME/rigbench/runs.db, or
/// $HOME/.local/share/rigbench/runs.db when XDG_DATA_HOME is unset or empty. Creates the
/// directory when `createDirectory` is true.
/// @throws std::runtime_error when neither variable is set or the directory cannot be created.
std::string defaultDatabasePath(bool createDirectory = true);

/// How a RunDatabase opens its file.
struct DatabaseOptions {
  bool readOnly = false;            ///< open without writing (no migration, no recovery)
  int busyTimeoutMs = 5000;         ///< how long a statement waits for another connection's lock
  std::size_t chunkSamples = 1000;  ///< samples per stored chunk (>= 1), see docs/database.md
  bool synchronousFull = true;      ///< fsync the WAL at every commit (survives power loss)
  /// Before anything is written, run SQLite's `PRAGMA quick_check` (reads the whole file: 0.28 s
  /// for 64 MB, a 10-minute run of 13 channels at 1 kHz, warm cache) and refuse a damaged file:
  /// SQLite notices damaged pages only when a statement reads them, so writes into a damaged
  /// file otherwise succeed. For the command line's writing commands (annotate, delete, import).
  bool checkIntegrity = false;

  bool isValid(std::string* error) const;
};

/// Owner of one connection to a run database file.
///
/// Opening a file: refuses, without writing to it, a file that is not a run database (another
/// program's SQLite file, or not SQLite) and, with DatabaseOptions::checkIntegrity, a damaged
/// one; then sets WAL mode, foreign keys and the busy timeout; creates the schema in an
/// empty file, upgrades an older schema in place (PRAGMA user_version, ordered migrations, one
/// transaction) and refuses a file written by a newer program. Then every run still marked
/// `recording` whose recorder is gone (its process died or its RunDatabase was destroyed before
/// finishRun) is marked `interrupted`; see recoveredRuns().
///
/// A run is being recorded while some RunDatabase holds its recording lock (an open-file-
/// description lock on a byte of the file `<path>-recording.lock`, released by the kernel when
/// the process dies). createRun() takes the lock and finishRun() releases it.
///
/// Every query uses bound parameters; user text never becomes SQL. Not thread-safe: use one
/// RunDatabase per thread (several may be open on the same file, in one or several processes;
/// readers see committed data while another connection records). Not copyable or movable: it owns
/// the connection and its prepared statements. Errors from SQLite throw std::runtime_error with
/// SQLite's message and the file's path; invalid arguments throw std::invalid_argument; unknown
/// ids throw std::out_of_range. None of these methods is real-time safe.
class RunDatabase {
 public:
  /// Schema version written by this program (PRAGMA user_version).
  static constexpr int kSchemaVersion = 5;

  /// Opens (creating if needed) the database file at `path` (":memory:" for a private in-memory
  /// database).
  /// @throws std::invalid_argument for invalid options.
  /// @throws std::runtime_error when the file cannot be opened, is not a run database, is from a
  ///   newer schema version, or (read-only) needs an upgrade.
  explicit RunDatabase(const std::string& path, const DatabaseOptions& options = {});
  ~RunDatabase();
  RunDatabase(const RunDatabase&) = delete;
  RunDatabase& operator=(const RunDatabase&) = delete;
  RunDatabase(RunDatabase&&) = delete;
  RunDatabase& operator=(RunDatabase&&) = delete;

  const std::string& path() const;
  const DatabaseOptions& options() const;
  /// The schema version of the open file (kSchemaVersion once opened read-write).
  int schemaVersion() const;
  /// Runs this open found left `recording` by a dead recorder and marked `interrupted`.
  const std::vector<RunId>& recoveredRuns() const;

  /// How a transaction journals its writes.
  enum class Journal {
    Wal,  ///< the file's write-ahead log (every page written twice: log, then checkpoint)
    /// For a transaction that mostly appends (an import): the file switches to a rollback
    /// journal for the transaction and back to WAL after it, so that appended pages are written
    /// once and only the few pages it changes are journaled. Crash safety is the same (a killed
    /// transaction leaves a hot journal that the next open rolls back). Where another connection
    /// has the file open the switch is refused and the transaction uses the WAL; while it runs,
    /// other connections wait for it (their busy timeout) instead of reading the old state.
    RollbackForBulkAppend,
  };

  /// RAII transaction: BEGIN IMMEDIATE at construction, ROLLBACK at destruction unless commit()
  /// was called. Transactions do not nest.
  class Transaction {
   public:
    explicit Transaction(RunDatabase& db, Journal journal = Journal::Wal);
    ~Transaction();
    Transaction(const Transaction&) = delete;
    Transaction& operator=(const Transaction&) = delete;
    void commit();
    /// True when the transaction runs with a rollback journal (RollbackForBulkAppend granted).
    bool rollbackJournal() const { return switched_; }

   private:
    void restoreWal();
    RunDatabase& db_;
    bool done_ = false;
    bool switched_ = false;
  };

  // --- rigs and parameter sets ---------------------------------------------------------------
  /// Adds a rig. @throws std::invalid_argument for an empty or already used name.
  RigId addRig(const std::string& name, const std::string& description = "");
  /// The rig with this exact name, if any.
  std::optional<Rig> findRig(const std::string& name) const;
  /// The id of the rig with this name, adding it when absent.
  RigId findOrAddRig(const std::string& name);
  std::vector<Rig> rigs() const;
  /// Adds a parameter set (createdAt defaults to now). @throws std::invalid_argument for an
  /// unknown rig or an empty name.
  ParameterSetId addParameterSet(const ParameterSet& set);
  /// @throws std::out_of_range for an unknown id.
  ParameterSet parameterSet(ParameterSetId id) const;
  /// The sets of one rig, oldest first, optionally of one kind.
  std::vector<ParameterSet> parameterSets(RigId rig,
                                          std::optional<ParameterSetKind> kind = {}) const;

  // --- writing runs ----------------------------------------------------------------------------
  /// Creates a run in status `recording` with its channels and takes its recording lock.
  /// Channel 0 must be the time, named "t" with unit "s"; channel names must be unique and
  /// non-empty; spec.sampleRateHz > 0; spec.configJson must be valid JSON.
  /// @throws std::invalid_argument naming the field, the value and the rule.
  RunId createRun(const RunSpec& spec, const std::vector<ChannelSpec>& channels);
  /// Stores `count` samples of every channel, starting at sample index `firstIndex`;
  /// columns[c] points to the `count` values of channel c (NaN: not recorded). Samples are split
  /// into chunks of at most options().chunkSamples. Runs inside the caller's transaction if one
  /// is open, else in its own.
  /// @throws std::invalid_argument when columns.size() differs from the run's channel count or
  ///   the samples overlap stored ones.
  void appendSamples(RunId run, std::uint64_t firstIndex, std::size_t count,
                     const std::vector<const double*>& columns);
  /// Adds an event to a run; returns its id. @throws std::invalid_argument for a non-finite time
  /// or invalid payload JSON; std::out_of_range for an unknown run.
  std::int64_t addEvent(RunId run, const Event& event);
  /// Records how a run ended and releases its recording lock.
  /// @throws std::invalid_argument when outcome.status is Recording.
  void finishRun(RunId run, const RunOutcome& outcome);

  // --- editing runs (CLI/GUI) -----------------------------------------------------------------
  void setNotes(RunId run, const std::string& notes);
  void addTag(RunId run, const std::string& tag);
  void removeTag(RunId run, const std::string& tag);
  /// An operator's annotation at `timeS` seconds into the run; returns the event id.
  std::int64_t annotate(RunId run, double timeS, const std::string& text);
  /// Deletes a run with its channels, samples, events and tags.
  /// @throws std::out_of_range for an unknown run.
  void deleteRun(RunId run);

  // --- reading ---------------------------------------------------------------------------------
  /// @throws std::out_of_range ("run 12 does not exist") for an unknown id.
  RunInfo run(RunId id) const;
  /// Runs matching every set field of the filter, newest first.
  std::vector<RunInfo> findRuns(const RunFilter& filter = {}) const;
  /// The channels of a run in their stored order (channel 0 is "t").
  std::vector<ChannelSpec> channels(RunId run) const;
  /// All samples of one channel; gaps (never written) read as NaN.
  /// @throws std::out_of_range for an unknown run or channel.
  std::vector<double> readChannel(RunId run, const std::string& channel) const;
  /// Samples [firstIndex, firstIndex + count) of one channel (clipped to what is stored).
  std::vector<double> readChannel(RunId run, const std::string& channel, std::uint64_t firstIndex,
                                  std::uint64_t count) const;
  /// Min/max per bucket of `buckets` equal buckets over [fromS, toS) of run time. Unrecorded
  /// (NaN) samples are skipped. Only the chunks that overlap the range are read.
  /// @throws std::invalid_argument unless buckets >= 1 and fromS < toS (both finite).
  DecimatedChannel readDecimated(RunId run, const std::string& channel, double fromS, double toS,
                                 std::size_t buckets) const;
  /// Events of a run in time order.
  std::vector<Event> events(RunId run) const;

  /// Impl is public so the helpers in runDatabase.cpp can name it; it is defined only there.
  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigbench::db
