#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include <QDoubleSpinBox>

#include "core/design/pdDesign.h"
#include "core/lti/frequencyAnalysis.h"
#include "widgets/controllerPanel.h"
#include "widgets/widgetsTestSupport.h"

namespace rigbench::widgets {
namespace {

TEST(ControllerPanel, DefaultPdDesignGivesTheThesisGainsAndOraclePhaseMargin) {
  test::application();
  ControllerPanel panel;
  ASSERT_TRUE(panel.isValid());
  // oracle-values.md: PD Kp 632, Kd 35.7 (omega_n 25.13961018 rad/s, zeta 0.7100348761),
  // phase margin 65.68235916 deg, gain margin infinite.
  EXPECT_NEAR(panel.pdGains().kp, 632.0, 1e-5);
  EXPECT_NEAR(panel.pdGains().kd, 35.7, 1e-6);
  EXPECT_NEAR(panel.margins().phaseMarginDeg, 65.68235916, 1e-5);
  EXPECT_TRUE(std::isinf(panel.margins().gainMargin));
  EXPECT_NE(panel.summaryText().find("65.6824"), std::string::npos) << panel.summaryText();
  panel.resize(380, 620);
  panel.grab().save(QString::fromStdString(test::screenshotPath("controllerPanel_pd.png")));
}

TEST(ControllerPanel, ShownMarginsAreThoseOfTheCoreLoopOfTheShownParameters) {
  test::application();
  ControllerPanel panel;
  ControllerDesignParameters p;
  p.pdOmegaN = 30.0;
  p.pdZeta = 0.5;
  p.inertiaEstimate = 0.5;
  p.inertia = 0.71;
  panel.setParameters(p);
  ASSERT_TRUE(panel.isValid());
  const PdGains g = designPd(30.0, 0.5);
  EXPECT_DOUBLE_EQ(panel.pdGains().kp, g.kp);
  EXPECT_DOUBLE_EQ(panel.pdGains().kd, g.kd);
  const lti::Margins m = lti::margins(pdLoop(g, 0.5, 0.71));
  EXPECT_DOUBLE_EQ(panel.margins().phaseMarginDeg, m.phaseMarginDeg);
  EXPECT_DOUBLE_EQ(panel.margins().gainCrossoverRadPerS, m.gainCrossoverRadPerS);
}

TEST(ControllerPanel, RobustPidAndLeadDesignsMatchTheOracleMargins) {
  test::application();
  ControllerPanel panel;
  ControllerDesignParameters p;
  p.controller = ControllerKind::RobustPid;
  panel.setParameters(p);
  ASSERT_TRUE(panel.isValid());
  // Thesis PID 118.4, 18.85, 248.1 (rounded there); oracle PM 71.25501213 deg for those gains.
  EXPECT_NEAR(panel.pidGains().kp, 118.4, 0.05);
  EXPECT_NEAR(panel.pidGains().kd, 18.85, 0.005);
  EXPECT_NEAR(panel.pidGains().ki, 248.1, 0.05);
  EXPECT_NEAR(panel.margins().phaseMarginDeg, 71.255, 0.05);
  panel.resize(380, 620);
  panel.grab().save(QString::fromStdString(test::screenshotPath("controllerPanel_pid.png")));

  p.controller = ControllerKind::HInfLead;
  panel.setParameters(p);
  ASSERT_TRUE(panel.isValid());
  // oracle: 53.13010235 deg (= atan 3 - atan 1/3), gain margin infinite.
  EXPECT_NEAR(panel.margins().phaseMarginDeg, 53.13010235, 1e-6);
  EXPECT_TRUE(std::isinf(panel.margins().gainMargin));
}

TEST(ControllerPanel, InvalidDampingIsMarkedAndNamedAsThePanelLabelsIt) {
  test::application();
  ControllerPanel panel;
  ControllerDesignParameters p;
  p.pdZeta = 0.0;
  panel.setParameters(p);
  std::string error;
  EXPECT_FALSE(panel.isValid(&error));
  EXPECT_EQ(error, "\u03b6 = 0: must be finite and > 0");
  EXPECT_NE(panel.summaryText().find(error), std::string::npos);
  EXPECT_EQ(panel.invalidFields(), QStringList{QStringLiteral("pdZeta")});
  hw::Experiment e;
  EXPECT_THROW(panel.applyTo(&e), std::invalid_argument);
  EXPECT_THROW(panel.designCurve(), std::logic_error);
  panel.resize(380, 620);
  panel.grab().save(QString::fromStdString(test::screenshotPath("controllerPanel_invalid.png")));
}

TEST(ControllerPanel, PreloadWithTheInfinityNormIsRefusedByTheLawValidation) {
  test::application();
  ControllerPanel panel;
  ControllerDesignParameters p;
  p.allocation = AllocationKind::MinimumInfinityNorm;
  p.preloadN = 50.0;
  panel.setParameters(p);
  std::string error;
  EXPECT_FALSE(panel.isValid(&error));
  EXPECT_EQ(error.rfind("Pre-load F_pl = 50 N: must be 0 with the infinity-norm allocation", 0), 0u)
      << error;
  EXPECT_EQ(panel.invalidFields(), QStringList{QStringLiteral("preloadN")});
  p.preloadN = 0.0;
  panel.setParameters(p);
  EXPECT_TRUE(panel.isValid());
  EXPECT_TRUE(panel.invalidFields().isEmpty());
}

TEST(ControllerPanel, ARobustPoleIsNamedAsThePanelLabelsItNotByItsIndex) {
  test::application();
  ControllerPanel panel;
  ControllerDesignParameters p;
  p.controller = ControllerKind::RobustPid;
  p.pidPole3 = 1.0;
  panel.setParameters(p);
  std::string error;
  EXPECT_FALSE(panel.isValid(&error));
  EXPECT_EQ(error, "Pole p3 = 1 rad/s: every robust pole must be finite with real part < 0");
  EXPECT_EQ(panel.invalidFields(), QStringList{QStringLiteral("pidPole3")});
}

TEST(ControllerPanel, AnInertiaEstimateOfZeroIsReportedOnceNotOncePerController) {
  test::application();
  ControllerPanel panel;
  ControllerDesignParameters p;
  p.inertiaEstimate = 0.0;
  panel.setParameters(p);
  std::string error;
  EXPECT_FALSE(panel.isValid(&error));
  const std::string expected = "Inertia estimate I^ = 0 kg m\u00b2: must be finite and > 0";
  EXPECT_EQ(error, expected);
  EXPECT_EQ(error.find("JointControlLawConfig"), std::string::npos);
  EXPECT_EQ(panel.invalidFields(), QStringList{QStringLiteral("inertiaEstimate")});
}

TEST(ControllerPanel, SpinBoxesShowFourSignificantDigitsAndKeepTheFullValue) {
  test::application();
  ControllerPanel panel;
  auto* omegaN = panel.findChild<QDoubleSpinBox*>(QStringLiteral("pdOmegaN"));
  auto* zeta = panel.findChild<QDoubleSpinBox*>(QStringLiteral("pdZeta"));
  ASSERT_NE(omegaN, nullptr);
  ASSERT_NE(zeta, nullptr);
  EXPECT_EQ(omegaN->text(), QStringLiteral("25.14 rad/s"));
  EXPECT_EQ(zeta->text(), QStringLiteral("0.71"));
  // Inside: the thesis value, so the gains stay Kp 632, Kd 35.7 (oracle-values.md).
  EXPECT_DOUBLE_EQ(panel.parameters().pdOmegaN, 25.13961018);
  EXPECT_NEAR(panel.pdGains().kp, 632.0, 1e-5);
  // Confirming the field without an edit keeps the full value, not the 25.14 shown.
  omegaN->setFocus();
  omegaN->interpretText();
  EXPECT_DOUBLE_EQ(omegaN->value(), 25.13961018);
  EXPECT_NEAR(panel.pdGains().kd, 35.7, 1e-6);
}

TEST(ControllerPanel, AppliesEveryChoiceToTheExperimentAtTheLoopRate) {
  test::application();
  ControllerPanel panel;
  ControllerDesignParameters p;
  p.controller = ControllerKind::HInfLead;
  p.omegaA = 12.0;
  p.inertiaEstimate = 0.6;
  p.feedforward = false;
  p.preloadN = 40.0;
  p.variableBandwidthFaN = 25.0;
  p.contactRegulation = true;
  p.forceLoop = "lead_lag";
  panel.setParameters(p);
  ASSERT_TRUE(panel.isValid());
  hw::Experiment e;
  e.loop.rateHz = 500.0;
  panel.applyTo(&e);
  EXPECT_EQ(e.law.controller, ControllerKind::HInfLead);
  EXPECT_EQ(e.law.hinf.spec.omegaA, 12.0);
  EXPECT_EQ(e.law.hinf.inertiaEstimate, 0.6);
  EXPECT_FALSE(e.law.hinf.feedforward);
  EXPECT_EQ(e.law.hinf.sampleTime, 1.0 / 500.0);
  EXPECT_EQ(e.law.preloadN, 40.0);
  EXPECT_EQ(e.law.variableBandwidthFaN, 25.0);
  EXPECT_TRUE(e.law.contactRegulation);
  EXPECT_EQ(e.forceLoop, "lead_lag");
  std::string error;
  EXPECT_TRUE(e.isValid(&error)) << error;
}

TEST(ControllerPanel, SavedStateRestoresEveryParameter) {
  test::application();
  ControllerPanel a;
  ControllerDesignParameters p;
  p.controller = ControllerKind::RobustPid;
  p.pidPole3 = -8.0;
  p.variableBandwidthFaN = 12.5;
  p.forceLoop = "open_loop";
  a.setParameters(p);
  ControllerPanel b;
  b.restoreState(a.saveState());
  EXPECT_EQ(b.parameters().controller, ControllerKind::RobustPid);
  EXPECT_EQ(b.parameters().pidPole3, -8.0);
  EXPECT_EQ(b.parameters().variableBandwidthFaN, 12.5);
  EXPECT_EQ(b.parameters().forceLoop, "open_loop");
}

}  // namespace
}  // namespace rigbench::widgets
