#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <QPixmap>

#include "widgets/livePlot.h"
#include "widgets/widgetsTestSupport.h"

namespace rigbench::widgets {
namespace {

using ::testing::HasSubstr;

constexpr double kPeriod = 1e-3;  // 1 kHz
constexpr int kPerFrame = 40;     // samples per 25 Hz frame

/// A sample whose channels are known functions of time.
hw::TelemetrySample sampleAt(std::uint64_t tick) {
  const double t = static_cast<double>(tick) * kPeriod;
  hw::TelemetrySample s;
  s.time = t;
  s.tick = tick;
  s.desiredAngle = 0.1 * std::sin(2.0 * M_PI * 0.5 * t);
  s.angle = 0.1 * std::sin(2.0 * M_PI * 0.5 * (t - 0.02));
  s.desiredVelocity = 0.1 * M_PI * std::cos(M_PI * t);
  s.velocity = s.desiredVelocity * 0.98;
  s.desiredAcceleration = -0.1 * M_PI * M_PI * std::sin(M_PI * t);
  s.torque = 20.0 * std::sin(2.0 * M_PI * 1.3 * t);
  s.forceCommand = {200.0 + 50.0 * std::sin(3.0 * t), 200.0 - 50.0 * std::sin(3.0 * t)};
  s.sensedForce = {s.forceCommand[0] - 2.0, s.forceCommand[1] + 1.5};
  s.lvdt = {0.003 + 1e-4 * std::sin(t), 0.003 - 1e-4 * std::sin(t)};
  s.valveCurrent = {0.1 * std::sin(3.0 * t), -0.1 * std::sin(3.0 * t)};
  s.contact = std::fmod(t, 2.0) > 1.0;
  s.saturated = false;
  return s;
}

std::vector<LiveChannel> sixteenChannels() {
  std::vector<LiveChannel> all = allLiveChannels();
  all.resize(16);  // every channel but the two 0/1 flags
  return all;
}

void saveScreenshot(QWidget& widget, const std::string& file) {
  QApplication::processEvents();
  const QPixmap shot = widget.grab();
  ASSERT_FALSE(shot.isNull());
  EXPECT_TRUE(shot.save(QString::fromStdString(test::screenshotPath(file))));
}

class LivePlotTest : public ::testing::Test {
 protected:
  void SetUp() override { test::application(); }
};

TEST_F(LivePlotTest, SixteenChannelsAtOneKilohertzKeepUpAndAreDrawn) {
  hw::Telemetry telemetry;
  LivePlot plot;
  plot.attach(telemetry);
  plot.setRefreshing(false);
  plot.setWindowSeconds(5.0);
  plot.setChannels(sixteenChannels());
  plot.resize(1100, 1400);
  plot.show();
  QApplication::processEvents();

  const std::uint64_t ticks = 8000;  // 8 s
  std::size_t frames = 0;
  for (std::uint64_t k = 0; k < ticks; ++k) {
    telemetry.push(sampleAt(k));
    if ((k + 1) % kPerFrame == 0) {
      plot.poll();
      ++frames;
    }
  }
  EXPECT_EQ(plot.drops(), 0U);
  EXPECT_EQ(plot.collectedSamples(), ticks);
  EXPECT_GE(plot.bufferedSamples(), 5000U);
  const auto [low, high] = plot.timeAxis();
  const double newest = static_cast<double>(ticks - 1) * kPeriod;
  EXPECT_LE(low, newest);
  EXPECT_GE(high, newest);
  EXPECT_NEAR(high - low, 5.0, 1e-12);
  for (LiveChannel c : sixteenChannels()) {
    const std::size_t points = plot.curvePointCount(c);
    // Data shown, and decimated: fewer points than the samples on the axis.
    EXPECT_GT(points, 100U) << channelName(c);
    EXPECT_LT(points, static_cast<std::size_t>((newest - low) / kPeriod)) << channelName(c);
  }
  // Painting is mostly incremental: full replots (scrolls of the axis, a plot's y range growing)
  // are rare next to the curves painted incrementally.
  EXPECT_GT(plot.incrementalPaints(), frames);
  EXPECT_GT(plot.incrementalPaints(), 10 * plot.fullReplots());
  plot.setCursor(0, 6.5);
  plot.setCursor(1, 7.0);
  saveScreenshot(plot, "livePlot16Channels.png");
}

TEST_F(LivePlotTest, AFullRingDropsOnTheProducerSideAndTheCountIsShown) {
  hw::Telemetry telemetry;
  LivePlot plot;
  plot.attach(telemetry, 64);
  plot.setRefreshing(false);
  for (std::uint64_t k = 0; k < 100; ++k) telemetry.push(sampleAt(k));
  EXPECT_EQ(plot.drops(), 36U);
  plot.poll();
  EXPECT_EQ(plot.collectedSamples(), 64U);
}

TEST_F(LivePlotTest, TheSupervisorsLimitsAreDrawnOnTheirQuantitysPlot) {
  LivePlot plot;
  plot.setChannels({LiveChannel::Angle, LiveChannel::SensedForce1, LiveChannel::Length1});
  plot.setLimitLines("force", -1000.0, 1000.0);
  plot.setLimitLines("angle", -0.25, 0.85);
  EXPECT_EQ(plot.limitLines("force"), (std::vector<double>{-1000.0, 1000.0}));
  EXPECT_EQ(plot.limitLines("angle"), (std::vector<double>{-0.25, 0.85}));
  EXPECT_TRUE(plot.limitLines("length").empty());
  // Kept when the channels change (the plots are rebuilt).
  plot.setChannels({LiveChannel::SensedForce1, LiveChannel::SensedForce2});
  EXPECT_EQ(plot.limitLines("force"), (std::vector<double>{-1000.0, 1000.0}));
  EXPECT_THROW(plot.setLimitLines("force", 1.0, -1.0), std::invalid_argument);
  plot.clearLimitLines();
  EXPECT_TRUE(plot.limitLines("force").empty());
}

TEST_F(LivePlotTest, FreezeKeepsTheViewWhileDataAreStillCollected) {
  hw::Telemetry telemetry;
  LivePlot plot;
  plot.attach(telemetry);
  plot.setRefreshing(false);
  plot.setWindowSeconds(2.0);
  plot.resize(900, 700);
  plot.show();
  std::uint64_t k = 0;
  auto run = [&](double seconds) {
    const auto n = static_cast<std::uint64_t>(seconds / kPeriod);
    for (std::uint64_t i = 0; i < n; ++i, ++k) {
      telemetry.push(sampleAt(k));
      if ((k + 1) % kPerFrame == 0) plot.poll();
    }
  };
  run(3.0);
  plot.freeze(true);
  EXPECT_TRUE(plot.isFrozen());
  const auto axis = plot.timeAxis();
  const std::size_t points = plot.curvePointCount(LiveChannel::Angle);
  plot.setCursor(0, 2.5);
  const double atFreeze = plot.cursorReadout().values.at(1).atT1;  // "gamma"
  EXPECT_NEAR(atFreeze, sampleAt(2500).angle, 1e-12);

  run(4.0);  // more than the window: the ring overwrote what the frozen view shows
  EXPECT_EQ(plot.collectedSamples(), 7000U);
  EXPECT_EQ(plot.drops(), 0U);
  EXPECT_EQ(plot.timeAxis(), axis);
  EXPECT_EQ(plot.curvePointCount(LiveChannel::Angle), points);
  EXPECT_NEAR(plot.cursorReadout().values.at(1).atT1, atFreeze, 1e-12);
  saveScreenshot(plot, "livePlotFrozen.png");

  plot.freeze(false);
  plot.poll();
  EXPECT_GT(plot.timeAxis().second, 6.9);
  // The cursor at 2.5 s is now older than the buffered window.
  EXPECT_TRUE(std::isnan(plot.cursorReadout().values.at(1).atT1));
}

TEST_F(LivePlotTest, CursorsReadTimeValueAndDifferenceOfKnownData) {
  LivePlot plot;
  plot.setRefreshing(false);
  plot.setChannels({LiveChannel::DesiredAngle, LiveChannel::ForceCommand1});
  for (int i = 0; i <= 1000; ++i) {
    hw::TelemetrySample s;
    s.time = 1e-3 * i;
    s.desiredAngle = 2.0 * s.time;  // rad, linear: interpolation is exact
    s.forceCommand = {150.0, 0.0};
    plot.pushForTest(s);
  }
  plot.poll();
  plot.setCursor(0, 0.2505);
  plot.setCursor(1, 0.7505);
  const CursorReadout r = plot.cursorReadout();
  ASSERT_TRUE(r.t1 && r.t2 && r.dt());
  EXPECT_DOUBLE_EQ(*r.dt(), 0.5);
  ASSERT_EQ(r.values.size(), 2U);
  EXPECT_EQ(r.values[0].channel, "gamma_d");
  EXPECT_EQ(r.values[0].unit, "rad");
  EXPECT_NEAR(r.values[0].atT1, 0.501, 1e-12);
  EXPECT_NEAR(r.values[0].atT2, 1.501, 1e-12);
  EXPECT_NEAR(r.values[1].atT2 - r.values[1].atT1, 0.0, 1e-12);
  const std::string text = plot.cursorText().toStdString();
  EXPECT_THAT(text, HasSubstr("Δt = 0.5 s"));
  EXPECT_THAT(text, HasSubstr("gamma_d: 0.501 / 1.501 rad   Δ = 1 rad"));
  EXPECT_THAT(text, HasSubstr("f1 cmd: 150 / 150 N"));
  plot.setCursor(1, std::nullopt);
  EXPECT_FALSE(plot.cursorReadout().dt());
}

TEST_F(LivePlotTest, ShortWindowsDrawEverySample) {
  LivePlot plot;
  plot.setRefreshing(false);
  plot.setWindowSeconds(1.0);
  plot.resize(1200, 600);
  plot.show();
  QApplication::processEvents();
  for (std::uint64_t k = 0; k < 500; ++k) plot.pushForTest(sampleAt(k));
  plot.poll();
  // 1 s over >= 1000 px: at most one sample per column, all drawn (the newest column may wait).
  EXPECT_GE(plot.curvePointCount(LiveChannel::Angle), 498U);
  EXPECT_LE(plot.curvePointCount(LiveChannel::Angle), 500U);
}

TEST_F(LivePlotTest, ANewRunWhoseClockRestartsClearsTheOldData) {
  LivePlot plot;
  plot.setRefreshing(false);
  for (std::uint64_t k = 0; k < 3000; ++k) plot.pushForTest(sampleAt(k));
  plot.poll();
  EXPECT_EQ(plot.bufferedSamples(), 3000U);
  for (std::uint64_t k = 0; k < 100; ++k) plot.pushForTest(sampleAt(k));
  plot.poll();
  EXPECT_EQ(plot.bufferedSamples(), 100U);
  EXPECT_DOUBLE_EQ(plot.timeAxis().first, 0.0);
}

TEST_F(LivePlotTest, EventMarksAreKeptForTheRunAndClearedWithItsData) {
  LivePlot plot;
  plot.setRefreshing(false);
  for (std::uint64_t k = 0; k < 2000; ++k) plot.pushForTest(sampleAt(k));
  plot.addEventMarker(1.234, QStringLiteral("gains #1"));
  plot.poll();
  ASSERT_EQ(plot.eventMarkers().size(), 1U);
  EXPECT_DOUBLE_EQ(plot.eventMarkers()[0].first, 1.234);
  plot.setChannels({LiveChannel::Angle, LiveChannel::Torque});  // rebuilt plots keep the marks
  EXPECT_EQ(plot.eventMarkers().size(), 1U);
  plot.resize(900, 600);
  plot.show();
  plot.poll();
  saveScreenshot(plot, "livePlotEventMarker.png");
  for (std::uint64_t k = 0; k < 10; ++k) plot.pushForTest(sampleAt(k));  // the clock restarts
  plot.poll();
  EXPECT_TRUE(plot.eventMarkers().empty());
}

TEST_F(LivePlotTest, RefusesBadSettingsNamingTheField) {
  LivePlot plot;
  try {
    plot.setWindowSeconds(0.5);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("windowSeconds = 0.5"));
  }
  EXPECT_THROW(plot.setWindowSeconds(61.0), std::invalid_argument);
  EXPECT_THROW(plot.setChannels({}), std::invalid_argument);
  try {
    plot.setChannels({LiveChannel::Angle, LiveChannel::Angle});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'gamma' is given twice"));
  }
  EXPECT_THROW(plot.setCursor(2, 1.0), std::out_of_range);
  EXPECT_THROW(plot.setRefreshRateHz(0.0), std::invalid_argument);
  EXPECT_THROW(plot.setSampleRateHz(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::widgets
