#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "db/dbTestSupport.h"
#include "db/runDatabase.h"

namespace rigbench::db {
namespace {

using test::RawDb;
using test::TempDir;

const std::vector<ChannelSpec> kChannels = {{"t", "s", 0}, {"lvdt1", "m", 0}, {"fs1", "N", 0}};

RunSpec specAt(const std::string& startedAt, const std::string& controller = "pd") {
  RunSpec spec;
  spec.sampleRateHz = 1000;
  spec.controller = controller;
  spec.startedAt = startedAt;
  spec.backend = "sim";
  spec.configJson = R"({"gains":{"kp":632,"kd":35.7}})";
  return spec;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(RunDatabase, ANewFileGetsTheCurrentSchemaInWalModeWithForeignKeysOn) {
  TempDir dir;
  const std::string path = dir.file("runs.db");
  {
    RunDatabase db(path);
    EXPECT_EQ(db.schemaVersion(), RunDatabase::kSchemaVersion);
  }
  RawDb raw(path);
  EXPECT_EQ(raw.scalar("PRAGMA journal_mode"), "wal");
  EXPECT_EQ(raw.scalar("PRAGMA user_version"), std::to_string(RunDatabase::kSchemaVersion));
  EXPECT_EQ(raw.scalar("PRAGMA integrity_check"), "ok");
}

TEST(RunDatabase, AFileFromANewerSchemaIsRefusedWithAClearMessageAndLeftUnchanged) {
  TempDir dir;
  const std::string path = dir.file("future.db");
  { RunDatabase db(path); }
  { RawDb(path).exec("PRAGMA user_version = 99"); }
  const std::string before = RawDb(path).dump();
  try {
    RunDatabase db(path);
    FAIL() << "a version 99 file was opened";
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("schema version 99 is newer than this program's " +
                           std::to_string(RunDatabase::kSchemaVersion)),
              std::string::npos)
        << message;
  }
  EXPECT_EQ(RawDb(path).dump(), before);
}

TEST(RunDatabase, AnSqliteFileThatIsNotARunDatabaseIsRefused) {
  TempDir dir;
  const std::string path = dir.file("other.db");
  RawDb(path).exec("CREATE TABLE x(a)");
  EXPECT_THROW(RunDatabase db(path), std::runtime_error);
}

TEST(RunDatabase, SamplesReadBackBitExactAcrossChunkBoundaries) {
  DatabaseOptions options;
  options.chunkSamples = 7;  // 100 samples -> 15 chunks, the last one partial
  RunDatabase db(":memory:", options);
  const RunId run = db.createRun(specAt("2026-01-01T00:00:00.000Z"), kChannels);
  std::vector<double> t(100), lvdt(100), fs(100);
  std::mt19937_64 random(5);
  for (std::size_t i = 0; i < 100; ++i) {
    t[i] = 0.001 * static_cast<double>(i);
    std::uint64_t bits = random();
    std::memcpy(&lvdt[i], &bits, sizeof bits);
    if (!std::isfinite(lvdt[i])) lvdt[i] = 1.0 / 3.0;
    fs[i] = i % 10 == 3 ? std::numeric_limits<double>::quiet_NaN() : -0.0;
  }
  fs[5] = std::numeric_limits<double>::denorm_min();
  // Two appends: the second one continues where the first stopped.
  db.appendSamples(run, 0, 40, {t.data(), lvdt.data(), fs.data()});
  db.appendSamples(run, 40, 60, {t.data() + 40, lvdt.data() + 40, fs.data() + 40});
  const auto lvdtBack = db.readChannel(run, "lvdt1");
  const auto fsBack = db.readChannel(run, "fs1");
  ASSERT_EQ(lvdtBack.size(), 100u);
  for (std::size_t i = 0; i < 100; ++i) {
    EXPECT_TRUE(sameBits(lvdtBack[i], lvdt[i])) << i;
    EXPECT_TRUE(sameBits(fsBack[i], fs[i]) || (std::isnan(fs[i]) && std::isnan(fsBack[i]))) << i;
  }
  const auto middle = db.readChannel(run, "t", 33, 10);
  ASSERT_EQ(middle.size(), 10u);
  EXPECT_EQ(middle[0], t[33]);
  EXPECT_EQ(middle[9], t[42]);
  EXPECT_EQ(db.readChannel(run, "t", 95, 100).size(), 5u);  // clipped to what is stored
  EXPECT_EQ(db.run(run).sampleCount, 100u);
}

TEST(RunDatabase, AppendingSamplesThatOverlapStoredOnesIsRefused) {
  RunDatabase db(":memory:");
  const RunId run = db.createRun(specAt(""), kChannels);
  std::vector<double> v(10, 1.0);
  db.appendSamples(run, 0, 10, {v.data(), v.data(), v.data()});
  EXPECT_THROW(db.appendSamples(run, 5, 10, {v.data(), v.data(), v.data()}), std::invalid_argument);
  EXPECT_THROW(db.appendSamples(run, 10, 10, {v.data(), v.data()}), std::invalid_argument);
  EXPECT_EQ(db.run(run).sampleCount, 10u);
}

TEST(RunDatabase, CreateRunRefusesChannelsWithoutTimeFirstOrWithRepeatedNames) {
  RunDatabase db(":memory:");
  try {
    db.createRun(specAt(""), {{"lvdt1", "m", 0}, {"t", "s", 0}});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("channels[0] = 'lvdt1'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(db.createRun(specAt(""), {{"t", "s", 0}, {"a", "", 0}, {"a", "", 0}}),
               std::invalid_argument);
  RunSpec bad = specAt("");
  bad.sampleRateHz = -1;
  EXPECT_THROW(db.createRun(bad, kChannels), std::invalid_argument);
  bad = specAt("");
  bad.configJson = "{not json";
  EXPECT_THROW(db.createRun(bad, kChannels), std::invalid_argument);
  EXPECT_TRUE(db.findRuns().empty());
}

TEST(RunDatabase, DecimatedMinMaxEqualsABruteForcePassOverTheFullChannel) {
  DatabaseOptions options;
  options.chunkSamples = 64;
  RunDatabase db(":memory:", options);
  const RunId run = db.createRun(specAt(""), kChannels);
  const std::size_t n = 5000;
  std::vector<double> t(n), x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 0.001 * static_cast<double>(i);
    x[i] = std::sin(7.0 * t[i]) + 0.1 * std::cos(331.0 * t[i]);
    y[i] = i % 17 == 0 ? std::numeric_limits<double>::quiet_NaN() : 1.0;
  }
  db.appendSamples(run, 0, n, {t.data(), x.data(), y.data()});
  const double from = 1.2345, to = 3.9;
  const std::size_t buckets = 37;
  const DecimatedChannel d = db.readDecimated(run, "lvdt1", from, to, buckets);
  ASSERT_EQ(d.min.size(), buckets);
  const double width = (to - from) / buckets;
  EXPECT_DOUBLE_EQ(d.widthS, width);
  std::vector<double> lo(buckets, INFINITY), hi(buckets, -INFINITY);
  std::vector<std::uint64_t> count(buckets, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (t[i] < from || t[i] >= to) continue;
    const auto b = std::min(buckets - 1, static_cast<std::size_t>((t[i] - from) / width));
    lo[b] = std::min(lo[b], x[i]);
    hi[b] = std::max(hi[b], x[i]);
    ++count[b];
  }
  for (std::size_t b = 0; b < buckets; ++b) {
    EXPECT_EQ(d.min[b], lo[b]) << b;
    EXPECT_EQ(d.max[b], hi[b]) << b;
    EXPECT_EQ(d.count[b], count[b]) << b;
  }
  // Unrecorded samples are skipped; a range past the end gives empty (NaN) buckets.
  const DecimatedChannel withGaps = db.readDecimated(run, "fs1", 0.0, 5.0, 5);
  for (std::size_t b = 0; b < 5; ++b) EXPECT_EQ(withGaps.min[b], 1.0);
  const DecimatedChannel past = db.readDecimated(run, "lvdt1", 10.0, 11.0, 4);
  EXPECT_TRUE(std::isnan(past.min[0]));
  EXPECT_EQ(past.count[3], 0u);
  EXPECT_THROW(db.readDecimated(run, "lvdt1", 2.0, 1.0, 4), std::invalid_argument);
  EXPECT_THROW(db.readDecimated(run, "lvdt1", 0.0, 1.0, 0), std::invalid_argument);
  EXPECT_THROW(db.readDecimated(run, "nope", 0.0, 1.0, 4), std::out_of_range);
}

TEST(RunDatabase, FindRunsFiltersByDateRigControllerOutcomeTagsAndNotes) {
  RunDatabase db(":memory:");
  const RigId rigA = db.addRig("rig A");
  const RigId rigB = db.addRig("rig B");
  RunSpec s1 = specAt("2026-03-01T10:00:00.000Z", "pd");
  s1.rigId = rigA;
  s1.tags = {"step", "baseline"};
  s1.notes = "Step response, dry run";
  RunSpec s2 = specAt("2026-03-02T10:00:00.000Z", "hinf");
  s2.rigId = rigB;
  s2.tags = {"step"};
  s2.notes = "sine sweep";
  RunSpec s3 = specAt("2026-03-03T10:00:00.000Z", "pd");
  s3.rigId = rigB;
  const RunId r1 = db.createRun(s1, kChannels);
  const RunId r2 = db.createRun(s2, kChannels);
  const RunId r3 = db.createRun(s3, kChannels);
  RunOutcome tripped;
  tripped.status = RunStatus::Tripped;
  tripped.tripReason = "pressure limit";
  db.finishRun(r2, tripped);
  db.finishRun(r1, RunOutcome{});
  db.finishRun(r3, RunOutcome{});

  auto ids = [&](const RunFilter& f) {
    std::vector<RunId> out;
    for (const RunInfo& r : db.findRuns(f)) out.push_back(r.id);
    return out;
  };
  EXPECT_EQ(ids({}), (std::vector<RunId>{r3, r2, r1}));  // newest first
  RunFilter f;
  f.startedFrom = "2026-03-02";
  f.startedTo = "2026-03-03";
  EXPECT_EQ(ids(f), (std::vector<RunId>{r2}));
  f = {};
  f.rigName = "rig B";
  EXPECT_EQ(ids(f), (std::vector<RunId>{r3, r2}));
  f = {};
  f.rigId = rigA;
  EXPECT_EQ(ids(f), (std::vector<RunId>{r1}));
  f = {};
  f.controller = "pd";
  EXPECT_EQ(ids(f), (std::vector<RunId>{r3, r1}));
  f = {};
  f.status = RunStatus::Tripped;
  EXPECT_EQ(ids(f), (std::vector<RunId>{r2}));
  f = {};
  f.tags = {"step"};
  EXPECT_EQ(ids(f), (std::vector<RunId>{r2, r1}));
  f.tags = {"step", "baseline"};
  EXPECT_EQ(ids(f), (std::vector<RunId>{r1}));
  f = {};
  f.notesContain = "STEP";  // case-insensitive
  EXPECT_EQ(ids(f), (std::vector<RunId>{r1}));
  f = {};
  f.limit = 2;
  EXPECT_EQ(ids(f), (std::vector<RunId>{r3, r2}));

  const RunInfo info = db.run(r2);
  EXPECT_EQ(info.status, RunStatus::Tripped);
  EXPECT_EQ(info.tripReason, "pressure limit");
  EXPECT_EQ(info.rigName, "rig B");
  EXPECT_EQ(info.spec.tags, std::vector<std::string>{"step"});
  EXPECT_FALSE(info.endedAt.empty());
}

TEST(RunDatabase, ANotesSearchWithQuotesAndSqlMetacharactersIsLiteralAndHarmless) {
  TempDir dir;
  RunDatabase db(dir.file("runs.db"));
  const std::string nasty = "it's \"50%\" done_'; DROP TABLE runs; --";
  RunSpec s = specAt("2026-01-01T00:00:00.000Z");
  s.notes = nasty;
  const RunId r1 = db.createRun(s, kChannels);
  s.notes = "plain 50 done";
  db.createRun(s, kChannels);
  for (const std::string& query : {std::string("'; DROP TABLE runs; --"), std::string("\"50%\""),
                                   std::string("it's"), std::string("done_")}) {
    RunFilter f;
    f.notesContain = query;
    const auto found = db.findRuns(f);
    ASSERT_EQ(found.size(), 1u) << query;
    EXPECT_EQ(found[0].id, r1);
    EXPECT_EQ(found[0].spec.notes, nasty);
  }
  RunFilter wildcard;
  wildcard.notesContain = "%";  // a LIKE wildcard must not match everything
  EXPECT_EQ(db.findRuns(wildcard).size(), 1u);
  RunFilter byTag;
  byTag.tags = {"x' OR '1'='1"};
  EXPECT_TRUE(db.findRuns(byTag).empty());
  EXPECT_EQ(db.findRuns().size(), 2u);
  EXPECT_EQ(RawDb(db.path()).scalar("PRAGMA integrity_check"), "ok");
}

TEST(RunDatabase, EventsAndAnnotationsComeBackInTimeOrderWithTheirPayload) {
  RunDatabase db(":memory:");
  const RunId run = db.createRun(specAt(""), kChannels);
  db.addEvent(run, Event{0, 2.5, EventKind::Trip, "pressure limit", R"({"p_bar":210})"});
  db.addEvent(run, Event{0, 0.75, EventKind::Contact, "contact detected", ""});
  db.annotate(run, 1.0, "valve noise");
  db.addEvent(run, Event{0, 1.5, EventKind::ModeSwitch, "pd -> hinf", ""});
  const auto events = db.events(run);
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].kind, EventKind::Contact);
  EXPECT_EQ(events[1].kind, EventKind::Annotation);
  EXPECT_EQ(events[1].text, "valve noise");
  EXPECT_EQ(events[2].kind, EventKind::ModeSwitch);
  EXPECT_EQ(events[3].payloadJson, R"({"p_bar":210})");
  EXPECT_THROW(db.addEvent(run, Event{0, 1.0, EventKind::Trip, "", "{bad"}), std::invalid_argument);
  EXPECT_THROW(db.annotate(run + 1, 1.0, "x"), std::out_of_range);
}

