#include "app/gui/kinematicCalibrationWizard.h"

#include <atomic>
#include <cmath>
#include <exception>
#include <utility>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScrollArea>
#include <QSpinBox>
#include <QTableWidget>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>
#include <QWizardPage>

#include "core/calibration/loopClosure.h"
#include "widgets/calibrationResidualPlot.h"

namespace rigbench::app {

namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }

bool isLength(int j) { return static_cast<KinematicParameter>(j) != KinematicParameter::Psi; }

// Lengths in mm (the rig's drawings), psi in rad.
QString valueText(int j, double v) {
  return isLength(j) ? QString::number(v * 1e3, 'f', 4) + QStringLiteral(" mm")
                     : QString::number(v, 'f', 6) + QStringLiteral(" rad");
}

QString deviationText(int j, double v) {
  return isLength(j) ? QString::number(v * 1e3, 'g', 3) + QStringLiteral(" mm")
                     : QString::number(v, 'g', 3) + QStringLiteral(" rad");
}

QString changeText(int j, double v) {
  const QString sign = v > 0.0 ? QStringLiteral("+") : QString();
  return isLength(j) ? sign + QString::number(v * 1e3, 'f', 4) + QStringLiteral(" mm")
                     : sign + QString::number(v, 'f', 6) + QStringLiteral(" rad");
}

QLabel* wrapped(const QString& text = {}) {
  auto* label = new QLabel(text);
  label->setWordWrap(true);
  label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return label;
}

}  // namespace

struct KinematicCalibrationWizard::Worker {
  SessionSwitch control;
  std::atomic<double> runTime{0.0};
  KinematicWizardOutcome outcome;  // written by the thread, read once it has finished
};

// -- pages ---------------------------------------------------------------------------------------

class KinematicSettingsPage : public QWizardPage {
 public:
  explicit KinematicSettingsPage(KinematicCalibrationWizard* w) : wizard_(w) {
    setTitle(QStringLiteral("Kinematic calibration: settings"));
    auto* form = new QFormLayout;
    w->poses_ = new QSpinBox;
    w->poses_->setRange(6, 400);
    w->poses_->setValue(50);
    w->poses_->setSuffix(QStringLiteral(" poses"));
    form->addRow(QStringLiteral("Poses M"), w->poses_);
    w->samples_ = new QSpinBox;
    w->samples_->setRange(1, 5000);
    w->samples_->setValue(100);
    w->samples_->setSuffix(QStringLiteral(" samples"));
    form->addRow(QStringLiteral("Samples averaged per dwell"), w->samples_);
    w->fixed_ = new QComboBox;
    w->fixed_->addItem(QStringLiteral("r and k2 (thesis' final choice)"));
    w->fixed_->addItem(
        QStringLiteral("r only (thesis' first try: k1, k2, rho10 poorly determined)"));
    form->addRow(QStringLiteral("Fixed parameters"), w->fixed_);
    w->lowAngle_ = new QDoubleSpinBox;
    w->lowAngle_->setRange(0.01, 1.5);
    w->lowAngle_->setDecimals(3);
    w->lowAngle_->setSingleStep(0.05);
    w->lowAngle_->setValue(0.05);
    w->lowAngle_->setSuffix(QStringLiteral(" rad"));
    form->addRow(QStringLiteral("First pose"), w->lowAngle_);
    w->highAngle_ = new QDoubleSpinBox;
    w->highAngle_->setRange(0.02, 1.5);
    w->highAngle_->setDecimals(3);
    w->highAngle_->setSingleStep(0.05);
    w->highAngle_->setValue(0.80);
    w->highAngle_->setSuffix(QStringLiteral(" rad"));
    form->addRow(QStringLiteral("Last pose"), w->highAngle_);
    auto* layout = new QVBoxLayout(this);
    // The page's description, wrapped (a wizard's subtitle is clipped at one line).
    layout->addWidget(wrapped(QStringLiteral(
        "The arm moves slowly through M poses and dwells at each; both actuator lengths are "
        "averaged over the last samples of each dwell and the kinematic parameters are fitted to "
        "the loop-closure equation (thesis 3.3). No angle is measured: clear the workspace.")));
    layout->addLayout(form);
    w->settingsInfo_ = wrapped();
    layout->addWidget(w->settingsInfo_);
    w->settingsError_ = wrapped();
    w->settingsError_->setStyleSheet(QStringLiteral("color: #b00000; font-weight: bold"));
    layout->addWidget(w->settingsError_);
    layout->addStretch(1);
    for (QSpinBox* box : {w->poses_, w->samples_}) {
      connect(box, qOverload<int>(&QSpinBox::valueChanged), this, [this] { describe(); });
    }
    for (QDoubleSpinBox* box : {w->lowAngle_, w->highAngle_}) {
      connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { describe(); });
    }
  }

  void initializePage() override { describe(); }

  bool validatePage() override {
    QString error;
    if (!wizard_->startRun(&error)) {
      wizard_->settingsError_->setText(error);
      return false;
    }
    wizard_->settingsError_->clear();
    return true;
  }

 private:
  // What the run will be, from the settings: where, how long, what it starts from.
  void describe() {
    const KinematicWizardSettings s = wizard_->settings();
    std::string error;
    if (!s.isValid(&error)) {
      wizard_->settingsError_->setText(q(error));
      return;
    }
    try {
      const KinematicWizardStart start = prepareKinematicWizard(wizard_->rig_, s);
      wizard_->settingsError_->clear();
      wizard_->settingsInfo_->setText(
          QStringLiteral("Backend: %1, rig '%2'. Run of about %3 s (recorded, tag calibration). "
                         "Starts from the geometry in use: %4. Noise of a dwell-averaged length "
                         "%5 um.")
              .arg(q(wizard_->rig_.backend), q(wizard_->rig_.resolvedRigName()))
              .arg(start.expectedDurationS, 0, 'f', 1)
              .arg(q(start.inUseName))
              .arg(start.lengthNoiseStd * 1e6, 0, 'g', 3));
    } catch (const std::exception& e) {
      wizard_->settingsError_->setText(q(e.what()));
    }
  }

  KinematicCalibrationWizard* wizard_;
};

