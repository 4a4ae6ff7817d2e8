#include "app/gui/sensorCalibrationWizard.h"

#include <atomic>
#include <cmath>
#include <utility>

#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QThread>
#include <QVBoxLayout>
#include <QWizardPage>

namespace rigbench::app {

namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }

QLabel* wrapped(const QString& text = {}) {
  auto* label = new QLabel(text);
  label->setWordWrap(true);
  label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return label;
}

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

class SensorSettingsPage : public QWizardPage {
 public:
  explicit SensorSettingsPage(SensorCalibrationWizard* w) : wizard_(w) {
    setTitle(QStringLiteral("Sensor calibration and valve trim: settings"));
    auto* form = new QFormLayout;
    w->actuator_ = new QSpinBox;
    w->actuator_->setRange(1, 2);
    form->addRow(QStringLiteral("Actuator"), w->actuator_);
    w->retracted_ = new QDoubleSpinBox;
    w->retracted_->setRange(-100.0, 100.0);
    w->retracted_->setDecimals(2);
    w->retracted_->setValue(0.0);
    w->retracted_->setSuffix(QStringLiteral(" mm"));
    form->addRow(QStringLiteral("Piston extension at the retracted stop"), w->retracted_);
    w->extended_ = new QDoubleSpinBox;
    w->extended_->setRange(-100.0, 100.0);
    w->extended_->setDecimals(2);
    w->extended_->setValue(50.0);
    w->extended_->setSuffix(QStringLiteral(" mm"));
    form->addRow(QStringLiteral("Piston extension at the extended stop"), w->extended_);
    w->samples_ = new QSpinBox;
    w->samples_->setRange(2, 10000);
    w->samples_->setValue(100);
    w->samples_->setSuffix(QStringLiteral(" readings"));
    form->addRow(QStringLiteral("Readings averaged per stroke end"), w->samples_);
    w->force_ = new QDoubleSpinBox;
    w->force_->setRange(10.0, 2000.0);
    w->force_->setDecimals(0);
    w->force_->setValue(500.0);
    w->force_->setSuffix(QStringLiteral(" N"));
    form->addRow(QStringLiteral("Largest locked-piston test force"), w->force_);
    auto* layout = new QVBoxLayout(this);
    // The page's description, wrapped (a wizard's subtitle is clipped at one line).
    layout->addWidget(wrapped(QStringLiteral(
        "Supply pressure off, the piston is moved to its two stroke ends (LVDT offset and gain) "
        "and the load cell read at zero load; then the piston is locked and held at a few force "
        "levels (load-cell stiffness k_s); then the valve current is stepped about the trim in "
        "use to find the current at which the force at rest is zero (A14).")));
    layout->addLayout(form);
    auto* where = wrapped();
    where->setText(QStringLiteral("Backend: %1, rig '%2'. The simulated rig's sensor errors are "
                                  "those of its parameter file ([effects.sensor_errors]).")
                       .arg(q(w->rig_.backend), q(w->rig_.resolvedRigName())));
    layout->addWidget(where);
    w->settingsError_ = wrapped();
    w->settingsError_->setStyleSheet(QStringLiteral("color: #b00000; font-weight: bold"));
    layout->addWidget(w->settingsError_);
    layout->addStretch(1);
  }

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
  SensorCalibrationWizard* wizard_;
};

class SensorRunPage : public QWizardPage {
 public:
  explicit SensorRunPage(SensorCalibrationWizard* w) : wizard_(w) {
    setTitle(QStringLiteral("Sensor calibration and valve trim: tests"));
    auto* layout = new QVBoxLayout(this);
    busy_ = new QProgressBar;
    busy_->setRange(0, 0);  // the tests report no progress of their own
    layout->addWidget(busy_);
    w->runLabel_ = wrapped();
    layout->addWidget(w->runLabel_);
    layout->addStretch(1);
  }
  bool isComplete() const override {
    return !wizard_->running() && wizard_->outcome_ && wizard_->outcome_->fitted;
  }
  void changed() {
    busy_->setRange(0, wizard_->running() ? 0 : 1);
    busy_->setValue(wizard_->running() ? 0 : 1);
    emit completeChanged();
  }

 private:
  SensorCalibrationWizard* wizard_;
  QProgressBar* busy_ = nullptr;
};

class SensorResultPage : public QWizardPage {
 public:
  explicit SensorResultPage(SensorCalibrationWizard* w) : wizard_(w) {
    setTitle(QStringLiteral("Sensor calibration and valve trim: result"));
    auto* layout = new QVBoxLayout(this);
    w->measured_ = wrapped();
    layout->addWidget(w->measured_);
    w->table_ = new QTableWidget(0, 5);
    w->table_->setHorizontalHeaderLabels({QStringLiteral("Quantity"), QStringLiteral("Fitted"),
                                          QStringLiteral("Uncertainty (1 sigma)"),
                                          QStringLiteral("In use"), QStringLiteral("Change")});
    w->table_->verticalHeader()->setVisible(false);
    w->table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    w->table_->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
    w->table_->horizontalHeader()->setStretchLastSection(true);
    layout->addWidget(w->table_, 1);
    w->trim_ = wrapped();
    layout->addWidget(w->trim_);
    auto* row = new QHBoxLayout;
    row->addWidget(new QLabel(QStringLiteral("Name")));
    w->name_ = new QLineEdit;
    w->name_->setPlaceholderText(QStringLiteral("sensors <actuator> <date>"));
    row->addWidget(w->name_, 1);
    w->save_ = new QPushButton(QStringLiteral("Save calibration"));
    row->addWidget(w->save_);
    layout->addLayout(row);
    w->saveLabel_ = wrapped();
    layout->addWidget(w->saveLabel_);
    connect(w->save_, &QPushButton::clicked, w, [w] { w->save(); });
  }
  void initializePage() override { wizard_->showResult(); }