TEST(RunDatabase, EditingNotesAndTagsAndDeletingARunRemovesEverythingItOwned) {
  TempDir dir;
  RunDatabase db(dir.file("runs.db"));
  const RunId keep = db.createRun(specAt("2026-01-01T00:00:00.000Z"), kChannels);
  const RunId run = db.createRun(specAt("2026-01-02T00:00:00.000Z"), kChannels);
  std::vector<double> v(2500, 0.5);
  db.appendSamples(run, 0, v.size(), {v.data(), v.data(), v.data()});
  db.annotate(run, 0.1, "note");
  db.addTag(run, "sweep");
  db.addTag(run, "sweep");  // twice is once
  db.removeTag(keep, "absent");
  db.setNotes(run, "edited");
  EXPECT_EQ(db.run(run).spec.tags, std::vector<std::string>{"sweep"});
  EXPECT_EQ(db.run(run).spec.notes, "edited");
  db.deleteRun(run);
  EXPECT_THROW(db.run(run), std::out_of_range);
  EXPECT_THROW(db.deleteRun(run), std::out_of_range);
  RawDb raw(db.path());
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM channels"), "3");  // the kept run's
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM chunks"), "0");
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM events"), "0");
  EXPECT_EQ(raw.scalar("SELECT count(*) FROM run_tags"), "0");
  EXPECT_EQ(db.run(keep).id, keep);
}