class KinematicRunPage : public QWizardPage {
 public:
  explicit KinematicRunPage(KinematicCalibrationWizard* w) : wizard_(w) {
    setTitle(QStringLiteral("Kinematic calibration: run"));
    auto* layout = new QVBoxLayout(this);
    // The page's description, wrapped (a wizard's subtitle is clipped at one line).
    layout->addWidget(wrapped(QStringLiteral(
        "The pose procedure runs as a recorded run under the supervisor. Cancel aborts it (the "
        "run is recorded as aborted, nothing is fitted or saved); the emergency stop (F12, the "
        "tool bar's stop) trips it from any window.")));
    w->progress_ = new QProgressBar;
    w->progress_->setRange(0, 1000);
    w->progress_->setValue(0);
    w->progress_->setTextVisible(true);
    layout->addWidget(w->progress_);
    w->runLabel_ = wrapped();
    layout->addWidget(w->runLabel_);
    layout->addStretch(1);
  }

  bool isComplete() const override {
    return !wizard_->running() && wizard_->outcome_ && wizard_->outcome_->fitted;
  }

  void cleanupPage() override {
    // Back to the settings during a run: the run is aborted.
    if (wizard_->running()) wizard_->cancelRun();
  }

  void changed() { emit completeChanged(); }

 private:
  KinematicCalibrationWizard* wizard_;
};

