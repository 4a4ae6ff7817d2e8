#pragma once
/// @file diagnosisTab.h
/// Puts the diagnosis panel (widgets/diagnosisPanel.h) into the workbench window: a "Diagnosis"
/// tab of the central area (where there is room for its tables and plots), a Diagnosis menu
/// (show the panel; diagnose the runs selected in the run browser) and the run browser's
/// "Diagnose selected runs" button. Kept out of mainWindow.cpp so that its edit stays small.

#include <memory>
#include <string>

class QMainWindow;

namespace rigbench::db {
class RunDatabase;
}  // namespace rigbench::db

namespace rigbench::widgets {
class DiagnosisPanel;
class RunBrowser;
}  // namespace rigbench::widgets

namespace rigbench::app {

struct RigModel;

/// Creates the panel in `window` (whose central widget must be a QTabWidget; else the panel goes
/// into a "Diagnosis" dock) and connects `browser` to it. The window owns the panel.
widgets::DiagnosisPanel* installDiagnosisPanel(QMainWindow& window, widgets::RunBrowser& browser);

/// Points the panel at the run database (run names, parameter sets) and at a runner reading
/// runs from `databasePath` (nullptr / empty: the panel has no database, start is refused), with
/// `rig` (the window's loaded rig model) as the nominal model; without one, the runner reads the
/// default rig file.
void connectDiagnosisDatabase(widgets::DiagnosisPanel& panel, db::RunDatabase* database,
                              const std::string& databasePath,
                              std::shared_ptr<const RigModel> rig = nullptr);

}  // namespace rigbench::app
