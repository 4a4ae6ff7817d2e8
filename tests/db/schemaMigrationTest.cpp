// Opening a file written by an older schema version upgrades it in place, keeping its data.
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "db/dbTestSupport.h"
#include "db/runDatabase.h"

namespace rigbench::db {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(SchemaMigration, AStoredVersion1FileIsUpgradedInPlaceAndKeepsItsRunsSamplesAndTags) {
  test::TempDir dir;
  const std::string path = dir.file("v1.db");
  {
    test::RawDb raw(path);
    raw.exec(readText(RIGBENCH_TEST_DATA_DIR "/db/schemaV1.sql"));
    ASSERT_EQ(raw.scalar("PRAGMA user_version"), "1");
  }
  {
    RunDatabase db(path);
    EXPECT_EQ(db.schemaVersion(), RunDatabase::kSchemaVersion);
    const RunInfo first = db.run(1);
    EXPECT_EQ(first.rigName, "joint prototype");
    EXPECT_EQ(first.status, RunStatus::Completed);
    EXPECT_EQ(first.spec.notes, "first light");
    // The v1 comma-separated tags became rows of run_tags (trimmed, sorted on read).
    EXPECT_EQ(first.spec.tags, (std::vector<std::string>{"baseline", "pd", "step"}));
    EXPECT_EQ(db.readChannel(1, "lvdt1"), (std::vector<double>{0.5, -0.25, 2.0}));
    EXPECT_EQ(db.readChannel(1, "t"), (std::vector<double>{0.0, 0.001, 0.002}));
    EXPECT_EQ(db.events(1).at(0).text, "ok");
    EXPECT_EQ(db.run(2).status, RunStatus::Tripped);
    RunFilter f;
    f.tags = {"baseline"};
    ASSERT_EQ(db.findRuns(f).size(), 1u);
    db.addTag(2, "after, upgrade");  // commas are fine in a tag now
    EXPECT_EQ(db.run(2).spec.tags, std::vector<std::string>{"after, upgrade"});
    // v3: the rebuilt events table kept the v1 row and takes parameter changes.
    db.addEvent(1, Event{0, 0.002, EventKind::ParameterChange, "pd.gains.kp: 632 -> 700", ""});
    const std::vector<Event> events = db.events(1);
    ASSERT_EQ(events.size(), 2u);
    EXPECT_EQ(events[0].kind, EventKind::Annotation);
    EXPECT_EQ(events[1].kind, EventKind::ParameterChange);
  }
  test::RawDb raw(path);
  EXPECT_EQ(raw.scalar("PRAGMA user_version"), std::to_string(RunDatabase::kSchemaVersion));
  EXPECT_EQ(raw.scalar("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM pragma_table_info('runs') WHERE name = 'tags'"), "0");
  EXPECT_EQ(raw.scalar("PRAGMA foreign_key_check"), "");
}

TEST(SchemaMigration, AStoredVersion3FileIsUpgradedToTakeRefusedRunsAndKeepsEveryRow) {
  test::TempDir dir;
  const std::string path = dir.file("v3.db");
  {
    test::RawDb raw(path);
    raw.exec(readText(RIGBENCH_TEST_DATA_DIR "/db/schemaV3.sql"));
    ASSERT_EQ(raw.scalar("PRAGMA user_version"), "3");
    // Version 3 cannot hold a refused run: its CHECK constraint says so.
    EXPECT_ANY_THROW(raw.exec("UPDATE runs SET status = 'refused' WHERE id = 2"));
  }
  {
    RunDatabase db(path);
    EXPECT_EQ(db.schemaVersion(), RunDatabase::kSchemaVersion);
    // Every row kept: runs (with their rig), tags, samples, both events.
    const RunInfo first = db.run(1);
    EXPECT_EQ(first.rigName, "joint prototype");
    EXPECT_EQ(first.status, RunStatus::Completed);
    EXPECT_EQ(first.spec.configJson, R"({"gains":{"kp":632,"kd":35.7}})");
    EXPECT_EQ(first.spec.tags, (std::vector<std::string>{"baseline", "pd", "step"}));
    EXPECT_EQ(db.readChannel(1, "lvdt1"), (std::vector<double>{0.5, -0.25, 2.0}));
    const std::vector<Event> events = db.events(1);
    ASSERT_EQ(events.size(), 2u);
    EXPECT_EQ(events[1].kind, EventKind::ParameterChange);
    EXPECT_EQ(events[1].payloadJson, R"({"tick": 1})");
    EXPECT_EQ(db.run(2).status, RunStatus::Tripped);
    EXPECT_EQ(db.run(2).spec.notes, "overpressure");
    // Version 4 takes a refused run with its refusal event.
    RunSpec spec;
    spec.controller = "pid";
    spec.sampleRateHz = 1000;
    const RunId refused = db.createRun(spec, {{"t", "s", 0}});
    db.addEvent(refused, Event{0, 0.0, EventKind::Refusal, "Refused: the design check failed", ""});
    RunOutcome outcome;
    outcome.status = RunStatus::Refused;
    outcome.tripReason = "Refused: the design check failed";
    db.finishRun(refused, outcome);
    RunFilter f;
    f.status = RunStatus::Refused;
    ASSERT_EQ(db.findRuns(f).size(), 1u);
    EXPECT_EQ(db.events(refused).at(0).kind, EventKind::Refusal);
    // Foreign keys still act on the rebuilt runs table: deleting a run deletes what it owned.
    db.deleteRun(1);
  }
  test::RawDb raw(path);
  EXPECT_EQ(raw.scalar("PRAGMA user_version"), std::to_string(RunDatabase::kSchemaVersion));
  EXPECT_EQ(raw.scalar("PRAGMA integrity_check"), "ok");
  EXPECT_EQ(raw.scalar("PRAGMA foreign_key_check"), "");
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM channels WHERE run_id = 1"), "0");
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM run_tags WHERE run_id = 1"), "0");
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM events WHERE run_id = 1"), "0");
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM sqlite_schema WHERE type = 'index' AND name IN "
                       "('runs_started', 'runs_rig', 'runs_controller', 'events_run')"),
            "4");
}