class KinematicResultPage : public QWizardPage {
 public:
  explicit KinematicResultPage(KinematicCalibrationWizard* w) : wizard_(w) {
    setTitle(QStringLiteral("Kinematic calibration: result"));
    auto* layout = new QVBoxLayout(this);
    w->verdict_ = wrapped();
    w->verdict_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    // Several refusals can take many lines: they scroll rather than squeeze the table.
    auto* verdictArea = new QScrollArea;
    verdictArea->setWidget(w->verdict_);
    verdictArea->setWidgetResizable(true);
    verdictArea->setFrameShape(QFrame::NoFrame);
    verdictArea->setMaximumHeight(96);
    layout->addWidget(verdictArea);
    w->table_ = new QTableWidget(kKinematicParameterCount, 6);
    w->table_->setHorizontalHeaderLabels({QStringLiteral("Parameter"), QStringLiteral("Fitted"),
                                          QStringLiteral("Std dev (a posteriori)"),
                                          QStringLiteral("In use"), QStringLiteral("Change"),
                                          QStringLiteral("Note")});
    w->table_->verticalHeader()->setVisible(false);
    w->table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    w->table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    w->table_->horizontalHeader()->setStretchLastSection(true);
    w->table_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
    // Six rows, all visible.
    w->table_->setFixedHeight(w->table_->horizontalHeader()->sizeHint().height() +
                              kKinematicParameterCount *
                                  w->table_->verticalHeader()->defaultSectionSize() +
                              2 * w->table_->frameWidth() + 2);
    layout->addWidget(w->table_);
    auto* lower = new QHBoxLayout;
    w->residualPlot_ = new widgets::CalibrationResidualPlot;
    w->residualPlot_->setMinimumSize(420, 160);
    lower->addWidget(w->residualPlot_, 3);
    w->condition_ = wrapped();
    w->condition_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    lower->addWidget(w->condition_, 2);
    layout->addLayout(lower, 1);
    auto* saveRow = new QHBoxLayout;
    saveRow->addWidget(new QLabel(QStringLiteral("Name")));
    w->name_ = new QLineEdit;
    w->name_->setPlaceholderText(QStringLiteral("kinematic <date>"));
    saveRow->addWidget(w->name_, 1);
    w->use_ = new QCheckBox(QStringLiteral("Use it once saved"));
    saveRow->addWidget(w->use_);
    w->save_ = new QPushButton(QStringLiteral("Save calibration"));
    saveRow->addWidget(w->save_);
    w->useNow_ = new QPushButton(QStringLiteral("Use it"));
    w->useNow_->setVisible(false);
    saveRow->addWidget(w->useNow_);
    layout->addLayout(saveRow);
    w->saveLabel_ = wrapped();
    layout->addWidget(w->saveLabel_);
    connect(w->save_, &QPushButton::clicked, w, [w] { w->save(); });
    connect(w->useNow_, &QPushButton::clicked, w, [w] {
      try {
        useCalibration(w->rig_, w->savedId_);
        w->saveLabel_->setText(QStringLiteral("Calibration %1 is now in use on rig '%2'.")
                                   .arg(w->savedId_)
                                   .arg(q(w->rig_.resolvedRigName())));
        w->useNow_->setEnabled(false);
        emit w->calibrationSaved(w->savedId_, true);
      } catch (const std::exception& e) {
        w->saveLabel_->setText(q(e.what()));
      }
    });
  }

  void initializePage() override { wizard_->showResult(); }

 private:
  KinematicCalibrationWizard* wizard_;
};

// -- the wizard ----------------------------------------------------------------------------------

KinematicCalibrationWizard::KinematicCalibrationWizard(WizardRig rig, QWidget* parent)
    : QWizard(parent), rig_(std::move(rig)) {
  setWindowTitle(QStringLiteral("Kinematic calibration"));
  setWindowModality(Qt::NonModal);
  setModal(false);
  setOption(QWizard::NoBackButtonOnLastPage, false);
  setPage(SettingsPageId, new KinematicSettingsPage(this));
  setPage(RunPageId, new KinematicRunPage(this));
  setPage(ResultPageId, new KinematicResultPage(this));
  setStartId(SettingsPageId);
  resize(1100, 720);
  poll_ = new QTimer(this);
  poll_->setInterval(100);
  connect(poll_, &QTimer::timeout, this, [this] { pollProgress(); });
}

KinematicCalibrationWizard::~KinematicCalibrationWizard() {
  if (thread_ != nullptr) {
    worker_->control.abort();
    thread_->wait();
    delete thread_;
  }
}

KinematicWizardSettings KinematicCalibrationWizard::settings() const {
  KinematicWizardSettings s;
  s.poses = poses_->value();
  s.samplesPerPose = samples_->value();
  s.fixK2 = fixed_->currentIndex() == 0;
  s.lowAngle = lowAngle_->value();
  s.highAngle = highAngle_->value();
  return s;
}

bool KinematicCalibrationWizard::running() const { return thread_ != nullptr; }

QString KinematicCalibrationWizard::runMessage() const { return runLabel_->text(); }
QString KinematicCalibrationWizard::verdictText() const { return verdict_->text(); }
QString KinematicCalibrationWizard::conditionText() const { return condition_->text(); }
QString KinematicCalibrationWizard::saveText() const { return saveLabel_->text(); }

bool KinematicCalibrationWizard::startRun(QString* error) {
  if (running()) {
    *error = QStringLiteral("The previous run is still stopping; wait for it to end.");
    return false;
  }
  const KinematicWizardSettings s = settings();
  try {
    start_ = prepareKinematicWizard(rig_, s);
  } catch (const std::exception& e) {
    *error = q(e.what());
    return false;
  }
  outcome_.reset();
  savedId_ = 0;
  worker_ = std::make_unique<Worker>();
  Worker* worker = worker_.get();
  const WizardRig rig = rig_;
  thread_ = QThread::create([worker, rig, s] {
    worker->outcome = runKinematicWizard(
        rig, s, [worker](double t) { worker->runTime.store(t); }, worker->control);
  });
  connect(thread_, &QThread::finished, this, [this] { runEnded(); });
  progress_->setValue(0);
  progress_->setFormat(QStringLiteral("%p %"));
  runLabel_->setStyleSheet(QString());
  runLabel_->setText(QStringLiteral("Starting the calibration run on %1...").arg(q(rig_.backend)));
  thread_->start();
  poll_->start();
  static_cast<KinematicRunPage*>(page(RunPageId))->changed();
  return true;
}