TEST(RunDatabase, RigsAndParameterSetsKeepTheirContentAndProvenance) {
  RunDatabase db(":memory:");
  const RigId rig = db.addRig("joint prototype", "McGill 1992");
  EXPECT_THROW(db.addRig("joint prototype"), std::invalid_argument);
  EXPECT_EQ(db.findOrAddRig("joint prototype"), rig);
  ParameterSet model;
  model.rigId = rig;
  model.kind = ParameterSetKind::Model;
  model.name = "thesis";
  model.content = "[model]\ninertia = 0.1\n";
  model.provenance = "resources/rig.toml, thesis table";
  const ParameterSetId m = db.addParameterSet(model);
  ParameterSet calibration = model;
  calibration.kind = ParameterSetKind::Calibration;
  calibration.name = "2026-12-01";
  calibration.provenance = "calibration run 4";
  calibration.createdAt = "2026-12-01T08:00:00.000Z";
  const ParameterSetId c = db.addParameterSet(calibration);
  const ParameterSet back = db.parameterSet(m);
  EXPECT_EQ(back.content, model.content);
  EXPECT_EQ(back.provenance, model.provenance);
  EXPECT_FALSE(back.createdAt.empty());
  EXPECT_EQ(db.parameterSets(rig).size(), 2u);
  const auto calibrations = db.parameterSets(rig, ParameterSetKind::Calibration);
  ASSERT_EQ(calibrations.size(), 1u);
  EXPECT_EQ(calibrations[0].createdAt, "2026-12-01T08:00:00.000Z");
  RunSpec s = specAt("");
  s.rigId = rig;
  s.modelParametersId = m;
  s.calibrationId = c;
  const RunId run = db.createRun(s, kChannels);
  EXPECT_EQ(db.run(run).spec.calibrationId, c);
  s.calibrationId = 999;
  EXPECT_THROW(db.createRun(s, kChannels), std::invalid_argument);
  model.rigId = 999;
  EXPECT_THROW(db.addParameterSet(model), std::invalid_argument);
}

