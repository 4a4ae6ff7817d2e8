#include "app/gui/mainWindow.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <QAction>
#include <QCheckBox>
#include <QCloseEvent>
#include <QComboBox>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QGuiApplication>
#include <QLabel>
#include <QLineEdit>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QStatusBar>
#include <QTabWidget>
#include <QTime>
#include <QTimer>
#include <QToolBar>
#include <QUndoStack>

#include "app/gui/calibrationMenu.h"
#include "app/gui/diagnosisTab.h"
#include "app/gui/emergencyStopKeys.h"
#include "app/gui/runPlot.h"
#include "app/session/calibrationInUse.h"
#include "app/session/experimentSession.h"
#include "app/session/rigBackends.h"
#include "app/session/runSession.h"
#include "app/session/softwareVersion.h"
#include "app/session/tripText.h"
#include "core/control/jointControlLaw.h"
#include "core/params/parameterFile.h"
#include "db/runDatabase.h"
#include "db/runRecorder.h"
#include "hw/controlLoop.h"
#include "hw/networkedRig.h"
#include "hw/retuneChannel.h"
#include "hw/safetySupervisor.h"
#include "hw/startRamp.h"
#include "hw/telemetry.h"
#include "widgets/bodeView.h"
#include "widgets/controllerPanel.h"
#include "widgets/livePlot.h"
#include "widgets/nonModalDialogs.h"
#include "widgets/nyquistView.h"
#include "widgets/rigStatusPanel.h"
#include "widgets/runBrowser.h"
#include "widgets/trajectoryDesigner.h"

