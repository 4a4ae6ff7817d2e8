#pragma once
/// @file identificationWizard.h
/// Calibration > Identification: the locked actuator's ARX model with order selection, fit % and
/// pole-zero map; the force loop's and the joint's measured frequency responses with coherence
/// overlaid on the model's and the design's Bode and Nyquist curves, with the measured bandwidth
/// and margins beside the designed ones (A3-A5, J11). Non-modal; the work runs on a worker
/// thread. Save stores the identified models as a parameter set (kind model); Export writes the
/// responses as CSV and the ARX model as JSON. docs/calibration.md, "Workbench wizards".

#include <memory>
#include <optional>

#include <QWizard>

#include "app/gui/identificationWizardProcedures.h"

class QCheckBox;
class QDoubleSpinBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTabWidget;

namespace rigbench::widgets {
class PoleZeroMap;
class ResponseBodePlot;
class ResponseNyquistPlot;
}  // namespace rigbench::widgets

namespace rigbench::app {

class WizardRunPage;
class WizardWorkerRun;
struct WizardSaveRow;

class IdentificationWizard : public QWizard {
  Q_OBJECT
 public:
  enum PageId { SettingsPageId = 0, RunPageId = 1, ResultPageId = 2 };

  explicit IdentificationWizard(WizardRig rig, QWidget* parent = nullptr);
  ~IdentificationWizard() override;

  QCheckBox* actuatorBox() const { return actuator_; }
  QCheckBox* forceLoopBox() const { return forceLoop_; }
  QCheckBox* jointBox() const { return joint_; }
  QSpinBox* forceRealisationsBox() const { return forceRealisations_; }
  QSpinBox* jointRealisationsBox() const { return jointRealisations_; }
  IdentificationWizardSettings settings() const;
  bool running() const;
  QString runMessage() const;
  const std::optional<IdentificationWizardOutcome>& outcome() const { return outcome_; }
  /// The result's tabs: Actuator (ARX), Force loop, Joint (those identified).
  QTabWidget* resultTabs() const { return tabs_; }
  /// The summary text of a tab ("actuator", "force loop", "joint"), empty when not identified.
  QString summaryText(const QString& which) const;
  widgets::ResponseBodePlot* actuatorBode() const { return actuatorBode_; }
  widgets::PoleZeroMap* poleZeroMap() const { return poleZero_; }
  widgets::ResponseBodePlot* forceLoopBode() const { return forceBode_; }
  widgets::ResponseNyquistPlot* forceLoopNyquist() const { return forceNyquist_; }
  widgets::ResponseBodePlot* jointBode() const { return jointBode_; }
  widgets::ResponseNyquistPlot* jointNyquist() const { return jointNyquist_; }
  QPushButton* saveButton() const;
  QString saveText() const;
  db::ParameterSetId savedId() const { return savedId_; }

 public slots:
  bool save();
  /// Writes the responses (CSV) and the ARX model (JSON). @return false (reason in saveText()).
  bool exportTo(const QString& csvPath, const QString& jsonPath);
  /// The identifications are not interruptible: the rest is skipped, nothing is saved.
  void cancelRun();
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
  std::optional<IdentificationWizardOutcome> outcome_;
  std::unique_ptr<Worker> worker_;
  WizardWorkerRun* run_ = nullptr;
  WizardRunPage* runPage_ = nullptr;
  db::ParameterSetId savedId_ = 0;

  QCheckBox* actuator_ = nullptr;
  QCheckBox* forceLoop_ = nullptr;
  QCheckBox* joint_ = nullptr;
  QDoubleSpinBox* prbsAmplitude_ = nullptr;
  QDoubleSpinBox* prbsDuration_ = nullptr;
  QDoubleSpinBox* forcePeak_ = nullptr;
  QSpinBox* forceRealisations_ = nullptr;
  QDoubleSpinBox* jointPeak_ = nullptr;
  QSpinBox* jointRealisations_ = nullptr;
  QLabel* runLabel_ = nullptr;
  QTabWidget* tabs_ = nullptr;
  QLabel* actuatorSummary_ = nullptr;
  QLabel* forceSummary_ = nullptr;
  QLabel* jointSummary_ = nullptr;
  widgets::ResponseBodePlot* actuatorBode_ = nullptr;
  widgets::PoleZeroMap* poleZero_ = nullptr;
  widgets::ResponseBodePlot* forceBode_ = nullptr;
  widgets::ResponseNyquistPlot* forceNyquist_ = nullptr;
  widgets::ResponseBodePlot* jointBode_ = nullptr;
  widgets::ResponseNyquistPlot* jointNyquist_ = nullptr;
  std::unique_ptr<WizardSaveRow> saveRow_;
  QPushButton* export_ = nullptr;
};

}  // namespace rigbench::app
