#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "db/dbTestSupport.h"
#include "db/rigLogTransfer.h"

namespace rigbench::db {
namespace {

const std::string kData = RIGBENCH_TEST_DATA_DIR "/db/";

bool sameSample(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b));
}

/// A recorded-like run with awkward values in several channels.
RunId makeRun(RunDatabase& db) {
  RunSpec spec;
  spec.rigId = db.findOrAddRig("joint prototype");
  spec.controller = "hinf";
  spec.sampleRateHz = 500;
  spec.startedAt = "2026-12-13T20:00:00.000Z";
  spec.configJson = R"({"gains":{"kp":632,"kd":35.7},"allocation":"min_infnorm","preload_n":200})";
  spec.notes = "sweep 1-20 Hz";
  const std::vector<ChannelSpec> channels = {
      {"t", "s", 0},     {"f1_cmd", "N", 0}, {"f2_cmd", "N", 0}, {"lvdt1", "m", 0},
      {"lvdt2", "m", 0}, {"fs1", "N", 0},    {"fs2", "N", 0},    {"gamma", "rad", 0}};
  const RunId run = db.createRun(spec, channels);
  const std::size_t n = 2345;
  std::vector<std::vector<double>> columns(channels.size(), std::vector<double>(n));
  std::mt19937_64 random(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    columns[0][i] = 0.002 * static_cast<double>(i) + 1e-4 * noise(random);  // jittered clock
    for (std::size_t c = 1; c < channels.size(); ++c) {
      columns[c][i] = noise(random) * std::pow(10.0, static_cast<double>(c) - 4.0);
    }
    if (i % 97 == 0) columns[7][i] = std::numeric_limits<double>::quiet_NaN();
  }
  std::vector<const double*> pointers;
  for (const auto& c : columns) pointers.push_back(c.data());
  db.appendSamples(run, 0, n, pointers);
  db.finishRun(run, RunOutcome{});
  return run;
}

TEST(RigLogTransfer, ExportingARunAndImportingItAgainGivesTheSameSamplesAndMetadata) {
  test::TempDir dir;
  RunDatabase db(dir.file("runs.db"));
  const RunId original = makeRun(db);
  const std::string csv = dir.file("run.csv");
  exportRigLogFile(db, original, csv);
  const RigLogImportResult imported = importRigLogFile(db, csv);
  EXPECT_NE(imported.run, original);
  EXPECT_EQ(imported.rows, 2345u);
  EXPECT_GT(imported.timing.offNominal, 0u);  // the jittered clock is reported

  for (const ChannelSpec& c : db.channels(original)) {
    const auto a = db.readChannel(original, c.name);
    const auto b = db.readChannel(imported.run, c.name);
    ASSERT_EQ(a.size(), b.size()) << c.name;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_TRUE(sameSample(a[i], b[i])) << c.name << "[" << i << "]: " << a[i] << " vs " << b[i];
    }
  }
  const RigLog first = exportRigLog(db, original);
  const RigLog second = exportRigLog(db, imported.run);
  EXPECT_EQ(first.metadata, second.metadata);
  EXPECT_EQ(first.columnNames, second.columnNames);
  const RunInfo info = db.run(imported.run);
  EXPECT_EQ(info.rigName, "joint prototype");
  EXPECT_EQ(info.spec.controller, "hinf");
  EXPECT_EQ(info.spec.notes, "sweep 1-20 Hz");
  EXPECT_EQ(info.spec.startedAt, "2026-12-13T20:00:00.000Z");
  EXPECT_EQ(info.spec.sampleRateHz, 500.0);
  EXPECT_EQ(info.status, RunStatus::Completed);
  EXPECT_EQ(info.spec.backend, "import");
  EXPECT_EQ(db.channels(imported.run)[3].unit, "m");  // lvdt1, from the format's column table
}

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(RigLogTransfer, ExportProgressRisesToOneAndACancelLeavesNoFileAndTheOldOneUntouched) {
  test::TempDir dir;
  RunDatabase db(dir.file("runs.db"));
  const RunId run = makeRun(db);
  const std::string csv = dir.file("run.csv");
  std::vector<double> seen;
  exportRigLogFile(db, run, csv, [&seen](double f) {
    seen.push_back(f);
    return true;
  });
  ASSERT_FALSE(seen.empty());
  EXPECT_DOUBLE_EQ(seen.front(), 0.0);
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  const std::string before = readText(csv);

  // Cancelled while writing (past the half): the complete earlier file is kept, no .part left.
  EXPECT_THROW(exportRigLogFile(db, run, csv, [](double f) { return f < 0.6; }), Cancelled);
  EXPECT_EQ(readText(csv), before);
  EXPECT_FALSE(std::ifstream(csv + ".part").good());
  // Cancelled while reading: nothing is written at all.
  const std::string fresh = dir.file("fresh.csv");
  EXPECT_THROW(exportRigLogFile(db, run, fresh, [](double f) { return f < 0.2; }), Cancelled);
  EXPECT_FALSE(std::ifstream(fresh).good());
  EXPECT_FALSE(std::ifstream(fresh + ".part").good());
}

