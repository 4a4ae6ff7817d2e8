#include "app/gui/kinematicCalibrationWizard.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <memory>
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
#include <QVBoxLayout>

#include "app/gui/calibrationWizardPages.h"
#include "core/calibration/loopClosure.h"
#include "widgets/calibrationResidualPlot.h"

namespace rigbench::app {

namespace {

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

}  // namespace

struct KinematicCalibrationWizard::Worker {
  SessionSwitch control;
  std::atomic<double> runTime{0.0};
  KinematicWizardOutcome outcome;  // written by the thread, read once it has finished
};

KinematicCalibrationWizard::KinematicCalibrationWizard(WizardRig rig, QWidget* parent)
    : QWizard(parent), rig_(std::move(rig)) {
  setWindowTitle(QStringLiteral("Kinematic calibration"));
  setWindowModality(Qt::NonModal);
  setModal(false);
  setOption(QWizard::NoBackButtonOnLastPage, false);
  run_ = new WizardWorkerRun(this, 100, [this] { pollProgress(); });

  // -- settings ----------------------------------------------------------------------------------
  auto* form = new QFormLayout;
  poses_ = new QSpinBox;
  poses_->setRange(6, 400);
  poses_->setValue(50);
  poses_->setSuffix(QStringLiteral(" poses"));
  form->addRow(QStringLiteral("Poses M"), poses_);
  samples_ = new QSpinBox;
  samples_->setRange(1, 5000);
  samples_->setValue(100);
  samples_->setSuffix(QStringLiteral(" samples"));
  form->addRow(QStringLiteral("Samples averaged per dwell"), samples_);
  fixed_ = new QComboBox;
  fixed_->addItem(QStringLiteral("r and k2 (thesis' final choice)"));
  fixed_->addItem(QStringLiteral("r only (thesis' first try: k1, k2, rho10 poorly determined)"));
  form->addRow(QStringLiteral("Fixed parameters"), fixed_);
  lowAngle_ = new QDoubleSpinBox;
  lowAngle_->setRange(0.01, 1.5);
  lowAngle_->setDecimals(3);
  lowAngle_->setSingleStep(0.05);
  lowAngle_->setValue(0.05);
  lowAngle_->setSuffix(QStringLiteral(" rad"));
  form->addRow(QStringLiteral("First pose"), lowAngle_);
  highAngle_ = new QDoubleSpinBox;
  highAngle_->setRange(0.02, 1.5);
  highAngle_->setDecimals(3);
  highAngle_->setSingleStep(0.05);
  highAngle_->setValue(0.80);
  highAngle_->setSuffix(QStringLiteral(" rad"));
  form->addRow(QStringLiteral("Last pose"), highAngle_);
  settingsInfo_ = wrappedLabel();
  settingsPage_ = new WizardSettingsPage(
      QStringLiteral("Kinematic calibration: settings"),
      QStringLiteral("The arm moves slowly through M poses and dwells at each; both actuator "
                     "lengths are averaged over the last samples of each dwell and the kinematic "
                     "parameters are fitted to the loop-closure equation (thesis 3.3). No angle "
                     "is measured: clear the workspace."),
      form, settingsInfo_, [this](QString* error) { return startRun(error); });
  settingsPage_->setOnShow([this] { describe(); });
  for (QSpinBox* box : {poses_, samples_}) {
    connect(box, qOverload<int>(&QSpinBox::valueChanged), this, [this] { describe(); });
  }
  for (QDoubleSpinBox* box : {lowAngle_, highAngle_}) {
    connect(box, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this] { describe(); });
  }
  setPage(SettingsPageId, settingsPage_);

  // -- run ---------------------------------------------------------------------------------------
  runPage_ = new WizardRunPage(
      QStringLiteral("Kinematic calibration: run"),
      QStringLiteral("The pose procedure runs as a recorded run under the supervisor. Cancel "
                     "aborts it (the run is recorded as aborted, nothing is fitted or saved); the "
                     "emergency stop (F12, the tool bar's stop) trips it from any window."),
      true, [this] { return !running() && outcome_ && outcome_->fitted; });
  // Back to the settings during a run: the run is aborted.
  runPage_->setOnBack([this] {
    if (running()) cancelRun();
  });
  runLabel_ = runPage_->messageLabel();
  setPage(RunPageId, runPage_);

