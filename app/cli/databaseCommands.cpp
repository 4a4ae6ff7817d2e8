#include "app/cli/databaseCommands.h"

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "app/cli/commandSupport.h"
#include "app/cli/optionChecks.h"
#include "app/cli/textFormat.h"
#include "app/session/softwareVersion.h"
#include "db/calibrationStore.h"
#include "db/matExport.h"
#include "db/rigLogCsv.h"
#include "db/rigLogTransfer.h"
#include "db/runDatabase.h"

namespace rigbench::cli {

namespace {

using nlohmann::json;

struct DbOption {
  std::string path;
};

// Opens the database, creating its folder on first use. A command that writes checks the file
// first (a damaged file takes writes without a word from SQLite).
std::unique_ptr<db::RunDatabase> openDatabase(const std::string& requested, bool writing = false) {
  const std::string path = preparedDatabasePath(requested);
  db::DatabaseOptions options;
  options.checkIntegrity = writing;
  auto database = std::make_unique<db::RunDatabase>(path, options);
  for (db::RunId id : database->recoveredRuns()) {
    std::cerr << "note: run " << id << " was left recording by a program that died; marked "
              << "interrupted\n";
  }
  return database;
}

// Runs a command body (a rig-log CSV error is bad input).
template <typename Body>
int guarded(const char* command, Body body) {
  return guardedCommand<db::RigLogError, kBadInput>(command, body);
}

// The database's own JSON form of a run (db::runInfoToJson), so scripts see one schema.
json runJson(const db::RunInfo& r) { return json::parse(db::runInfoToJson(r)); }

std::string joined(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ",") + s;
  return out;
}

void addDbOption(CLI::App* cmd, DbOption& option) {
  cmd->add_option("--db", option.path,
                  "Run database (default: " + db::defaultDatabasePath(false) + ")")
      ->check(nonEmptyPath());
}

// -- list --------------------------------------------------------------------------------------
struct ListOptions {
  DbOption db;
  std::string from, to, rig, controller, outcome, notes;
  std::vector<std::string> tags;
  std::size_t limit = 0;
  bool json = false;
};

int runList(const ListOptions& o) {
  return guarded("list", [&] {
    // A time that is not ISO 8601 would compare as text and silently match nothing (or all).
    for (const auto& [option, value] : {std::pair{"--from", &o.from}, std::pair{"--to", &o.to}}) {
      if (!value->empty() && !db::isIso8601(*value)) {
        throw std::invalid_argument(std::string(option) + " '" + *value +
                                    "': not an ISO 8601 date or time (e.g. 2026-12-01 or "
                                    "2026-12-01T14:30:00Z)");
      }
    }
    auto database = openDatabase(o.db.path);
    db::RunFilter filter;
    if (!o.from.empty()) filter.startedFrom = o.from;
    if (!o.to.empty()) filter.startedTo = o.to;
    if (!o.rig.empty()) filter.rigName = o.rig;
    if (!o.controller.empty()) filter.controller = o.controller;
    if (!o.outcome.empty()) filter.status = db::runStatusFromString(o.outcome);
    if (!o.notes.empty()) filter.notesContain = o.notes;
    filter.tags = o.tags;
    filter.limit = o.limit;
    const std::vector<db::RunInfo> runs = database->findRuns(filter);
    if (o.json) {
      json out = json::array();
      for (const auto& r : runs) out.push_back(runJson(r));
      std::cout << out.dump(2) << "\n";
      return kOk;
    }
    std::printf("%6s  %-20s  %-10s  %-11s  %9s  %-20s  %s\n", "run", "started", "controller",
                "outcome", "samples", "tags", "notes");
    for (const auto& r : runs) {
      std::printf("%6lld  %-20s  %-10s  %-11s  %9llu  %-20s  %s\n", static_cast<long long>(r.id),
                  r.spec.startedAt.substr(0, 19).c_str(), r.spec.controller.c_str(),
                  db::toString(r.status), static_cast<unsigned long long>(r.sampleCount),
                  joined(r.spec.tags).c_str(), r.spec.notes.substr(0, 40).c_str());
    }
    std::printf("%zu run(s)\n", runs.size());
    return kOk;
  });
}

// -- show --------------------------------------------------------------------------------------
struct ShowOptions {
  DbOption db;
  db::RunId run = 0;
  bool json = false;
};

int runShow(const ShowOptions& o) {
  return guarded("show", [&] {
    auto database = openDatabase(o.db.path);
    const db::RunInfo r = database->run(o.run);
    json out = runJson(r);
    json channels = json::array();
    for (const auto& c : database->channels(o.run)) {
      channels.push_back({{"name", c.name}, {"unit", c.unit}, {"rateHz", c.rateHz}});
    }
    out["channels"] = channels;
    json events = json::array();
    for (const auto& e : database->events(o.run)) {
      events.push_back({{"timeS", e.timeS}, {"kind", db::toString(e.kind)}, {"text", e.text}});
    }
    out["events"] = events;
    // Every calibration the run ran with (run_calibrations), with its kind and name.
    std::vector<db::RunCalibration> ranWith;
    {
      db::CalibrationStore store(*database);
      ranWith = store.runCalibrationDetails(o.run);
    }
    json calibrations = json::array();
    for (const db::RunCalibration& c : ranWith) {
      calibrations.push_back(
          {{"id", c.id}, {"kind", c.kind}, {"name", c.name}, {"procedure", c.procedure}});
    }
    out["calibrations"] = calibrations;
    std::string ranWithText = ranWith.empty() ? "no calibration" : "";
    for (const db::RunCalibration& c : ranWith) {
      ranWithText += (ranWithText.empty() ? "" : ", ") + std::string("calibration ") +
                     std::to_string(c.id) + " (" + (c.kind.empty() ? "?" : c.kind) +
                     (c.name.empty() ? "" : " '" + c.name + "'") + ")";
    }
    if (o.json) {
      std::cout << out.dump(2) << "\n";
      return kOk;
    }
    const auto& s = r.statistics;
    std::cout << "run " << r.id << ": " << r.spec.controller << " on " << r.spec.backend
              << (r.rigName.empty() ? "" : " (" + r.rigName + ")") << "\n"
              << "  started    " << r.spec.startedAt << "\n"
              << "  ended      " << (r.endedAt.empty() ? "-" : r.endedAt) << "\n"
              << "  outcome    " << db::toString(r.status)
              << (r.tripReason.empty() ? "" : ": " + r.tripReason) << "\n"
              << "  samples    " << r.sampleCount << " at " << formatNumber(r.spec.sampleRateHz)
              << " Hz\n"
              << "  jitter     p50 " << formatNumber(s.jitterP50S * 1e6, 4) << " us, p99 "
              << formatNumber(s.jitterP99S * 1e6, 4) << " us, p99.9 "
              << formatNumber(s.jitterP999S * 1e6, 4) << " us, max "
              << formatNumber(s.jitterMaxS * 1e6, 4) << " us\n"
              << "  overruns   " << s.overruns << ", drops " << s.drops << ", stale ticks "
              << s.staleTicks << "\n"
              << "  software   " << r.spec.softwareVersion << "\n"
              << "  revision   " << (r.spec.sourceRevision.empty() ? "-" : r.spec.sourceRevision)
              << "\n"
              << "  calibration "
              << (r.spec.calibrationId ? std::to_string(*r.spec.calibrationId) : "-") << "\n"
              << "  ran with   " << ranWithText << "\n"
              << "  tags       " << joined(r.spec.tags) << "\n"
              << "  notes      " << r.spec.notes << "\n"
              << "  channels  ";
    for (const auto& c : channels) {
      std::cout << " " << c["name"].get<std::string>() << " [" << c["unit"].get<std::string>()
                << "]";
    }
    std::cout << "\n  events     " << events.size() << "\n";
    for (const auto& e : events) {
      std::cout << "    t = " << formatNumber(e["timeS"].get<double>(), 6) << " s  "
                << e["kind"].get<std::string>() << "  " << e["text"].get<std::string>() << "\n";
    }
    std::cout << "  configuration " << out["config"].dump() << "\n";
    return kOk;
  });
}

// -- export ------------------------------------------------------------------------------------
struct ExportOptions {
  DbOption db;
  db::RunId run = 0;
  std::string format;
  std::string out;
};

int runExport(const ExportOptions& o) {
  return guarded("export", [&] {
    auto database = openDatabase(o.db.path);
    database->run(o.run);  // an unknown run is reported before any file is created
    if (o.format == "csv") {
      db::exportRigLogFile(*database, o.run, o.out);
    } else {
      db::exportRunMat(*database, o.run, o.out);
    }
    std::cout << "exported run " << o.run << " to " << o.out << " (" << o.format << ")\n";
    return kOk;
  });
}

// -- import ------------------------------------------------------------------------------------
struct ImportOptions {
  DbOption db;
  std::vector<std::string> files;
  std::vector<std::string> tags;
};

int runImport(const ImportOptions& o) {
  return guarded("import", [&] {
    auto database = openDatabase(o.db.path, true);
    db::RigLogImportOptions options;
    options.tags = o.tags;
    options.softwareVersion = "rigbench-cli import";
    options.sourceRevision = "imported by " + app::softwareVersion() + " " + app::sourceRevision();
    int status = kOk;
    for (const std::string& file : o.files) {
      try {
        const db::RigLogImportResult r = db::importRigLogFile(*database, file, options);
        std::cout << file << ": run " << r.run << ", " << r.rows << " rows";
        if (r.timing.offNominal > 0) {
          std::cout << "; " << r.timing.offNominal << " of " << r.timing.intervals
                    << " intervals more than 1 % off the nominal rate (worst "
                    << formatNumber(100.0 * r.timing.worstRelativeError, 3) << " % at line "
                    << r.timing.worstLine << ")";
        }
        std::cout << "\n";
        for (const std::string& w : r.warnings) {
          std::cerr << "rigbench-cli import: warning: " << file << ": " << w << "\n";
        }
      } catch (const db::RigLogError& e) {
        // One file's refusal leaves the database as it was and does not stop the others.
        std::cerr << "rigbench-cli import: refused " << file << ": " << e.what() << "\n";
        if (status == kOk) status = kBadInput;
      } catch (const std::invalid_argument& e) {
        std::cerr << "rigbench-cli import: refused " << file << ": " << e.what() << "\n";
        if (status == kOk) status = kBadInput;
      } catch (const std::exception& e) {
        // The database failed (a write error, a damaged file): exit 3, which outranks a refusal.
        std::cerr << "rigbench-cli import: " << file << " not imported: " << e.what() << "\n";
        status = kDatabaseError;
      }
    }
    return status;
  });
}

// -- annotate ----------------------------------------------------------------------------------
struct AnnotateOptions {
  DbOption db;
  db::RunId run = 0;
  std::string text;
  double time = 0.0;
  std::optional<std::string> notes;
  std::vector<std::string> addTags, removeTags;
};

int runAnnotate(const AnnotateOptions& o) {
  return guarded("annotate", [&] {
    if (o.text.empty() && !o.notes && o.addTags.empty() && o.removeTags.empty()) {
      throw std::invalid_argument("nothing to do: give --text, --notes, --tag or --untag");
    }
    auto database = openDatabase(o.db.path, true);
    database->run(o.run);
    if (!o.text.empty()) database->annotate(o.run, o.time, o.text);
    if (o.notes) database->setNotes(o.run, *o.notes);
    for (const auto& t : o.addTags) database->addTag(o.run, t);
    for (const auto& t : o.removeTags) database->removeTag(o.run, t);
    std::cout << "run " << o.run << " updated\n";
    return kOk;
  });
}

// -- delete ------------------------------------------------------------------------------------
struct DeleteOptions {
  DbOption db;
  db::RunId run = 0;
  bool yes = false;
};

int runDelete(const DeleteOptions& o) {
  return guarded("delete", [&] {
    auto database = openDatabase(o.db.path, true);
    const db::RunInfo r = database->run(o.run);
    if (!o.yes) {
      if (!isatty(STDIN_FILENO)) {
        std::cerr << "rigbench-cli delete: not confirmed (standard input is not a terminal; "
                     "pass --yes to delete run "
                  << o.run << ")\n";
        return kRefused;
      }
      std::cout << "Delete run " << r.id << " (" << r.spec.controller << ", " << r.spec.startedAt
                << ", " << r.sampleCount << " samples)? [y/N] " << std::flush;
      std::string answer;
      std::getline(std::cin, answer);
      if (answer != "y" && answer != "Y" && answer != "yes") {
        std::cerr << "rigbench-cli delete: not confirmed; run " << o.run << " kept\n";
        return kRefused;
      }
    }
    database->deleteRun(o.run);
    std::cout << "deleted run " << o.run << "\n";
    return kOk;
  });
}

template <typename Options, typename Runner>
void bind(CLI::App* cmd, std::shared_ptr<Options> options, Runner runner) {
  cmd->callback([options, runner]() { throw CLI::RuntimeError(runner(*options)); });
}

}  // namespace

