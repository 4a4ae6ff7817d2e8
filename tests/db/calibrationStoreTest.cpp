#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sqlite3.h>
#include <unistd.h>

#include "db/calibrationStore.h"

namespace rigbench::db {
namespace {

class CalibrationStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = (std::filesystem::temp_directory_path() /
             ("rigbench-calibration-store-" + std::to_string(::getpid()) + ".db"))
                .string();
    std::filesystem::remove(path_);
  }
  void TearDown() override {
    std::filesystem::remove(path_);
    std::filesystem::remove(path_ + "-wal");
    std::filesystem::remove(path_ + "-shm");
    std::filesystem::remove(path_ + "-recording.lock");
  }
  RunId recordRun(RunDatabase& db, std::optional<ParameterSetId> calibration = {}) {
    RunSpec spec;
    spec.rigId = db.findOrAddRig("joint prototype");
    spec.calibrationId = calibration;
    spec.controller = "pd";
    spec.sampleRateHz = 1000;
    const RunId run = db.createRun(spec, {{"t", "s", 0}});
    std::vector<double> t = {0.0, 0.001};
    db.appendSamples(run, 0, t.size(), {t.data()});
    db.finishRun(run, RunOutcome{});
    return run;
  }
  static Calibration kinematic(RunId source, double k1) {
    Calibration c;
    c.rig = "joint prototype";
    c.name = "kinematic";
    c.procedure = "kinematic";
    c.parameters = {{"k1", "m", k1, 8.8e-4, false},
                    {"k2", "m", 0.2229, 0.0, true},
                    {"psi", "rad", 0.627072, 2.3e-4, false}};
    c.sourceRuns = {source};
    c.settingsJson = R"({"poses":50,"fixed":["r","k2"]})";
    c.verdict = "verdict: accepted";
    return c;
  }
  static Calibration sensors(RunId source, int actuator, double forceOffset) {
    Calibration c;
    c.rig = "joint prototype";
    c.name = "sensors " + std::to_string(actuator);
    c.procedure = "sensors";
    const std::string n = std::to_string(actuator);
    c.parameters = {{"lvdt" + n + "_gain", "m/m", 1.03, 1.5e-4, false},
                    {"lvdt" + n + "_offset", "m", 0.0012, 5.3e-6, false},
                    {"force" + n + "_offset", "N", forceOffset, 0.11, false},
                    {"valve" + n + "_current_offset", "A", -0.16736, 1.4e-4, false}};
    c.sourceRuns = {source};
    return c;
  }
  // Runs SQL on the file through a connection of its own (to write what an older program wrote).
  void rawSql(const std::string& sql) {
    sqlite3* raw = nullptr;
    ASSERT_EQ(sqlite3_open(path_.c_str(), &raw), SQLITE_OK);
    char* error = nullptr;
    const int rc = sqlite3_exec(raw, sql.c_str(), nullptr, nullptr, &error);
    const std::string message = error != nullptr ? error : "";
    sqlite3_free(error);
    sqlite3_close(raw);
    ASSERT_EQ(rc, SQLITE_OK) << message;
  }
  std::string path_;
};