TEST(RunDatabase, ARunLeftRecordingByAClosedConnectionIsMarkedInterruptedOnTheNextOpen) {
  TempDir dir;
  const std::string path = dir.file("runs.db");
  RunId run = 0;
  {
    RunDatabase db(path);
    run = db.createRun(specAt(""), kChannels);
  }  // closed without finishRun: as if the recorder had died
  RunDatabase db(path);
  EXPECT_EQ(db.recoveredRuns(), std::vector<RunId>{run});
  EXPECT_EQ(db.run(run).status, RunStatus::Interrupted);
  EXPECT_NE(db.run(run).tripReason.find("without finishing"), std::string::npos);
}

TEST(RunDatabase, ARunStillOwnedByALiveConnectionIsNotMarkedInterrupted) {
  TempDir dir;
  const std::string path = dir.file("runs.db");
  RunDatabase recorder(path);
  const RunId run = recorder.createRun(specAt(""), kChannels);
  {
    RunDatabase reader(path);
    EXPECT_TRUE(reader.recoveredRuns().empty());
    EXPECT_EQ(reader.run(run).status, RunStatus::Recording);
  }
  recorder.finishRun(run, RunOutcome{});
  RunDatabase later(path);
  EXPECT_EQ(later.run(run).status, RunStatus::Completed);
}

