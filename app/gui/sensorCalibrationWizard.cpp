#include "app/gui/sensorCalibrationWizard.h"

#include <atomic>
#include <cmath>
#include <memory>
#include <utility>

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QStringList>
#include <QTableWidget>
#include <QVBoxLayout>

#include "app/gui/calibrationWizardPages.h"

namespace rigbench::app {

namespace {

// A value in the unit shown: lengths in mm, the rest as stored.
QString shownValue(const std::string& unit, double v, bool uncertainty, bool change = false) {
  const QString sign = change && v > 0.0 ? QStringLiteral("+") : QString();
  if (unit == "m") {
    return sign + QString::number(v * 1e3, uncertainty ? 'g' : 'f', uncertainty ? 2 : 4) +
           QStringLiteral(" mm");
  }
  if (unit == "N/m") {
    return sign + QString::number(v, 'g', uncertainty ? 2 : 5) + QStringLiteral(" N/m");
  }
  if (unit == "N") {
    return sign + QString::number(v, uncertainty ? 'g' : 'f', uncertainty ? 2 : 3) +
           QStringLiteral(" N");
  }
  if (unit == "A") {
    return sign + QString::number(v, uncertainty ? 'g' : 'f', uncertainty ? 2 : 5) +
           QStringLiteral(" A");
  }
  return sign + QString::number(v, uncertainty ? 'g' : 'f', uncertainty ? 2 : 5);
}

}  // namespace

struct SensorCalibrationWizard::Worker {
  std::atomic<bool> cancelled{false};
  SensorWizardOutcome outcome;
};

SensorCalibrationWizard::SensorCalibrationWizard(WizardRig rig, QWidget* parent)
    : QWizard(parent), rig_(std::move(rig)) {
  setWindowTitle(QStringLiteral("Sensor calibration and valve trim"));
  setWindowModality(Qt::NonModal);
  setModal(false);
  run_ = new WizardWorkerRun(this);

  // Settings.
  auto* form = new QFormLayout;
  actuator_ = new QSpinBox;
  actuator_->setRange(1, 2);
  form->addRow(QStringLiteral("Actuator"), actuator_);
  retracted_ = new QDoubleSpinBox;
  retracted_->setRange(-100.0, 100.0);
  retracted_->setDecimals(2);
  retracted_->setValue(0.0);
  retracted_->setSuffix(QStringLiteral(" mm"));
  form->addRow(QStringLiteral("Piston extension at the retracted stop"), retracted_);
  extended_ = new QDoubleSpinBox;
  extended_->setRange(-100.0, 100.0);
  extended_->setDecimals(2);
  extended_->setValue(50.0);
  extended_->setSuffix(QStringLiteral(" mm"));
  form->addRow(QStringLiteral("Piston extension at the extended stop"), extended_);
  samples_ = new QSpinBox;
  samples_->setRange(2, 10000);
  samples_->setValue(100);
  samples_->setSuffix(QStringLiteral(" readings"));
  form->addRow(QStringLiteral("Readings averaged per stroke end"), samples_);
  force_ = new QDoubleSpinBox;
  force_->setRange(10.0, 2000.0);
  force_->setDecimals(0);
  force_->setValue(500.0);
  force_->setSuffix(QStringLiteral(" N"));
  form->addRow(QStringLiteral("Largest locked-piston test force"), force_);
  QLabel* where = wrappedLabel(
      QStringLiteral("Backend: %1, rig '%2'. The simulated rig's sensor errors are those of its "
                     "parameter file ([effects.sensor_errors]).\nWhat runs where: the "
                     "locked-piston test and the valve trim steps (pistons locked, the valve "
                     "current commanded directly, two passes) are recorded runs on the rig "
                     "(supervised; Cancel aborts them). The stroke ends and the zero-load "
                     "reading run on the simulated actuator model: the rig interface has no "
                     "supply-pressure-off state, so they cannot be run on a rig through it.")
          .arg(q(rig_.backend), q(rig_.resolvedRigName())));
  setPage(SettingsPageId,
          new WizardSettingsPage(
              QStringLiteral("Sensor calibration and valve trim: settings"),
              QStringLiteral("Supply pressure off, the piston is moved to its two stroke ends "
                             "(LVDT offset and gain) and the load cell read at zero load; then "
                             "the piston is locked and held at a few force levels (load-cell "
                             "stiffness k_s); then the valve current is stepped about the trim in "
                             "use to find the current at which the force at rest is zero (A14)."),
              form, where, [this](QString* error) { return startRun(error); }));

  // The tests.
  runPage_ =
      new WizardRunPage(QStringLiteral("Sensor calibration and valve trim: tests"), QString(),
                        false, [this] { return !running() && outcome_ && outcome_->fitted; });
  runLabel_ = runPage_->messageLabel();
  setPage(RunPageId, runPage_);

  // The result.
  auto* result = new WizardResultPage(QStringLiteral("Sensor calibration and valve trim: result"),
                                      [this] { showResult(); });
  auto* layout = new QVBoxLayout(result);
  measured_ = wrappedLabel();
  layout->addWidget(measured_);
  table_ = parameterTable(0, {QStringLiteral("Quantity"), QStringLiteral("Fitted"),
                              QStringLiteral("Uncertainty (1 sigma)"), QStringLiteral("In use"),
                              QStringLiteral("Change")});
  layout->addWidget(table_, 1);
  trim_ = wrappedLabel();
  layout->addWidget(trim_);
  saveRow_ = std::make_unique<WizardSaveRow>(addSaveRow(
      layout, QStringLiteral("sensors <actuator> <date>"), QStringLiteral("Save calibration")));
  use_ = new QCheckBox(QStringLiteral("Use it once saved"));
  use_->setChecked(true);
  saveRow_->row->insertWidget(saveRow_->row->indexOf(saveRow_->save), use_);
  connect(saveRow_->save, &QPushButton::clicked, this, [this] { save(); });
  setPage(ResultPageId, result);

  setStartId(SettingsPageId);
  resize(1000, 640);
}

SensorCalibrationWizard::~SensorCalibrationWizard() {
  run_->stop([this] { worker_->cancelled.store(true); });
}

SensorWizardSettings SensorCalibrationWizard::settings() const {
  SensorWizardSettings s;
  s.actuator = actuator_->value();
  s.retractedLengthM = retracted_->value() * 1e-3;
  s.extendedLengthM = extended_->value() * 1e-3;
  s.samplesPerPose = samples_->value();
  s.testForceN = force_->value();
  return s;
}

bool SensorCalibrationWizard::running() const { return run_->running(); }
QString SensorCalibrationWizard::runMessage() const { return runLabel_->text(); }
QString SensorCalibrationWizard::measuredText() const { return measured_->text(); }
QPushButton* SensorCalibrationWizard::saveButton() const { return saveRow_->save; }
QString SensorCalibrationWizard::saveText() const { return saveRow_->status->text(); }

bool SensorCalibrationWizard::startRun(QString* error) {
  if (running()) {
    *error = QStringLiteral("The previous tests are still running; wait for them to end.");
    return false;
  }
  const SensorWizardSettings s = settings();
  std::string why;
  if (!s.isValid(&why)) {
    *error = q(why);
    return false;
  }
  outcome_.reset();
  savedId_ = 0;
  worker_ = std::make_unique<Worker>();
  Worker* worker = worker_.get();
  const WizardRig rig = rig_;
  showPlain(runLabel_, QStringLiteral("Stroke ends, locked-piston test and valve trim on "
                                      "actuator %1 (%2)...")
                           .arg(s.actuator)
                           .arg(q(rig_.backend)));
  run_->start([worker, rig, s] { worker->outcome = runSensorWizard(rig, s, &worker->cancelled); },
              [this] { runEnded(); });
  runPage_->changed(true);
  return true;
}

void SensorCalibrationWizard::runEnded() {
  outcome_ = std::move(worker_->outcome);
  worker_.reset();
  if (outcome_->fitted) {
    showPlain(runLabel_, QStringLiteral("Done. ") + q(outcome_->measured));
  } else {
    showRefusal(runLabel_, nothingDoneText(QStringLiteral("fitted"), outcome_->error), true);
  }
  runPage_->changed(false);
  emit runFinished();
}

void SensorCalibrationWizard::showResult() {
  if (!outcome_ || !outcome_->fitted) return;
  measured_->setText(q(outcome_->measured));
  table_->setRowCount(static_cast<int>(outcome_->values.size()));
  for (int i = 0; i < table_->rowCount(); ++i) {
    const SensorWizardValue& v = outcome_->values[static_cast<std::size_t>(i)];
    setTableRow(
        table_, i,
        {q(v.label), shownValue(v.unit, v.value, false), shownValue(v.unit, v.uncertainty, true),
         shownValue(v.unit, v.inUse, false), shownValue(v.unit, v.value - v.inUse, false, true)});
  }
  QStringList trimRuns;
  for (db::RunId r : outcome_->trimRuns) trimRuns << QString::number(r);
  trim_->setText(QStringLiteral("Force at rest with zero command (A14, below 1 N): %1 N with the "
                                "trim in use, %2 N with the fitted trim%3. In use: %4.")
                     .arg(outcome_->residualBeforeN, 0, 'f', 2)
                     .arg(outcome_->residualAfterN, 0, 'f', 2)
                     .arg(trimRuns.isEmpty()
                              ? QStringLiteral(" (on the actuator model)")
                              : QStringLiteral(" (valve trim: recorded run%1 %2)")
                                    .arg(trimRuns.size() > 1 ? QStringLiteral("s") : QString(),
                                         trimRuns.join(QStringLiteral(", "))))
                     .arg(q(outcome_->inUseName)));
  saveRow_->save->setEnabled(savedId_ == 0);
  use_->setEnabled(savedId_ == 0);
  if (savedId_ == 0) saveRow_->status->setText(QStringLiteral("Not saved yet."));
}

bool SensorCalibrationWizard::save() {
  if (!outcome_ || savedId_ != 0) return false;
  const bool use = use_->isChecked();
  const int actuator = settings().actuator;
  savedId_ = saveOnce(
      *saveRow_,
      [this, use] {
        return saveSensorCalibration(rig_, settings(), *outcome_,
                                     saveRow_->name->text().toStdString(), use);
      },
      [this, use, actuator](db::ParameterSetId id) {
        return QStringLiteral("Saved as calibration %1 for rig '%2'%3.")
            .arg(id)
            .arg(q(rig_.resolvedRigName()))
            .arg(use ? QStringLiteral(", now in use for actuator %1 (its readings are corrected "
                                      "and its trim applied in every run from now on)")
                           .arg(actuator)
                     : QStringLiteral(" (not in use)"));
      });
  if (savedId_ != 0) use_->setEnabled(false);
  return savedId_ != 0;
}

void SensorCalibrationWizard::cancelRun() {
  if (!running()) return;
  worker_->cancelled.store(true);
  runLabel_->setText(runLabel_->text() +
                     QStringLiteral("\nCancelling: the run is aborted at its next tick (recorded "
                                    "as aborted); nothing is fitted or saved."));
}

void SensorCalibrationWizard::emergencyStop() { cancelRun(); }

void SensorCalibrationWizard::reject() {
  if (running()) {
    cancelRun();
    return;
  }
  QWizard::reject();
}

}  // namespace rigbench::app
