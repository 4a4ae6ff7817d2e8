#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "widgets/rigStatusPanel.h"
#include "widgets/widgetsTestSupport.h"

namespace rigbench::widgets {
namespace {

using Rs = RigStatusPanel;

TEST(RigStatusPanel, ReadoutsStandAgainstTheSupervisorsLimits) {
  test::application();
  RigStatusPanel panel;
  hw::SupervisorLimits limits;  // angle -0.25 .. 0.85 rad, force +-1000 N, stroke +-35 mm
  panel.setLimits(limits);
  EXPECT_EQ(panel.valueText(Rs::Angle), QStringLiteral("\u2014"));  // no sample yet
  EXPECT_EQ(panel.limitText(Rs::Force1), QStringLiteral("\u00b11000 N"));
  EXPECT_EQ(panel.limitText(Rs::Stroke2), QStringLiteral("\u00b135 mm"));
  EXPECT_EQ(panel.limitText(Rs::TrackingError), QStringLiteral("\u2014"));

  hw::TelemetrySample s;
  s.angle = 0.5;
  s.desiredAngle = 0.52;
  s.sensedForce = {900.0, -250.0};
  s.lvdt = {0.0175, -0.035};
  panel.showSample(s);
  EXPECT_EQ(panel.valueText(Rs::Angle), QStringLiteral("0.5 rad"));
  EXPECT_EQ(panel.valueText(Rs::TrackingError), QStringLiteral("0.02 rad"));
  EXPECT_EQ(panel.valueText(Rs::Stroke1), QStringLiteral("17.5 mm"));
  // The share of the way from the band's centre (0.3 rad) to its edge (0.85 rad).
  EXPECT_NEAR(panel.usedFraction(Rs::Angle), 0.2 / 0.55, 1e-12);
  EXPECT_NEAR(panel.usedFraction(Rs::Force1), 0.9, 1e-12);
  EXPECT_NEAR(panel.usedFraction(Rs::Force2), 0.25, 1e-12);
  EXPECT_NEAR(panel.usedFraction(Rs::Stroke2), 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(panel.usedFraction(Rs::TrackingError)));
  // Unmeasured valve currents (NaN) show as such, not as 0.
  EXPECT_EQ(panel.valueText(Rs::Current1), QStringLiteral("\u2014"));
  EXPECT_TRUE(std::isnan(panel.usedFraction(Rs::Current1)));

  panel.setRealtime(QStringLiteral("SCHED_FIFO refused (Operation not permitted)"), false);
  panel.setLink(QStringLiteral("sim: no network link"), true);
  panel.resize(460, 480);
  panel.show();
  QApplication::processEvents();
  EXPECT_TRUE(panel.grab().save(QString::fromStdString(test::screenshotPath("rigStatus.png"))));
}

TEST(RigStatusPanel, TicksWithoutAFreshFrameAreCountedAndLeaveTheLastReadouts) {
  test::application();
  RigStatusPanel panel;
  panel.setLimits(hw::SupervisorLimits{});
  EXPECT_EQ(panel.staleText(), QStringLiteral("0 ticks"));
  hw::TelemetrySample s;
  s.tick = 999;
  s.angle = 0.5;
  panel.showSample(s);
  EXPECT_EQ(panel.staleText(), QStringLiteral("0 of 1000 ticks"));
  // 68 of 1000 ticks had no fresh frame (about the 7 % seen on the emulator): the count, in red,
  // and the readouts keep the last measured angle instead of a NaN or 0.
  hw::TelemetrySample stale;
  stale.tick = 999;
  stale.fresh = false;
  stale.staleTicks = 68;
  stale.angle = std::numeric_limits<double>::quiet_NaN();
  panel.showSample(stale);
  EXPECT_EQ(panel.staleText(), QStringLiteral("68 of 1000 ticks (6.8 %)"));
  EXPECT_EQ(panel.valueText(Rs::Angle), QStringLiteral("0.5 rad"));
  panel.setLimits(hw::SupervisorLimits{});  // the next run starts from 0
  EXPECT_EQ(panel.staleText(), QStringLiteral("0 ticks"));
}

}  // namespace
}  // namespace rigbench::widgets