  // -- result ------------------------------------------------------------------------------------
  auto* result = new WizardResultPage(QStringLiteral("Kinematic calibration: result"),
                                      [this] { showResult(); });
  auto* layout = new QVBoxLayout(result);
  verdict_ = wrappedLabel();
  verdict_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  // Several refusals can take many lines: they scroll rather than squeeze the table.
  auto* verdictArea = new QScrollArea;
  verdictArea->setWidget(verdict_);
  verdictArea->setWidgetResizable(true);
  verdictArea->setFrameShape(QFrame::NoFrame);
  verdictArea->setMaximumHeight(96);
  layout->addWidget(verdictArea);
  table_ = parameterTable(kKinematicParameterCount,
                          {QStringLiteral("Parameter"), QStringLiteral("Fitted"),
                           QStringLiteral("Std dev (a posteriori)"), QStringLiteral("In use"),
                           QStringLiteral("Change"), QStringLiteral("Note")});
  table_->setVerticalScrollBarPolicy(Qt::ScrollBarAlwaysOff);
  // Six rows, all visible.
  table_->setFixedHeight(table_->horizontalHeader()->sizeHint().height() +
                         kKinematicParameterCount * table_->verticalHeader()->defaultSectionSize() +
                         2 * table_->frameWidth() + 2);
  layout->addWidget(table_);
  auto* lower = new QHBoxLayout;
  residualPlot_ = new widgets::CalibrationResidualPlot;
  residualPlot_->setMinimumSize(420, 160);
  lower->addWidget(residualPlot_, 3);
  condition_ = wrappedLabel();
  condition_->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  lower->addWidget(condition_, 2);
  layout->addLayout(lower, 1);
  saveRow_ = std::make_unique<WizardSaveRow>(
      addSaveRow(layout, QStringLiteral("kinematic <date>"), QStringLiteral("Save calibration")));
  use_ = new QCheckBox(QStringLiteral("Use it once saved"));
  saveRow_->row->insertWidget(saveRow_->row->indexOf(saveRow_->save), use_);
  useNow_ = new QPushButton(QStringLiteral("Use it"));
  useNow_->setVisible(false);
  saveRow_->row->addWidget(useNow_);
  connect(saveRow_->save, &QPushButton::clicked, this, [this] { save(); });
  connect(useNow_, &QPushButton::clicked, this, [this] { useSaved(); });
  setPage(ResultPageId, result);

  setStartId(SettingsPageId);
  resize(1100, 720);
}

KinematicCalibrationWizard::~KinematicCalibrationWizard() {
  run_->stop([this] { worker_->control.abort(); });
}

// What the run will be, from the settings: where, how long, what it starts from.
void KinematicCalibrationWizard::describe() {
  const KinematicWizardSettings s = settings();
  std::string error;
  if (!s.isValid(&error)) {
    settingsPage_->errorLabel()->setText(q(error));
    return;
  }
  try {
    const KinematicWizardStart start = prepareKinematicWizard(rig_, s);
    settingsPage_->errorLabel()->clear();
    const QString sensors =
        start.sensorsInUse.empty()
            ? QStringLiteral("No sensor calibration is in use: the poses' lengths are the raw "
                             "LVDT readings.")
            : QStringLiteral("The poses' lengths are corrected by the sensor calibrations in "
                             "use: %1.")
                  .arg(q(start.sensorsInUse));
    settingsInfo_->setText(
        QStringLiteral("Backend: %1, rig '%2'. Run of about %3 s (recorded, tag calibration). "
                       "Starts from the geometry in use: %4. Noise of a dwell-averaged length "
                       "%5 um. %6")
            .arg(q(rig_.backend), q(rig_.resolvedRigName()))
            .arg(start.expectedDurationS, 0, 'f', 1)
            .arg(q(start.inUseName))
            .arg(start.lengthNoiseStd * 1e6, 0, 'g', 3)
            .arg(sensors));
  } catch (const std::exception& e) {
    settingsPage_->errorLabel()->setText(q(e.what()));
  }
}

