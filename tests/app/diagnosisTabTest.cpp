#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <QAction>
#include <QApplication>
#include <QDir>
#include <QElapsedTimer>
#include <QItemSelectionModel>
#include <QMenu>
#include <QMenuBar>
#include <QPushButton>
#include <QTabWidget>
#include <QTableView>
#include <QTableWidget>
#include <QTemporaryDir>

#include "app/gui/mainWindow.h"
#include "db/rigLogTransfer.h"
#include "db/runDatabase.h"
#include "widgets/diagnosisPanel.h"
#include "widgets/runBrowser.h"

#include "diagnosis/diagnosisTestRuns.h"

namespace rigbench::app {
namespace {

using widgets::DiagnosisPanel;

QApplication& application() {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  static int argc = 1;
  static char name[] = "app_tests";
  static char* argv[] = {name, nullptr};
  static QApplication* app = new QApplication(argc, argv);  // never destroyed (see widgets tests)
  return *app;
}

QString screenshotPath(const char* file) {
  const QString dir = QStringLiteral(RIGBENCH_SCREENSHOT_DIR);
  QDir().mkpath(dir);
  return dir + QLatin1Char('/') + QString::fromLatin1(file);
}

bool waitUntil(const std::function<bool()>& done, int ms) {
  QElapsedTimer timer;
  timer.start();
  while (!done() && timer.elapsed() < ms) {
    QApplication::processEvents(QEventLoop::AllEvents, 20);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return done();
}

/// A window on a private database holding three nominal-simulator runs of 1.2 s.
struct Fixture {
  QTemporaryDir dir;
  MainWindowOptions options() const {
    MainWindowOptions o;
    o.databasePath = dir.filePath(QStringLiteral("runs.sqlite")).toStdString();
    o.settingsPath = dir.filePath(QStringLiteral("settings.ini")).toStdString();
    o.restoreSettings = false;
    return o;
  }
  std::vector<db::RunId> storeRuns() const {
    db::RunDatabase database(options().databasePath);
    std::vector<db::RunId> ids;
    const sim::JointSimulatorConfig nominal = diagnosis::testing::nominalConfig();
    for (const auto& [kind, seed] : std::vector<std::pair<const char*, std::uint64_t>>{
             {"standard", 21}, {"sine", 22}, {"step", 23}}) {
      ids.push_back(
          db::importRigLog(database, diagnosis::testing::testLog(nominal, kind, 1.2, seed)).run);
    }
    return ids;
  }
};

QPushButton* buttonWithText(QWidget& parent, const QString& text) {
  for (QPushButton* b : parent.findChildren<QPushButton*>()) {
    if (b->text() == text) return b;
  }
  return nullptr;
}

void selectAllRuns(widgets::RunBrowser& browser) {
  browser.refresh();
  browser.table().selectAll();
  QApplication::processEvents();
}

TEST(DiagnosisTab, DiagnoseSelectedRunsInTheBrowserPutsThemIntoTheDiagnosisTab) {
  application();
  Fixture f;
  const std::vector<db::RunId> ids = f.storeRuns();
  MainWindow w(f.options());
  w.show();
  ASSERT_NE(w.diagnosisPanel(), nullptr);
  selectAllRuns(*w.runBrowser());
  EXPECT_EQ(w.runBrowser()->selectedRuns(), ids);
  QPushButton* diagnose = buttonWithText(*w.runBrowser(), QStringLiteral("Diagnose selected runs"));
  ASSERT_NE(diagnose, nullptr);
  diagnose->click();
  EXPECT_EQ(w.diagnosisPanel()->runTable().rowCount(), 3);
  EXPECT_EQ(w.diagnosisPanel()->request().diagnosis, ids);
  auto* tabs = qobject_cast<QTabWidget*>(w.centralWidget());
  ASSERT_NE(tabs, nullptr);
  EXPECT_EQ(tabs->tabText(tabs->currentIndex()), QStringLiteral("Diagnosis"));

  // The Diagnosis menu, before Help, holds the same and the held-out role.
  QMenu* menu = w.findChild<QMenu*>(QStringLiteral("diagnosisMenu"));
  ASSERT_NE(menu, nullptr);
  const QList<QAction*> menus = w.menuBar()->actions();
  ASSERT_GE(menus.size(), 2);
  EXPECT_EQ(menus[menus.size() - 2]->menu(), menu);
  QAction* holdOut = nullptr;
  for (QAction* a : menu->actions()) {
    if (a->text() == QStringLiteral("Hold out selected runs")) holdOut = a;
  }
  ASSERT_NE(holdOut, nullptr);
  holdOut->trigger();
  EXPECT_TRUE(w.diagnosisPanel()->request().diagnosis.empty());
  EXPECT_EQ(w.diagnosisPanel()->request().heldOut, ids);
  w.resize(1366, 768);
  QApplication::processEvents();
  w.grab().save(screenshotPath("mainWindow_diagnosisTab_1366x768.png"));

  // In a window of its own and back into the tabs.
  auto* own = w.findChild<QAction*>(QStringLiteral("diagnosisOwnWindow"));
  ASSERT_NE(own, nullptr);
  const int tabCount = tabs->count();
  own->setChecked(true);
  QApplication::processEvents();
  EXPECT_EQ(tabs->count(), tabCount - 1);
  EXPECT_TRUE(w.diagnosisPanel()->window() != &w);
  EXPECT_TRUE(w.diagnosisPanel()->isVisible());
  EXPECT_EQ(w.diagnosisPanel()->runTable().rowCount(), 3);  // the same panel
  own->setChecked(false);
  QApplication::processEvents();
  EXPECT_EQ(tabs->count(), tabCount);
  EXPECT_EQ(w.diagnosisPanel()->window(), &w);
}

TEST(DiagnosisTab, TheEmergencyStopTripsARunWhileADiagnosisIsRunning) {
  application();
  Fixture f;
  f.storeRuns();
  MainWindow w(f.options());
  w.show();
  DiagnosisPanel& panel = *w.diagnosisPanel();
  selectAllRuns(*w.runBrowser());
  w.runBrowser()->selectedRuns();
  panel.addRuns(w.runBrowser()->selectedRuns(), true);
  panel.setLeaveOneRunOut(true);
  panel.setFitSeconds(1.2);
  panel.setJobs(1);  // the default: the cores less one
  ASSERT_TRUE(panel.start()) << panel.statusText().toStdString();

  w.setRunDuration(30.0);
  ASSERT_TRUE(w.arm()) << w.statusMessage().toStdString();
  ASSERT_TRUE(w.start()) << w.statusMessage().toStdString();
  waitUntil([] { return false; }, 300);
  ASSERT_TRUE(panel.busy()) << "the diagnosis must still run when the stop is pressed";
  w.emergencyStopAction()->trigger();
  ASSERT_TRUE(waitUntil([&] { return !w.running(); }, 10000));
  ASSERT_TRUE(w.lastResult().has_value());
  EXPECT_EQ(w.lastResult()->outcome, hw::RunOutcome::Tripped);
  EXPECT_EQ(w.lastResult()->trip.what, hw::TripReason::EmergencyStop);
  panel.cancel();
  ASSERT_TRUE(waitUntil([&] { return !panel.busy(); }, 60000));
  EXPECT_EQ(panel.state(), DiagnosisPanel::State::Cancelled);
}

}  // namespace
}  // namespace rigbench::app