TEST(RunDatabase, TheDefaultFileLivesInTheXdgDataDirectoryWhichIsCreatedOnFirstUse) {
  TempDir dir;
  const char* oldXdg = std::getenv("XDG_DATA_HOME");
  const std::string saved = oldXdg ? oldXdg : "";
  const std::string savedHome = std::getenv("HOME") ? std::getenv("HOME") : "";
  setenv("XDG_DATA_HOME", dir.file("data").c_str(), 1);
  const std::string path = defaultDatabasePath();
  EXPECT_EQ(path, dir.file("data") + "/rigbench/runs.db");
  EXPECT_TRUE(std::filesystem::is_directory(dir.file("data") + "/rigbench"));
  { RunDatabase db(path); }
  setenv("XDG_DATA_HOME", "", 1);
  setenv("HOME", dir.file("home").c_str(), 1);
  EXPECT_EQ(defaultDatabasePath(false), dir.file("home") + "/.local/share/rigbench/runs.db");
  setenv("HOME", savedHome.c_str(), 1);
  if (oldXdg) {
    setenv("XDG_DATA_HOME", saved.c_str(), 1);
  } else {
    unsetenv("XDG_DATA_HOME");
  }
}

// Issue 12: JSON nested thousands of levels deep made `show --json` and `list --json` take
// minutes and crashed the MAT export. Written, it is refused naming the limit; found in a file
// written by something else, it is shown as its text and never parsed.
TEST(RunDatabase, JsonNestedBeyondTheStoredDepthIsRefusedWhenWrittenAndShownAsTextWhenRead) {
  TempDir dir;
  const std::string path = dir.file("runs.db");
  RunDatabase db(path);
  const auto nested = [](int levels) {
    return std::string(static_cast<std::size_t>(levels), '[') +
           std::string(static_cast<std::size_t>(levels), ']');
  };
  RunSpec spec = specAt("2026-12-01T10:00:00.000Z");
  spec.configJson = nested(kMaxStoredJsonDepth + 1);
  try {
    db.createRun(spec, kChannels);
    FAIL() << "a configuration nested " << kMaxStoredJsonDepth + 1 << " levels was stored";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("RunSpec.configJson"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("deeper than 64 levels"), std::string::npos) << e.what();
  }
  spec.configJson = nested(kMaxStoredJsonDepth);  // at the limit: stored and parsed
  const RunId run = db.createRun(spec, kChannels);
  EXPECT_TRUE(nlohmann::json::parse(runInfoToJson(db.run(run)))["config"].is_array());
  EXPECT_THROW(db.addEvent(run, {0, 0.1, EventKind::Annotation, "deep", nested(65)}),
               std::invalid_argument);

  const std::string deep = nested(20000);
  RawDb(path).exec("UPDATE runs SET config_json = '" + deep +
                   "' WHERE id = " + std::to_string(run));
  const nlohmann::json shown = nlohmann::json::parse(runInfoToJson(db.run(run)));
  ASSERT_TRUE(shown["config"].is_string());
  EXPECT_EQ(shown["config"].get<std::string>(), deep);
}

