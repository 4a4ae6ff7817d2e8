#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <QElapsedTimer>
#include <QLabel>
#include <QPixmap>
#include <QPushButton>
#include <QSignalSpy>
#include <QSvgRenderer>
#include <QTabWidget>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTest>
#include <QTimer>

#include "db/runDatabase.h"
#include "widgets/diagnosisPanel.h"
#include "widgets/widgetsTestSupport.h"

namespace rigbench::widgets {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

/// A report in the schema of docs/diagnosis.md: the backlash case of its speed table (width
/// 0.00497 rad +- 2.3e-5 by curvature, held-out NRMSE 0.197 -> 0.058), two runs.
json knownReport() {
  json j;
  j["schema"] = "rigbench-diagnosis/1";
  j["parameterFile"] = "resources/rig.toml";
  j["catalogue"] = "resources/effects-catalogue.toml";
  j["verdict"] = {{"kind", "effect"},
                  {"effects", {"backlash"}},
                  {"parameters", {{"backlash.width", 0.00497}}},
                  {"uncertainty", {{"backlash.width", 2.3e-5}}},
                  {"confidence", 0.93},
                  {"reason", "backlash explains 97 % of the held-out gap"}};
  j["heldOut"] = {{"mode", "given"},
                  {"runs", {"prbs6"}},
                  {"nrmseBefore", 0.197},
                  {"nrmseAfter", 0.058},
                  {"shrinkAllChannels", 1.0 - 0.058 / 0.197},
                  {"comparedChannels", 9},
                  {"localisedChannels", 4},
                  {"nrmseBeforeLocalised", 0.40},
                  {"nrmseAfterLocalised", 0.08},
                  {"shrinkLocalised", 0.8},
                  {"shrink", 0.8},
                  {"shrinkBasis", "localised"}};
  j["residualEnergy"] = {{"nominalDiagnosis", 41.5}, {"nominalHeldOut", 38.2}};
  j["lvdtNoiseRatio"] = 1.02;
  j["effectiveSamples"] = 900.0;
  j["candidates"] = json::array({{{"name", "backlash"},
                                  {"parameters", {{"backlash.width", 0.00497}}},
                                  {"uncertainty", {{"backlash.width", 2.3e-5}}},
                                  {"parameterCount", 1},
                                  {"fitEnergy", 1.9},
                                  {"heldOutEnergy", 2.1},
                                  {"heldOutNrmse", 0.058},
                                  {"criterion", 512.0},
                                  {"explained", 0.97},
                                  {"rank", 1}},
                                 {{"name", "nominal"},
                                  {"parameters", {{"nominal.inertia", 0.74}}},
                                  {"uncertainty", json::object()},
                                  {"parameterCount", 4},
                                  {"fitEnergy", 20.5},
                                  {"heldOutEnergy", 22.0},
                                  {"heldOutNrmse", 0.15},
                                  {"criterion", 2800.0},
                                  {"explained", 0.44},
                                  {"rank", 2}},
                                 {{"name", "none"},
                                  {"parameters", json::object()},
                                  {"parameterCount", 0},
                                  {"fitEnergy", 41.5},
                                  {"heldOutEnergy", 38.2},
                                  {"heldOutNrmse", 0.197},
                                  {"criterion", nullptr},
                                  {"explained", 0.0},
                                  {"rank", 3}}});
  const json channels = json::array({{{"channel", "gamma"},
                                      {"floor", 2.0e-5},
                                      {"nrmseBefore", 0.197},
                                      {"nrmseAfter", 0.058},
                                      {"fitPercentBefore", 80.3},
                                      {"fitPercentAfter", 94.2},
                                      {"energyBefore", 40.0},
                                      {"energyAfter", 2.0},
                                      {"significantBefore", true},
                                      {"significantAfter", false},
                                      {"ratioToFloorBefore", 6.3},
                                      {"ratioToFloorAfter", 1.4},
                                      {"whitenessAfter", {{"white", true}}}},
                                     {{"channel", "fs1"},
                                      {"floor", 0.8},
                                      {"nrmseBefore", 0.31},
                                      {"nrmseAfter", 0.12},
                                      {"fitPercentBefore", 69.0},
                                      {"fitPercentAfter", 88.0},
                                      {"energyBefore", 9.0},
                                      {"energyAfter", 1.5}}});
  const json localisation = {{"windows", json::array({{{"channel", "gamma"},
                                                       {"start", 0.4},
                                                       {"end", 0.6},
                                                       {"peakRatio", 7.5},
                                                       {"rmsRatioBefore", 6.0},
                                                       {"rmsRatioAfter", 1.2},
                                                       {"shrink", 0.8},
                                                       {"score", 0.55}}})},
                             {"bands", json::array({{{"channel", "gamma"},
                                                     {"fLowHz", 8.0},
                                                     {"fHighHz", 12.0},
                                                     {"peakHz", 10.0},
                                                     {"peakRatio", 30.0},
                                                     {"score", 0.6},
                                                     {"powerShrink", 0.9}}})},
                             {"regions", json::array({{{"channel", "gamma"},
                                                       {"variable", "velocity"},
                                                       {"low", -0.2},
                                                       {"high", 0.2},
                                                       {"samples", 420},
                                                       {"ratioToFloorBefore", 8.1},
                                                       {"ratioToFloorAfter", 1.3},
                                                       {"score", 0.4}}})}};
  j["runs"] = json::array({{{"name", "standard0"},
                            {"heldOut", false},
                            {"channels", channels},
                            {"localisation", localisation}},
                           {{"name", "prbs6"},
                            {"heldOut", true},
                            {"channels", channels},
                            {"localisation", localisation}}});
  return j;
}

/// A 10 Hz residual of 1e-4 rad (before) and 1e-5 rad (after) for 1 s at 1 kHz; spectra with a
/// peak at 10 Hz.
DiagnosisChannelCurves knownCurves(const std::string& run) {
  DiagnosisChannelCurves c;
  c.run = run;
  c.channel = "gamma";
  for (int k = 0; k < 1000; ++k) {
    const double t = 1e-3 * k;
    c.t.push_back(t);
    c.residualBefore.push_back(1e-4 * std::sin(2.0 * kPi * 10.0 * t));
    c.residualAfter.push_back(1e-5 * std::sin(2.0 * kPi * 10.0 * t));
  }
  c.floorSigma = 2.0e-5;
  for (int k = 0; k <= 128; ++k) {
    const double f = 500.0 * k / 128.0;
    c.frequencyHz.push_back(f);
    const double peak = std::exp(-std::pow((f - 10.0) / 2.0, 2));
    c.spectrumBefore.push_back(1e-9 + 1e-6 * peak);
    c.spectrumAfter.push_back(1e-9 + 1e-8 * peak);
    c.floorSpectrum.push_back(1e-9);
  }
  return c;
}

DiagnosisOutcome knownOutcome() {
  DiagnosisOutcome o;
  o.report = knownReport();
  o.curves = {knownCurves("standard0"), knownCurves("prbs6")};
  o.bounds["backlash.width"] = {0.001, 0.01, false};
  o.bounds["nominal.inertia"] = {0.8, 1.2, true};
  o.augmentedToml = "# augmented\n[effects.backlash]\nenabled = true\nwidth = 0.00497\n";
  o.provenance = "test: runs 1, 2";
  return o;
}

QString cell(QTableWidget& t, int row, int column) {
  const QTableWidgetItem* item = t.item(row, column);
  return item != nullptr ? item->text() : QString();
}

/// The row whose first cell is `first` (and second `second` when given), or -1.
int findRow(QTableWidget& t, const QString& first, const QString& second = QString()) {
  for (int r = 0; r < t.rowCount(); ++r) {
    if (cell(t, r, 0) == first && (second.isEmpty() || cell(t, r, 1) == second)) return r;
  }
  return -1;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void saveScreenshot(QWidget& w, int width, int height, const std::string& file) {
  w.resize(width, height);
  w.show();
  QApplication::processEvents();
  const QPixmap shot = w.grab();
  ASSERT_FALSE(shot.isNull());
  EXPECT_TRUE(shot.save(QString::fromStdString(test::screenshotPath(file))));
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

TEST(DiagnosisPanel, AKnownReportShowsItsVerdictParametersBoundsAndRanking) {
  test::application();
  DiagnosisPanel panel;
  panel.showOutcome(knownOutcome());
  EXPECT_TRUE(panel.hasOutcome());
  const QString verdict = panel.verdictLabel().text();
  EXPECT_THAT(verdict.toStdString(), HasSubstr("effect"));
  EXPECT_THAT(verdict.toStdString(), HasSubstr("backlash"));
  EXPECT_THAT(verdict.toStdString(), HasSubstr("confidence 0.93"));

  QTableWidget& p = panel.parameterTable();
  ASSERT_EQ(p.rowCount(), 1);
  EXPECT_EQ(cell(p, 0, 0), QStringLiteral("backlash.width"));
  EXPECT_DOUBLE_EQ(cell(p, 0, 1).toDouble(), 0.00497);
  EXPECT_DOUBLE_EQ(cell(p, 0, 2).toDouble(), 2.3e-5);
  EXPECT_EQ(cell(p, 0, 3), QStringLiteral("[0.001, 0.01]"));

  QTableWidget& c = panel.candidateTable();
  ASSERT_EQ(c.rowCount(), 3);
  EXPECT_EQ(cell(c, 0, 1), QStringLiteral("backlash"));
  EXPECT_EQ(cell(c, 1, 1), QStringLiteral("nominal"));
  EXPECT_EQ(cell(c, 2, 1), QStringLiteral("none"));
  EXPECT_EQ(cell(c, 0, 2),
            QStringLiteral("backlash.width = 0.00497 \u00b1 2.3e-05  [0.001, 0.01]"));
  EXPECT_THAT(cell(c, 1, 2).toStdString(), HasSubstr("[0.8, 1.2] x nominal"));  // factor bounds
  EXPECT_DOUBLE_EQ(cell(c, 0, 5).toDouble(), 2.1);                              // held-out energy
  EXPECT_EQ(cell(c, 0, 7), QStringLiteral("70.6 %"));  // NRMSE shrink 1 - 0.058 / 0.197
  EXPECT_EQ(cell(c, 2, 7), QStringLiteral("0.0 %"));   // none is the nominal model
  EXPECT_EQ(cell(c, 0, 8), QStringLiteral("97.0 %"));  // gap explained
  EXPECT_EQ(cell(c, 2, 9), QStringLiteral("-"));       // null criterion

  // The headline shrink is over the localised channels, the all-channel one beside it.
  const std::string summary = panel.summaryLabel().text().toStdString();
  EXPECT_THAT(summary, HasSubstr("shrink <b>80.0 %</b> (over the 4 of 9 channels where the gap "
                                 "was localised: 0.4 \u2192 0.08)"));
  EXPECT_THAT(summary, HasSubstr("0.197 (nominal) \u2192 0.058 (augmented): shrink 70.6 %"));
}

TEST(DiagnosisPanel, TheHeldOutTableListsOnlyTheHeldOutRunBeforeAndAfter) {
  test::application();
  DiagnosisPanel panel;
  panel.showOutcome(knownOutcome());
  QTableWidget& h = panel.heldOutTable();
  ASSERT_EQ(h.rowCount(), 2);  // prbs6: gamma, fs1; the diagnosis run is not listed
  const int row = findRow(h, QStringLiteral("prbs6"), QStringLiteral("gamma"));
  ASSERT_GE(row, 0);
  EXPECT_DOUBLE_EQ(cell(h, row, 2).toDouble(), 0.197);
  EXPECT_DOUBLE_EQ(cell(h, row, 3).toDouble(), 0.058);
  EXPECT_DOUBLE_EQ(cell(h, row, 4).toDouble(), 80.3);
  EXPECT_DOUBLE_EQ(cell(h, row, 5).toDouble(), 94.2);
  EXPECT_EQ(cell(h, row, 8), QStringLiteral("yes"));  // significant before: in the shrink
  EXPECT_EQ(findRow(h, QStringLiteral("standard0")), -1);
}

TEST(DiagnosisPanel, LeaveOneRunOutReportsListEveryRunAsPredicted) {
  test::application();
  DiagnosisOutcome o = knownOutcome();
  o.report["heldOut"]["mode"] = "leave-one-run-out";
  DiagnosisPanel panel;
  panel.showOutcome(o);
  EXPECT_EQ(panel.heldOutTable().rowCount(), 4);
}

TEST(DiagnosisPanel, TheLocalisationTablesShowTheSelectedRunsChannelsAndRegions) {
  test::application();
  DiagnosisPanel panel;
  panel.showOutcome(knownOutcome());
  ASSERT_TRUE(panel.selectCurves("prbs6", "gamma"));
  QTableWidget& ch = panel.channelTable();
  ASSERT_EQ(ch.rowCount(), 2);
  EXPECT_EQ(cell(ch, 0, 1), QStringLiteral("2e-05 rad"));
  EXPECT_DOUBLE_EQ(cell(ch, 0, 2).toDouble(), 6.3);
  EXPECT_DOUBLE_EQ(cell(ch, 0, 3).toDouble(), 1.4);
  EXPECT_EQ(cell(ch, 0, 4), QStringLiteral("yes"));
  EXPECT_EQ(cell(ch, 0, 5), QStringLiteral("no"));
  EXPECT_EQ(cell(ch, 1, 1), QStringLiteral("0.8 N"));
  QTableWidget& reg = panel.regionTable();
  ASSERT_EQ(reg.rowCount(), 1);
  EXPECT_EQ(cell(reg, 0, 1), QStringLiteral("velocity"));
  EXPECT_EQ(cell(reg, 0, 2), QStringLiteral("-0.2 to 0.2 rad/s"));
  EXPECT_FALSE(panel.selectCurves("prbs6", "tau_cmd"));  // no curves for it
  EXPECT_FALSE(panel.selectCurves("no such run", "gamma"));
}

TEST(DiagnosisPanel, RefusesAReportOfAnotherSchema) {
  test::application();
  DiagnosisPanel panel;
  DiagnosisOutcome o = knownOutcome();
  o.report["schema"] = "something/2";
  EXPECT_THROW(panel.showOutcome(o), std::invalid_argument);
  o = knownOutcome();
  o.report.erase("verdict");
  EXPECT_THROW(panel.showOutcome(o), std::invalid_argument);
  EXPECT_FALSE(panel.hasOutcome());
}

TEST(DiagnosisPanel, ExportWritesTheReportBackUnchangedTheModelAndReadableFigures) {
  test::application();
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  DiagnosisPanel panel;
  EXPECT_THROW(panel.exportReport(dir.path().toStdString()), std::logic_error);
  panel.showOutcome(knownOutcome());
  const std::string out = dir.path().toStdString() + "/report";
  panel.exportReport(out);
  EXPECT_EQ(json::parse(readFile(out + "/diagnosis.json")), knownReport());
  EXPECT_EQ(readFile(out + "/augmented.toml"), knownOutcome().augmentedToml);
  for (const char* f :
       {"residual_prbs6_gamma", "spectrum_prbs6_gamma", "residual_standard0_gamma", "candidates"}) {
    const QString png = QString::fromStdString(out + "/" + f + ".png");
    EXPECT_FALSE(QPixmap(png).isNull()) << f;
    QSvgRenderer svg(QString::fromStdString(out + "/" + f + ".svg"));
    EXPECT_TRUE(svg.isValid()) << f;
  }
  panel.saveAugmentedFile(out + "/copy.toml");
  EXPECT_EQ(readFile(out + "/copy.toml"), knownOutcome().augmentedToml);
}

TEST(DiagnosisPanel, SavesTheAugmentedModelAsAParameterSetWithItsProvenance) {
  test::application();
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  db::RunDatabase database(QString(dir.path() + QStringLiteral("/runs.db")).toStdString());
  DiagnosisPanel panel;
  panel.setDatabase(&database);
  EXPECT_THROW(panel.saveAugmentedParameterSet("x"), std::logic_error);
  panel.showOutcome(knownOutcome());
  const db::ParameterSetId id = panel.saveAugmentedParameterSet("diagnosed backlash");
  const db::ParameterSet set = database.parameterSet(id);
  EXPECT_EQ(set.name, "diagnosed backlash");
  EXPECT_EQ(set.kind, db::ParameterSetKind::Model);
  EXPECT_EQ(set.content, knownOutcome().augmentedToml);
  EXPECT_EQ(set.provenance, "test: runs 1, 2");
  panel.setDatabase(nullptr);
}

TEST(DiagnosisPanel, RefusesToStartWithoutRunsOrWithOneRunAndNothingHeldOut) {
  test::application();
  DiagnosisPanel panel;
  EXPECT_FALSE(panel.start());
  EXPECT_THAT(panel.statusText().toStdString(), HasSubstr("runner"));
  panel.setRunner([](const DiagnosisRequest&, const std::atomic<bool>&, const DiagnosisProgress&) {
    return knownOutcome();
  });
  EXPECT_FALSE(panel.start());
  EXPECT_THAT(panel.statusText().toStdString(), HasSubstr("No run"));
  panel.addRuns({7}, true);
  EXPECT_FALSE(panel.start());
  EXPECT_THAT(panel.statusText().toStdString(), HasSubstr("One run"));
  panel.addRuns({8}, false);
  const DiagnosisRequest r = panel.request();
  EXPECT_EQ(r.diagnosis, std::vector<db::RunId>{7});
  EXPECT_EQ(r.heldOut, std::vector<db::RunId>{8});
  panel.setLeaveOneRunOut(true);
  EXPECT_EQ(panel.request().diagnosis, (std::vector<db::RunId>{7, 8}));
  EXPECT_TRUE(panel.request().heldOut.empty());
}

TEST(DiagnosisPanel, RunsTheRunnerOnAWorkerThreadAndShowsItsOutcome) {
  test::application();
  DiagnosisPanel panel;
  std::atomic<bool> onGuiThread{true};
  const std::thread::id gui = std::this_thread::get_id();
  DiagnosisRequest seen;
  panel.setRunner(
      [&](const DiagnosisRequest& r, const std::atomic<bool>&, const DiagnosisProgress& progress) {
        onGuiThread = std::this_thread::get_id() == gui;
        seen = r;
        progress("diagnose: fitted backlash (1/1)");
        return knownOutcome();
      });
  panel.addRuns({3, 4}, true);
  panel.addRuns({5}, false);
  panel.setEffects({"backlash", "resonance"});
  panel.setJobs(2);
  ASSERT_TRUE(panel.start());
  ASSERT_TRUE(waitUntil([&] { return !panel.busy(); }, 10000));
  EXPECT_EQ(panel.state(), DiagnosisPanel::State::Finished) << panel.statusText().toStdString();
  EXPECT_FALSE(onGuiThread);
  EXPECT_EQ(seen.diagnosis, (std::vector<db::RunId>{3, 4}));
  EXPECT_EQ(seen.heldOut, std::vector<db::RunId>{5});
  EXPECT_EQ(seen.effects, (std::vector<std::string>{"backlash", "resonance"}));
  EXPECT_EQ(seen.jobs, 2);
  EXPECT_TRUE(panel.hasOutcome());
  EXPECT_EQ(panel.progressLines(), QStringList{QStringLiteral("diagnose: fitted backlash (1/1)")});
  EXPECT_THAT(panel.verdictLabel().text().toStdString(), HasSubstr("backlash"));
}

TEST(DiagnosisPanel, CancelStopsTheWorkerAndLeavesNoResultWhileTheGuiKeepsRunning) {
  test::application();
  DiagnosisPanel panel;
  std::atomic<bool> started{false};
  panel.setRunner([&](const DiagnosisRequest&, const std::atomic<bool>& cancel,
                      const DiagnosisProgress&) -> DiagnosisOutcome {
    started = true;
    while (!cancel) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    throw std::runtime_error("diagnosis cancelled");
  });
  panel.addRuns({1, 2}, true);
  panel.setLeaveOneRunOut(true);
  ASSERT_TRUE(panel.start());
  EXPECT_FALSE(panel.start());  // one at a time
  ASSERT_TRUE(waitUntil([&] { return started.load(); }, 5000));
  // The GUI thread is free: a timer fires while the worker runs.
  bool fired = false;
  QTimer::singleShot(10, [&] { fired = true; });
  ASSERT_TRUE(waitUntil([&] { return fired; }, 2000));
  EXPECT_TRUE(panel.busy());
  EXPECT_TRUE(panel.cancelButton().isEnabled());
  panel.cancel();
  ASSERT_TRUE(waitUntil([&] { return !panel.busy(); }, 5000));
  EXPECT_EQ(panel.state(), DiagnosisPanel::State::Cancelled);
  EXPECT_THAT(panel.statusText().toStdString(), HasSubstr("nothing was saved"));
  EXPECT_FALSE(panel.hasOutcome());
  EXPECT_TRUE(panel.startButton().isEnabled());
}

TEST(DiagnosisPanel, AFailingRunnerIsReportedWithItsMessage) {
  test::application();
  DiagnosisPanel panel;
  panel.setRunner([](const DiagnosisRequest&, const std::atomic<bool>&,
                     const DiagnosisProgress&) -> DiagnosisOutcome {
    throw std::invalid_argument("run 2: cannot replay: metadata key 'gains' is missing");
  });
  panel.addRuns({1, 2}, true);
  panel.setLeaveOneRunOut(true);
  QSignalSpy ended(&panel, &DiagnosisPanel::diagnosisEnded);
  ASSERT_TRUE(panel.start());
  ASSERT_TRUE(ended.wait(5000));
  EXPECT_EQ(panel.state(), DiagnosisPanel::State::Failed);
  EXPECT_THAT(panel.statusText().toStdString(), HasSubstr("metadata key 'gains' is missing"));
}

TEST(DiagnosisPanel, DestroyingThePanelDuringARunCancelsAndJoinsTheWorker) {
  test::application();
  std::atomic<bool> started{false}, sawCancel{false};
  {
    DiagnosisPanel panel;
    panel.setRunner([&](const DiagnosisRequest&, const std::atomic<bool>& cancel,
                        const DiagnosisProgress&) -> DiagnosisOutcome {
      started = true;
      while (!cancel) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      sawCancel = true;
      throw std::runtime_error("cancelled");
    });
    panel.addRuns({1, 2}, true);
    panel.setLeaveOneRunOut(true);
    ASSERT_TRUE(panel.start());
    ASSERT_TRUE(waitUntil([&] { return started.load(); }, 5000));
  }
  EXPECT_TRUE(sawCancel);
  QApplication::processEvents();  // the worker's queued end is dropped with the panel
}

TEST(DiagnosisPanel, ScreenshotsAt1366x768And1920x1200) {
  test::application();
  DiagnosisPanel panel;
  panel.addRuns({1, 2, 3}, true);
  panel.addRuns({4}, false);
  panel.showOutcome(knownOutcome());
  saveScreenshot(panel, 1366, 768, "diagnosisPanel_verdict_1366x768.png");
  panel.resultTabs().setCurrentIndex(1);
  ASSERT_TRUE(panel.selectCurves("prbs6", "gamma"));
  saveScreenshot(panel, 1366, 768, "diagnosisPanel_localisation_1366x768.png");
  saveScreenshot(panel, 1920, 1200, "diagnosisPanel_localisation_1920x1200.png");
  panel.resultTabs().setCurrentIndex(2);
  saveScreenshot(panel, 1920, 1200, "diagnosisPanel_heldOut_1920x1200.png");
}

}  // namespace
}  // namespace rigbench::widgets