TEST_F(CalibrationStoreTest, OneCalibrationOfEachKindIsInUseSoASensorCalibrationKeepsTheKinematic) {
  RunDatabase db(path_);
  CalibrationStore store(db);
  const RunId run = recordRun(db);
  const ParameterSetId geometry = store.add(kinematic(run, 0.2253));
  const ParameterSetId actuator1 = store.add(sensors(run, 1, 4.2));
  const ParameterSetId actuator2 = store.add(sensors(run, 2, -3.1));
  // The command line's sensor calibration names its actuator in its settings.
  Calibration cli = sensors(run, 1, 4.0);
  cli.procedure = "sensor_calibration";
  cli.parameters = {{"lvdt_gain", "", 1.03, 1.5e-4, false}};
  cli.settingsJson = R"({"actuator":2})";
  const ParameterSetId fromCli = store.add(cli);
  EXPECT_EQ(useKind(store.get(geometry)), "kinematic");
  EXPECT_EQ(useKind(store.get(actuator1)), "sensors1");
  EXPECT_EQ(useKind(store.get(actuator2)), "sensors2");
  EXPECT_EQ(useKind(store.get(fromCli)), "sensors2");
  store.use(geometry);
  store.use(actuator1);
  store.use(actuator2);
  EXPECT_EQ(store.inUse("joint prototype"), geometry);
  EXPECT_EQ(store.inUse("joint prototype", "kinematic"), geometry);
  EXPECT_EQ(store.inUse("joint prototype", "sensors1"), actuator1);
  EXPECT_EQ(store.inUse("joint prototype", "sensors2"), actuator2);
  store.use(fromCli);  // replaces actuator 2's only
  EXPECT_EQ(store.inUse("joint prototype", "sensors2"), fromCli);
  EXPECT_EQ(store.inUse("joint prototype", "sensors1"), actuator1);
  EXPECT_EQ(store.inUse("joint prototype"), geometry);
  const std::vector<CalibrationUse> now = store.allInUse("joint prototype");
  ASSERT_EQ(now.size(), 3u);
  EXPECT_EQ(now[0].kind, "kinematic");
  EXPECT_EQ(now[0].calibration, geometry);
  EXPECT_EQ(now[2].calibration, fromCli);
  EXPECT_TRUE(nlohmann::json::parse(store.exportJson(geometry))["in_use"].get<bool>());
  EXPECT_TRUE(nlohmann::json::parse(store.exportJson(actuator1))["in_use"].get<bool>());
  EXPECT_FALSE(nlohmann::json::parse(store.exportJson(actuator2))["in_use"].get<bool>());
  EXPECT_EQ(store.history("joint prototype").size(), 4u);
}

TEST_F(CalibrationStoreTest, ARunRecordsEveryCalibrationItRanWithAndLosesThemWhenDeleted) {
  RunDatabase db(path_);
  CalibrationStore store(db);
  const ParameterSetId geometry = store.add(kinematic(recordRun(db), 0.2253));
  const ParameterSetId actuator1 = store.add(sensors(recordRun(db), 1, 4.2));
  const RunId run = recordRun(db, geometry);
  store.recordRun(run, {actuator1, geometry, actuator1});
  EXPECT_EQ(store.runCalibrations(run), (std::vector<ParameterSetId>{geometry, actuator1}));
  EXPECT_TRUE(store.runCalibrations(run + 1).empty());
  EXPECT_THROW(store.recordRun(run + 100, {geometry}), std::out_of_range);
  EXPECT_THROW(store.recordRun(run, {999}), std::out_of_range);
  db.deleteRun(run);
  EXPECT_TRUE(store.runCalibrations(run).empty());
}