TEST(RigLogTransfer, ImportingTheExampleFileAndExportingItKeepsEveryMetadataKeyAndColumn) {
  test::TempDir dir;
  RunDatabase db(dir.file("runs.db"));
  const RigLog file = readRigLogFile(kData + "goodPd.csv");
  const RigLogImportResult result = importRigLog(db, file);
  const RigLog back = exportRigLog(db, result.run);
  EXPECT_EQ(back.metadata, file.metadata);
  EXPECT_EQ(back.columnNames, file.columnNames);  // t is first in this file already
  for (std::size_t c = 0; c < file.columns.size(); ++c) {
    for (std::size_t r = 0; r < file.rowCount(); ++r) {
      EXPECT_TRUE(sameSample(file.columns[c][r], back.columns[c][r])) << c << "," << r;
    }
  }
  RunFilter f;
  f.controller = "pd";
  f.rigName = "joint prototype, actuators S/N 11 and 12";
  EXPECT_EQ(db.findRuns(f).size(), 1u);
}

TEST(RigLogTransfer, ARunWithoutSomeRequiredChannelsExportsThemAsEmptyColumns) {
  RunDatabase db(":memory:");
  RunSpec spec;
  spec.sampleRateHz = 1000;
  const RunId run = db.createRun(spec, {{"t", "s", 0}, {"lvdt1", "m", 0}});
  const std::vector<double> t = {0.0, 0.001}, x = {1.0, 2.0};
  db.appendSamples(run, 0, 2, {t.data(), x.data()});
  std::stringstream text;
  writeRigLog(exportRigLog(db, run), text);
  const RigLog back = parseRigLog(text);  // readable: all required columns are present
  EXPECT_EQ(back.column("lvdt1")->at(1), 2.0);
  EXPECT_TRUE(std::isnan(back.column("fs2")->at(0)));
}

TEST(RigLogTransfer, ARefusedFileLeavesTheDatabaseExactlyAsItWas) {
  test::TempDir dir;
  const std::string path = dir.file("runs.db");
  RunDatabase db(path);
  importRigLogFile(db, kData + "goodPd.csv");
  const std::string before = test::RawDb(path).dump();
  for (const char* bad : {"empty.csv", "missingFormat.csv", "missingColumn.csv", "nonNumeric.csv",
                          "timeNotIncreasing.csv", "truncatedLastLine.csv"}) {
    EXPECT_THROW(importRigLogFile(db, kData + bad), RigLogError) << bad;
    EXPECT_EQ(test::RawDb(path).dump(), before) << bad;
  }
}

TEST(RigLogTransfer, AnImportThatFailsHalfwayInTheDatabaseIsRolledBackCompletely) {
  test::TempDir dir;
  const std::string path = dir.file("runs.db");
  RunDatabase db(path);
  importRigLogFile(db, kData + "goodPd.csv");
  const std::string before = test::RawDb(path).dump();
  // A log that passes the parser's shape checks but has a time the database refuses; the run,
  // its channels and a new rig are written before the samples fail.
  RigLog log = readRigLogFile(kData + "goodPd.csv");
  log.metadata["rig"] = "a rig that does not exist yet";
  log.columns[0][3] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(importRigLog(db, log), std::invalid_argument);
  EXPECT_EQ(test::RawDb(path).dump(), before);
  EXPECT_FALSE(db.findRig("a rig that does not exist yet"));
  EXPECT_EQ(db.findRuns().size(), 1u);
}

