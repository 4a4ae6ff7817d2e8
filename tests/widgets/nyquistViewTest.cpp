#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <QPixmap>

#include "widgets/nyquistView.h"
#include "widgets/widgetsTestSupport.h"

namespace rigbench::widgets {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

class NyquistViewTest : public ::testing::Test {
 protected:
  void SetUp() override { test::application(); }
};

TEST_F(NyquistViewTest, VerdictOfEveryThesisDesignIsStable) {
  NyquistView view;
  view.setDesigns(test::thesisDesigns());
  ASSERT_EQ(view.verdicts().size(), 3U);
  for (const DesignVerdict& v : view.verdicts()) {
    EXPECT_TRUE(v.verdict.closedLoopStable) << v.name;
    EXPECT_EQ(v.verdict.closedLoopUnstablePoles, 0) << v.name;
  }
  const std::string text = view.verdictText();
  EXPECT_THAT(text, HasSubstr("PD: closed loop stable"));
  EXPECT_THAT(text, HasSubstr("PID: closed loop stable"));
  EXPECT_THAT(text, HasSubstr("H-inf lead: closed loop stable"));
  EXPECT_THAT(text, Not(HasSubstr("NOT stable")));

  view.resize(800, 800);
  view.show();
  QApplication::processEvents();
  EXPECT_TRUE(
      view.grab().save(QString::fromStdString(test::screenshotPath("nyquistThesisDesigns.png"))));
}

TEST_F(NyquistViewTest, PidWithTooSmallAnInertiaEstimateIsShownUnstable) {
  // oracle-values.md: the PID loop stays stable for estimates down to I^ = 0.0789 (I = 0.71).
  const lti::TransferFunction plant = jointPlant(test::kInertia);
  NyquistView view;
  view.setDesigns({{"PID, I^ = 0.07", pidLoop(PidGains{}, 0.07, test::kInertia), plant},
                   {"PID, I^ = 0.09", pidLoop(PidGains{}, 0.09, test::kInertia), plant}});
  ASSERT_EQ(view.verdicts().size(), 2U);
  EXPECT_FALSE(view.verdicts()[0].verdict.closedLoopStable);
  EXPECT_TRUE(view.verdicts()[1].verdict.closedLoopStable);
  EXPECT_THAT(view.verdictText(), HasSubstr("PID, I^ = 0.07: closed loop NOT stable"));
  EXPECT_THAT(view.verdictText(), HasSubstr("PID, I^ = 0.09: closed loop stable"));

  view.setViewWindow(-2.0, 1.0, -1.5, 1.5);
  view.resize(800, 800);
  view.show();
  QApplication::processEvents();
  EXPECT_TRUE(
      view.grab().save(QString::fromStdString(test::screenshotPath("nyquistPidLowEstimate.png"))));
}

TEST_F(NyquistViewTest, ResizesAndDesignChangesNeverReplotFromInsideAResize) {
  // The workbench crashed (stack overflow) switching PD -> robust PID -> PD with this view shown:
  // a resize replotted, the replot changed the axis labels, the layout resized the canvas again.
  const std::vector<DesignCurve> designs = test::thesisDesigns();
  NyquistView view;
  view.show();
  int step = 0;
  for (int width = 300; width <= 1000; width += 53) {
    for (int height = 300; height <= 900; height += 61) {
      view.setDesigns({designs[static_cast<std::size_t>(step++ % 2)]});
      view.resize(width, height);
      QApplication::processEvents();
    }
  }
  EXPECT_THAT(view.verdictText(), HasSubstr("closed loop stable"));
}

TEST_F(NyquistViewTest, BadViewWindowIsRefused) {
  NyquistView view;
  EXPECT_THROW(view.setViewWindow(1.0, -1.0, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(view.setViewWindow(-1.0, 1.0, 0.0, 0.0), std::invalid_argument);
  EXPECT_THROW(view.setFrequencySpan(FrequencySpan{1.0, 1.0, 10}), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::widgets
