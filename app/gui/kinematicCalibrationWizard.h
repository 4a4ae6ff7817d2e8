#pragma once
/// @file kinematicCalibrationWizard.h
/// Calibration > Kinematic calibration: the autonomous kinematic calibration (thesis section
/// 3.3) as a non-modal wizard. Settings (poses M, samples per dwell, the fixed parameters), the
/// run (a recorded run through ExperimentSession on the selected backend, on a worker thread:
/// progress from the session, Cancel aborts it and saves nothing, the emergency stop trips it from
/// any window), the result (fitted k1, k2, r, rho10, rho20, psi with standard deviations, the
/// residual per pose, the condition of the problem, the change against the calibration in use)
/// and Save (refused with the reason when the fit was refused; stored via db::CalibrationStore,
/// optionally put in use). docs/calibration.md, "Workbench wizards".

#include <memory>
#include <optional>

#include <QWizard>

#include "app/gui/calibrationWizardProcedures.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace rigbench::widgets {
class CalibrationResidualPlot;
}  // namespace rigbench::widgets

namespace rigbench::app {

class WizardRunPage;
class WizardSettingsPage;
class WizardWorkerRun;
struct WizardSaveRow;

class KinematicCalibrationWizard : public QWizard {
  Q_OBJECT
 public:
  enum PageId { SettingsPageId = 0, RunPageId = 1, ResultPageId = 2 };

  /// Non-modal, deletes itself when closed only if the caller sets Qt::WA_DeleteOnClose.
  explicit KinematicCalibrationWizard(WizardRig rig, QWidget* parent = nullptr);
  /// Aborts a run still going and waits for its thread.
  ~KinematicCalibrationWizard() override;

  // The settings page.
  QSpinBox* posesBox() const { return poses_; }
  QSpinBox* samplesBox() const { return samples_; }
  /// Index 0: r and k2 fixed; 1: r alone.
  QComboBox* fixedBox() const { return fixed_; }
  QDoubleSpinBox* lowAngleBox() const { return lowAngle_; }
  QDoubleSpinBox* highAngleBox() const { return highAngle_; }
  KinematicWizardSettings settings() const;
  /// The settings page's description of the run (backend, duration, the geometry and the sensor
  /// calibrations it starts from).
  QString settingsText() const;

  // The run page.
  bool running() const;
  QProgressBar* progressBar() const;
  /// The run page's message (progress, or why nothing was fitted).
  QString runMessage() const;

  // The result page.
  /// The outcome of the last finished run, if any.
  const std::optional<KinematicWizardOutcome>& outcome() const { return outcome_; }
  /// Rows k1, k2, r, rho10, rho20, psi; columns: parameter, fitted, std dev, in use, change, note.
  QTableWidget* resultTable() const { return table_; }
  QString verdictText() const;
  QString conditionText() const;
  widgets::CalibrationResidualPlot* residualPlot() const { return residualPlot_; }
  QPushButton* saveButton() const;
  QCheckBox* useBox() const { return use_; }
  QLineEdit* nameEdit() const;
  /// Why Save is refused, or what was saved.
  QString saveText() const;
  /// The calibration saved by this wizard (0: none).
  db::ParameterSetId savedId() const { return savedId_; }

 public slots:
  /// Saves as the Save button does. @return false (reason in saveText()) when refused.
  bool save();
  /// Ends the running procedure (outcome aborted: nothing fitted, nothing saved).
  void cancelRun();
  /// Trips the running procedure's supervisor (connected to the workbench's emergency stop).
  void emergencyStop();

 signals:
  /// The run ended (fitted or not) and the run page shows why.
  void runFinished();
  void calibrationSaved(qint64 id, bool inUse);

 protected:
  /// Cancel (or closing the window) during a run aborts the run and keeps the wizard open to say
  /// how it ended; otherwise it closes the wizard.
  void reject() override;

 private:
  struct Worker;
  void describe();
  void useSaved();
  bool startRun(QString* error);
  void pollProgress();
  void runEnded();
  void showResult();

  WizardRig rig_;
  std::optional<KinematicWizardStart> start_;
  std::optional<KinematicWizardOutcome> outcome_;
  std::unique_ptr<Worker> worker_;
  WizardWorkerRun* run_ = nullptr;
  WizardSettingsPage* settingsPage_ = nullptr;
  WizardRunPage* runPage_ = nullptr;
  db::ParameterSetId savedId_ = 0;

  QSpinBox* poses_ = nullptr;
  QSpinBox* samples_ = nullptr;
  QComboBox* fixed_ = nullptr;
  QDoubleSpinBox* lowAngle_ = nullptr;
  QDoubleSpinBox* highAngle_ = nullptr;
  QLabel* settingsInfo_ = nullptr;
  QLabel* runLabel_ = nullptr;
  QLabel* verdict_ = nullptr;
  QTableWidget* table_ = nullptr;
  QLabel* condition_ = nullptr;
  widgets::CalibrationResidualPlot* residualPlot_ = nullptr;
  std::unique_ptr<WizardSaveRow> saveRow_;
  QCheckBox* use_ = nullptr;
  QPushButton* useNow_ = nullptr;
};

}  // namespace rigbench::app