namespace rigbench::app {

namespace {

// The rig file read once (app::loadRigModel: RIGBENCH_PARAMETERS, else resources/rig.toml) into
// the value that the trajectory designer checks moves against (widgets never read files), the
// controller is built with (currentExperiment) and the simulated backend runs (arm). A file that
// cannot be used is said, every move is refused, and so is Arm.
std::shared_ptr<const RigModel> giveTheDesignerItsRig(widgets::TrajectoryDesigner& designer) {
  const std::string path = rigFilePath("");
  try {
    std::shared_ptr<const RigModel> rig = loadRigModel(path);
    designer.setRig(rig->geometry, rig->limits, rig->inertia);
    return rig;
  } catch (const std::exception& e) {
    designer.setRigUnavailable("the parameter file " + path + " cannot be used (" + e.what() + ")");
    return nullptr;
  }
}

QString q(const std::string& s) { return QString::fromStdString(s); }

/// Sets a status-bar field and keeps it wide enough for its text (the message takes what is left).
void setFitted(QLabel* label, const QString& text) {
  label->setText(text);
  label->setMinimumWidth(std::max(label->minimumWidth(), label->sizeHint().width()));
}

/// `w` in a scroll area that takes its size: a panel shows scroll bars instead of forcing its
/// minimum size on the window (which must fit a 1366 x 768 laptop screen in every state).
QScrollArea* scrollable(QWidget* w) {
  auto* area = new QScrollArea;
  area->setWidget(w);
  area->setWidgetResizable(true);
  area->setFrameShape(QFrame::NoFrame);
  return area;
}

std::string formatNumber(double v, int precision) {
  std::ostringstream out;
  out.precision(precision);
  out << v;
  return out.str();
}

}  // namespace

/// One armed or running experiment: the backend and the session that runs it (app/session/
/// runSession.h: the same run path as the command line's). Members are destroyed in reverse
/// order: the session (which stops and joins its threads) before the backend.
struct MainWindow::Run {
  std::unique_ptr<RigInterface> rig;
  std::unique_ptr<RunSession> session;
  hw::Telemetry::Ring* ring = nullptr;      // the GUI's: plot, readouts, live jitter
  hw::Telemetry::Ring* liveRing = nullptr;  // the live plot's
  const hw::Experiment& experiment() const { return session->experiment(); }
  // Gain changes while running (the session's retune channel): what each change is (by id), and
  // the newest panel configuration not yet handed off (all slots were in flight).
  std::map<std::uint64_t, std::string> retuneTexts;
  std::optional<JointControlLawConfig> pendingRetune;
  // The panel's parameters of the gains the control thread has (or has been handed), and those
  // of pendingRetune: a refused change puts the panel back to what runs.
  widgets::ControllerDesignParameters runningPanel;
  widgets::ControllerDesignParameters pendingPanel;
  // The wake-up latencies of the drained samples (GUI thread only): the jitter shown while the
  // run goes; the loop's own statistics replace it at the end.
  hw::JitterHistogram liveJitter;
  bool started = false;
  QElapsedTimer wall;
};

MainWindow::MainWindow(const MainWindowOptions& options, QWidget* parent)
    : QMainWindow(parent), options_(options) {
  databasePath_ =
      options.databasePath.empty() ? db::defaultDatabasePath(true) : options.databasePath;
  setWindowTitle(QStringLiteral("RigBench workbench"));
  plot_ = new RunPlot;
  livePlot_ = new widgets::LivePlot;
  livePlot_->setWindowSeconds(10.0);
  auto* central = new QTabWidget;
  central->addTab(scrollable(livePlot_), QStringLiteral("Live (scrolling)"));
  central->addTab(scrollable(plot_), QStringLiteral("Whole run"));
  setCentralWidget(central);
  buildDocks();
  buildActions();
  buildMenus();
  diagnosis_ = installDiagnosisPanel(*this, *browser_);
  try {
    database_ = std::make_unique<db::RunDatabase>(databasePath_);
    browser_->setDatabase(database_.get());
    connectDiagnosisDatabase(*diagnosis_, database_.get(), databasePath_, rigModel_);
  } catch (const std::exception& e) {
    // The runs can still be recorded once the problem is fixed; the browser stays empty.
    browser_->setToolTip(q(std::string("Run database unavailable: ") + e.what()));
  }

  rateLabel_ = new QLabel;
  jitterLabel_ = new QLabel;
  overrunLabel_ = new QLabel;
  dropLabel_ = new QLabel;
  supervisorLabel_ = new QLabel;
  messageLabel_ = new QLabel;
  messageLabel_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  statusBar()->addWidget(messageLabel_, 1);
  for (QLabel* l : {rateLabel_, jitterLabel_, overrunLabel_, dropLabel_, supervisorLabel_}) {
    l->setFrameShape(QFrame::StyledPanel);
    statusBar()->addPermanentWidget(l);
  }
  // Room for the longest texts, so that a growing field never overlaps its neighbour.
  rateLabel_->setMinimumWidth(130);
  jitterLabel_->setMinimumWidth(230);
  overrunLabel_->setMinimumWidth(100);
  dropLabel_->setMinimumWidth(80);
  supervisorLabel_->setMinimumWidth(140);
  setFitted(rateLabel_, QStringLiteral("rate \u2014 Hz"));
  setFitted(jitterLabel_, QStringLiteral("jitter p99 \u2014"));
  setFitted(overrunLabel_, QStringLiteral("overruns 0"));
  setFitted(dropLabel_, QStringLiteral("drops 0"));
  setFitted(supervisorLabel_, QStringLiteral("supervisor: ok"));
  setStatus(QStringLiteral("Ready. Database: ") + q(databasePath_), false);

  timer_ = new QTimer(this);
  timer_->setInterval(40);  // 25 frames per second
  connect(timer_, &QTimer::timeout, this, &MainWindow::poll);

  connect(controller_, &widgets::ControllerPanel::designChanged, this,
          &MainWindow::updateDesignViews);
  // Settings are written when they change (a moment later, once per burst of changes), not only
  // on a clean close: a crash or a killed session keeps them.
  saveTimer_ = new QTimer(this);
  saveTimer_->setSingleShot(true);
  saveTimer_->setInterval(300);
  connect(saveTimer_, &QTimer::timeout, this, &MainWindow::saveSettings);
  // To the timer itself, not through this window: docks hide (visibilityChanged) while the window
  // is being destroyed, when it is no longer a MainWindow.
  QTimer* save = saveTimer_;
  const auto restart = qOverload<>(&QTimer::start);
  connect(controller_, &widgets::ControllerPanel::designChanged, save, restart);
  connect(trajectory_, &widgets::TrajectoryDesigner::trajectoryChanged, save, restart);
  connect(duration_, qOverload<double>(&QDoubleSpinBox::valueChanged), save, restart);
  connect(fast_, &QCheckBox::toggled, save, restart);
  connect(backend_, qOverload<int>(&QComboBox::currentIndexChanged), save, restart);
  connect(backendTarget_, &QLineEdit::textEdited, save, restart);
  for (QDockWidget* d : findChildren<QDockWidget*>()) {
    connect(d, &QDockWidget::dockLocationChanged, save, restart);
    connect(d, &QDockWidget::topLevelChanged, save, restart);
    connect(d, &QDockWidget::visibilityChanged, save, restart);
  }
  connect(trajectory_, &widgets::TrajectoryDesigner::trajectoryChanged, this,
          &MainWindow::configurationChanged);
  // The default geometry: the whole available screen (1366 x 768 and 1920 x 1200 alike; before,
  // 1600 x 1000 left a large screen part empty and cut the frequency-response dock's plots at its
  // right edge), shown maximised where a window manager can (showFittingTheScreen()); then the
  // saved layout, if any, over it.
  QSize size(1600, 1000);
  if (const QScreen* screen = QGuiApplication::primaryScreen()) {
    const QRect available = screen->availableGeometry();
    size = available.size();
    move(available.topLeft());
  }
  resize(size);
  if (auto* traj = findChild<QDockWidget*>(QStringLiteral("trajectoryDock"))) {
    resizeDocks({traj}, {std::max(200, size.height() * 3 / 10)}, Qt::Vertical);
  }
  // Side docks in proportion: the controller panel readable without scrolling at 1366 px.
  auto* left = findChild<QDockWidget*>(QStringLiteral("controllerDock"));
  auto* right = findChild<QDockWidget*>(QStringLiteral("frequencyDock"));
  if (left && right) {
    resizeDocks({left, right},
                {std::max(260, size.width() / 4), std::max(300, size.width() * 7 / 25)},
                Qt::Horizontal);
  }
  if (options_.restoreSettings) restoreSettings();
  updateDesignViews();
  updateButtons();
}

MainWindow::~MainWindow() {
  if (running()) {
    run_->session->abort();
    try {
      finishRun();
    } catch (const std::exception&) {
      // Shutting down: nothing left to report to.
    }
  }
  releaseRun();
  browser_->setDatabase(nullptr);  // the browser (a child widget) outlives database_
  connectDiagnosisDatabase(*diagnosis_, nullptr, {});
}

void MainWindow::buildDocks() {
  controller_ = new widgets::ControllerPanel;
  trajectory_ = new widgets::TrajectoryDesigner;
  rigModel_ = giveTheDesignerItsRig(*trajectory_);
  bode_ = new widgets::BodeView;
  nyquist_ = new widgets::NyquistView;
  const auto dock = [this](QWidget* w, const QString& title, const QString& name,
                           Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(name);
    d->setWidget(scrollable(w));
    addDockWidget(area, d);
    return d;
  };
  dock(controller_, QStringLiteral("Controller"), QStringLiteral("controllerDock"),
       Qt::LeftDockWidgetArea);
  QDockWidget* traj = dock(trajectory_, QStringLiteral("Trajectory"),
                           QStringLiteral("trajectoryDock"), Qt::BottomDockWidgetArea);
  auto* views = new QTabWidget;
  views->addTab(bode_, QStringLiteral("Bode"));
  views->addTab(nyquist_, QStringLiteral("Nyquist"));
  QDockWidget* frequency = dock(views, QStringLiteral("Frequency response of the design"),
                                QStringLiteral("frequencyDock"), Qt::RightDockWidgetArea);
  rigStatus_ = new widgets::RigStatusPanel;
  QDockWidget* status = dock(rigStatus_, QStringLiteral("Rig status"),
                             QStringLiteral("rigStatusDock"), Qt::RightDockWidgetArea);
  tabifyDockWidget(frequency, status);
  frequency->raise();
  browser_ = new widgets::RunBrowser;
  QDockWidget* runs =
      dock(browser_, QStringLiteral("Runs"), QStringLiteral("runsDock"), Qt::BottomDockWidgetArea);
  messages_ = new QPlainTextEdit;
  messages_->setReadOnly(true);
  messages_->setLineWrapMode(QPlainTextEdit::WidgetWidth);
  messages_->setMaximumBlockCount(2000);
  auto* log = new QDockWidget(QStringLiteral("Messages"), this);
  log->setObjectName(QStringLiteral("messagesDock"));
  log->setWidget(messages_);
  addDockWidget(Qt::BottomDockWidgetArea, log);
  tabifyDockWidget(traj, runs);
  tabifyDockWidget(runs, log);
  traj->raise();
}

void MainWindow::buildActions() {
  auto* bar = addToolBar(QStringLiteral("Run"));
  bar->setObjectName(QStringLiteral("runToolBar"));
  backend_ = new QComboBox;
  for (const BackendChoice& b : availableBackends()) backend_->addItem(q(b.label), q(b.name));
  backend_->setToolTip(QStringLiteral("Backend the experiment runs on"));
  bar->addWidget(new QLabel(QStringLiteral(" Backend ")));
  bar->addWidget(backend_);
  // Where the backend is: the rig-emulator's HOST:PORT, or the DAQ card's channel map file.
  backendTarget_ = new QLineEdit;
  backendTarget_->setMinimumWidth(150);
  backendTarget_->setMaximumWidth(260);
  // A widget in a tool bar is shown and hidden through its action.
  QAction* backendTargetAction = bar->addWidget(backendTarget_);
  auto backendSelected = [this, backendTargetAction] {
    const QString name = backend_->currentData().toString();
    const bool lockstep = name == QStringLiteral("sim");
    backendTargetAction->setVisible(!lockstep);
    if (name == QStringLiteral("emulator")) {
      backendTarget_->setPlaceholderText(QStringLiteral("127.0.0.1:47800"));
      backendTarget_->setToolTip(QStringLiteral("HOST:PORT of a running rig-emulator"));
      backendTarget_->setText(rigAddress_);
    } else if (name == QStringLiteral("comedi")) {
      backendTarget_->setPlaceholderText(
          QStringLiteral("channel map (default resources/comedi.toml)"));
      backendTarget_->setToolTip(QStringLiteral("Channel and scale map of the DAQ card (TOML)"));
      backendTarget_->setText(daqMapFile_);
    }
    // Only a lockstep backend can run without the wall clock.
    if (fast_ != nullptr) {
      fast_->setEnabled(lockstep);
      if (!lockstep) fast_->setChecked(false);
    }
  };
  connect(backendTarget_, &QLineEdit::textEdited, this, [this](const QString& text) {
    if (backend_->currentData().toString() == QStringLiteral("emulator")) {
      rigAddress_ = text;
    } else {
      daqMapFile_ = text;
    }
    configurationChanged();
  });
  connect(backend_, qOverload<int>(&QComboBox::currentIndexChanged), this, [this, backendSelected] {
    backendSelected();
    configurationChanged();
  });
  duration_ = new QDoubleSpinBox;
  duration_->setRange(0.01, 3600.0);
  duration_->setDecimals(2);
  duration_->setValue(2.5);
  duration_->setSuffix(QStringLiteral(" s"));
  bar->addWidget(new QLabel(QStringLiteral("  Duration ")));
  bar->addWidget(duration_);
  fast_ = new QCheckBox(QStringLiteral("as fast as possible"));
  fast_->setToolTip(QStringLiteral("Lockstep backends only: run without the wall clock"));
  bar->addWidget(fast_);
  // Offered only when the arm was found away from the trajectory's start (at Arm or at the first
  // frame of a run): a deliberate tick, then Arm again.
  moveToStart_ = new QCheckBox(QStringLiteral("move to start"));
  moveToStart_->setObjectName(QStringLiteral("moveToStart"));
  moveToStart_->setEnabled(false);
  moveToStart_->setToolTip(
      QStringLiteral("Offered when the arm is beyond loop.startTolerance of the trajectory's "
                     "start: the run first moves it there slowly (loop.moveToStartVelocity) and "
                     "is extended by that move"));
  bar->addWidget(moveToStart_);
  connect(moveToStart_, &QCheckBox::toggled, this, [this] { configurationChanged(); });
  backendSelected();
  bar->addSeparator();

  // Arm has no key (a deliberate click); Start (Ctrl+R) starts only an armed run.
  armAction_ = bar->addAction(QStringLiteral("Arm"), this, [this] { arm(); });
  armAction_->setToolTip(QStringLiteral("Build and check the experiment; the rig is armed"));
  startAction_ = bar->addAction(QStringLiteral("Start"), this, [this] { start(); });
  startAction_->setShortcut(QKeySequence(QStringLiteral("Ctrl+R")));  // no mixed enums
  startAction_->setToolTip(QStringLiteral("Start the armed run (Ctrl+R)"));
  pauseAction_ =
      bar->addAction(QStringLiteral("Pause"), this, [this](bool checked) { pause(checked); });
  pauseAction_->setCheckable(true);
  abortAction_ = bar->addAction(QStringLiteral("Abort"), this, [this] { abort(); });
  acknowledgeAction_ =
      bar->addAction(QStringLiteral("Acknowledge trip"), this, [this] { acknowledgeTrip(); });
  bar->addSeparator();

  emergencyStopAction_ = new QAction(QStringLiteral("EMERGENCY STOP"), this);
  emergencyStopAction_->setShortcuts({QKeySequence(Qt::Key_Escape), QKeySequence(Qt::Key_F12)});
  emergencyStopAction_->setShortcutContext(Qt::ApplicationShortcut);
  emergencyStopAction_->setToolTip(QStringLiteral("Emergency stop (Esc or F12)"));
  connect(emergencyStopAction_, &QAction::triggered, this, [this] { emergencyStop(); });
  addAction(emergencyStopAction_);
  // The keys act from any window, a modal dialog's too (the action's own shortcuts are ignored
  // while a dialog blocks this window); the filter claims them before any shortcut sees them.
  auto* keys = new EmergencyStopKeys(this);
  connect(keys, &EmergencyStopKeys::pressed, emergencyStopAction_, &QAction::trigger);
  // The emergency stop gets a toolbar row of its own, so that it is never pushed into the
  // toolbar's overflow menu.
  addToolBarBreak();
  auto* safety = addToolBar(QStringLiteral("Emergency stop"));
  safety->setObjectName(QStringLiteral("safetyToolBar"));
  safety->setMovable(false);
  safety->setFloatable(false);
  safetyToolBar_ = safety;
  emergencyButton_ = new QPushButton(QStringLiteral("EMERGENCY STOP  (Esc / F12)"));
  emergencyButton_->setMinimumHeight(44);
  emergencyButton_->setStyleSheet(QStringLiteral(
      "QPushButton { background-color: #d00000; color: white; font-weight: bold; "
      "font-size: 15px; padding: 4px 16px; border: 2px solid #700000; border-radius: 4px; }"));
  connect(emergencyButton_, &QPushButton::clicked, emergencyStopAction_, &QAction::trigger);
  emergencyButton_->setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed);
  safety->addWidget(emergencyButton_);
}