void KinematicCalibrationWizard::useSaved() {
  try {
    useCalibration(rig_, savedId_);
    saveRow_->status->setText(QStringLiteral("Calibration %1 is now in use on rig '%2'.")
                                  .arg(savedId_)
                                  .arg(q(rig_.resolvedRigName())));
    useNow_->setEnabled(false);
    emit calibrationSaved(savedId_, true);
  } catch (const std::exception& e) {
    saveRow_->status->setText(q(e.what()));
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

bool KinematicCalibrationWizard::running() const { return run_->running(); }

QProgressBar* KinematicCalibrationWizard::progressBar() const { return runPage_->progressBar(); }
QString KinematicCalibrationWizard::runMessage() const { return runLabel_->text(); }
QString KinematicCalibrationWizard::settingsText() const { return settingsInfo_->text(); }
QString KinematicCalibrationWizard::verdictText() const { return verdict_->text(); }
QString KinematicCalibrationWizard::conditionText() const { return condition_->text(); }
QPushButton* KinematicCalibrationWizard::saveButton() const { return saveRow_->save; }
QLineEdit* KinematicCalibrationWizard::nameEdit() const { return saveRow_->name; }
QString KinematicCalibrationWizard::saveText() const { return saveRow_->status->text(); }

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
  progressBar()->setValue(0);
  progressBar()->setFormat(QStringLiteral("%p %"));
  showPlain(runLabel_,
            QStringLiteral("Starting the calibration run on %1...").arg(q(rig_.backend)));
  run_->start(
      [worker, rig, s] {
        worker->outcome = runKinematicWizard(
            rig, s, [worker](double t) { worker->runTime.store(t); }, worker->control);
      },
      [this] { runEnded(); });
  runPage_->changed(true);
  return true;
}

void KinematicCalibrationWizard::pollProgress() {
  if (!running() || !start_) return;
  const double t = worker_->runTime.load();
  const double total = std::max(start_->expectedDurationS, 1e-3);
  progressBar()->setValue(static_cast<int>(std::min(1.0, t / total) * 1000.0));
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
  outcome_ = std::move(worker_->outcome);
  worker_.reset();
  if (outcome_->fitted) {
    progressBar()->setValue(1000);
    showPlain(runLabel_,
              QStringLiteral("Run %1 completed (%2 frames recorded), %3 poses averaged; the fit %4 "
                             "after %5 iterations. Next shows the result.")
                  .arg(outcome_->run.session.run)
                  .arg(outcome_->run.session.framesRecorded)
                  .arg(outcome_->run.dwells.poses.size())
                  .arg(outcome_->run.fit.converged ? QStringLiteral("converged")
                                                   : QStringLiteral("did NOT converge"))
                  .arg(outcome_->run.fit.iterations));
  } else {
    showRefusal(runLabel_, nothingDoneText(QStringLiteral("fitted"), outcome_->error), true);
  }
  runPage_->changed(false);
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
    setTableRow(table_, j,
                {q(kinematicParameterName(p)), valueText(j, fitted(j)),
                 isFixed ? QStringLiteral("(fixed)") : deviationText(j, fit.standardDeviation(j)),
                 valueText(j, inUse(j)), changeText(j, fitted(j) - inUse(j)), note},
                poor);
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
    verdict_->setStyleSheet(QStringLiteral("color: #006000; font-weight: bold"));  // green
    verdict_->setText(QStringLiteral("Accepted: converged in %1 iterations, residual explained "
                                     "by the sensor noise, every free parameter determined "
                                     "(run %2).")
                          .arg(fit.iterations)
                          .arg(outcome_->run.session.run));
  } else {
    QString why;
    for (const std::string& r : refusals) why += QStringLiteral("\n- ") + q(r);
    showRefusal(verdict_, QStringLiteral("Refused (run %1):").arg(outcome_->run.session.run) + why,
                true);
  }
  saveRow_->save->setEnabled(fit.accepted && savedId_ == 0);
  use_->setEnabled(fit.accepted && savedId_ == 0);
  useNow_->setVisible(false);
  if (savedId_ == 0 && fit.accepted) showPlain(saveRow_->status, QStringLiteral("Not saved yet."));
  if (savedId_ == 0 && !fit.accepted) {
    showRefusal(saveRow_->status, QStringLiteral("Save is refused: the fit was refused (see "
                                                 "above); nothing was saved."));
  }
}

bool KinematicCalibrationWizard::save() {
  if (!outcome_ || savedId_ != 0) {
    if (savedId_ == 0) saveRow_->status->setText(QStringLiteral("Nothing to save: no fit."));
    return false;
  }
  const bool use = use_->isChecked();
  savedId_ = saveOnce(
      *saveRow_,
      [this, use] {
        return saveKinematicCalibration(rig_, settings(), *outcome_,
                                        saveRow_->name->text().toStdString(), use);
      },
      [this, use](db::ParameterSetId id) {
        return QStringLiteral("Saved as calibration %1 for rig '%2'%3.")
            .arg(id)
            .arg(q(rig_.resolvedRigName()))
            .arg(use ? QStringLiteral(", now in use")
                     : QStringLiteral(" (not in use: Use it puts it in use)"));
      });
  if (savedId_ == 0) return false;
  use_->setEnabled(false);
  useNow_->setVisible(!use);
  useNow_->setEnabled(!use);
  emit calibrationSaved(savedId_, use);
  return true;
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
