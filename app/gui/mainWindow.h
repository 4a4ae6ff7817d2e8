#pragma once
/// @file mainWindow.h
/// The workbench's main window: dock panels (controller, trajectory, Bode and Nyquist views of the
/// selected design, rig status, messages), each in a scroll area so that the window fits a
/// 1366 x 768 screen, around a central plot of the running experiment; backend selection (the
/// simulated rig by default); arm, then start (two actions), pause, abort and a prominent
/// emergency stop (button, Esc and F12 from any window, dialogs non-modal) driving
/// hw::ControlLoop on its own thread; a status bar with loop rate, jitter, overruns, telemetry
/// drops and the supervisor's state (red, with the reason, on a trip); completed runs recorded in
/// the run database (db::RunRecorder) and listed in the run browser; quitting during a run asks
/// and stops it safely first; layout and last configuration kept in QSettings as they change.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <QMainWindow>
#include <QStringList>

#include "hw/experiment.h"
#include "hw/runResult.h"

class QAction;
class QCheckBox;
class QComboBox;
class QLineEdit;
class QMenu;
class QDoubleSpinBox;
class QLabel;
class QPlainTextEdit;
class QPushButton;
class QSettings;
class QTimer;
class QToolBar;

namespace rigbench::widgets {
class BodeView;
class ControllerPanel;
class DiagnosisPanel;
class LivePlot;
class NyquistView;
class RigStatusPanel;
class RunBrowser;
class TrajectoryDesigner;
}  // namespace rigbench::widgets

namespace rigbench::db {
class RunDatabase;
}  // namespace rigbench::db

namespace rigbench::app {

class RunPlot;
struct RigModel;
struct SessionOptions;
struct BackendOptions;
struct WizardRig;

struct MainWindowOptions {
  /// Run database file; empty: db::defaultDatabasePath() (XDG data directory).
  std::string databasePath;
  /// Settings file (INI); empty: the per-user QSettings of "RigBench/rigbench".
  std::string settingsPath;
  /// Read the last layout and configuration at start-up (written back when they change and at
  /// close either way).
  bool restoreSettings = true;
};

/// The workbench main window. All methods are for the GUI thread.
class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  /// @throws std::runtime_error when no database path is given and none can be derived.
  explicit MainWindow(const MainWindowOptions& options = {}, QWidget* parent = nullptr);
  ~MainWindow() override;

  widgets::ControllerPanel* controllerPanel() const { return controller_; }
  widgets::TrajectoryDesigner* trajectoryDesigner() const { return trajectory_; }
  widgets::BodeView* bodeView() const { return bode_; }
  widgets::NyquistView* nyquistView() const { return nyquist_; }
  /// The Rig status dock: channel readouts against the supervisor's limits, real-time priority,
  /// link.
  widgets::RigStatusPanel* rigStatus() const { return rigStatus_; }
  widgets::LivePlot* livePlot() const { return livePlot_; }
  widgets::RunBrowser* runBrowser() const { return browser_; }
  /// The Diagnosis tab (sim-to-real gap diagnosis of stored runs, app/gui/diagnosisTab.h).
  widgets::DiagnosisPanel* diagnosisPanel() const { return diagnosis_; }
  /// Where the calibration and identification wizards run (app/gui/calibrationMenu.h): this
  /// window's backend, rig address, DAQ map and database, and the rig model the window loaded at
  /// start-up (WizardRig::model and backendOptions.rig: the wizards read no rig file). Without a
  /// usable model (the file could not be used at start-up) the wizards read the file and say why
  /// it cannot be used.
  WizardRig wizardRig() const;
  /// Shows the window as the user left it (the saved geometry), else maximised: without a window
  /// manager to maximise it, it already covers the primary screen's available geometry.
  void showFittingTheScreen();

  /// The experiment the panels describe now (controller, trajectory, duration, rate, backend).
  /// @throws std::invalid_argument with the panel's message for an invalid controller design.
  hw::Experiment currentExperiment() const;