void MainWindow::buildMenus() {
  QMenu* file = menuBar()->addMenu(QStringLiteral("&File"));
  // Dialogs of this window are non-modal (widgets/nonModalDialogs.h): the emergency-stop button
  // stays clickable while one is open.
  file->addAction(QStringLiteral("&Open run database..."), this, [this] {
    widgets::askFile(this, false, QStringLiteral("Open run database"), q(databasePath_),
                     QStringLiteral("RigBench run databases (*.db *.sqlite);;All files (*)"),
                     [this](const QString& path) { openDatabase(path.toStdString()); });
  });
  recentMenu_ = file->addMenu(QStringLiteral("&Recent databases"));
  connect(recentMenu_, &QMenu::aboutToShow, this, [this] {
    recentMenu_->clear();
    for (const QString& path : recentDatabases()) {
      recentMenu_->addAction(path, this, [this, path] { openDatabase(path.toStdString()); });
    }
  });
  file->addSeparator();
  QAction* quit = file->addAction(QStringLiteral("&Quit"), this, [this] { close(); });
  quit->setShortcut(QKeySequence::Quit);

  QMenu* runMenu = menuBar()->addMenu(QStringLiteral("&Run"));
  for (QAction* a : {armAction_, startAction_, pauseAction_, abortAction_, acknowledgeAction_}) {
    runMenu->addAction(a);
  }
  runMenu->addSeparator();
  runMenu->addAction(emergencyStopAction_);

  // The dock and tool-bar toggles Qt builds for this window.
  QMenu* view = menuBar()->addMenu(QStringLiteral("&View"));
  // createPopupMenu() leaves out the emergency-stop bar: it cannot be hidden.
  connect(view, &QMenu::aboutToShow, this, [this, view] {
    view->clear();
    if (QMenu* toggles = createPopupMenu()) {
      for (QAction* a : toggles->actions()) view->addAction(a);
      toggles->setParent(view);  // keeps the actions alive while the menu shows them
    }
  });

  // Calibration: the wizards (app/gui/calibrationMenu.h) on this window's backend and database.
  addCalibrationMenu(*this, {[this] { return wizardRig(); },
                             [this] { return run_ ? QStringLiteral("a run is armed") : QString(); },
                             emergencyStopAction_});

  QMenu* help = menuBar()->addMenu(QStringLiteral("&Help"));
  help->addAction(QStringLiteral("&About RigBench"), this, [this] { showAbout(); });
}