TEST_F(CalibrationStoreTest, TheFirstVersionsTableIsUpgradedWithTheKindOfEveryUse) {
  ParameterSetId geometry = 0;
  ParameterSetId later = 0;
  ParameterSetId actuator1 = 0;
  {
    RunDatabase db(path_);
    CalibrationStore store(db);
    const RunId run = recordRun(db);
    geometry = store.add(kinematic(run, 0.2253));
    later = store.add(kinematic(run, 0.2254));
    actuator1 = store.add(sensors(run, 1, 4.2));
  }
  // The file as the first version of the store left it: calibration_use without a kind (the
  // table verbatim), no run_calibrations; geometry used, then later, then actuator 1's sensors,
  // which took the kinematic calibration out of use there.
  rawSql(
      "DROP TABLE calibration_use; DROP TABLE run_calibrations;"
      "CREATE TABLE calibration_use("
      "  id INTEGER PRIMARY KEY,"
      "  rig_id INTEGER NOT NULL REFERENCES rigs(id),"
      "  parameter_set_id INTEGER NOT NULL REFERENCES parameter_sets(id),"
      "  since TEXT NOT NULL);"
      "CREATE INDEX calibration_use_rig ON calibration_use(rig_id);"
      "INSERT INTO calibration_use(rig_id, parameter_set_id, since) VALUES"
      " (1, " +
      std::to_string(geometry) +
      ", '2026-12-17T03:40:00.000Z'),"
      " (1, " +
      std::to_string(later) +
      ", '2026-12-18T03:40:00.000Z'),"
      " (1, " +
      std::to_string(actuator1) + ", '2026-12-19T03:40:00.000Z');");
  RunDatabase db(path_);
  CalibrationStore store(db);
  const std::vector<CalibrationUse> h = store.history("joint prototype");
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[0].kind, "kinematic");
  EXPECT_EQ(h[0].since, "2026-12-17T03:40:00.000Z");
  EXPECT_EQ(h[1].kind, "kinematic");
  EXPECT_EQ(h[2].kind, "sensors1");
  // The last use of each kind is in use: the kinematic calibration is back beside the sensors.
  EXPECT_EQ(store.inUse("joint prototype", "kinematic"), later);
  EXPECT_EQ(store.inUse("joint prototype", "sensors1"), actuator1);
  // The upgraded table takes new uses and runs record their calibrations.
  store.use(geometry);
  EXPECT_EQ(store.inUse("joint prototype"), geometry);
  EXPECT_EQ(store.inUse("joint prototype", "sensors1"), actuator1);
  const RunId run = recordRun(db, geometry);
  store.recordRun(run, {geometry, actuator1});
  EXPECT_EQ(store.runCalibrations(run).size(), 2u);
  // A second open finds nothing to upgrade and changes nothing.
  CalibrationStore again(db);
  EXPECT_EQ(again.history("joint prototype").size(), 4u);
}

// One name for a sensor calibration: the wizard's first form (procedure "sensors", parameters
// named per actuator), stored before by an older program, reads as the command line's
// (procedure sensor_calibration, lvdt_gain, ..., settings.actuator) and keeps its kind, its use
// and its runs; its stored text, the record, is left as it was written. A calibration given in
// the first form now is stored in the one form.
TEST_F(CalibrationStoreTest, ASensorCalibrationOfTheWizardsFirstFormReadsAsTheOneForm) {
  RunDatabase db(path_);
  const RunId run = recordRun(db);
  ParameterSet old;
  old.rigId = db.findOrAddRig("joint prototype");
  old.kind = ParameterSetKind::Calibration;
  old.name = "sensors 2 (wizard, before)";
  old.content = R"({"schema": "rigbench-calibration/1", "rig": "joint prototype",
    "procedure": "sensors",
    "parameters": [{"name": "lvdt2_gain", "unit": "m/m", "value": 0.98, "std": 1.4e-4,
                    "fixed": false},
                   {"name": "force2_offset", "unit": "N", "value": -3.1, "std": 0.11,
                    "fixed": false},
                   {"name": "ks2", "unit": "N/m", "value": 3.9e6, "std": 4e4, "fixed": false}],
    "source_runs": [)" + std::to_string(run) + R"(], "settings": {"via": "workbench wizard"},
    "verdict": ""})";
  old.provenance = "sensors calibration from run " + std::to_string(run);
  const ParameterSetId id = db.addParameterSet(old);
  CalibrationStore store(db);
  const Calibration c = store.get(id);
  EXPECT_EQ(c.procedure, kSensorCalibrationProcedure);
  EXPECT_EQ(c.procedure, "sensor_calibration");
  ASSERT_NE(c.find("lvdt_gain"), nullptr);
  EXPECT_EQ(c.find("lvdt_gain")->value, 0.98);
  EXPECT_EQ(c.find("lvdt_gain")->unit, "");
  ASSERT_NE(c.find("force_offset"), nullptr);
  EXPECT_EQ(c.find("force_offset")->value, -3.1);
  ASSERT_NE(c.find("load_cell_stiffness"), nullptr);
  EXPECT_EQ(c.find("load_cell_stiffness")->standardDeviation, 4e4);
  EXPECT_EQ(c.find("lvdt2_gain"), nullptr);
  const nlohmann::json settings = nlohmann::json::parse(c.settingsJson);
  EXPECT_EQ(settings.at("actuator"), 2);
  EXPECT_EQ(settings.at("via"), "workbench wizard");
  EXPECT_EQ(useKind(c), "sensors2");
  store.use(id);
  EXPECT_EQ(store.inUse("joint prototype", "sensors2"), id);
  store.recordRun(run, {id});
  EXPECT_EQ(store.runCalibrations(run), std::vector<ParameterSetId>{id});
  EXPECT_EQ(nlohmann::json::parse(store.exportJson(id)).at("procedure"), "sensor_calibration");
  EXPECT_EQ(store.list().at(0).procedure, "sensor_calibration");
  EXPECT_EQ(db.parameterSet(id).content, old.content);  // the record as written

  // Given in the first form today: stored in the one form, as the command line stores it.
  const ParameterSetId now = store.add(sensors(run, 1, 4.2));
  const nlohmann::json stored = nlohmann::json::parse(db.parameterSet(now).content);
  EXPECT_EQ(stored.at("procedure"), "sensor_calibration");
  EXPECT_EQ(stored.at("parameters").at(0).at("name"), "lvdt_gain");
  EXPECT_EQ(stored.at("parameters").at(3).at("name"), "valve_current_offset");
  EXPECT_EQ(stored.at("settings").at("actuator"), 1);
  EXPECT_EQ(useKind(store.get(now)), "sensors1");
}

