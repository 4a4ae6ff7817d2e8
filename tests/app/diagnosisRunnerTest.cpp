#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QLabel>
#include <QPushButton>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>

#include "app/gui/diagnosisRunner.h"
#include "db/rigLogTransfer.h"
#include "db/runDatabase.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#include "widgets/diagnosisPanel.h"

#include "diagnosis/diagnosisTestRuns.h"

namespace rigbench::app {
namespace {

using ::testing::HasSubstr;
using widgets::DiagnosisPanel;

QApplication& application() {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "app_tests";
  static char* argv[] = {name, nullptr};
  static QApplication* app = new QApplication(argc, argv);  // never destroyed (see widgets tests)
  return *app;
}

bool waitUntil(const std::function<bool()>& done, int ms) {
  QElapsedTimer timer;
  timer.start();
  while (!done() && timer.elapsed() < ms) {
    QApplication::processEvents(QEventLoop::AllEvents, 20);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return done();
}

/// The temporary augmented files the runner writes (and must remove).
std::set<std::string> augmentedTemporaries() {
  std::set<std::string> out;
  for (const auto& e :
       std::filesystem::directory_iterator(std::filesystem::temp_directory_path())) {
    const std::string name = e.path().filename().string();
    if (name.rfind("rigbench-augmented-", 0) == 0) out.insert(name);
  }
  return out;
}

std::size_t parameterSetCount(db::RunDatabase& database) {
  std::size_t n = 0;
  for (const db::Rig& rig : database.rigs()) n += database.parameterSets(rig.id).size();
  return n;
}

/// The fast seeded case of tests/diagnosis (3 diagnosis runs and 1 held-out run of 1.2 s with
/// their own noise seeds), made with a backlash of 5 mrad and stored in a run database.
class DiagnosisRunnerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    application();
    ASSERT_TRUE(dir_.isValid());
    path_ = QString(dir_.path() + QStringLiteral("/runs.db")).toStdString();
    sim::JointSimulatorConfig truth = diagnosis::testing::nominalConfig();
    truth.effects.backlash.enabled = true;
    truth.effects.backlash.width = 0.005;
    db::RunDatabase database(path_);
    const std::vector<std::pair<const char*, std::uint64_t>> runs = {
        {"standard", 11}, {"step", 12}, {"sine", 13}, {"chirp", 14}};
    for (const auto& [kind, seed] : runs) {
      ids_.push_back(
          db::importRigLog(database, diagnosis::testing::testLog(truth, kind, 1.2, seed)).run);
    }
  }

  void prepare(DiagnosisPanel& panel) const {
    DiagnosisRunnerOptions options;
    options.databasePath = path_;
    panel.setRunner(makeDiagnosisRunner(options));
    panel.addRuns({ids_[0], ids_[1], ids_[2]}, true);
    panel.addRuns({ids_[3]}, false);
    panel.setEffects({"backlash"});
    panel.setFitSeconds(1.2);
    panel.setJobs(2);
  }