WizardRig MainWindow::wizardRig() const {
  WizardRig rig;
  rig.backend = backend_->currentData().toString().toStdString();
  if (!rigAddress_.isEmpty()) rig.backendOptions.rigAddress = rigAddress_.toStdString();
  rig.backendOptions.daqMapFile = daqMapFile_.toStdString();
  // The model loaded once: the controller believes it and the simulated rig runs it.
  rig.model = rigModel_;
  rig.backendOptions.rig = rigModel_;
  rig.databasePath = databasePath_;
  return rig;
}

QWidget* MainWindow::showAbout() {
  return widgets::showMessage(
      this, QMessageBox::Information, QStringLiteral("About RigBench"),
      QStringLiteral("<b>RigBench workbench</b> (%2, source revision %3)<p>Runs and reviews "
                     "experiments on the redundantly actuated hydraulic joint of Boulet (McGill, "
                     "1992): two jet-pipe actuators on one revolute joint.</p><p>Run database: "
                     "%1</p>")
          .arg(q(databasePath_).toHtmlEscaped(), q(softwareVersion()).toHtmlEscaped(),
               q(sourceRevision()).toHtmlEscaped()));
}

QMenu* MainWindow::createPopupMenu() {
  QMenu* menu = QMainWindow::createPopupMenu();
  if (menu && safetyToolBar_) menu->removeAction(safetyToolBar_->toggleViewAction());
  return menu;
}

bool MainWindow::openDatabase(const std::string& path) {
  if (running() || run_) {
    setStatus(QStringLiteral("Open the database after the run (disarm first)"), true);
    return false;
  }
  try {
    auto opened = std::make_unique<db::RunDatabase>(path);
    browser_->setDatabase(opened.get());
    connectDiagnosisDatabase(*diagnosis_, opened.get(), path, rigModel_);
    database_ = std::move(opened);
    databasePath_ = path;
    browser_->setToolTip(QString());
    rememberDatabase();
    setStatus(q("Run database: " + path), false);
    return true;
  } catch (const std::exception& e) {
    setStatus(q("Cannot open run database " + path + ": " + e.what()), true);
    return false;
  }
}

QStringList MainWindow::recentDatabases() const {
  return settings()->value(QStringLiteral("recentDatabases")).toStringList();
}

void MainWindow::rememberDatabase() const {
  auto s = settings();
  QStringList recent = s->value(QStringLiteral("recentDatabases")).toStringList();
  recent.removeAll(q(databasePath_));
  recent.prepend(q(databasePath_));
  while (recent.size() > 8) recent.removeLast();
  s->setValue(QStringLiteral("recentDatabases"), recent);
}

void MainWindow::updateDesignViews() {
  std::string error;
  if (controller_->isValid(&error)) {
    bode_->setDesigns({controller_->designCurve()});
    nyquist_->setDesigns({controller_->designCurve()});
    showDesignCheck();
  } else {
    controller_->setDesignCheck(QStringLiteral("Design check: \u2014 (the design is invalid)"),
                                false);
    // Never the last valid design beside an invalid panel: what is shown is what would run.
    const std::string reason = "Invalid design, nothing drawn: " + error;
    bode_->showNoDesign(reason);
    nyquist_->showNoDesign(reason);
  }
  configurationChanged();
}

void MainWindow::showDesignCheck() {
  // The same check Arm runs (hw::preRunCheck), at the loop rate of the next run.
  try {
    const hw::Experiment e = currentExperiment();
    const hw::PreRunVerdict v = hw::preRunCheck(e);
    const bool passed = !v.refused && !v.overridden;
    controller_->setDesignCheck(q("Design check at " + formatNumber(e.loop.rateHz, 6) +
                                  " Hz: " + (passed ? "passed: " + v.design.reason : v.reason)),
                                passed);
  } catch (const std::exception& e) {
    controller_->setDesignCheck(q(std::string("Design check: not possible: ") + e.what()), false);
  }
}

void MainWindow::configurationChanged() {
  if (running()) {
    // Only the controller panel is live while running: its gains go to the control thread,
    // checked, and take effect at a tick boundary (collectRetunes() records when).
    try {
      JointControlLawConfig law = currentExperiment().law;
      // The geometry is the run's (the calibration in use, applied at arm), not the panel's.
      law.geometry = run_->experiment().law.geometry;
      run_->pendingRetune = law;
      run_->pendingPanel = controller_->parameters();
      offerPendingRetune();
    } catch (const std::exception& e) {
      setStatus(
          QStringLiteral("Not applied (the run goes on with the gains it had): ") + q(e.what()),
          true);
    }
  } else if (run_) {
    // An armed run was built from the previous configuration: never start that one. Arm again
    // with the new one (refused, with the reason, if it is invalid or infeasible).
    releaseRun();
    // Not the operator's Arm: a refusal here disarms and says why, and is not recorded as a
    // refused run (every keystroke of an edit would be one).
    rearming_ = true;
    const bool armed = arm();
    rearming_ = false;
    if (armed) {
      setStatus(QStringLiteral("Re-armed with the changed configuration"), false);
    } else {
      setStatus(
          QStringLiteral("Disarmed: the changed configuration cannot be armed: ") + statusMessage(),
          true);
    }
  }
  updateButtons();
}

