#include "db/rigLogTransfer.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace rigbench::db {

namespace {
std::string textOf(const nlohmann::json& value) {
  return value.is_string() ? value.get<std::string>() : value.dump();
}
}  // namespace

RigLogImportResult importRigLog(RunDatabase& db, const RigLog& log,
                                const RigLogImportOptions& options) {
  const double rate = log.sampleRateHz();
  if (log.columns.size() != log.columnNames.size()) {
    throw std::invalid_argument("RigLog: " + std::to_string(log.columnNames.size()) +
                                " column names but " + std::to_string(log.columns.size()) +
                                " columns");
  }
  std::size_t timeColumn = log.columnNames.size();
  for (std::size_t c = 0; c < log.columnNames.size(); ++c) {
    if (log.columns[c].size() != log.rowCount()) {
      throw std::invalid_argument("RigLog.columns[" + std::to_string(c) + "] (" +
                                  log.columnNames[c] + ") has " +
                                  std::to_string(log.columns[c].size()) + " rows, column 0 has " +
                                  std::to_string(log.rowCount()));
    }
    if (log.columnNames[c] == "t") timeColumn = c;
  }
  if (timeColumn == log.columnNames.size()) {
    throw std::invalid_argument("RigLog.columnNames: the time column 't' is missing");
  }

  // Channel 0 is the time; the others keep their file order.
  std::vector<ChannelSpec> channels{{"t", "s", rate}};
  std::vector<const double*> columns{log.columns[timeColumn].data()};
  for (std::size_t c = 0; c < log.columnNames.size(); ++c) {
    if (c == timeColumn) continue;
    channels.push_back({log.columnNames[c], rigLogColumnUnit(log.columnNames[c]), rate});
    columns.push_back(log.columns[c].data());
  }

  nlohmann::json config = nlohmann::json::object();
  for (const auto& [key, value] : log.metadata) {
    if (key != "format") config[key] = value;
  }
  RunSpec spec;
  spec.sampleRateHz = rate;
  spec.configJson = config.dump();
  spec.backend = options.backend;
  spec.tags = options.tags;
  // Provenance: what the file says it was written by, else who imported it (never empty: an
  // empty revision would look like a run of unknown origin recorded here).
  spec.softwareVersion = options.softwareVersion;
  if (auto it = log.metadata.find("software_version"); it != log.metadata.end()) {
    spec.softwareVersion = textOf(it->second);
  }
  spec.sourceRevision = options.sourceRevision.empty() ? "imported" : options.sourceRevision;
  if (auto it = log.metadata.find("source_revision"); it != log.metadata.end()) {
    spec.sourceRevision = textOf(it->second);
  }
  if (auto it = log.metadata.find("controller"); it != log.metadata.end()) {
    spec.controller = textOf(it->second);
  }
  if (auto it = log.metadata.find("notes"); it != log.metadata.end()) {
    spec.notes = textOf(it->second);
  }
  if (auto it = log.metadata.find("started_at"); it != log.metadata.end()) {
    spec.startedAt = textOf(it->second);
  }

  // A run that did not complete says so (`status`, `trip_reason`, as export writes them);
  // without the key the log is a completed run. Checked before the database is touched.
  RunOutcome outcome;
  outcome.status = RunStatus::Completed;
  if (auto it = log.metadata.find("status"); it != log.metadata.end()) {
    const std::string text = textOf(it->second);
    try {
      outcome.status = runStatusFromString(text);
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument("rig log metadata status = '" + text +
                                  "': must be one of completed, aborted, tripped, interrupted, "
                                  "refused");
    }
    if (outcome.status == RunStatus::Recording) {
      throw std::invalid_argument(
          "rig log metadata status = 'recording': an imported run has ended; use completed, "
          "aborted, tripped, interrupted or refused");
    }
  }
  if (auto it = log.metadata.find("trip_reason"); it != log.metadata.end()) {
    outcome.tripReason = textOf(it->second);
  }

  RigLogImportResult result;
  result.rows = log.rowCount();
  result.timing = log.timing;
  result.warnings = log.warnings;
  RunDatabase::Transaction tx(db, RunDatabase::Journal::RollbackForBulkAppend);
  if (auto it = log.metadata.find("rig"); it != log.metadata.end()) {
    spec.rigId = db.findOrAddRig(textOf(it->second));
  }
  result.run = db.createRun(spec, channels);
  db.appendSamples(result.run, 0, log.rowCount(), columns);
  db.finishRun(result.run, outcome);
  tx.commit();
  return result;
}