TEST(SchemaMigration, RunsStoredBeforeVersion5HaveNoSourceRevisionAndNewRunsKeepTheirs) {
  test::TempDir dir;
  const std::string path = dir.file("v3.db");
  test::RawDb(path).exec(readText(RIGBENCH_TEST_DATA_DIR "/db/schemaV3.sql"));
  RunDatabase db(path);
  EXPECT_EQ(db.schemaVersion(), 5);
  EXPECT_EQ(db.run(1).spec.sourceRevision, "");
  RunSpec spec;
  spec.controller = "pd";
  spec.sampleRateHz = 1000;
  spec.softwareVersion = "rigbench 0.1.0";
  spec.sourceRevision = "v0.1-12-g0123abc-dirty";
  const RunId run = db.createRun(spec, {{"t", "s", 0}});
  EXPECT_EQ(db.run(run).spec.sourceRevision, "v0.1-12-g0123abc-dirty");
  EXPECT_EQ(db.run(run).spec.softwareVersion, "rigbench 0.1.0");
}

TEST(SchemaMigration, AVersion1FileOpenedReadOnlyIsRefusedAndNotChanged) {
  test::TempDir dir;
  const std::string path = dir.file("v1.db");
  test::RawDb(path).exec(readText(RIGBENCH_TEST_DATA_DIR "/db/schemaV1.sql"));
  DatabaseOptions readOnly;
  readOnly.readOnly = true;
  try {
    RunDatabase db(path, readOnly);
    FAIL() << "opened read-only";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("needs an upgrade"), std::string::npos) << e.what();
  }
  EXPECT_EQ(test::RawDb(path).scalar("PRAGMA user_version"), "1");
}

}  // namespace
}  // namespace rigbench::db