void MainWindow::offerPendingRetune() {
  Run& r = *run_;
  hw::RetuneChannel& retune = *r.session->retuneChannel();
  if (!r.pendingRetune || retune.inFlight() == hw::RetuneChannel::kSlots) return;
  const JointControlLawConfig next = *r.pendingRetune;
  const std::string change = describeRetune(retune.offered(), next);
  std::string error;
  if (change.empty() && isRetunable(retune.offered(), next, &error)) {
    r.pendingRetune.reset();  // nothing the control thread would see changed
    return;
  }
  r.pendingRetune.reset();
  // The new gains must pass the design check the run was armed with (an override of the run
  // covers them too): an unstable or too fast retune is refused, the reason beside the gains.
  std::string refusal;
  try {
    hw::Experiment candidate = r.experiment();
    candidate.law = next;
    const hw::PreRunVerdict verdict = hw::preRunCheck(candidate);
    if (verdict.refused) refusal = verdict.reason;
  } catch (const std::exception& e) {
    refusal = e.what();
  }
  if (!refusal.empty()) {
    setStatus(QStringLiteral("Not applied while running: ") + q(refusal) +
                  QStringLiteral(" (the panel shows the running design again)"),
              true);
    controller_->setParameters(r.runningPanel);
    controller_->setDesignCheck(
        q("Gain change refused while running, the run goes on with the gains shown: " + refusal),
        false);
    return;
  }
  const std::uint64_t id = retune.offer(next, &error);
  if (id == 0) {
    setStatus(QStringLiteral("Not applied while running: ") + q(error) +
                  QStringLiteral(" (the panel shows the running design again)"),
              true);
    // What is shown is what runs: back to the running design (its own change is empty, so
    // this offers nothing).
    controller_->setParameters(r.runningPanel);
    return;
  }
  r.runningPanel = r.pendingPanel;
  r.retuneTexts[id] = change;
  setStatus(QStringLiteral("Gain change sent to the control thread: ") + q(change), false);
}

void MainWindow::collectRetunes() {
  Run& r = *run_;
  hw::RetuneRecord record;
  while (r.session->retuneChannel()->collectApplied(&record)) {
    const std::string text = r.retuneTexts[record.id];
    r.retuneTexts.erase(record.id);
    ++appliedRetunes_;
    const std::string payload = "{\"tick\": " + std::to_string(record.tick) +
                                ", \"change\": " + std::to_string(record.id) + "}";
    try {
      r.session->addEvent(
          db::Event{0, record.runTime, db::EventKind::ParameterChange, text, payload});
    } catch (const std::exception& e) {
      setStatus(QStringLiteral("Recording the gain change failed: ") + q(e.what()), true);
    }
    livePlot_->addEventMarker(record.runTime, QStringLiteral("gains #%1").arg(appliedRetunes_));
    setStatus(q("Gains applied at t = " + formatNumber(record.runTime, 4) + " s (tick " +
                std::to_string(record.tick) + "): " + text),
              false);
  }
  offerPendingRetune();
}

hw::Experiment MainWindow::currentExperiment() const {
  hw::Experiment e;
  e.name = "workbench";
  e.backend = backend_->currentData().toString().toStdString();
  e.loop.duration = duration_->value();
  e.loop.asFastAsPossible = fast_->isChecked();
  e.loop.moveToStart = moveToStart_->isEnabled() && moveToStart_->isChecked();
  // The control thread asks for SCHED_FIFO so that the GUI thread cannot delay it (refused
  // without the privilege: the run goes on at normal priority and the status bar says so). No
  // mlockall: it would lock the whole GUI process's memory, not just the loop's.
  e.loop.realtimePriority = true;
  e.loop.lockMemory = false;
  // The rig the designer checks against and the simulator runs.
  if (rigModel_) applyRigModel(*rigModel_, &e);
  controller_->applyTo(&e);
  e.trajectory = trajectory_->spec();
  return e;
}

std::unique_ptr<RigInterface> MainWindow::sensorCalibratedBackend(hw::Experiment* experiment,
                                                                  SessionOptions* options,
                                                                  BackendOptions* where) {
  // The sensor calibrations in use: the readings corrected, k_s and the valve trim applied.
  const auto sensors = applySensorCalibrationsInUse(experiment, options, where);
  sensorNote_ = sensors ? sensors->note : std::string();
  return withSensorCorrection(makeBackend(experiment->backend, *where), sensors);
}

bool MainWindow::arm() {
  if (running()) return false;
  if (tripLatched_) {
    setStatus(
        QStringLiteral("Refused: acknowledge the trip first (") + q(tripText_) + QLatin1Char(')'),
        true);
    return false;
  }
  if (!trajectory_->feasible()) {
    // The designer's verdict without its own "Refused: ": one refusal, one reason.
    QString why = trajectory_->statusText();
    if (why.startsWith(QStringLiteral("Refused: "))) why.remove(0, 9);
    const QString text = QStringLiteral("Refused: the trajectory is infeasible: ") + why;
    try {
      recordRefusal(currentExperiment(), text);
    } catch (const std::exception&) {
      // an invalid panel as well: nothing valid to record, the refusal is shown
    }
    setStatus(text, true);
    return false;
  }
  // A valid experiment whose start is refused is recorded as a refused run (an invalid one is
  // bad input, shown in its panel, and not a run); the session decides and records (the same
  // path as the command line's).
  std::optional<hw::Experiment> checked;
  try {
    auto run = std::make_unique<Run>();
    hw::Experiment experiment = currentExperiment();
    std::string error;
    if (!experiment.isValid(&error)) throw std::invalid_argument(error);
    checked = experiment;
    SessionOptions options = sessionOptions();
    // The controller runs with the calibration in use on this rig, and the run records it.
    applyCalibrationInUse(&experiment, &options);
    checked = experiment;
    // Without the rig file nothing can be armed (the designer refuses every move first).
    if (!rigModel_) throw std::invalid_argument("no rig parameter file could be used");
    BackendOptions where;
    where.rig = rigModel_;  // the value loaded once: the file is not read again
    where.initialAngle = hw::makeTrajectory(experiment.trajectory)->sample(0.0).position;
    where.forceLoop = experiment.forceLoop;
    if (!rigAddress_.isEmpty()) where.rigAddress = rigAddress_.toStdString();
    where.daqMapFile = daqMapFile_.toStdString();
    run->rig = sensorCalibratedBackend(&experiment, &options, &where);
    checked = experiment;
    // The session keeps this callback (and calls it at each of its arms): it captures the Run
    // that owns the session, never this function's locals, which are gone once arm() returns.
    Run* armed = run.get();
    options.addConsumers = [armed](hw::Telemetry& telemetry) {
      armed->ring = &telemetry.addConsumer("gui", 1 << 16);
      armed->liveRing = &telemetry.addConsumer("live plot", 1 << 15);
    };
    run->session = std::make_unique<RunSession>(experiment, *run->rig, options);
    if (!run->session->arm(!rearming_)) {
      if (run->session->moveToStartWouldHelp()) moveToStart_->setEnabled(true);  // offered
      const std::string refusal = run->session->refusal();
      if (run->session->runId() != 0) {
        lastRunId_ = run->session->runId();
        refreshBrowser();
      }
      releaseRun();
      setStatus(q(refusal), true);
      updateButtons();
      return false;
    }
    run_ = std::move(run);
    livePlot_->setSampleRateHz(run_->experiment().loop.rateHz);
    livePlot_->attachRing(run_->liveRing);
  } catch (const std::exception& e) {
    // Bad input or a backend that cannot be built (no card, a bad address): refused, and recorded
    // as a refused run when the experiment was valid.
    releaseRun();
    const QString text = QStringLiteral("Refused: ") + q(e.what());
    if (checked) recordRefusal(*checked, text);
    setStatus(text, true);
    updateButtons();
    return false;
  }
  const std::string& note = run_->session->overrideNote();
  const bool overridden = !note.empty();
  // Every calibration the run is made with (kinematic, each actuator's sensors), with its kind.
  const std::string calibrations = calibrationsInUseText(run_->session->options());
  setStatus(QStringLiteral("Armed: ") + q(toString(run_->experiment().law.controller)) +
                QStringLiteral(" on ") + q(run_->experiment().backend) +
                (calibrations.empty() ? QString() : QLatin1Char(' ') + q(calibrations)) +
                (sensorNote_.empty() ? QString() : QStringLiteral("; ") + q(sensorNote_)) +
                (overridden ? QStringLiteral(" (") + q(note) + QLatin1Char(')') : QString()),
            overridden);
  updateButtons();
  return true;
}

