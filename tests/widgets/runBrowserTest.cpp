#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <QFile>
#include <QFileInfo>
#include <QPixmap>
#include <QSvgRenderer>
#include <QTableView>
#include <QTemporaryDir>

#include "db/calibrationStore.h"
#include "db/rigLogTransfer.h"
#include "db/runDatabase.h"
#include "widgets/channelPlot.h"
#include "widgets/runBrowser.h"
#include "widgets/runTableModel.h"
#include "widgets/widgetsTestSupport.h"

namespace rigbench::widgets {
namespace {

using ::testing::HasSubstr;

const std::string kGoodPd = std::string(RIGBENCH_TEST_DATA_DIR) + "/db/goodPd.csv";

std::string readFile(const std::string& path) {
  QFile file(QString::fromStdString(path));
  if (!file.open(QIODevice::ReadOnly)) return {};
  return file.readAll().toStdString();
}

void saveScreenshot(QWidget& widget, const std::string& file) {
  QApplication::processEvents();
  const QPixmap shot = widget.grab();
  ASSERT_FALSE(shot.isNull());
  EXPECT_TRUE(shot.save(QString::fromStdString(test::screenshotPath(file))));
}

/// A database in a temporary directory with goodPd.csv imported twice (the second tagged) and a
/// copy of its f1_cmd shifted by +0.5 N.
class RunBrowserTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test::application();
    ASSERT_TRUE(dir_.isValid());
    db_ = std::make_unique<db::RunDatabase>(path("runs.db"));
    first_ = db::importRigLogFile(*db_, kGoodPd).run;
    db::RigLogImportOptions tagged;
    tagged.tags = {"repeat"};
    second_ = db::importRigLogFile(*db_, kGoodPd, tagged).run;

    const std::vector<double> t = db_->readChannel(first_, "t");
    std::vector<double> f1 = db_->readChannel(first_, "f1_cmd");
    for (double& v : f1) v += 0.5;
    db::RunSpec spec;
    spec.controller = "pd";
    spec.sampleRateHz = 1000.0;
    spec.notes = "shifted by hand";
    shifted_ = db_->createRun(spec, {{"t", "s", 0.0}, {"f1_cmd", "N", 0.0}});
    db_->appendSamples(shifted_, 0, t.size(), {t.data(), f1.data()});
    db_->finishRun(shifted_, {});
  }

  std::string path(const std::string& file) const {
    return dir_.filePath(QString::fromStdString(file)).toStdString();
  }

  QTemporaryDir dir_;
  std::unique_ptr<db::RunDatabase> db_;
  db::RunId first_ = 0;
  db::RunId second_ = 0;
  db::RunId shifted_ = 0;
};

TEST_F(RunBrowserTest, ListsAndSearchesTheRunsOfTheDatabase) {
  RunBrowser browser;
  browser.setDatabase(db_.get());
  EXPECT_EQ(browser.visibleRunCount(), 3);
  EXPECT_EQ(browser.visibleRunId(0), shifted_);  // newest first (id descending)
  browser.setSearchText(QStringLiteral("REPEAT"));
  ASSERT_EQ(browser.visibleRunCount(), 1);
  EXPECT_EQ(browser.visibleRunId(0), second_);
  browser.setSearchText(QStringLiteral("J.B."));  // the notes of the imported runs
  EXPECT_EQ(browser.visibleRunCount(), 2);
  browser.setSearchText(QString());
  EXPECT_EQ(browser.visibleRunCount(), 3);
  EXPECT_THROW(browser.visibleRunId(3), std::out_of_range);
}

// The review pane names the calibrations a run ran with (run_calibrations), kind and name, and
// says so when it ran with none.
TEST_F(RunBrowserTest, TheDetailsPaneListsTheCalibrationsTheRunRanWith) {
  db::ParameterSetId geometry = 0;
  db::ParameterSetId sensors = 0;
  {
    db::CalibrationStore store(*db_);
    db::Calibration k;
    k.rig = "sim";
    k.name = "kinematic test";
    k.procedure = "kinematic";
    k.parameters = {{"k1", "m", 0.2245, 8.8e-4, false}};
    geometry = store.add(k);
    db::Calibration s;
    s.rig = "sim";
    s.name = "sensors 2 test";
    s.procedure = db::kSensorCalibrationProcedure;
    s.parameters = {{"force_offset", "N", -3.1, 0.11, false}};
    s.settingsJson = R"({"actuator": 2})";
    sensors = store.add(s);
    store.recordRun(first_, {sensors, geometry});
  }
  RunBrowser browser;
  browser.setDatabase(db_.get());
  browser.resize(1100, 900);
  browser.show();
  EXPECT_TRUE(browser.detailsText().isEmpty());
  browser.openRuns({first_});
  EXPECT_EQ(browser.detailsText().toStdString(),
            "Ran with calibration " + std::to_string(geometry) +
                " (kinematic 'kinematic test'), calibration " + std::to_string(sensors) +
                " (sensors2 'sensors 2 test').");
  saveScreenshot(browser, "runBrowser_calibrations.png");
  browser.openRuns({first_, second_});
  EXPECT_THAT(browser.detailsText().toStdString(),
              HasSubstr("Run " + std::to_string(second_) +
                        ": Ran with no calibration (the parameter file's values)."));
}

