#include <cstdio>
#include <filesystem>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "db/rigLogTransfer.h"
#include "db/runDatabase.h"
#include "hw/experiment.h"
#include "sim/diagnosis/recordedRun.h"

#include "diagnosis/diagnosisTestRuns.h"

namespace rigbench::diagnosis {
namespace {

using ::testing::HasSubstr;
using testing::nominalConfig;
using testing::testLog;

std::string refusal(const db::RigLog& log) {
  try {
    (void)recordedRunFromRigLog(log, "runs/broken.csv", nominalConfig());
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(RecordedRun, ReadsTheDocumentedMetadataKeysAndStartsAtTheMeasuredAngle) {
  const db::RigLog log = testLog(nominalConfig(), "sine", 0.8, 3);
  const RecordedRun run = recordedRunFromRigLog(log, "runs/sine3.csv", nominalConfig());
  EXPECT_EQ(run.metadataForm, "documented");
  EXPECT_EQ(run.law.controller, ControllerKind::Pd);
  EXPECT_DOUBLE_EQ(run.law.pd.gains.kp, 632.0);
  EXPECT_DOUBLE_EQ(run.law.pd.gains.kd, 35.7);
  EXPECT_EQ(run.forceLoop.type, sim::ForceLoop::LeadLag);
  EXPECT_EQ(run.name, "sine3");
  EXPECT_EQ(run.size(), 801u);
  // The sine starts at 0.3 rad: the initial angle is the measured one (12-bit LVDT: ~1e-3 rad).
  EXPECT_NEAR(run.initialAngle, 0.3, 2e-3);
  EXPECT_EQ(run.initialAngle, run.measured.at("gamma").front());
}

TEST(RecordedRun, RefusesARunWithoutAControllerNamingTheKeyAndTheFile) {
  db::RigLog log = testLog(nominalConfig(), "sine", 0.8, 3);
  log.metadata.erase("controller");
  const std::string message = refusal(log);
  EXPECT_THAT(message, HasSubstr("runs/broken.csv"));
  EXPECT_THAT(message, HasSubstr("'controller'"));
  EXPECT_THAT(message, HasSubstr("missing"));
}

TEST(RecordedRun, RefusesARunWithoutItsForceLoopOrAGain) {
  db::RigLog log = testLog(nominalConfig(), "sine", 0.8, 3);
  log.metadata.erase("force_loop");
  EXPECT_THAT(refusal(log), HasSubstr("'force_loop'"));
  log = testLog(nominalConfig(), "sine", 0.8, 3);
  log.metadata["gains"] = {{"kp", 632.0}};
  EXPECT_THAT(refusal(log), HasSubstr("'gains.kd'"));
}

TEST(RecordedRun, RefusesATooShortRunAndOneWithoutItsReference) {
  EXPECT_THAT(refusal(testLog(nominalConfig(), "sine", 0.3, 3)), HasSubstr("too short"));
  db::RigLog log = testLog(nominalConfig(), "sine", 0.8, 3);
  log.columnNames[1] = "something_else";  // gamma_des
  EXPECT_THAT(refusal(log), HasSubstr("'gamma_des' is missing"));
}

TEST(RecordedRun, ReadsTheExperimentJsonKeysBeforeTheDocumentedOnes) {
  db::RigLog log = testLog(nominalConfig(), "sine", 0.8, 3);
  hw::Experiment e;
  e.forceLoop = "proportional";
  e.law.pd.gains.kp = 500.0;
  const nlohmann::json experiment = nlohmann::json::parse(hw::toJson(e));
  for (const auto& [key, value] : experiment.items()) log.metadata[key] = value;
  const RecordedRun run = recordedRunFromRigLog(log, "exported.csv", nominalConfig());
  EXPECT_EQ(run.metadataForm, "experiment");
  EXPECT_DOUBLE_EQ(run.law.pd.gains.kp, 500.0);  // not the documented 632
  EXPECT_EQ(run.forceLoop.type, sim::ForceLoop::Proportional);
  // Without forceLoop the experiment form cannot be replayed: refused, naming it.
  log.metadata.erase("forceLoop");
  EXPECT_THAT(refusal(log), HasSubstr("'forceLoop'"));
}

TEST(RecordedRun, LoadsARunFromTheDatabaseByIdAndRefusesAnUnknownFile) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "diagnosisRecordedRunTest.db").string();
  std::filesystem::remove(path);
  {
    db::RunDatabase database(path);
    db::importRigLog(database, testLog(nominalConfig(), "step", 0.8, 5));
  }
  const RecordedRun run = loadRecordedRun("1", path, nominalConfig());
  EXPECT_EQ(run.name, "run 1");
  EXPECT_EQ(run.size(), 801u);
  EXPECT_DOUBLE_EQ(run.law.pd.gains.kp, 632.0);
  std::filesystem::remove(path);
  try {
    (void)loadRecordedRun("no/such/run.csv", "", nominalConfig());
    FAIL() << "an unknown file was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no/such/run.csv"));
  }
}

}  // namespace
}  // namespace rigbench::diagnosis