bool MainWindow::start() {
  if (running()) return false;
  // Arming and starting are two deliberate actions: start only what the operator armed.
  if (tripLatched_) {
    setStatus(QStringLiteral("Refused: acknowledge the trip first (") + q(tripText_) +
                  QStringLiteral("), then arm"),
              true);
    return false;
  }
  if (!run_) {
    setStatus(QStringLiteral("Refused: arm first (Run > Arm), then start"), true);
    return false;
  }
  Run& r = *run_;
  try {
    plot_->clear();
    appliedRetunes_ = 0;
    const hw::Experiment& experiment = r.experiment();
    rigStatus_->setLimits(experiment.limits);
    const hw::SupervisorLimits& limits = experiment.limits;
    livePlot_->setLimitLines("angle", limits.minAngle, limits.maxAngle);
    livePlot_->setLimitLines("force", -limits.maxForce, limits.maxForce);
    livePlot_->setLimitLines("length", limits.minLvdt, limits.maxLvdt);
    rigStatus_->setLink(experiment.backend == "emulator"
                            ? QStringLiteral("waiting for frames")
                            : q(experiment.backend + ": no network link"),
                        true);
    // Recording and the control thread (the session's pump records, whatever the GUI does).
    const std::string warning = r.session->start();
    if (experiment.loop.asFastAsPossible) {
      rigStatus_->setRealtime(QStringLiteral("not asked (lockstep, as fast as possible)"), true);
    } else if (warning.empty()) {
      rigStatus_->setRealtime(QStringLiteral("SCHED_FIFO granted"), true);
    } else {
      rigStatus_->setRealtime(q(warning), false);
    }
    r.started = true;
    r.runningPanel = controller_->parameters();
    // The figures of the last run must not pass for this one's: they are measured at its end.
    setFitted(jitterLabel_, QStringLiteral("jitter p99 \u2014 (measuring)"));
    jitterLabel_->setToolTip(QString());
    setFitted(overrunLabel_, QStringLiteral("overruns \u2014"));
    r.wall.start();
    pauseAction_->setChecked(false);
    setStatus(warning.empty() ? QStringLiteral("Running") : q("Running (" + warning + ")"), false);
  } catch (const std::exception& e) {
    setStatus(QStringLiteral("Start failed: ") + q(e.what()), true);
    releaseRun();
    updateButtons();
    return false;
  }
  timer_->start();
  updateButtons();
  return true;
}

void MainWindow::pause(bool paused) {
  if (running()) {
    run_->session->pause(paused);
    setStatus(
        paused ? QStringLiteral("Paused: holding the desired angle") : QStringLiteral("Running"),
        false);
  }
}

void MainWindow::abort() {
  if (running()) {
    run_->session->abort();
  } else if (run_ && !run_->started) {
    releaseRun();  // disarm an armed run that never started
    setStatus(QStringLiteral("Disarmed"), false);
  }
  updateButtons();
}

void MainWindow::emergencyStop() {
  if (running()) {
    // The control thread trips at its next tick; poll() records the trip. Pressed again: the
    // request is already there, nothing more to do.
    run_->session->emergencyStop();
    setStatus(QStringLiteral("EMERGENCY STOP"), true);
    updateButtons();
    return;
  }
  if (!run_) {
    // Nothing armed: no backend is connected, nothing to put in a safe state, nothing to latch
    // (docs/workbench.md). A latched trip stays as it is.
    setStatus(tripLatched_ ? QStringLiteral("Emergency stop: the trip is latched already")
                           : QStringLiteral("Emergency stop: nothing is armed (no rig connected)"),
              tripLatched_);
    return;
  }
  // Armed, not started: the backend goes to its safe state and the trip latches (once).
  run_->session->emergencyStop();  // safe state, disarmed
  // Disarming freed the session's telemetry and with it the live plot's ring: detach without the
  // last poll of releaseRun() (nothing ran, nothing was published).
  livePlot_->attachRing(nullptr);
  run_.reset();
  tripLatched_ = true;
  tripText_ = "emergency_stop: operator, armed run not started";
  setFitted(supervisorLabel_, QStringLiteral("supervisor: TRIPPED (emergency_stop)"));
  supervisorLabel_->setStyleSheet(
      QStringLiteral("QLabel { background: #d00000; color: white; font-weight: bold; }"));
  setStatus(QStringLiteral("EMERGENCY STOP"), true);
  updateButtons();
}

void MainWindow::acknowledgeTrip() {
  if (running()) return;
  tripLatched_ = false;
  tripText_.clear();
  setFitted(supervisorLabel_, QStringLiteral("supervisor: ok"));
  supervisorLabel_->setStyleSheet(QString());
  setStatus(QStringLiteral("Trip acknowledged"), false);
  updateButtons();
}

bool MainWindow::running() const { return run_ && run_->started; }

void MainWindow::releaseRun() {
  if (run_) {
    livePlot_->poll();  // what the control thread published last
    livePlot_->attachRing(nullptr);
  }
  run_.reset();
}

std::size_t MainWindow::plottedSamples() const { return plot_->sampleCount(); }