TEST_F(RunBrowserTest, OpensARunAndPlotsEveryStoredChannel) {
  RunBrowser browser;
  browser.setDatabase(db_.get());
  browser.resize(1100, 900);
  browser.show();
  browser.openRuns({first_});
  const ChannelPlot& plot = browser.channelPlot();
  // goodPd.csv: 10 channels besides t, 5 rows; extra_probe has one empty (not recorded) cell.
  EXPECT_EQ(plot.channels().size(), 10U);
  EXPECT_FALSE(plot.isDecimated(first_));
  EXPECT_EQ(plot.curvePointCount(first_, "f1_cmd"), 5U);
  EXPECT_EQ(plot.curvePointCount(first_, "extra_probe"), 4U);
  browser.channelPlot().setCursor(0, 0.001);
  browser.channelPlot().setCursor(1, 0.003);
  const CursorReadout r = browser.channelPlot().cursorReadout();
  ASSERT_TRUE(r.dt());
  EXPECT_NEAR(*r.dt(), 0.002, 1e-12);
  for (const auto& v : r.values) {
    if (v.channel == "f1_cmd") {
      EXPECT_DOUBLE_EQ(v.atT1, 12.5);  // the file's values at t = 0.001 and 0.003
      EXPECT_DOUBLE_EQ(v.atT2, 37.5);
      EXPECT_EQ(v.unit, "N");
    }
  }
  saveScreenshot(browser, "runBrowserReview.png");
}

TEST_F(RunBrowserTest, OverlaidRunsShowTheirDifferenceAgainstTheTolerance) {
  RunBrowser browser;
  browser.setDatabase(db_.get());
  browser.resize(1100, 900);
  browser.show();
  browser.openRuns({first_, second_, shifted_});
  ChannelPlot& plot = browser.channelPlot();
  plot.setTolerance(0.1);
  const std::vector<ChannelDifference> d = plot.differences();
  bool sawShifted = false;
  for (const ChannelDifference& c : d) {
    if (c.run == second_) {
      EXPECT_EQ(c.maxAbs, 0.0) << c.channel;  // the same file imported twice
      EXPECT_TRUE(c.withinTolerance);
    }
    if (c.run == shifted_) {
      sawShifted = true;
      EXPECT_EQ(c.channel, "f1_cmd");
      EXPECT_NEAR(c.maxAbs, 0.5, 1e-12);
      EXPECT_EQ(c.compared, 5U);
      EXPECT_FALSE(c.withinTolerance);
    }
  }
  EXPECT_TRUE(sawShifted);
  EXPECT_THAT(plot.differenceText().toStdString(), HasSubstr("exceeds tolerance 0.1"));
  saveScreenshot(browser, "runBrowserOverlay.png");
  plot.setTolerance(0.5);
  for (const ChannelDifference& c : plot.differences()) EXPECT_TRUE(c.withinTolerance);
  EXPECT_THROW(plot.setTolerance(-1.0), std::invalid_argument);
}

TEST_F(RunBrowserTest, AnnotationsAreStoredOnTheRun) {
  RunBrowser browser;
  browser.setDatabase(db_.get());
  EXPECT_THROW(browser.annotate(0.001, "too early"), std::logic_error);
  browser.openRuns({first_});
  browser.annotate(0.002, "valve noise");
  const std::vector<db::Event> events = db_->events(first_);
  ASSERT_EQ(events.size(), 1U);
  EXPECT_EQ(events[0].kind, db::EventKind::Annotation);
  EXPECT_DOUBLE_EQ(events[0].timeS, 0.002);
  EXPECT_EQ(events[0].text, "valve noise");
  // A long event text (a gain change lists every changed gain) is cut on the plot, kept whole.
  const std::string change = "pd.kp 632 -> 400, pd.kd 35.7 -> 28.4, preloadN 0 -> 50";
  db_->addEvent(first_, db::Event{0, 0.003, db::EventKind::ParameterChange, change, ""});
  browser.openRuns({first_});
  browser.resize(1200, 800);
  browser.show();
  saveScreenshot(browser, "runBrowserEvents.png");
  EXPECT_EQ(db_->events(first_).back().text, change);
}