  QTemporaryDir dir_;
  std::string path_;
  std::vector<db::RunId> ids_;
};

TEST_F(DiagnosisRunnerTest, ThePanelDiagnosesStoredRunsAndFindsTheBacklashTheyWereMadeWith) {
  db::RunDatabase database(path_);
  DiagnosisPanel panel;
  panel.setDatabase(&database);
  prepare(panel);
  QDir().mkpath(QStringLiteral(RIGBENCH_SCREENSHOT_DIR));
  ASSERT_TRUE(panel.start()) << panel.statusText().toStdString();
  ASSERT_TRUE(waitUntil([&] { return !panel.busy(); }, 600000));
  ASSERT_EQ(panel.state(), DiagnosisPanel::State::Finished) << panel.statusText().toStdString();
  const nlohmann::json& report = panel.outcome().report;
  EXPECT_EQ(report.at("schema"), "rigbench-diagnosis/1");
  ASSERT_EQ(report.at("verdict").at("kind"), "effect");
  ASSERT_EQ(report.at("verdict").at("effects"), nlohmann::json::array({"backlash"}));
  const double width = report.at("verdict").at("parameters").at("backlash.width").get<double>();
  EXPECT_NEAR(width, 0.005, 0.15 * 0.005);  // as tests/diagnosis: within 15 % of the truth
  EXPECT_EQ(report.at("heldOut").at("mode"), "given");
  EXPECT_GT(report.at("heldOut").at("shrink").get<double>(), 0.5);
  EXPECT_THAT(panel.verdictLabel().text().toStdString(), HasSubstr("backlash"));
  // The augmented model is the truth up to the fitted width: on the held-out run its angle
  // residual is at its floor (ratio about 1), far above the floor of the nominal model it was
  // first measured against (0.05 then: the whole backlash counted as floor).
  for (const nlohmann::json& run : report.at("runs")) {
    if (!run.at("heldOut").get<bool>()) continue;
    for (const nlohmann::json& c : run.at("channels")) {
      if (c.at("channel") != "gamma") continue;
      EXPECT_GT(c.at("ratioToFloorBefore").get<double>(), 3.0);
      EXPECT_GT(c.at("ratioToFloorAfter").get<double>(), 0.5);
      EXPECT_LT(c.at("ratioToFloorAfter").get<double>(), 2.0);
    }
  }

  // Curves for every run's angle, on the run's time base (1.2 s at 1 kHz).
  int gammaCurves = 0;
  for (const widgets::DiagnosisChannelCurves& c : panel.outcome().curves) {
    if (c.channel != "gamma") continue;
    ++gammaCurves;
    EXPECT_EQ(c.t.size(), c.residualBefore.size());
    EXPECT_EQ(c.t.size(), c.residualAfter.size());
    EXPECT_NEAR(c.t.back() - c.t.front(), 1.2, 2e-3);
    EXPECT_GT(c.floorSigma, 0.0);
    EXPECT_EQ(c.frequencyHz.size(), c.spectrumBefore.size());
  }
  EXPECT_EQ(gammaCurves, 4);
  EXPECT_EQ(panel.outcome().bounds.at("backlash.width").low, 0.001);  // the catalogue's bounds
  EXPECT_EQ(panel.outcome().bounds.at("backlash.width").high, 0.01);

  // The augmented model loads as the simulator's configuration with the fitted width.
  const std::string toml = QString(dir_.path() + QStringLiteral("/augmented.toml")).toStdString();
  panel.saveAugmentedFile(toml);
  const sim::JointSimulatorConfig augmented = sim::loadJointSimulatorConfig(toml);
  EXPECT_TRUE(augmented.effects.backlash.enabled);
  EXPECT_DOUBLE_EQ(augmented.effects.backlash.width, width);

  // Screenshots of the real case: the verdict, and the held-out run's localisation.
  for (const auto& [px, py] : {std::pair{1366, 768}}) {
    panel.resize(px, py);
    panel.show();
    panel.resultTabs().setCurrentIndex(0);
    QApplication::processEvents();
    panel.grab().save(
        QStringLiteral(RIGBENCH_SCREENSHOT_DIR "/diagnosisPanel_backlash_verdict_%1x%2.png")
            .arg(px)
            .arg(py));
    panel.resultTabs().setCurrentIndex(1);
    EXPECT_TRUE(panel.selectCurves("run " + std::to_string(ids_[3]), "gamma"));
    QApplication::processEvents();
    panel.grab().save(
        QStringLiteral(RIGBENCH_SCREENSHOT_DIR "/diagnosisPanel_backlash_localisation_%1x%2.png")
            .arg(px)
            .arg(py));
  }

  // Saved as a parameter set, with the runs in its provenance.
  const db::ParameterSetId id = panel.saveAugmentedParameterSet("backlash 5 mrad");
  const db::ParameterSet set = database.parameterSet(id);
  EXPECT_EQ(set.content, panel.outcome().augmentedToml);
  EXPECT_THAT(set.provenance, HasSubstr("verdict effect backlash"));
  EXPECT_THAT(set.provenance, HasSubstr("#" + std::to_string(ids_[3])));
  panel.setDatabase(nullptr);
}

TEST_F(DiagnosisRunnerTest, CancellingMidwayLeavesNoResultNoParameterSetAndNoFile) {
  db::RunDatabase database(path_);
  const std::set<std::string> before = augmentedTemporaries();
  DiagnosisPanel panel;
  panel.setDatabase(&database);
  prepare(panel);
  ASSERT_TRUE(panel.start());
  // Midway: the first candidate has been fitted, the others not yet.
  ASSERT_TRUE(waitUntil(
      [&] {
        for (const QString& line : panel.progressLines()) {
          if (line.contains(QStringLiteral("fitted"))) return true;
        }
        return !panel.busy();
      },
      600000));
  ASSERT_TRUE(panel.busy()) << "the diagnosis ended before it could be cancelled";
  QElapsedTimer sinceCancel;
  sinceCancel.start();
  panel.cancel();
  EXPECT_EQ(panel.state(), DiagnosisPanel::State::Cancelling);
  ASSERT_TRUE(waitUntil([&] { return !panel.busy(); }, 60000));
  RecordProperty("cancelToEndMs", static_cast<int>(sinceCancel.elapsed()));
  EXPECT_EQ(panel.state(), DiagnosisPanel::State::Cancelled) << panel.statusText().toStdString();
  EXPECT_FALSE(panel.hasOutcome());
  EXPECT_THROW(panel.saveAugmentedParameterSet("half"), std::logic_error);
  EXPECT_EQ(parameterSetCount(database), 0u);
  EXPECT_EQ(augmentedTemporaries(), before);
  // The runs are untouched and can be diagnosed again.
  EXPECT_EQ(database.findRuns().size(), 4u);
  EXPECT_TRUE(panel.startButton().isEnabled());
  panel.setDatabase(nullptr);
}

TEST_F(DiagnosisRunnerTest, ARunThatIsNotInTheDatabaseFailsNamingIt) {
  DiagnosisPanel panel;
  DiagnosisRunnerOptions options;
  options.databasePath = path_;
  panel.setRunner(makeDiagnosisRunner(options));
  panel.addRuns({ids_[0], 999}, true);
  panel.setLeaveOneRunOut(true);
  ASSERT_TRUE(panel.start());
  ASSERT_TRUE(waitUntil([&] { return !panel.busy(); }, 60000));
  EXPECT_EQ(panel.state(), DiagnosisPanel::State::Failed);
  EXPECT_THAT(panel.statusText().toStdString(), HasSubstr("run 999"));
}

}  // namespace
}  // namespace rigbench::app