 private:
  SensorCalibrationWizard* wizard_;
};

SensorCalibrationWizard::SensorCalibrationWizard(WizardRig rig, QWidget* parent)
    : QWizard(parent), rig_(std::move(rig)) {
  setWindowTitle(QStringLiteral("Sensor calibration and valve trim"));
  setWindowModality(Qt::NonModal);
  setModal(false);
  setPage(SettingsPageId, new SensorSettingsPage(this));
  setPage(RunPageId, new SensorRunPage(this));
  setPage(ResultPageId, new SensorResultPage(this));
  setStartId(SettingsPageId);
  resize(1000, 640);
}

SensorCalibrationWizard::~SensorCalibrationWizard() {
  if (thread_ != nullptr) {
    worker_->cancelled.store(true);
    thread_->wait();
    delete thread_;
  }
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

QString SensorCalibrationWizard::runMessage() const { return runLabel_->text(); }
QString SensorCalibrationWizard::measuredText() const { return measured_->text(); }
QString SensorCalibrationWizard::saveText() const { return saveLabel_->text(); }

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
  thread_ = QThread::create([worker, rig, s] {
    worker->outcome = runSensorWizard(rig, s, [worker] { return worker->cancelled.load(); });
  });
  connect(thread_, &QThread::finished, this, [this] { runEnded(); });
  runLabel_->setStyleSheet(QString());
  runLabel_->setText(QStringLiteral("Stroke ends, locked-piston test and valve trim on actuator "
                                    "%1 (%2)...")
                         .arg(s.actuator)
                         .arg(q(rig_.backend)));
  thread_->start();
  static_cast<SensorRunPage*>(page(RunPageId))->changed();
  return true;
}

void SensorCalibrationWizard::runEnded() {
  thread_->wait();
  delete thread_;
  thread_ = nullptr;
  outcome_ = std::move(worker_->outcome);
  worker_.reset();
  if (outcome_->fitted) {
    runLabel_->setStyleSheet(QString());
    runLabel_->setText(QStringLiteral("Done. ") + q(outcome_->measured));
  } else {
    runLabel_->setStyleSheet(QStringLiteral("color: #b00000; font-weight: bold"));
    runLabel_->setText(QStringLiteral("Nothing was fitted or saved: %1\nGo Back to change the "
                                      "settings and run again.")
                           .arg(q(outcome_->error)));
  }
  static_cast<SensorRunPage*>(page(RunPageId))->changed();
  emit runFinished();
}

void SensorCalibrationWizard::showResult() {
  if (!outcome_ || !outcome_->fitted) return;
  measured_->setText(q(outcome_->measured));
  table_->setRowCount(static_cast<int>(outcome_->values.size()));
  for (int i = 0; i < table_->rowCount(); ++i) {
    const SensorWizardValue& v = outcome_->values[static_cast<std::size_t>(i)];
    const QStringList cells = {
        q(v.label), shownValue(v.unit, v.value, false), shownValue(v.unit, v.uncertainty, true),
        shownValue(v.unit, v.inUse, false), shownValue(v.unit, v.value - v.inUse, false, true)};
    for (int c = 0; c < cells.size(); ++c) table_->setItem(i, c, new QTableWidgetItem(cells[c]));
  }
  trim_->setText(QStringLiteral("Force at rest with zero command (A14, below 1 N): %1 N with the "
                                "trim in use, %2 N with the fitted trim. In use: %3.")
                     .arg(outcome_->residualBeforeN, 0, 'f', 2)
                     .arg(outcome_->residualAfterN, 0, 'f', 2)
                     .arg(q(outcome_->inUseName)));
  save_->setEnabled(savedId_ == 0);
  if (savedId_ == 0) saveLabel_->setText(QStringLiteral("Not saved yet."));
}

bool SensorCalibrationWizard::save() {
  if (!outcome_ || savedId_ != 0) return false;
  try {
    savedId_ = saveSensorCalibration(rig_, settings(), *outcome_, name_->text().toStdString());
    saveLabel_->setStyleSheet(QString());
    saveLabel_->setText(QStringLiteral("Saved as calibration %1 for rig '%2'.")
                            .arg(savedId_)
                            .arg(q(rig_.resolvedRigName())));
    save_->setEnabled(false);
    return true;
  } catch (const std::exception& e) {
    saveLabel_->setStyleSheet(QStringLiteral("color: #b00000"));
    saveLabel_->setText(q(e.what()));
    return false;
  }
}

void SensorCalibrationWizard::cancelRun() {
  if (!running()) return;
  worker_->cancelled.store(true);
  runLabel_->setText(runLabel_->text() +
                     QStringLiteral("\nCancelling: the test ends, its result is dropped, nothing "
                                    "is saved."));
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
