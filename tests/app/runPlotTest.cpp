#include <cmath>

#include <gtest/gtest.h>

#include <QApplication>

#include "app/gui/runPlot.h"

namespace rigbench::app {
namespace {

QApplication& app() {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "app_tests";
  static char* argv[] = {name, nullptr};
  // One per process (mainWindowTest may have made it); never destroyed.
  static QApplication* a = qobject_cast<QApplication*>(QCoreApplication::instance())
                               ? qobject_cast<QApplication*>(QCoreApplication::instance())
                               : new QApplication(argc, argv);
  return *a;
}

hw::TelemetrySample sample(std::size_t k) {
  hw::TelemetrySample s;
  s.time = static_cast<double>(k) * 1e-3;
  s.desiredAngle = 0.5 * std::sin(0.01 * s.time);
  s.angle = s.desiredAngle;
  s.forceCommand = {100.0, -100.0};
  s.sensedForce = {100.0, -100.0};
  return s;
}

// A 10-minute run at 1 kHz: before, every refresh replotted all 600,000 samples of 6 curves
// (and dropped the first half of the run at the capacity); now the drawn points stay bounded
// and every extreme, even a one-sample spike, is still drawn.
TEST(RunPlot, TenMinutesAt1kHzDrawBoundedPointsKeepTheWholeRunAndEverySpike) {
  app();
  RunPlot plot;
  const std::size_t n = 600000;
  for (std::size_t k = 0; k < n; ++k) {
    hw::TelemetrySample s = sample(k);
    if (k == 123457) s.sensedForce[0] = 850.0;   // one sample, the largest force of the run
    if (k == 543210) s.sensedForce[1] = -690.0;  // one sample, the smallest
    plot.append(s);
    if (k % 40000 == 0) plot.refresh();
  }
  plot.refresh();
  EXPECT_EQ(plot.sampleCount(), n);
  for (std::size_t c = 0; c < 6; ++c) {
    EXPECT_LE(plot.drawnPoints(c), 2 * RunPlot::kMaxBuckets + 2) << "curve " << c;
    EXPECT_GE(plot.drawnPoints(c), RunPlot::kMaxBuckets) << "curve " << c;
  }
  EXPECT_EQ(plot.drawnMaximum(3), 850.0);
  EXPECT_EQ(plot.drawnMinimum(3), 100.0);
  EXPECT_EQ(plot.drawnMinimum(5), -690.0);
  // The slow sine's extremes over the whole run (0.5 sin(0.01 t), t up to 600 s: up to 0.5 sin 6).
  EXPECT_NEAR(plot.drawnMaximum(1), 0.5, 1e-6);
  EXPECT_NEAR(plot.drawnMinimum(1), 0.5 * std::sin(4.71238898), 1e-6);
}

TEST(RunPlot, ARefreshWithoutNewSamplesDoesNotReplot) {
  app();
  RunPlot plot;
  plot.append(sample(0));
  plot.refresh();
  const auto replots = plot.replots();
  plot.refresh();
  EXPECT_EQ(plot.replots(), replots);
  plot.append(sample(1));
  plot.refresh();
  EXPECT_EQ(plot.replots(), replots + 1);
  EXPECT_EQ(plot.drawnPoints(0), 4u);  // two buckets of one sample, each drawn by its two extremes
}

}  // namespace
}  // namespace rigbench::app