void addDatabaseCommands(CLI::App& app) {
  {
    auto o = std::make_shared<ListOptions>();
    CLI::App* cmd = app.add_subcommand("list", "List stored runs, newest first");
    addDbOption(cmd, o->db);
    cmd->add_option("--from", o->from, "Started at or after (ISO 8601, e.g. 2026-12-01)");
    cmd->add_option("--to", o->to, "Started before (ISO 8601)");
    cmd->add_option("--rig", o->rig, "Rig name");
    cmd->add_option("--controller", o->controller, "Controller: pd, pid, hinf, ...");
    cmd->add_option("--outcome", o->outcome,
                    "recording, completed, aborted, tripped, interrupted, refused");
    cmd->add_option("--tag", o->tags, "Carries this tag (repeatable: all must match)");
    cmd->add_option("--notes-contain", o->notes, "Text in the notes (literal)");
    cmd->add_option("--limit", o->limit, "At most this many runs");
    cmd->add_flag("--json", o->json, "Machine-readable output");
    bind(cmd, o, runList);
  }
  {
    auto o = std::make_shared<ShowOptions>();
    CLI::App* cmd = app.add_subcommand("show", "Configuration, outcome and statistics of a run");
    addDbOption(cmd, o->db);
    cmd->add_option("run", o->run, "Run id")->required();
    cmd->add_flag("--json", o->json, "Machine-readable output");
    bind(cmd, o, runShow);
  }
  {
    auto o = std::make_shared<ExportOptions>();
    CLI::App* cmd = app.add_subcommand("export", "Export a run as rig-log CSV or MATLAB file");
    addDbOption(cmd, o->db);
    cmd->add_option("run", o->run, "Run id")->required();
    cmd->add_option("--format", o->format, "csv or mat")
        ->required()
        ->check(CLI::IsMember({"csv", "mat"}));
    cmd->add_option("--out", o->out, "Output file")->required();
    bind(cmd, o, runExport);
  }
  {
    auto o = std::make_shared<ImportOptions>();
    CLI::App* cmd = app.add_subcommand("import", "Import rig-log CSV files, one run each");
    addDbOption(cmd, o->db);
    cmd->add_option("files", o->files, "rig-log CSV v1 files")
        ->required()
        ->check(CLI::ExistingFile);
    cmd->add_option("--tag", o->tags, "Tag for the imported runs (repeatable)");
    bind(cmd, o, runImport);
  }
  {
    auto o = std::make_shared<AnnotateOptions>();
    CLI::App* cmd = app.add_subcommand("annotate", "Add an annotation, notes or tags to a run");
    addDbOption(cmd, o->db);
    cmd->add_option("run", o->run, "Run id")->required();
    cmd->add_option("--text", o->text, "Annotation text (an event at --time)");
    cmd->add_option("--time", o->time, "Time of the annotation, s since the start")
        ->check(CLI::NonNegativeNumber);
    cmd->add_option("--notes", o->notes, "Replace the run's notes");
    cmd->add_option("--tag", o->addTags, "Add a tag (repeatable)");
    cmd->add_option("--untag", o->removeTags, "Remove a tag (repeatable)");
    bind(cmd, o, runAnnotate);
  }
  {
    auto o = std::make_shared<DeleteOptions>();
    CLI::App* cmd = app.add_subcommand("delete", "Delete a run and its samples (asks first)");
    addDbOption(cmd, o->db);
    cmd->add_option("run", o->run, "Run id")->required();
    cmd->add_flag("--yes", o->yes, "Do not ask for confirmation");
    bind(cmd, o, runDelete);
  }
}

}  // namespace rigbench::cli