TEST_F(RunBrowserTest, EveryExportWritesAValidFile) {
  RunBrowser browser;
  browser.setDatabase(db_.get());
  EXPECT_THROW(browser.exportPlot(path("none.png")), std::logic_error);
  browser.openRuns({first_});

  browser.exportPlot(path("run.png"));
  const std::string png = readFile(path("run.png"));
  ASSERT_GE(png.size(), 8U);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_FALSE(QPixmap(QString::fromStdString(path("run.png"))).isNull());

  browser.exportPlot(test::screenshotPath("runBrowserExport.png"));  // to be looked at
  browser.exportPlot(path("run.svg"));
  QSvgRenderer svg(QString::fromStdString(path("run.svg")));
  EXPECT_TRUE(svg.isValid());

  browser.exportPlot(path("run.pdf"));
  const std::string pdf = readFile(path("run.pdf"));
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  EXPECT_NE(pdf.find("%%EOF"), std::string::npos);

  // CSV: read back by the importer, the same samples.
  browser.exportCsv(path("run.csv"));
  const db::RunId back = db::importRigLogFile(*db_, path("run.csv")).run;
  EXPECT_EQ(db_->readChannel(back, "f1_cmd"), db_->readChannel(first_, "f1_cmd"));
  EXPECT_EQ(db_->readChannel(back, "t"), db_->readChannel(first_, "t"));

  browser.exportMat(path("run.mat"));
  const std::string mat = readFile(path("run.mat"));
  ASSERT_GE(mat.size(), 128U);
  EXPECT_EQ(mat.substr(0, 10), "MATLAB 5.0");

  EXPECT_THROW(browser.exportPlot(path("run.bmp")), std::runtime_error);
}

TEST_F(RunBrowserTest, ACancelledDataExportWritesNothing) {
  RunBrowser browser;
  browser.setDatabase(db_.get());
  browser.openRuns({first_});
  double last = -1.0;
  const db::Progress cancelHalfway = [&last](double f) {
    last = f;
    return f < 0.5;
  };
  EXPECT_THROW(browser.exportCsv(path("cancelled.csv"), cancelHalfway), db::Cancelled);
  EXPECT_GE(last, 0.5);
  EXPECT_FALSE(QFileInfo::exists(QString::fromStdString(path("cancelled.csv"))));
  EXPECT_FALSE(QFileInfo::exists(QString::fromStdString(path("cancelled.csv.part"))));
  EXPECT_THROW(browser.exportMat(path("cancelled.mat"), cancelHalfway), db::Cancelled);
  EXPECT_FALSE(QFileInfo::exists(QString::fromStdString(path("cancelled.mat"))));
}

TEST_F(RunBrowserTest, LongRunsAreReadDecimatedAndKeepTheirExtremes) {
  const std::size_t n = 50000;  // 50 s at 1 kHz
  std::vector<double> t(n);
  std::vector<double> y(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = 1e-3 * static_cast<double>(i);
    y[i] = std::sin(2.0 * M_PI * 3.0 * t[i]);
  }
  y[31234] = 7.0;  // one spike
  db::RunSpec spec;
  spec.controller = "open_loop";
  spec.sampleRateHz = 1000.0;
  const db::RunId id = db_->createRun(spec, {{"t", "s", 0.0}, {"gamma", "rad", 0.0}});
  db_->appendSamples(id, 0, n, {t.data(), y.data()});
  db_->finishRun(id, {});

  ChannelPlot plot;
  plot.setDatabase(db_.get());
  plot.showRuns({id});
  EXPECT_TRUE(plot.isDecimated(id));
  EXPECT_LE(plot.curvePointCount(id, "gamma"), 2U * 2000U);
  plot.setDecimationThreshold(n + 1);
  plot.showRuns({id});
  EXPECT_FALSE(plot.isDecimated(id));
  EXPECT_EQ(plot.curvePointCount(id, "gamma"), n);
  plot.setDecimationThreshold(1000);
  plot.showRuns({id});
  // channelPlotDecimated.png: the envelope of 2000 buckets keeps the one-sample spike.
  plot.resize(900, 400);
  plot.show();
  saveScreenshot(plot, "channelPlotDecimated.png");
  plot.exportFigure(path("long.png"));
  EXPECT_THROW(plot.showRuns({}), std::invalid_argument);
  EXPECT_THROW(plot.showRuns({id}, {"no_such_channel"}), std::invalid_argument);
  EXPECT_THROW(plot.showRuns({999}), std::out_of_range);
}

}  // namespace
}  // namespace rigbench::widgets