QString MainWindow::statusMessage() const { return messageLabel_->text(); }
QString MainWindow::supervisorText() const { return supervisorLabel_->text(); }
QString MainWindow::jitterText() const { return jitterLabel_->text(); }
QString MainWindow::messageLog() const { return messages_->toPlainText(); }

bool MainWindow::selectBackend(const std::string& name, const std::string& target) {
  const int index = backend_->findData(q(name));
  if (index < 0) return false;
  if (!target.empty()) (name == "emulator" ? rigAddress_ : daqMapFile_) = q(target);
  if (index == backend_->currentIndex()) {
    backendTarget_->setText(name == "emulator" ? rigAddress_ : daqMapFile_);
  }
  backend_->setCurrentIndex(index);
  return true;
}

void MainWindow::setRunDuration(double seconds) { duration_->setValue(seconds); }
void MainWindow::setAsFastAsPossible(bool on) { fast_->setChecked(on); }

void MainWindow::drainTelemetry() {
  Run& r = *run_;
  hw::TelemetrySample s;
  bool any = false;
  while (r.ring->tryPop(&s, 1)) {
    any = true;
    if (s.fresh) plot_->append(s);  // a tick without a fresh frame is recorded as a gap
    if (std::isfinite(s.wakeLatency)) r.liveJitter.record(s.wakeLatency);
  }
  if (any) rigStatus_->showSample(s);  // the newest sample
  if (auto* link = dynamic_cast<const hw::NetworkedRig*>(&unwrappedBackend(*r.rig))) {
    const hw::LinkStatistics l = link->statistics();
    rigStatus_->setLink(QStringLiteral("%1 frames, %2 lost, %3 late, %4 link time-outs; largest "
                                       "transit %5 ms")
                            .arg(l.framesReceived)
                            .arg(l.lost)
                            .arg(l.late)
                            .arg(l.linkTimeouts)
                            .arg(l.maxTransit * 1e3, 0, 'f', 2),
                        l.lost == 0 && l.linkTimeouts == 0);
  }
}

void MainWindow::poll() {
  if (!running()) return;
  Run& r = *run_;
  drainTelemetry();
  collectRetunes();
  plot_->refresh();
  const double elapsed = static_cast<double>(r.wall.elapsed()) * 1e-3;
  if (elapsed > 0.0) {
    setFitted(
        rateLabel_,
        q("rate " + formatNumber(static_cast<double>(r.session->ticks()) / elapsed, 5) + " Hz"));
  }
  // Frames missing from the recording (a failed recording stops the run from the session).
  setFitted(dropLabel_, QStringLiteral("drops %1").arg(r.session->recordingDrops()));
  const hw::JitterStats live = r.liveJitter.stats();
  if (live.samples > 0) {
    setFitted(jitterLabel_, q("jitter p99 " + formatNumber(live.p99 * 1e6, 4) + " \u00b5s (live)"));
    jitterLabel_->setToolTip(q("wake-up latency so far (" + std::to_string(live.samples) +
                               " wake-ups): median " + formatNumber(live.p50 * 1e6, 4) +
                               " \u00b5s, p99.9 " + formatNumber(live.p999 * 1e6, 4) +
                               " \u00b5s, max " + formatNumber(live.max * 1e6, 4) + " \u00b5s"));
  }
  setFitted(overrunLabel_, QStringLiteral("overruns %1").arg(r.session->overruns()));
  if (r.session->tripping()) setFitted(supervisorLabel_, QStringLiteral("supervisor: TRIPPING"));
  if (r.session->ended()) finishRun();
}

void MainWindow::finishRun() {
  timer_->stop();
  Run& r = *run_;
  // The session waits for the control thread and records the outcome (status, reason, trip and
  // refusal events, statistics), as for every run.
  r.session->setAbortReason(abortReason_);
  abortReason_ = "aborted by the operator";
  const SessionResult finished = r.session->finish();
  const hw::ExperimentResult& result = finished.result;
  // Drain what the control thread published after the last poll.
  r.started = false;
  drainTelemetry();
  collectRetunes();  // changes applied after the last poll; any still pending missed the run
  r.pendingRetune.reset();
  plot_->refresh();
  lastRunId_ = finished.run;
  if (result.warning.rfind("recording failed: ", 0) == 0) {
    setStatus(QStringLiteral("Recording failed: ") + q(result.warning), true);
  }
  lastResult_ = result;
  refreshBrowser();

  if (result.jitter.samples > 0) {
    setFitted(jitterLabel_,
              q("jitter p99 " + formatNumber(result.jitter.p99 * 1e6, 4) + " \u00b5s"));
    jitterLabel_->setToolTip(q("wake-up latency: median " +
                               formatNumber(result.jitter.p50 * 1e6, 4) + " \u00b5s, p99.9 " +
                               formatNumber(result.jitter.p999 * 1e6, 4) + " \u00b5s, max " +
                               formatNumber(result.jitter.max * 1e6, 4) + " \u00b5s"));
  } else {
    setFitted(jitterLabel_, QStringLiteral("jitter \u2014 (as fast as possible)"));
  }
  setFitted(overrunLabel_, QStringLiteral("overruns %1").arg(result.overruns));
  setFitted(dropLabel_, QStringLiteral("drops %1").arg(finished.recordingDrops));
  if (result.outcome == hw::RunOutcome::Tripped) {
    tripLatched_ = true;
    tripText_ = tripText(result.trip);
    // The short name here; the whole record in the message field and the tool tip.
    setFitted(supervisorLabel_, q(std::string("supervisor: TRIPPED (") + result.trip.name() + ")"));
    supervisorLabel_->setToolTip(q(tripText_));
    supervisorLabel_->setStyleSheet(
        QStringLiteral("QLabel { background: #d00000; color: white; font-weight: bold; }"));
    setStatus(q("Run " + std::to_string(lastRunId_) + " tripped: " + tripText_), true);
  } else if (result.outcome == hw::RunOutcome::Refused) {
    // The arm was away from the start at the first frame: offer the move there.
    if (result.warning.find("refused at the start") != std::string::npos) {
      moveToStart_->setEnabled(true);
    }
    setStatus(q("Run " + std::to_string(lastRunId_) + " refused: " + result.warning), true);
  } else {
    setFitted(supervisorLabel_, QStringLiteral("supervisor: ok"));
    supervisorLabel_->setStyleSheet(QString());
    setStatus(q("Run " + std::to_string(lastRunId_) + " " + hw::toString(result.outcome) + ": " +
                formatNumber(result.runTime, 4) + " s, " + std::to_string(result.ticks) + " ticks" +
                (result.staleFrames > 0 ? " (" + std::to_string(result.staleFrames) +
                                              " without a fresh frame, recorded as gaps)"
                                        : std::string()) +
                ", recorded"),
              false);
    messageLabel_->setToolTip(q("Database: " + databasePath_));
  }
  releaseRun();
  updateButtons();
  emit runFinished();
}

