#pragma once
/// @file widgetsTestSupport.h
/// Shared helpers of the widget tests: the one QApplication (offscreen unless the environment
/// says otherwise), the screenshot directory, and the three thesis designs of oracle-values.md.

#include <string>
#include <vector>

#include <QApplication>
#include <QDir>
#include <QString>

#include "core/design/hInfLeadDesign.h"
#include "core/design/pdDesign.h"
#include "core/design/robustPidDesign.h"
#include "widgets/designCurve.h"

namespace rigbench::widgets::test {

/// Creates the QApplication once, on first use, for the whole test program. It is never
/// destroyed: destroying it from a static destructor, after Qt's own statics, crashes at exit.
inline QApplication& application() {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
  }
  static int argc = 1;
  static char name[] = "widgets_tests";
  static char* argv[] = {name, nullptr};
  static QApplication* app = new QApplication(argc, argv);
  return *app;
}

/// RIGBENCH_SCREENSHOT_DIR/<file>, the directory created if needed.
inline std::string screenshotPath(const std::string& file) {
  const QString dir = QStringLiteral(RIGBENCH_SCREENSHOT_DIR);
  QDir().mkpath(dir);
  return QString(dir + QLatin1Char('/') + QString::fromStdString(file)).toStdString();
}

constexpr double kInertia = 0.71;  ///< I of oracle-values.md [kg m^2], I^ = I

/// PD (Kp 632, Kd 35.7), robust PID (118.4, 18.85, 248.1) and H-inf lead (wa 15) on
/// G = 1/(I s^2), as in oracle-values.md.
inline std::vector<DesignCurve> thesisDesigns() {
  const lti::TransferFunction plant = jointPlant(kInertia);
  const HInfLeadDesign lead = designHInfLead(HInfLeadSpec{15.0}, kInertia);
  return {{"PD", pdLoop(PdGains{632.0, 35.7}, kInertia, kInertia), plant},
          {"PID", pidLoop(PidGains{118.4, 18.85, 248.1}, kInertia, kInertia), plant},
          {"H-inf lead", lti::series(lead.controller, plant), plant}};
}

}  // namespace rigbench::widgets::test