TEST_F(CalibrationStoreTest, ACalibrationRoundTripsWithValuesUncertaintiesSourcesAndSettings) {
  RunDatabase db(path_);
  CalibrationStore store(db);
  const RunId run = recordRun(db);
  const ParameterSetId id = store.add(kinematic(run, 0.225325819));
  const Calibration back = store.get(id);
  EXPECT_EQ(back.id, id);
  EXPECT_EQ(back.rig, "joint prototype");
  EXPECT_EQ(back.procedure, "kinematic");
  ASSERT_EQ(back.parameters.size(), 3u);
  EXPECT_EQ(back.find("k1")->value, 0.225325819);  // exact: JSON keeps round-trip precision
  EXPECT_EQ(back.find("k1")->standardDeviation, 8.8e-4);
  EXPECT_TRUE(back.find("k2")->fixed);
  EXPECT_EQ(back.find("psi")->unit, "rad");
  EXPECT_EQ(back.sourceRuns, std::vector<RunId>{run});
  EXPECT_EQ(nlohmann::json::parse(back.settingsJson)["poses"], 50);
  EXPECT_FALSE(back.createdAt.empty());
  // It is a parameter set of kind calibration, with its provenance.
  const ParameterSet set = db.parameterSet(id);
  EXPECT_EQ(set.kind, ParameterSetKind::Calibration);
  EXPECT_EQ(set.provenance, "kinematic calibration from run " + std::to_string(run));
}

TEST_F(CalibrationStoreTest, UseMarksOneInUsePerRigAndCanGoBackToAnEarlierOne) {
  RunDatabase db(path_);
  CalibrationStore store(db);
  const RunId run = recordRun(db);
  const ParameterSetId first = store.add(kinematic(run, 0.2250));
  const ParameterSetId second = store.add(kinematic(run, 0.2253));
  EXPECT_FALSE(store.inUse("joint prototype").has_value());
  store.use(first);
  EXPECT_EQ(store.inUse("joint prototype"), first);
  store.use(second);
  EXPECT_EQ(store.inUse("joint prototype"), second);
  store.use(first);  // back to the earlier one
  EXPECT_EQ(store.inUse("joint prototype"), first);
  const auto h = store.history("joint prototype");
  ASSERT_EQ(h.size(), 3u);
  EXPECT_EQ(h[1].calibration, second);
  EXPECT_EQ(store.list().size(), 2u);
  EXPECT_TRUE(store.list(std::string("another rig")).empty());
  EXPECT_TRUE(nlohmann::json::parse(store.exportJson(first))["in_use"].get<bool>());
  EXPECT_FALSE(nlohmann::json::parse(store.exportJson(second))["in_use"].get<bool>());
  // A second store on the same file sees the same (the table persists).
  CalibrationStore again(db);
  EXPECT_EQ(again.inUse("joint prototype"), first);
}