  /// Validates the experiment, builds the backend, control law, supervisor and loop. Refused
  /// (false, reason in statusMessage()) for an invalid or infeasible experiment, while a run is
  /// active, or while a trip is unacknowledged.
  bool arm();
  /// Starts the armed run (control thread and recorder). Refused (false, the reason in
  /// statusMessage()) unless arm() succeeded first and no trip is latched: one action never arms
  /// and starts.
  bool start();
  /// Pauses (true) or resumes the running experiment.
  void pause(bool paused);
  /// Ends the running experiment (outcome aborted).
  void abort();
  /// The emergency stop. Running: the supervisor trips on the next tick. Armed, not started: the
  /// backend goes to its safe state, the run is disarmed and a trip latches. Nothing armed:
  /// nothing to stop, no trip (and a latched trip is never latched twice). Re-arming after a trip
  /// needs acknowledgeTrip().
  void emergencyStop();
  /// Clears a latched trip, so that arm() is allowed again.
  void acknowledgeTrip();

  bool running() const;
  bool tripLatched() const { return tripLatched_; }
  /// The result of the last finished run.
  const std::optional<hw::ExperimentResult>& lastResult() const { return lastResult_; }
  /// Database id of the last recorded run (0: none).
  std::int64_t lastRunId() const { return lastRunId_; }
  const std::string& databasePath() const { return databasePath_; }
  /// Samples drawn in the central plot.
  std::size_t plottedSamples() const;
  /// The status bar's texts, for tests and scripts.
  QString statusMessage() const;
  QString supervisorText() const;
  QString jitterText() const;
  /// Every status message so far, one per line with its time (the Messages dock): a long
  /// refusal is there whole, wrapped.
  QString messageLog() const;
  /// The emergency-stop action (Esc and F12 from any window of the application, a modal
  /// dialog's included; the red button of the window's emergency-stop bar).
  QAction* emergencyStopAction() const { return emergencyStopAction_; }
  QPushButton* emergencyStopButton() const { return emergencyButton_; }
  /// Help > About: a non-modal box (deleted when closed), like every dialog of the window, so
  /// that the emergency-stop button stays clickable.
  QWidget* showAbout();
  /// The View menu and the tool-bar context menu: Qt's dock and tool-bar toggles without the
  /// emergency-stop bar, which cannot be hidden.
  QMenu* createPopupMenu() override;

  /// Gain changes of the running experiment applied by the control thread so far.
  int appliedRetunes() const { return appliedRetunes_; }

  /// Opens another run database: the run browser shows its runs and the next runs are recorded
  /// there; it joins the recent databases (File menu). Refused while armed or running.
  /// @return false with the reason in statusMessage().
  bool openDatabase(const std::string& path);
  /// The databases opened before, newest first (at most 8).
  QStringList recentDatabases() const;

  /// Selects the backend of the next run (a name of availableBackends()) and, for the emulator
  /// or a DAQ card, where it is ("HOST:PORT" or a channel-map file; empty keeps the current one).
  /// @return false for a name the list does not have.
  bool selectBackend(const std::string& name, const std::string& target = "");

  /// Replaces the question asked when the window is closed (Ctrl+Q, the window's close button)
  /// during a run: `ask(question)` returns true to stop the run and quit, false to go on. Without
  /// one, a non-modal Yes/No box asks. On yes the run is aborted, the control thread joined and
  /// the run recorded as aborted before the window closes.
  void setQuitQuestion(std::function<bool(const QString&)> ask);

  /// Duration of the next run [s] and whether a lockstep backend runs without the wall clock.
  void setRunDuration(double seconds);
  void setAsFastAsPossible(bool on);
  /// The "move to start" box: enabled (offered) once the arm was found beyond loop.startTolerance
  /// of the trajectory's start; ticked, the next run moves it there first (loop.moveToStart).
  QCheckBox* moveToStartBox() const { return moveToStart_; }

