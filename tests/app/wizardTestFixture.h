#pragma once
// What the calibration wizards' tests share: the offscreen application, the screenshot folder,
// waiting for a worker while the GUI thread runs its events, a parameter file edited from
// resources/rig.toml, the number shown in a result cell, and the calibrations stored.
#include <chrono>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QString>
#include <QTableWidget>
#include <QTemporaryDir>

#include "app/gui/calibrationWizardProcedures.h"
#include "core/params/parameterFile.h"
#include "db/calibrationStore.h"
#include "db/runDatabase.h"

namespace rigbench::app::wizardTest {

inline QApplication& application() {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "app_tests";
  static char* argv[] = {name, nullptr};
  static QApplication* app = new QApplication(argc, argv);  // never destroyed (see widgets tests)
  return *app;
}

inline QString screenshotPath(const char* file) {
  const QString dir = QStringLiteral(RIGBENCH_SCREENSHOT_DIR);
  QDir().mkpath(dir);
  return dir + QLatin1Char('/') + QString::fromLatin1(file);
}

/// Runs the GUI thread's events until `done` or `ms` milliseconds. @return done().
inline bool waitUntil(const std::function<bool()>& done, int ms) {
  QElapsedTimer timer;
  timer.start();
  while (!done() && timer.elapsed() < ms) {
    QApplication::processEvents(QEventLoop::AllEvents, 20);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return done();
}

/// `text` with its first `from` replaced by `to` (a failure when there is none).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

/// resources/rig.toml's text, edited by `edit`, written to `file` in `dir`. @return its path.
inline std::string writeEditedRig(const QTemporaryDir& dir, const char* file,
                                  const std::function<std::string(std::string)>& edit) {
  std::ifstream in(defaultParameterFilePath());
  std::stringstream text;
  text << in.rdbuf();
  const std::string path = dir.filePath(QString::fromLatin1(file)).toStdString();
  std::ofstream(path) << edit(text.str());
  return path;
}

/// The simulated rig with a fresh run database in `dir` (and `parameterFile`, if any).
inline WizardRig simulatedRig(const QTemporaryDir& dir, const std::string& parameterFile = {}) {
  WizardRig rig;
  rig.backend = "sim";
  rig.backendOptions.parameterFile = parameterFile;
  rig.databasePath = dir.filePath(QStringLiteral("runs.db")).toStdString();
  { db::RunDatabase create(rig.databasePath); }
  return rig;
}

/// The number shown in a result cell such as "224.5123 mm" (in the unit shown).
inline double shown(const QTableWidget& table, int row, int column) {
  return table.item(row, column)->text().section(QLatin1Char(' '), 0, 0).toDouble();
}

inline std::size_t storedCalibrationCount(const WizardRig& rig) {
  db::RunDatabase database(rig.databasePath);
  db::CalibrationStore store(database);
  return store.list().size();
}

}  // namespace rigbench::app::wizardTest