RigLogImportResult importRigLogFile(RunDatabase& db, const std::string& path,
                                    const RigLogImportOptions& options) {
  const RigLog log = readRigLogFile(path);
  return importRigLog(db, log, options);
}

RigLog exportRigLog(const RunDatabase& db, RunId runId, const Progress& progress) {
  const RunInfo run = db.run(runId);
  RigLog log;
  const nlohmann::json config = storedJsonIsParsable(run.spec.configJson)
                                    ? nlohmann::json::parse(run.spec.configJson, nullptr, false)
                                    : nlohmann::json(nlohmann::json::value_t::discarded);
  if (config.is_object()) {
    for (const auto& [key, value] : config.items()) log.metadata[key] = value;
  } else if (!config.is_discarded()) {
    log.metadata["config"] = config;
  }
  log.metadata["format"] = kRigLogFormat;
  log.metadata["sample_rate_hz"] = run.spec.sampleRateHz;
  // The run's own fields win over the configuration; the configuration's value is kept when it
  // says the same thing (so a number stays a number).
  auto put = [&](const char* key, const std::string& text) {
    const auto it = log.metadata.find(key);
    if (text.empty()) {
      if (it != log.metadata.end() && textOf(it->second).empty()) log.metadata.erase(it);
      return;
    }
    if (it == log.metadata.end() || textOf(it->second) != text) log.metadata[key] = text;
  };
  put("rig", run.rigName);
  put("controller", run.spec.controller);
  put("started_at", run.spec.startedAt);
  put("notes", run.spec.notes);
  // How the run ended, unless it completed (a log without `status` is a completed run).
  if (run.status != RunStatus::Completed) {
    put("status", toString(run.status));
    put("trip_reason", run.tripReason);
  }
  if (config.is_object() && config.contains("sample_rate_hz") &&
      config["sample_rate_hz"].is_number() &&
      config["sample_rate_hz"].get<double>() == run.spec.sampleRateHz) {
    log.metadata["sample_rate_hz"] = config["sample_rate_hz"];  // 1000 stays 1000, not 1000.0
  }

  const std::vector<ChannelSpec> channels = db.channels(runId);
  for (std::size_t c = 0; c < channels.size(); ++c) {
    reportProgress(progress, static_cast<double>(c) / static_cast<double>(channels.size()),
                   "rig-log export");
    log.columnNames.push_back(channels[c].name);
    log.columns.push_back(db.readChannel(runId, channels[c].name));
  }
  reportProgress(progress, 1.0, "rig-log export");
  const std::size_t rows = log.rowCount();
  for (const std::string& required : rigLogRequiredColumns()) {
    if (log.column(required) == nullptr) {
      log.columnNames.push_back(required);
      log.columns.emplace_back(rows, std::numeric_limits<double>::quiet_NaN());
    }
  }
  // Chunks of channels are written together, but guard against a channel shorter than t.
  for (auto& column : log.columns) column.resize(rows, std::numeric_limits<double>::quiet_NaN());
  return log;
}

void exportRigLogFile(const RunDatabase& db, RunId run, const std::string& path,
                      const Progress& progress) {
  const auto half = [&progress](double offset) -> Progress {
    if (!progress) return {};
    return [&progress, offset](double f) { return progress(offset + 0.5 * f); };
  };
  const RigLog log = exportRigLog(db, run, half(0.0));
  const std::string part = path + ".part";
  try {
    writeRigLogFile(log, part, half(0.5));
  } catch (...) {
    std::remove(part.c_str());
    throw;
  }
  if (std::rename(part.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(part.c_str());
    throw std::runtime_error("rig log " + path + ": cannot rename " + part + " (" + reason + ")");
  }
}

}  // namespace rigbench::db