TEST(RunDatabase, AShownRunAsJsonCarriesItsOutcomeStatisticsAndConfiguration) {
  RunDatabase db(":memory:");
  const RunId run = db.createRun(specAt("2026-01-01T00:00:00.000Z"), kChannels);
  RunOutcome o;
  o.status = RunStatus::Aborted;
  o.tripReason = "operator stop";
  o.statistics.drops = 2;
  db.finishRun(run, o);
  const nlohmann::json j = nlohmann::json::parse(runInfoToJson(db.run(run)));
  EXPECT_EQ(j.at("status"), "aborted");
  EXPECT_EQ(j.at("trip_reason"), "operator stop");
  EXPECT_EQ(j.at("statistics").at("drops"), 2);
  EXPECT_EQ(j.at("config").at("gains").at("kp"), 632);
}

TEST(RunDatabase, ARefusedStartIsStoredAsRefusedWithItsReasonAndStaleTicksInItsStatistics) {
  RunDatabase db(":memory:");
  const RunId run = db.createRun(specAt("2026-01-01T00:00:00.000Z"), kChannels);
  db.addEvent(run, Event{0, 0.0, EventKind::Refusal, "Refused: the arm is at 0.4 rad", ""});
  RunOutcome o;
  o.status = RunStatus::Refused;
  o.tripReason = "Refused: the arm is at 0.4 rad";
  o.statistics.staleTicks = 171;
  db.finishRun(run, o);
  const RunInfo info = db.run(run);
  EXPECT_EQ(info.status, RunStatus::Refused);
  EXPECT_EQ(info.sampleCount, 0u);
  EXPECT_EQ(info.statistics.staleTicks, 171u);
  EXPECT_EQ(db.events(run).at(0).kind, EventKind::Refusal);
  const nlohmann::json j = nlohmann::json::parse(runInfoToJson(info));
  EXPECT_EQ(j.at("status"), "refused");
  EXPECT_EQ(j.at("statistics").at("stale_ticks"), 171);
  EXPECT_EQ(runStatusFromString("refused"), RunStatus::Refused);
  EXPECT_EQ(eventKindFromString("refusal"), EventKind::Refusal);
  // Statistics written before stale ticks were counted read as 0.
  EXPECT_EQ(RunStatistics::fromJson(R"({"drops": 3})").staleTicks, 0u);
}

}  // namespace
}  // namespace rigbench::db
