// rigbench: the workbench GUI.
//   rigbench [--db PATH] [--settings FILE] [--offscreen-screenshot DIR]
// --offscreen-screenshot builds the window, runs a short simulated experiment (lockstep, as fast
// as possible), saves screenshots of the window and of each panel into DIR and exits (0 when the
// run completed); for scripts under xvfb-run or QT_QPA_PLATFORM=offscreen.

#include <cstdio>
#include <exception>
#include <string>

#include <QApplication>
#include <QCommandLineParser>
#include <QDir>
#include <QEventLoop>
#include <QTimer>

#include "app/gui/mainWindow.h"
#include "widgets/bodeView.h"
#include "widgets/controllerPanel.h"
#include "widgets/runBrowser.h"
#include "widgets/trajectoryDesigner.h"

namespace {

int screenshots(rigbench::app::MainWindow& window, const QString& dir) {
  QDir().mkpath(dir);
  window.show();
  window.setRunDuration(2.5);
  window.setAsFastAsPossible(true);
  QEventLoop wait;
  QObject::connect(&window, &rigbench::app::MainWindow::runFinished, &wait, &QEventLoop::quit);
  QTimer::singleShot(60000, &wait, &QEventLoop::quit);
  if (!window.arm() || !window.start()) {
    std::fprintf(stderr, "rigbench: %s\n", window.statusMessage().toStdString().c_str());
    return 1;
  }
  wait.exec();
  QApplication::processEvents();
  const auto save = [&dir](QWidget* w, const char* name) {
    const QString path = dir + QLatin1Char('/') + QString::fromLatin1(name);
    if (!w->grab().save(path)) std::fprintf(stderr, "rigbench: cannot write %s\n", name);
  };
  save(&window, "mainWindow.png");
  save(window.controllerPanel(), "controllerPanel.png");
  save(window.trajectoryDesigner(), "trajectoryDesigner.png");
  save(window.bodeView(), "bodeView.png");
  save(window.runBrowser(), "runBrowser.png");
  std::printf("%s\n", window.statusMessage().toStdString().c_str());
  const bool ok =
      window.lastResult() && window.lastResult()->outcome == rigbench::hw::RunOutcome::Completed;
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("rigbench"));
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("RigBench workbench"));
  parser.addHelpOption();
  const QCommandLineOption db(QStringLiteral("db"), QStringLiteral("Run database file."),
                              QStringLiteral("PATH"));
  const QCommandLineOption settings(QStringLiteral("settings"),
                                    QStringLiteral("Settings file (INI) instead of the user's."),
                                    QStringLiteral("FILE"));
  const QCommandLineOption shots(
      QStringLiteral("offscreen-screenshot"),
      QStringLiteral("Run a short simulated experiment, save screenshots into DIR and exit."),
      QStringLiteral("DIR"));
  parser.addOptions({db, settings, shots});
  parser.process(app);
  try {
    rigbench::app::MainWindowOptions options;
    options.databasePath = parser.value(db).toStdString();
    options.settingsPath = parser.value(settings).toStdString();
    // Screenshots show the defaults, not whatever the user left in the settings.
    options.restoreSettings = !parser.isSet(shots);
    rigbench::app::MainWindow window(options);
    if (parser.isSet(shots)) return screenshots(window, parser.value(shots));
    window.showFittingTheScreen();
    return QApplication::exec();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rigbench: %s\n", e.what());
    return 1;
  }
}