 signals:
  /// A run ended (completed, aborted, tripped) and was recorded.
  void runFinished();

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void buildActions();
  void buildDocks();
  void buildMenus();
  void rememberDatabase() const;  // puts databasePath_ first in the recent list
  void updateDesignViews();
  void showDesignCheck();       // hw::preRunCheck of the panel's design, beside its gains
  void configurationChanged();  // retunes a running run; re-arms an armed one that has not started
  void offerPendingRetune();    // hands the newest panel gains to the control thread
  void collectRetunes();        // changes the control thread applied -> events, marks, status
  void poll();                  // GUI timer: drain telemetry, update the plot and status bar
  void finishRun();             // after the control thread ended
  void drainTelemetry();
  void releaseRun();  // detaches the live plot from the run's telemetry, then drops the run  //
                      // telemetry ring -> plot and recorder
  void setStatus(const QString& text, bool error);
  // Records a refused start (status refused, `text` as its event) and shows it in the browser.
  void recordRefusal(const hw::Experiment& experiment, const QString& text);
  SessionOptions sessionOptions() const;  // the workbench's: its database, tag, live gains
  // The run's backend with the sensor calibrations in use applied (calibrationInUse.h); what
  // could not be applied goes to sensorNote_ for the status line.
  std::unique_ptr<RigInterface> sensorCalibratedBackend(hw::Experiment* experiment,
                                                        SessionOptions* options,
                                                        BackendOptions* where);
  void refreshBrowser();
  void updateButtons();
  void saveSettings() const;
  void restoreSettings();
  std::unique_ptr<QSettings> settings() const;

  struct Run;
  std::unique_ptr<Run> run_;
  MainWindowOptions options_;
  std::string databasePath_;
  // The rig file read once at start-up (designer, controller, simulator); null: it could not be.
  std::shared_ptr<const RigModel> rigModel_;
  bool geometryRestored_ = false;  // restoreSettings() found a saved window geometry

  widgets::ControllerPanel* controller_ = nullptr;
  widgets::TrajectoryDesigner* trajectory_ = nullptr;
  widgets::BodeView* bode_ = nullptr;
  widgets::NyquistView* nyquist_ = nullptr;
  widgets::RigStatusPanel* rigStatus_ = nullptr;
  RunPlot* plot_ = nullptr;
  widgets::LivePlot* livePlot_ = nullptr;
  widgets::RunBrowser* browser_ = nullptr;
  widgets::DiagnosisPanel* diagnosis_ = nullptr;
  std::unique_ptr<db::RunDatabase> database_;  // the browser's connection

  QMenu* recentMenu_ = nullptr;
  QComboBox* backend_ = nullptr;
  QLineEdit* backendTarget_ = nullptr;  // emulator address or DAQ map file, per backend
  QString rigAddress_;                  // empty: BackendOptions' default
  QString daqMapFile_;                  // empty: resources/comedi.toml
  QDoubleSpinBox* duration_ = nullptr;
  QCheckBox* fast_ = nullptr;
  QCheckBox* moveToStart_ = nullptr;  // offered when the arm is away from the trajectory's start
  QAction* armAction_ = nullptr;
  QAction* startAction_ = nullptr;
  QAction* pauseAction_ = nullptr;
  QAction* abortAction_ = nullptr;
  QAction* acknowledgeAction_ = nullptr;
  QAction* emergencyStopAction_ = nullptr;
  QPushButton* emergencyButton_ = nullptr;
  QToolBar* safetyToolBar_ = nullptr;
  QLabel* rateLabel_ = nullptr;
  QLabel* jitterLabel_ = nullptr;
  QLabel* overrunLabel_ = nullptr;
  QLabel* dropLabel_ = nullptr;
  QLabel* supervisorLabel_ = nullptr;
  QLabel* messageLabel_ = nullptr;
  QPlainTextEdit* messages_ = nullptr;  // the Messages dock
  QString lastMessage_;
  QTimer* timer_ = nullptr;
  QTimer* saveTimer_ = nullptr;  // settings written 300 ms after the last change

  int appliedRetunes_ = 0;
  bool tripLatched_ = false;
  bool rearming_ = false;  // arm() called by a configuration change, not by the operator
  std::function<bool(const QString&)> quitQuestion_;
  bool quitConfirmed_ = false;
  std::string abortReason_ = "aborted by the operator";  // of the next aborted run, recorded
  std::string tripText_;
  std::string sensorNote_;
  std::optional<hw::ExperimentResult> lastResult_;
  std::int64_t lastRunId_ = 0;
};

}  // namespace rigbench::app
