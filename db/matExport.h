#pragma once
/// @file matExport.h
/// MATLAB export of a stored run with matio: one .mat file per run, readable by MATLAB and Octave.
///
/// The file holds one variable (default name `run`), a 1x1 struct:
///   run.time        N x 1 double, s (channel "t")
///   run.channels    struct, one N x 1 double field per other channel (NaN: not recorded)
///   run.units       struct of strings, one field per channel including "t"
///   run.config_json the experiment configuration, JSON text
///   run.config      the same configuration as nested structs (objects -> structs, numeric
///                   arrays -> row vectors, other arrays -> cells, strings -> char, booleans ->
///                   logical, null -> [])
///   run.info        struct: id, rig, controller, backend, software_version, started_at,
///                   ended_at, status, trip_reason, notes, tags (cell), sample_rate_hz,
///                   statistics (struct of doubles)
///   run.events      struct: t (K x 1 double, s), kind and text (K x 1 cells of strings)
/// Channel and key names that are not MATLAB identifiers are mapped by matFieldName().
/// MAT 5 files are written uncompressed: matio 1.5.23 does not read back its own zlib-compressed
/// nested structs (fields after the first nested struct come back empty).

#include <string>

#include "db/progress.h"
#include "db/runDatabase.h"

namespace rigbench::db {

/// Settings of a MAT export.
struct MatExportOptions {
  bool mat73 = false;                ///< MAT 7.3 (HDF5) instead of MAT 5
  std::string variableName = "run";  ///< name of the struct variable (a MATLAB identifier)
};

/// A MATLAB identifier for `name`: characters other than letters, digits and '_' become '_', a
/// leading non-letter gets an "x" prefix, and the result is cut to 63 characters.
std::string matFieldName(const std::string& name);

/// Writes one run to `path` (overwritten).
/// @throws std::out_of_range for an unknown run; std::invalid_argument for a bad variable
///   name; std::runtime_error when matio cannot create or write the file.
/// `progress` (may be empty) sees the fraction of channels read; returning false stops with
/// Cancelled before the file is created (so nothing is left behind).
void exportRunMat(const RunDatabase& db, RunId run, const std::string& path,
                  const MatExportOptions& options = {}, const Progress& progress = {});

}  // namespace rigbench::db
