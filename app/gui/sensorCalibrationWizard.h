#pragma once
/// @file sensorCalibrationWizard.h
/// Calibration > Sensor calibration and valve trim: one actuator's LVDT offset and gain from the
/// stroke ends, load-cell offset at zero load and stiffness k_s from a locked-piston test, and the
/// valve current trim that zeroes the force at rest (thesis chapter 2, target A14), as a
/// non-modal wizard: settings, the tests on a worker thread, the result (what was measured, the
/// fitted values with their uncertainty, the change against the values in use) and Save (a
/// calibration of procedure "sensor_calibration" in the run database, as the command line stores
/// it). Today on the simulated rig only (calibrationWizardProcedures.h). docs/calibration.md, "Workbench wizards".

#include <memory>
#include <optional>

#include <QWizard>

#include "app/gui/calibrationWizardProcedures.h"

class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTableWidget;

class QCheckBox;

namespace rigbench::app {

class WizardRunPage;
class WizardWorkerRun;
struct WizardSaveRow;

class SensorCalibrationWizard : public QWizard {
  Q_OBJECT
 public:
  enum PageId { SettingsPageId = 0, RunPageId = 1, ResultPageId = 2 };

  explicit SensorCalibrationWizard(WizardRig rig, QWidget* parent = nullptr);
  /// Waits for the tests still going (they end on their own; the result is dropped).
  ~SensorCalibrationWizard() override;

  QSpinBox* actuatorBox() const { return actuator_; }
  SensorWizardSettings settings() const;
  bool running() const;
  QString runMessage() const;
  const std::optional<SensorWizardOutcome>& outcome() const { return outcome_; }
  /// Rows: LVDT gain, LVDT offset, load-cell offset, k_s, valve trim; columns: quantity, fitted,
  /// uncertainty, in use, change.
  QTableWidget* resultTable() const { return table_; }
  QString measuredText() const;
  QPushButton* saveButton() const;
  QString saveText() const;
  /// "Use it once saved": the saved calibration becomes the one in use for its actuator (the
  /// kinematic calibration and the other actuator's stay in use).
  QCheckBox* useBox() const { return use_; }
  db::ParameterSetId savedId() const { return savedId_; }

 public slots:
  bool save();
  /// Cancels the tests: the recorded locked-piston run is aborted through its session at its
  /// next tick (recorded as aborted), the steps on the actuator model stop between tests, and
  /// nothing is fitted or saved.
  void cancelRun();
  /// As cancelRun(): the locked-piston run ends at its next tick.
  void emergencyStop();

 signals:
  void runFinished();

 protected:
  void reject() override;

 private:
  struct Worker;
  bool startRun(QString* error);
  void runEnded();
  void showResult();

  WizardRig rig_;
  std::optional<SensorWizardOutcome> outcome_;
  std::unique_ptr<Worker> worker_;
  WizardWorkerRun* run_ = nullptr;
  WizardRunPage* runPage_ = nullptr;
  db::ParameterSetId savedId_ = 0;

  QSpinBox* actuator_ = nullptr;
  QDoubleSpinBox* retracted_ = nullptr;
  QDoubleSpinBox* extended_ = nullptr;
  QSpinBox* samples_ = nullptr;
  QDoubleSpinBox* force_ = nullptr;
  QLabel* runLabel_ = nullptr;
  QLabel* measured_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* trim_ = nullptr;
  std::unique_ptr<WizardSaveRow> saveRow_;
  QCheckBox* use_ = nullptr;
};

}  // namespace rigbench::app