void KinematicCalibrationWizard::pollProgress() {
  if (!running() || !start_) return;
  const double t = worker_->runTime.load();
  const double total = std::max(start_->expectedDurationS, 1e-3);
  progress_->setValue(static_cast<int>(std::min(1.0, t / total) * 1000.0));
  QString text = QStringLiteral("Run time %1 s of about %2 s.")
                     .arg(t, 0, 'f', 1)
                     .arg(start_->expectedDurationS, 0, 'f', 1);
  if (worker_->control.emergencyStopRequested()) {
    text += QStringLiteral(" Emergency stop: the run is tripping.");
  } else if (worker_->control.abortRequested()) {
    text += QStringLiteral(" Cancelling: the run is being aborted (nothing will be saved).");
  } else if (t >= total) {
    text += QStringLiteral(" Fitting...");
  }
  runLabel_->setText(text);
}

void KinematicCalibrationWizard::runEnded() {
  poll_->stop();
  thread_->wait();
  delete thread_;
  thread_ = nullptr;
  outcome_ = std::move(worker_->outcome);
  worker_.reset();
  if (outcome_->fitted) {
    progress_->setValue(1000);
    runLabel_->setStyleSheet(QString());
    runLabel_->setText(
        QStringLiteral("Run %1 completed (%2 frames recorded), %3 poses averaged; the fit %4 "
                       "after %5 iterations. Next shows the result.")
            .arg(outcome_->run.session.run)
            .arg(outcome_->run.session.framesRecorded)
            .arg(outcome_->run.dwells.poses.size())
            .arg(outcome_->run.fit.converged ? QStringLiteral("converged")
                                             : QStringLiteral("did NOT converge"))
            .arg(outcome_->run.fit.iterations));
  } else {
    runLabel_->setStyleSheet(QStringLiteral("color: #b00000; font-weight: bold"));
    runLabel_->setText(QStringLiteral("Nothing was fitted or saved: %1\nGo Back to change the "
                                      "settings and run again.")
                           .arg(q(outcome_->error)));
  }
  static_cast<KinematicRunPage*>(page(RunPageId))->changed();
  emit runFinished();
}

