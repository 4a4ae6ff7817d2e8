#include "app/gui/diagnosisTab.h"

#include <QAction>
#include <QDockWidget>
#include <QMainWindow>
#include <QMenu>
#include <QMenuBar>
#include <QScrollArea>
#include <QTabWidget>

#include "app/gui/diagnosisRunner.h"
#include "widgets/diagnosisPanel.h"
#include "widgets/runBrowser.h"

namespace rigbench::app {

namespace {

/// Brings the panel to the front, whether it is a central tab, a window of its own or a dock.
void showPanel(QMainWindow& window, widgets::DiagnosisPanel& panel, QWidget& container) {
  if (container.isWindow()) {
    container.show();
    container.raise();
    container.activateWindow();
  } else if (auto* tabs = qobject_cast<QTabWidget*>(window.centralWidget())) {
    const int index = tabs->indexOf(&container);
    if (index >= 0) tabs->setCurrentIndex(index);
  } else if (auto* dock = qobject_cast<QDockWidget*>(&container)) {
    dock->show();
    dock->raise();
  }
  panel.setFocus();
}

}  // namespace

widgets::DiagnosisPanel* installDiagnosisPanel(QMainWindow& window, widgets::RunBrowser& browser) {
  auto* panel = new widgets::DiagnosisPanel;
  panel->setObjectName(QStringLiteral("diagnosisPanel"));
  // The panel scrolls its own controls; a vertical scroll keeps it usable on a short window.
  auto* area = new QScrollArea;
  area->setWidget(panel);
  area->setWidgetResizable(true);
  area->setFrameShape(QFrame::NoFrame);
  // Sideways too where the window is narrower than the panel's minimum: never cut off silently.
  area->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
  panel->setMinimumHeight(420);
  QWidget* container = area;
  if (auto* tabs = qobject_cast<QTabWidget*>(window.centralWidget())) {
    tabs->addTab(area, QStringLiteral("Diagnosis"));
  } else {
    auto* dock = new QDockWidget(QStringLiteral("Diagnosis"), &window);
    dock->setObjectName(QStringLiteral("diagnosisDock"));
    dock->setWidget(area);
    window.addDockWidget(Qt::BottomDockWidgetArea, dock);
    container = dock;
  }
  QObject::connect(&browser, &widgets::RunBrowser::diagnoseRequested, panel,
                   [&window, panel, container](const std::vector<db::RunId>& runs) {
                     panel->addRuns(runs, true);
                     showPanel(window, *panel, *container);
                   });

  auto* menu = new QMenu(QStringLiteral("&Diagnosis"), &window);
  menu->setObjectName(QStringLiteral("diagnosisMenu"));
  menu->addAction(QStringLiteral("Show the &diagnosis panel"), panel,
                  [&window, panel, container] { showPanel(window, *panel, *container); });
  menu->addAction(QStringLiteral("Diagnose &selected runs"), panel,
                  [&window, &browser, panel, container] {
                    panel->addRuns(browser.selectedRuns(), true);
                    showPanel(window, *panel, *container);
                  });
  menu->addAction(QStringLiteral("Hold out selected runs"), panel,
                  [&window, &browser, panel, container] {
                    panel->addRuns(browser.selectedRuns(), false);
                    showPanel(window, *panel, *container);
                  });
  // On a laptop screen the central area is small beside the docks: the panel can have a window
  // of its own (still a child of the main window, so it closes with it and its worker is
  // cancelled and joined; Esc and F12 stop the rig from it as from every window).
  if (auto* tabs = qobject_cast<QTabWidget*>(window.centralWidget())) {
    QAction* own = menu->addAction(QStringLiteral("Diagnosis in its own &window"));
    own->setObjectName(QStringLiteral("diagnosisOwnWindow"));
    own->setCheckable(true);
    QObject::connect(own, &QAction::toggled, area, [&window, tabs, area](bool on) {
      if (on) {
        tabs->removeTab(tabs->indexOf(area));
        area->setParent(&window, Qt::Window);
        area->setWindowTitle(QStringLiteral("RigBench diagnosis"));
        area->resize(1280, 760);
        area->show();
      } else {
        area->hide();
        area->setParent(nullptr);
        tabs->addTab(area, QStringLiteral("Diagnosis"));
        tabs->setCurrentWidget(area);
      }
    });
  }
  // Before Help, the last menu.
  QList<QAction*> menus = window.menuBar()->actions();
  if (!menus.isEmpty()) {
    window.menuBar()->insertMenu(menus.back(), menu);
  } else {
    window.menuBar()->addMenu(menu);
  }
  return panel;
}

void connectDiagnosisDatabase(widgets::DiagnosisPanel& panel, db::RunDatabase* database,
                              const std::string& databasePath,
                              std::shared_ptr<const RigModel> rig) {
  panel.setDatabase(database);
  if (database == nullptr || databasePath.empty()) {
    panel.setRunner({});
    return;
  }
  DiagnosisRunnerOptions options;
  options.databasePath = databasePath;
  options.rig = std::move(rig);
  panel.setRunner(makeDiagnosisRunner(options));
}

}  // namespace rigbench::app