TEST_F(CalibrationStoreTest, ARunRecordsTheCalibrationItRanWith) {
  RunDatabase db(path_);
  CalibrationStore store(db);
  const ParameterSetId id = store.add(kinematic(recordRun(db), 0.2253));
  const RunId run = recordRun(db, id);
  EXPECT_EQ(db.run(run).spec.calibrationId, id);
}

TEST_F(CalibrationStoreTest, BadCalibrationsAreRefusedNamingTheFault) {
  RunDatabase db(path_);
  CalibrationStore store(db);
  const RunId run = recordRun(db);
  Calibration c = kinematic(run, 0.2253);
  c.parameters[2].standardDeviation = -1.0;
  try {
    store.add(c);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("psi"), std::string::npos) << e.what();
  }
  c = kinematic(run + 100, 0.2253);
  try {
    store.add(c);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("run " + std::to_string(run + 100) + " does not exist"),
              std::string::npos)
        << e.what();
  }
  c = kinematic(run, std::numeric_limits<double>::quiet_NaN());
  EXPECT_THROW(store.add(c), std::invalid_argument);
  c = kinematic(run, 0.2253);
  c.settingsJson = "[1,2]";
  EXPECT_THROW(store.add(c), std::invalid_argument);
  EXPECT_TRUE(store.list().empty());  // nothing half-saved
  EXPECT_THROW(store.get(99), std::out_of_range);
  EXPECT_THROW(store.use(99), std::out_of_range);
  // A model parameter set is no calibration.
  ParameterSet model;
  model.rigId = db.findOrAddRig("joint prototype");
  model.name = "thesis table 3.1";
  model.content = "{}";
  const ParameterSetId modelId = db.addParameterSet(model);
  EXPECT_THROW(store.get(modelId), std::out_of_range);
}

TEST_F(CalibrationStoreTest, AnIdentifiedModelRoundTripsAndIsExportedAndOnlyThen) {
  RunDatabase db(path_);
  CalibrationStore store(db);
  const RunId run = recordRun(db);
  Calibration c = kinematic(run, 0.2253);
  c.procedure = "actuator_identification";
  c.modelJson =
      R"({"arx":{"na":2,"nb":1,"nk":1,"a":[-1.5,0.7],"b":[0.2]},)"
      R"("response":[{"frequency_hz":1.0,"gain_db":-0.5,"phase_deg":-10.0,"coherence":0.99}]})";
  const ParameterSetId id = store.add(c);
  const Calibration back = store.get(id);
  EXPECT_EQ(nlohmann::json::parse(back.modelJson), nlohmann::json::parse(c.modelJson));
  const nlohmann::json exported = nlohmann::json::parse(store.exportJson(id));
  EXPECT_EQ(exported.at("model").at("arx").at("a").size(), 2u);
  // A calibration without a model stores no "model" key and reads back "{}".
  const ParameterSetId plain = store.add(kinematic(run, 0.2254));
  EXPECT_EQ(store.get(plain).modelJson, "{}");
  EXPECT_FALSE(nlohmann::json::parse(store.exportJson(plain)).contains("model"));
  // A model that is not a JSON object is refused by name.
  c.modelJson = "[1, 2]";
  try {
    store.add(c);
    ADD_FAILURE() << "a model that is a list was stored";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("calibration.model"), std::string::npos) << e.what();
  }
  c.modelJson = "{not json";
  EXPECT_THROW(store.add(c), std::invalid_argument);
}

TEST_F(CalibrationStoreTest, AnInMemoryDatabaseIsRefused) {
  RunDatabase db(":memory:");
  EXPECT_THROW(CalibrationStore store(db), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::db