/// A log of `rows` rows at 1 kHz, eight columns.
RigLog bigLog(std::size_t rows) {
  RigLog log;
  log.metadata["format"] = kRigLogFormat;
  log.metadata["sample_rate_hz"] = 1000;
  log.metadata["rig"] = "a rig added by the import";
  log.columnNames = {"t", "f1_cmd", "f2_cmd", "lvdt1", "lvdt2", "fs1", "fs2", "gamma"};
  log.columns.assign(log.columnNames.size(), std::vector<double>(rows));
  for (std::size_t i = 0; i < rows; ++i) {
    log.columns[0][i] = 1e-3 * static_cast<double>(i);
    for (std::size_t c = 1; c < log.columns.size(); ++c) {
      log.columns[c][i] = std::sin(1e-3 * static_cast<double>(i * c));
    }
  }
  return log;
}

// The import's transaction leaves WAL for a rollback journal (its appended pages are written
// once): a process killed in the middle of it must still leave the database as it was, and the
// next open must find the file intact and in WAL mode again.
TEST(RigLogTransfer, AnImportKilledInTheMiddleOfItsTransactionLeavesTheDatabaseAsItWas) {
  test::TempDir dir;
  const std::string path = dir.file("runs.db");
  {
    RunDatabase db(path);
    importRigLogFile(db, kData + "goodPd.csv");
  }
  const std::string before = test::RawDb(path).dump();
  const RigLog log = bigLog(600000);  // about 38 MB of samples: a second or more to write
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    try {
      RunDatabase db(path);
      importRigLog(db, log);
    } catch (...) {
      _exit(3);
    }
    _exit(0);
  }
  // The rollback journal exists from the transaction's first write until its commit.
  const std::string journal = path + "-journal";
  bool seen = false;
  for (int i = 0; i < 200000 && !seen; ++i) {
    seen = access(journal.c_str(), F_OK) == 0;
    if (!seen) std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  // Past the journal mode switch (which may journal page 1 for a moment) into the bulk insert.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const bool stillInTransaction = access(journal.c_str(), F_OK) == 0;
  ASSERT_EQ(kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(seen) << "the import never opened a rollback journal";
  ASSERT_TRUE(WIFSIGNALED(status)) << "the import finished before it was killed: make it longer";
  ASSERT_TRUE(stillInTransaction) << "the journal was gone before the kill";
  EXPECT_EQ(test::RawDb(path).dump(), before);  // the first reader rolls the hot journal back
  RunDatabase db(path);
  EXPECT_EQ(db.findRuns().size(), 1u);
  EXPECT_FALSE(db.findRig("a rig added by the import"));
  EXPECT_EQ(test::RawDb(path).scalar("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(test::RawDb(path).scalar("PRAGMA quick_check"), "ok");
}

// After an import the file is in WAL mode again; with another connection open the import keeps
// the WAL (SQLite cannot leave it then), and the other connection reads the new run.
TEST(RigLogTransfer, AnImportReturnsTheFileToWalAndKeepsTheWalWhileAnotherConnectionIsOpen) {
  test::TempDir dir;
  const std::string path = dir.file("runs.db");
  {
    RunDatabase db(path);
    importRigLog(db, bigLog(3000));
    EXPECT_EQ(test::RawDb(path).scalar("PRAGMA journal_mode"), "wal");
  }
  RunDatabase reader(path);
  EXPECT_EQ(reader.findRuns().size(), 1u);
  {
    RunDatabase writer(path);
    RunDatabase::Transaction tx(writer, RunDatabase::Journal::RollbackForBulkAppend);
    EXPECT_FALSE(tx.rollbackJournal());
  }
  {
    RunDatabase writer(path);
    importRigLog(writer, bigLog(3000));
  }
  EXPECT_EQ(reader.findRuns().size(), 2u);
  EXPECT_EQ(test::RawDb(path).scalar("PRAGMA journal_mode"), "wal");
}

TEST(RigLogTransfer, ARefusedRunExportsItsStatusAndReasonAndImportsBackAsRefused) {
  test::TempDir dir;
  RunDatabase db(dir.file("runs.db"));
  RunSpec spec;
  spec.controller = "pid";
  spec.sampleRateHz = 1000;
  spec.configJson = R"({"overrideDesignCheck": false})";
  const RunId run = db.createRun(spec, {{"t", "s", 0}, {"gamma", "rad", 0}});
  RunOutcome outcome;
  outcome.status = RunStatus::Refused;
  outcome.tripReason = "Refused: the design check failed: robust PID is unstable";
  db.finishRun(run, outcome);
  const std::string csv = dir.file("refused.csv");
  exportRigLogFile(db, run, csv);
  const RigLog log = readRigLogFile(csv);
  EXPECT_EQ(log.rowCount(), 0u);
  EXPECT_EQ(log.metadata.at("status"), "refused");
  EXPECT_EQ(log.metadata.at("trip_reason"), outcome.tripReason);
  const RigLogImportResult imported = importRigLogFile(db, csv);
  const RunInfo back = db.run(imported.run);
  EXPECT_EQ(back.status, RunStatus::Refused);
  EXPECT_EQ(back.tripReason, outcome.tripReason);
  EXPECT_EQ(exportRigLog(db, imported.run).metadata, log.metadata);
  // A completed run writes no status (a log without one is a completed run, as before).
  EXPECT_EQ(exportRigLog(db, makeRun(db)).metadata.count("status"), 0u);
}

TEST(RigLogTransfer, AnUnknownOrRecordingStatusIsRefusedNamingTheKeyAndChangesNothing) {
  test::TempDir dir;
  RunDatabase db(dir.file("runs.db"));
  for (const char* status : {"exploded", "recording"}) {
    std::istringstream text(std::string("# format: rig-log-csv/1\n# sample_rate_hz: 1000\n") +
                            "# status: " + status +
                            "\nt,f1_cmd,f2_cmd,lvdt1,lvdt2,fs1,fs2\n0,0,0,0,0,0,0\n");
    const RigLog log = parseRigLog(text, "status.csv");
    try {
      importRigLog(db, log);
      FAIL() << status << " was imported";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("metadata status = '") + status + "'"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_TRUE(db.findRuns().empty());
}

}  // namespace
}  // namespace rigbench::db

namespace rigbench::db {
namespace {

std::string writeLog(const test::TempDir& dir, const char* name, const std::string& extra) {
  const std::string path = dir.file(name);
  std::ofstream(path) << "# format: rig-log-csv/1\n# sample_rate_hz: 1000\n"
                      << extra << "t,f1_cmd,f2_cmd,lvdt1,lvdt2,fs1,fs2\n0,0,0,0,0,0,0\n"
                      << "0.001,1,2,0.001,0.002,3,4\n";
  return path;
}

TEST(RigLogTransfer, AnImportedRunStoresTheFilesSoftwareAndRevisionOrWhoImportedIt) {
  test::TempDir dir;
  RunDatabase db(dir.file("runs.db"));
  RigLogImportOptions options;
  options.softwareVersion = "rigbench-cli import";
  options.sourceRevision = "imported by rigbench 0.1.0 abc1234";
  // The file names its writer: that is what the run stores.
  const RunId named = importRigLogFile(db,
                                       writeLog(dir, "named.csv",
                                                "# software_version: rig logger 2.3\n"
                                                "# source_revision: v2.3-7-gdeadbee\n"),
                                       options)
                          .run;
  EXPECT_EQ(db.run(named).spec.softwareVersion, "rig logger 2.3");
  EXPECT_EQ(db.run(named).spec.sourceRevision, "v2.3-7-gdeadbee");
  // It names none: the importing program, never an empty revision.
  const RunId plain = importRigLogFile(db, writeLog(dir, "plain.csv", ""), options).run;
  EXPECT_EQ(db.run(plain).spec.softwareVersion, "rigbench-cli import");
  EXPECT_EQ(db.run(plain).spec.sourceRevision, "imported by rigbench 0.1.0 abc1234");
  const RunId bare = importRigLogFile(db, writeLog(dir, "bare.csv", "")).run;
  EXPECT_EQ(db.run(bare).spec.sourceRevision, "imported");
}

}  // namespace
}  // namespace rigbench::db
