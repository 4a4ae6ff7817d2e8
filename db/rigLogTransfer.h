#pragma once
/// @file rigLogTransfer.h
/// Moving runs between the run database and rig-log CSV v1 files.
///
/// Mapping (see docs/database.md): the file's metadata without "format" becomes the run's
/// configuration JSON object; "rig" (a rig of that name, added when new), "controller", "notes"
/// and "started_at" also fill the run's own fields; each column becomes a channel ("t" first,
/// units from the format's column table). Export reverses it: format, sample_rate_hz, rig,
/// controller, started_at and notes come from the run's fields, the other metadata from the
/// members of its configuration object (a configuration that is not an object is written as the
/// key "config"); required columns the run lacks are written empty ("not recorded").

#include <cstddef>
#include <string>
#include <vector>

#include "db/progress.h"
#include "db/rigLogCsv.h"
#include "db/runDatabase.h"

namespace rigbench::db {

/// Settings of an import.
struct RigLogImportOptions {
  std::string backend = "import";  ///< RunSpec::backend of the new run
  /// RunSpec::softwareVersion of the new run, unless the file's `software_version` says one.
  std::string softwareVersion;
  /// RunSpec::sourceRevision of the new run, unless the file's `source_revision` says one: who
  /// imported it (e.g. "imported by rigbench 0.1.0 d239e4b"); empty: "imported".
  std::string sourceRevision;
  std::vector<std::string> tags;  ///< tags of the new run
};

/// What an import did.
struct RigLogImportResult {
  RunId run = 0;
  std::size_t rows = 0;
  RigLogTiming timing;                ///< intervals off the nominal rate (reported, not an error)
  std::vector<std::string> warnings;  ///< RigLog::warnings of the file (accepted, but worth a look)
};

/// Stores a parsed rig log as a new, completed run, in one transaction: on any error nothing is
/// written and the database is exactly as before.
/// @throws std::invalid_argument when the log is inconsistent (column lengths, no "t" column,
///   bad sample rate); std::runtime_error from SQLite.
RigLogImportResult importRigLog(RunDatabase& db, const RigLog& log,
                                const RigLogImportOptions& options = {});
/// Parses and imports one file (parse first: a refused file never touches the database).
/// @throws RigLogError (line, column, rule) for a file that breaks the format; as importRigLog.
RigLogImportResult importRigLogFile(RunDatabase& db, const std::string& path,
                                    const RigLogImportOptions& options = {});

/// The rig log of a stored run (all samples, metadata as described above). `progress` sees the
/// fraction of channels read.
/// @throws std::out_of_range for an unknown run; Cancelled when `progress` returns false.
RigLog exportRigLog(const RunDatabase& db, RunId run, const Progress& progress = {});
/// Writes exportRigLog(db, run) to a file: first to `path`.part, renamed to `path` when complete,
/// so a cancelled or failed export leaves no partial file (and an existing `path` untouched).
/// `progress` sees reading as the first half and writing as the second.
/// @throws std::runtime_error when it cannot be written; Cancelled when `progress` returns false.
void exportRigLogFile(const RunDatabase& db, RunId run, const std::string& path,
                      const Progress& progress = {});

}  // namespace rigbench::db