void KinematicCalibrationWizard::showResult() {
  if (!outcome_ || !outcome_->fitted) return;
  const KinematicCalibrationResult& fit = outcome_->run.fit;
  const KinematicParameterVector fitted = toParameterVector(fit.fitted);
  const KinematicParameterVector inUse = toParameterVector(outcome_->start.inUse);
  for (int j = 0; j < kKinematicParameterCount; ++j) {
    const auto p = static_cast<KinematicParameter>(j);
    const bool isFixed = fit.fixed[static_cast<std::size_t>(j)];
    bool poor = false;
    for (KinematicParameter b : fit.poorlyDetermined) poor = poor || b == p;
    QString note = isFixed ? QStringLiteral("fixed") : QString();
    if (poor) {
      note = QStringLiteral("poorly determined: predicted std %1")
                 .arg(deviationText(j, fit.predictedStandardDeviation(j)));
    }
    const QStringList cells = {
        q(kinematicParameterName(p)),
        valueText(j, fitted(j)),
        isFixed ? QStringLiteral("(fixed)") : deviationText(j, fit.standardDeviation(j)),
        valueText(j, inUse(j)),
        changeText(j, fitted(j) - inUse(j)),
        note};
    for (int c = 0; c < cells.size(); ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      if (poor) item->setForeground(QColor(0xb0, 0, 0));
      table_->setItem(j, c, item);
    }
  }
  // The planned pose angles (the arm's true angle is what the calibration cannot measure).
  std::vector<double> angles = outcome_->run.plan.angles;
  angles.resize(fit.lengthResiduals.size(), angles.empty() ? 0.0 : angles.back());
  residualPlot_->setResiduals(angles, fit.lengthResiduals, fit.expectedResidualRms);

  QString weakest;
  for (int j = 0; j < kKinematicParameterCount; ++j) {
    if (std::abs(fit.weakestDirection(j)) < 0.05) continue;
    weakest += QStringLiteral(" %1%2 %3")
                   .arg(weakest.isEmpty() ? QString()
                                          : (fit.weakestDirection(j) < 0 ? QStringLiteral("- ")
                                                                         : QStringLiteral("+ ")))
                   .arg(std::abs(fit.weakestDirection(j)), 0, 'f', 2)
                   .arg(q(kinematicParameterName(static_cast<KinematicParameter>(j))));
  }
  QString poorly;
  for (KinematicParameter p : fit.poorlyDetermined) {
    poorly += (poorly.isEmpty() ? QString() : QStringLiteral(", ")) + q(kinematicParameterName(p));
  }
  condition_->setText(
      QStringLiteral("Residual RMS %1 um (as an actuator length) against the %2 um the sensor "
                     "noise explains. Condition number %3 (column-scaled Jacobian of the free "
                     "parameters); determined worst:%4. Poorly determined: %5. Compared with the "
                     "geometry in use: %6.")
          .arg(fit.residualRms * 1e6, 0, 'g', 3)
          .arg(fit.expectedResidualRms * 1e6, 0, 'g', 3)
          .arg(fit.conditionNumber, 0, 'g', 3)
          .arg(weakest)
          .arg(poorly.isEmpty() ? QStringLiteral("none") : poorly)
          .arg(q(outcome_->start.inUseName)));

  const std::vector<std::string> refusals = outcome_->saveRefusals();
  if (fit.accepted) {
    verdict_->setStyleSheet(QStringLiteral("color: #006000; font-weight: bold"));
    verdict_->setText(QStringLiteral("Accepted: converged in %1 iterations, residual explained "
                                     "by the sensor noise, every free parameter determined "
                                     "(run %2).")
                          .arg(fit.iterations)
                          .arg(outcome_->run.session.run));
  } else {
    QString why;
    for (const std::string& r : refusals) why += QStringLiteral("\n- ") + q(r);
    verdict_->setStyleSheet(QStringLiteral("color: #b00000; font-weight: bold"));
    verdict_->setText(QStringLiteral("Refused (run %1):").arg(outcome_->run.session.run) + why);
  }
  save_->setEnabled(fit.accepted && savedId_ == 0);
  use_->setEnabled(fit.accepted && savedId_ == 0);
  useNow_->setVisible(false);
  if (savedId_ == 0) {
    saveLabel_->setStyleSheet(fit.accepted ? QString() : QStringLiteral("color: #b00000"));
    saveLabel_->setText(fit.accepted ? QStringLiteral("Not saved yet.")
                                     : QStringLiteral("Save is refused: the fit was refused "
                                                      "(see above); nothing was saved."));
  }
}

bool KinematicCalibrationWizard::save() {
  if (!outcome_ || savedId_ != 0) {
    saveLabel_->setText(savedId_ != 0 ? saveLabel_->text()
                                      : QStringLiteral("Nothing to save: no fit."));
    return false;
  }
  try {
    const bool use = use_->isChecked();
    savedId_ =
        saveKinematicCalibration(rig_, settings(), *outcome_, name_->text().toStdString(), use);
    saveLabel_->setStyleSheet(QString());
    saveLabel_->setText(QStringLiteral("Saved as calibration %1 for rig '%2'%3.")
                            .arg(savedId_)
                            .arg(q(rig_.resolvedRigName()))
                            .arg(use ? QStringLiteral(", now in use")
                                     : QStringLiteral(" (not in use: Use it puts it in use)")));
    save_->setEnabled(false);
    use_->setEnabled(false);
    useNow_->setVisible(!use);
    useNow_->setEnabled(!use);
    emit calibrationSaved(savedId_, use);
    return true;
  } catch (const std::exception& e) {
    saveLabel_->setStyleSheet(QStringLiteral("color: #b00000"));
    saveLabel_->setText(q(e.what()));
    return false;
  }
}

void KinematicCalibrationWizard::cancelRun() {
  if (running()) worker_->control.abort();
  pollProgress();
}

void KinematicCalibrationWizard::emergencyStop() {
  if (running()) worker_->control.emergencyStop();
  pollProgress();
}

void KinematicCalibrationWizard::reject() {
  // The wizard stays open to say how the run ended; a second Cancel closes it.
  if (running()) {
    cancelRun();
    return;
  }
  QWizard::reject();
}

}  // namespace rigbench::app