void MainWindow::recordRefusal(const hw::Experiment& experiment, const QString& text) {
  if (rearming_) return;
  try {
    lastRunId_ = recordRefusedStart(databasePath_, sessionRunSpec(experiment, sessionOptions()),
                                    text.toStdString());
    refreshBrowser();
  } catch (const std::exception& e) {
    setStatus(QStringLiteral("Recording the refusal failed: ") + q(e.what()), true);
  }
}

SessionOptions MainWindow::sessionOptions() const {
  SessionOptions options;
  options.databasePath = databasePath_;
  options.tags = {"workbench"};
  options.retune = true;  // the controller panel is live while running
  options.rig = rigModel_;  // the session checks the move on the rig the designer checks it on
  return options;
}

void MainWindow::refreshBrowser() {
  if (!database_) return;
  try {
    browser_->refresh();
  } catch (const std::exception& e) {
    setStatus(QStringLiteral("Run browser: ") + q(e.what()), true);
  }
}

void MainWindow::setStatus(const QString& text, bool error) {
  messageLabel_->setText(text);
  // The status field is one line and cuts a long refusal: the tool tip and the Messages dock
  // (wrapped, time-stamped) have it whole.
  messageLabel_->setToolTip(text);
  if (messages_ != nullptr && text != lastMessage_) {
    lastMessage_ = text;
    messages_->appendHtml(QStringLiteral("<span style=\"color:%1\">%2 %3</span>")
                              .arg(error ? QStringLiteral("#b00000") : QStringLiteral("#000000"),
                                   QTime::currentTime().toString(QStringLiteral("HH:mm:ss")),
                                   text.toHtmlEscaped()));
  }
  messageLabel_->setStyleSheet(error ? QStringLiteral("QLabel { color: #b00000; }") : QString());
}

void MainWindow::updateButtons() {
  const bool active = running();
  const bool designOk = controller_->isValid() && trajectory_->feasible();
  armAction_->setEnabled(!active && !run_ && !tripLatched_ && designOk);
  startAction_->setEnabled(!active && run_ != nullptr && !tripLatched_ && designOk);
  pauseAction_->setEnabled(active);
  abortAction_->setEnabled(active || run_ != nullptr);
  acknowledgeAction_->setEnabled(!active && tripLatched_);
  backend_->setEnabled(!active);
  backendTarget_->setEnabled(!active);
  controller_->setEnabled(true);  // live: gain changes while running are applied at a tick
  trajectory_->setEnabled(!active);
}

std::unique_ptr<QSettings> MainWindow::settings() const {
  if (!options_.settingsPath.empty()) {
    return std::make_unique<QSettings>(q(options_.settingsPath), QSettings::IniFormat);
  }
  return std::make_unique<QSettings>(QStringLiteral("RigBench"), QStringLiteral("rigbench"));
}

void MainWindow::saveSettings() const {
  auto s = settings();
  s->setValue(QStringLiteral("window/geometry"), saveGeometry());
  s->setValue(QStringLiteral("window/state"), saveState());
  s->setValue(QStringLiteral("controller"), controller_->saveState());
  s->setValue(QStringLiteral("trajectory"), widgets::trajectoryToJson(trajectory_->spec()));
  s->setValue(QStringLiteral("run/duration"), duration_->value());
  s->setValue(QStringLiteral("run/asFastAsPossible"), fast_->isChecked());
  s->setValue(QStringLiteral("run/backend"), backend_->currentData());
  s->setValue(QStringLiteral("run/rigAddress"), rigAddress_);
  s->setValue(QStringLiteral("run/daqMapFile"), daqMapFile_);
  s.reset();  // one QSettings object on the file at a time
  rememberDatabase();
}

void MainWindow::showFittingTheScreen() {
  if (geometryRestored_) {
    show();
  } else {
    showMaximized();
  }
}

void MainWindow::restoreSettings() {
  auto s = settings();
  geometryRestored_ = restoreGeometry(s->value(QStringLiteral("window/geometry")).toByteArray());
  restoreState(s->value(QStringLiteral("window/state")).toByteArray());
  controller_->restoreState(s->value(QStringLiteral("controller")).toMap());
  const QByteArray trajectory = s->value(QStringLiteral("trajectory")).toByteArray();
  if (!trajectory.isEmpty()) {
    try {
      trajectory_->setSpec(widgets::trajectoryFromJson(trajectory));
      trajectory_->undoStack()->clear();
    } catch (const std::invalid_argument&) {
      // A stale or foreign setting: keep the default move.
    }
  }
  duration_->setValue(s->value(QStringLiteral("run/duration"), duration_->value()).toDouble());
  rigAddress_ = s->value(QStringLiteral("run/rigAddress"), rigAddress_).toString();
  daqMapFile_ = s->value(QStringLiteral("run/daqMapFile"), daqMapFile_).toString();
  const int backend =
      backend_->findData(s->value(QStringLiteral("run/backend"), QStringLiteral("sim")));
  if (backend >= 0) backend_->setCurrentIndex(backend);
  fast_->setChecked(s->value(QStringLiteral("run/asFastAsPossible"), false).toBool() &&
                    fast_->isEnabled());
}

void MainWindow::setQuitQuestion(std::function<bool(const QString&)> ask) {
  quitQuestion_ = std::move(ask);
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (running() && !quitConfirmed_) {
    const QString question =
        QStringLiteral("A run is going (%1 s of %2 s). Stop it (recorded as aborted) and quit?")
            .arg(static_cast<double>(run_->wall.elapsed()) * 1e-3, 0, 'f', 1)
            .arg(run_->experiment().loop.duration);
    if (quitQuestion_) {
      if (!quitQuestion_(question)) {
        event->ignore();
        setStatus(QStringLiteral("Quit cancelled: the run goes on"), false);
        return;
      }
    } else {
      // Asked without blocking the window: the emergency stop stays clickable meanwhile.
      event->ignore();
      QMessageBox* box = widgets::showMessage(this, QMessageBox::Question,
                                              QStringLiteral("Quit RigBench"), question);
      box->setStandardButtons(QMessageBox::Yes | QMessageBox::No);
      box->setDefaultButton(QMessageBox::No);
      connect(box, &QMessageBox::finished, this, [this](int answer) {
        if (answer != QMessageBox::Yes) {
          setStatus(QStringLiteral("Quit cancelled: the run goes on"), false);
          return;
        }
        quitConfirmed_ = true;
        close();
      });
      return;
    }
  }
  quitConfirmed_ = false;
  if (running()) {
    // Stop safely before anything goes away: abort, wait for the control thread, record.
    abortReason_ = "aborted: the operator quit the workbench during the run";
    run_->session->abort();
    finishRun();
  } else if (run_) {
    releaseRun();  // an armed run that never started: disarm
  }
  saveSettings();
  QMainWindow::closeEvent(event);
}

}  // namespace rigbench::app
