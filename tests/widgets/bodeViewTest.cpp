#include <cmath>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <QMouseEvent>
#include <QPixmap>

#include "widgets/bodeView.h"
#include "widgets/widgetsTestSupport.h"

namespace rigbench::widgets {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kRel = 1e-6;  // oracle-values.md tolerance

void expectRelNear(double actual, double expected) {
  EXPECT_NEAR(actual, expected, kRel * std::abs(expected));
}

void showAndSave(QWidget& widget, const std::string& file) {
  widget.resize(1000, 800);
  widget.show();
  QApplication::processEvents();
  const QPixmap shot = widget.grab();
  EXPECT_FALSE(shot.isNull());
  EXPECT_TRUE(shot.save(QString::fromStdString(test::screenshotPath(file))));
}

class BodeViewTest : public ::testing::Test {
 protected:
  void SetUp() override { test::application(); }
};

TEST_F(BodeViewTest, AnnotatedMarginsOfTheThesisDesignsEqualTheOracle) {
  BodeView view;
  view.setDesigns(test::thesisDesigns());
  const std::vector<DesignMargins>& m = view.annotatedMargins();
  ASSERT_EQ(m.size(), 3U);
  EXPECT_EQ(m[0].name, "PD");
  expectRelNear(m[0].margins.phaseMarginDeg, 65.68235916);
  expectRelNear(m[0].margins.gainCrossoverRadPerS, 39.17581409);
  EXPECT_TRUE(std::isinf(m[0].margins.gainMargin));

  expectRelNear(m[1].margins.phaseMarginDeg, 71.25501213);
  expectRelNear(m[1].margins.gainCrossoverRadPerS, 19.1947394);
  expectRelNear(m[1].margins.gainMargin, 0.1111638827);
  expectRelNear(m[1].margins.gainMarginDb, -19.080726);
  expectRelNear(m[1].margins.phaseCrossoverRadPerS, 3.627920026);
  EXPECT_TRUE(m[1].margins.gainMarginIsLower);

  expectRelNear(m[2].margins.phaseMarginDeg, 53.13010235);
  expectRelNear(m[2].margins.phaseMarginDeg,
                (std::atan(3.0) - std::atan(1.0 / 3.0)) * 180.0 / std::acos(-1.0));
  expectRelNear(m[2].margins.gainCrossoverRadPerS, 15.0);
  EXPECT_TRUE(std::isinf(m[2].margins.gainMargin));

  showAndSave(view, "bodeThesisDesigns.png");
}

TEST_F(BodeViewTest, AnnotationTextShowsEachMarginWithItsCrossover) {
  BodeView view;
  view.setDesigns(test::thesisDesigns());
  const std::string text = view.annotationText();
  EXPECT_THAT(text, HasSubstr("phase margin 65.68 deg at 39.18 rad/s"));
  EXPECT_THAT(text, HasSubstr("phase margin 71.26 deg at 19.19 rad/s"));
  EXPECT_THAT(text, HasSubstr("gain margin -19.08 dB"));
  EXPECT_THAT(text, HasSubstr("at 3.628 rad/s"));
  EXPECT_THAT(text, HasSubstr("phase margin 53.13 deg at 15 rad/s"));
  EXPECT_THAT(text, HasSubstr("PD: phase margin")) << "plain text, one line per design";
  EXPECT_THAT(text, Not(HasSubstr("<")));
}

TEST_F(BodeViewTest, ShownFunctionsSelectTheCurvesOfEveryDesign) {
  BodeView view;
  view.setDesigns(test::thesisDesigns());
  EXPECT_EQ(view.visibleCurveCount(), 3) << "open loop only by default";
  view.setShown(ShownFunctions{true, true, true, true});
  EXPECT_EQ(view.visibleCurveCount(), 12);
  view.setShown(ShownFunctions{false, false, true, false});
  EXPECT_EQ(view.visibleCurveCount(), 3);
  EXPECT_TRUE(view.shown().sensitivity);
}

TEST_F(BodeViewTest, ScreenshotsOfClosedLoopSensitivityAndImpedance) {
  BodeView view;
  std::vector<DesignCurve> designs = test::thesisDesigns();
  view.setDesigns({designs[0]});
  view.setShown(ShownFunctions{true, true, true, true});
  view.resize(1000, 800);
  view.show();
  QApplication::processEvents();
  // Hover the magnitude plot so that the cursor readout is in the screenshot.
  QWidget* canvas = nullptr;
  for (QWidget* child : view.findChildren<QWidget*>()) {
    if (child->inherits("QwtPlotCanvas")) {
      canvas = child;
      break;
    }
  }
  ASSERT_NE(canvas, nullptr);
  const QPoint at(canvas->width() / 3, canvas->height() / 3);
  QMouseEvent enter(QEvent::Enter, at, Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(canvas, &enter);
  QMouseEvent move(QEvent::MouseMove, at, Qt::NoButton, Qt::NoButton, Qt::NoModifier);
  QApplication::sendEvent(canvas, &move);
  QApplication::processEvents();
  showAndSave(view, "bodePdAllFunctions.png");

  BodeView overlay;
  overlay.setDesigns(designs);
  overlay.setShown(ShownFunctions{false, true, true, false});
  showAndSave(overlay, "bodeThesisClosedLoopAndSensitivity.png");
}

TEST_F(BodeViewTest, ReadoutGivesFrequencyAndValueWithUnits) {
  EXPECT_EQ(BodeView::readoutText(39.17581409, -3.0, false), "\u03c9 = 39.18 rad/s, -3 dB");
  EXPECT_EQ(BodeView::readoutText(15.0, -126.87, true), "\u03c9 = 15 rad/s, -126.9 deg");
}

TEST_F(BodeViewTest, InvalidFrequencySpanIsRefusedNamingTheField) {
  BodeView view;
  try {
    view.setFrequencySpan(FrequencySpan{10.0, 1.0, 100});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("FrequencySpan.maxRadPerS = 1"));
  }
  EXPECT_THROW(view.setFrequencySpan(FrequencySpan{0.0, 1.0, 100}), std::invalid_argument);
  EXPECT_THROW(view.setFrequencySpan(FrequencySpan{0.1, 1.0, 1}), std::invalid_argument);
}

TEST(ViewFrequencies, DiscreteLoopsStopAtTheNyquistFrequency) {
  const lti::TransferFunction loop = lti::TransferFunction::discrete({0.1}, {-0.9, 1.0}, 1e-3);
  const std::vector<double> w = viewFrequencies(FrequencySpan{0.1, 1e5, 50}, loop);
  ASSERT_GE(w.size(), 2U);
  EXPECT_DOUBLE_EQ(w.front(), 0.1);
  EXPECT_DOUBLE_EQ(w.back(), std::acos(-1.0) / 1e-3);
  for (std::size_t i = 1; i < w.size(); ++i) {
    EXPECT_GT(w[i], w[i - 1]);
  }
}

}  // namespace
}  // namespace rigbench::widgets
