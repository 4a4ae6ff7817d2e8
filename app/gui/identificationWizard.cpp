#include "app/gui/identificationWizard.h"

#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>
#include <utility>

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>
#include <QVBoxLayout>

#include "app/gui/calibrationWizardPages.h"
#include "widgets/identificationPlots.h"
#include "widgets/nonModalDialogs.h"

namespace rigbench::app {

namespace {

widgets::FrequencyResponseSeries series(const SampledResponse& r) {
  widgets::FrequencyResponseSeries s;
  s.name = r.name;
  s.frequencyHz = r.frequencyHz;
  s.response = r.response;
  s.coherence = r.coherence;
  s.measured = !r.coherence.empty();
  return s;
}

QDoubleSpinBox* numberBox(double low, double high, double value, int decimals,
                          const QString& suffix) {
  auto* box = new QDoubleSpinBox;
  box->setRange(low, high);
  box->setDecimals(decimals);
  box->setValue(value);
  box->setSuffix(suffix);
  return box;
}

}  // namespace

struct IdentificationWizard::Worker {
  std::atomic<bool> cancelled{false};
  std::mutex mutex;
  std::string step;  // guarded by mutex
  IdentificationWizardOutcome outcome;
};

IdentificationWizard::IdentificationWizard(WizardRig rig, QWidget* parent)
    : QWizard(parent), rig_(std::move(rig)) {
  setWindowTitle(QStringLiteral("Identification"));
  setWindowModality(Qt::NonModal);
  setModal(false);
  run_ = new WizardWorkerRun(this, 200, [this] {
    if (!running()) return;
    std::lock_guard<std::mutex> lock(worker_->mutex);
    runLabel_->setText(q(worker_->step) + QStringLiteral("..."));
  });

  // -- settings ----------------------------------------------------------------------------------
  auto* form = new QFormLayout;
  actuator_ = new QCheckBox(QStringLiteral("Actuator ARX model (A3)"));
  actuator_->setChecked(true);
  form->addRow(actuator_);
  prbsAmplitude_ = numberBox(0.001, 0.2, 0.02, 3, QStringLiteral(" A"));
  form->addRow(QStringLiteral("PRBS level on the valve current"), prbsAmplitude_);
  prbsDuration_ = numberBox(0.2, 20.0, 2.0, 1, QStringLiteral(" s"));
  form->addRow(QStringLiteral("PRBS record"), prbsDuration_);
  forceLoop_ = new QCheckBox(QStringLiteral("Force loop, proportional (A4)"));
  forceLoop_->setChecked(true);
  form->addRow(forceLoop_);
  forcePeak_ = numberBox(1.0, 1000.0, 120.0, 0, QStringLiteral(" N"));
  form->addRow(QStringLiteral("Multisine peak on the force command"), forcePeak_);
  forceRealisations_ = new QSpinBox;
  forceRealisations_->setRange(1, 32);
  forceRealisations_->setValue(4);
  form->addRow(QStringLiteral("Force multisine realisations"), forceRealisations_);
  joint_ = new QCheckBox(QStringLiteral("Joint under PD (J11)"));
  joint_->setChecked(true);
  form->addRow(joint_);
  jointPeak_ = numberBox(0.005, 0.3, 0.05, 3, QStringLiteral(" rad"));
  form->addRow(QStringLiteral("Multisine peak on the angle"), jointPeak_);
  jointRealisations_ = new QSpinBox;
  jointRealisations_->setRange(1, 32);
  jointRealisations_->setValue(6);
  form->addRow(QStringLiteral("Joint multisine realisations"), jointRealisations_);
  setPage(SettingsPageId,
          new WizardSettingsPage(
              QStringLiteral("Identification: what to measure"),
              QStringLiteral("Actuator: piston locked at mid-stroke, a low-amplitude PRBS on the "
                             "valve current at the plant rate and an ARX fit with order selection "
                             "(the thesis found a tenth-order model with two delays, eq. 2.14). "
                             "Force loop and joint: multisine excitation, the H1 frequency "
                             "response with coherence (Welch averaging)."),
              form,
              wrappedLabel(QStringLiteral("Backend: %1, rig '%2'.")
                               .arg(q(rig_.backend), q(rig_.resolvedRigName()))),
              [this](QString* error) { return startRun(error); }));

  // -- measuring ---------------------------------------------------------------------------------
  runPage_ = new WizardRunPage(QStringLiteral("Identification: measuring"), QString(), false,
                               [this] { return !running() && outcome_ && outcome_->completed; });
  runLabel_ = runPage_->messageLabel();
  setPage(RunPageId, runPage_);

  // -- result ------------------------------------------------------------------------------------
  auto* result =
      new WizardResultPage(QStringLiteral("Identification: result"), [this] { showResult(); });
  auto* layout = new QVBoxLayout(result);
  tabs_ = new QTabWidget;
  layout->addWidget(tabs_, 1);
  saveRow_ = std::make_unique<WizardSaveRow>(addSaveRow(
      layout, QStringLiteral("identification <date>"), QStringLiteral("Save as parameter set")));
  export_ = new QPushButton(QStringLiteral("Export CSV and JSON..."));
  saveRow_->row->addWidget(export_);
  connect(saveRow_->save, &QPushButton::clicked, this, [this] { save(); });
  connect(export_, &QPushButton::clicked, this, [this] {
    widgets::askFile(this, true, QStringLiteral("Export the responses (CSV)"),
                     QStringLiteral("identification.csv"), QStringLiteral("CSV (*.csv)"),
                     [this](const QString& path) {
                       const QFileInfo info(path);
                       exportTo(path, info.path() + QLatin1Char('/') + info.completeBaseName() +
                                          QStringLiteral("_arx.json"));
                     });
  });
  setPage(ResultPageId, result);
  setStartId(SettingsPageId);
  resize(1240, 720);

  // The result's tabs, filled by showResult().
  auto tab = [this](const QString& title, QWidget* left, QWidget* right, QLabel** summary) {
    // The Bode panels take the page's height; the Nyquist or pole-zero map and the numbers share
    // the right-hand column.
    auto* page = new QWidget;
    auto* h = new QHBoxLayout(page);
    h->addWidget(left, 3);
    auto* v = new QVBoxLayout;
    v->addWidget(right, 1);
    *summary = wrappedLabel();
    (*summary)->setAlignment(Qt::AlignTop | Qt::AlignLeft);
    v->addWidget(*summary);
    h->addLayout(v, 2);
    tabs_->addTab(page, title);
  };
  actuatorBode_ = new widgets::ResponseBodePlot;
  poleZero_ = new widgets::PoleZeroMap;
  tab(QStringLiteral("Actuator (ARX)"), actuatorBode_, poleZero_, &actuatorSummary_);
  forceBode_ = new widgets::ResponseBodePlot;
  forceNyquist_ = new widgets::ResponseNyquistPlot;
  tab(QStringLiteral("Force loop"), forceBode_, forceNyquist_, &forceSummary_);
  jointBode_ = new widgets::ResponseBodePlot;
  jointNyquist_ = new widgets::ResponseNyquistPlot;
  tab(QStringLiteral("Joint"), jointBode_, jointNyquist_, &jointSummary_);
}

IdentificationWizard::~IdentificationWizard() {
  run_->stop([this] { worker_->cancelled.store(true); });
}

IdentificationWizardSettings IdentificationWizard::settings() const {
  IdentificationWizardSettings s;
  s.actuator = actuator_->isChecked();
  s.forceLoop = forceLoop_->isChecked();
  s.joint = joint_->isChecked();
  s.prbsAmplitudeA = prbsAmplitude_->value();
  s.prbsDurationS = prbsDuration_->value();
  s.forcePeakN = forcePeak_->value();
  s.forceRealisations = forceRealisations_->value();
  s.jointPeakRad = jointPeak_->value();
  s.jointRealisations = jointRealisations_->value();
  return s;
}

bool IdentificationWizard::running() const { return run_->running(); }
QString IdentificationWizard::runMessage() const { return runLabel_->text(); }
QPushButton* IdentificationWizard::saveButton() const { return saveRow_->save; }
QString IdentificationWizard::saveText() const { return saveRow_->status->text(); }

QString IdentificationWizard::summaryText(const QString& which) const {
  if (which == QStringLiteral("actuator")) return actuatorSummary_->text();
  if (which == QStringLiteral("force loop")) return forceSummary_->text();
  if (which == QStringLiteral("joint")) return jointSummary_->text();
  return {};
}

bool IdentificationWizard::startRun(QString* error) {
  if (running()) {
    *error = QStringLiteral("The previous identification is still running; wait for it to end.");
    return false;
  }
  const IdentificationWizardSettings s = settings();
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
  showPlain(runLabel_, QStringLiteral("Starting on %1...").arg(q(rig_.backend)));
  run_->start(
      [worker, rig, s] {
        worker->outcome = runIdentificationWizard(
            rig, s,
            [worker](const std::string& step) {
              std::lock_guard<std::mutex> lock(worker->mutex);
              worker->step = step;
            },
            [worker] { return worker->cancelled.load(); });
      },
      [this] { runEnded(); });
  runPage_->changed(true);
  return true;
}

void IdentificationWizard::runEnded() {
  outcome_ = std::move(worker_->outcome);
  worker_.reset();
  if (outcome_->completed) {
    showPlain(runLabel_, QStringLiteral("Done. Next shows the responses."));
  } else {
    showRefusal(runLabel_, nothingDoneText(QStringLiteral("identified"), outcome_->error), true);
  }
  runPage_->changed(false);
  emit runFinished();
}

void IdentificationWizard::showResult() {
  if (!outcome_ || !outcome_->completed) return;
  const IdentificationWizardOutcome& o = *outcome_;
  tabs_->setTabEnabled(0, o.actuator.has_value());
  tabs_->setTabEnabled(1, o.forceLoop.has_value());
  tabs_->setTabEnabled(2, o.joint.has_value());
  if (o.actuator) {
    const IdentifiedActuator& a = *o.actuator;
    actuatorBode_->setSeries(
        {series(a.measured), series(a.identified), series(a.linearBlocks), series(a.thesis)});
    actuatorBode_->setMarks({{a.openLoopBandwidthHz, "ARX -3 dB"}});
    poleZero_->setModels({a.identified.name, "eq. 2.14"}, {a.poles, a.thesisPoles}, {a.zeros, {}});
    actuatorSummary_->setText(q(a.summary) +
                              QStringLiteral(" Responses relative to their DC gain."));
  }
  auto loop = [](const IdentifiedLoop& l, widgets::ResponseBodePlot* bode,
                 widgets::ResponseNyquistPlot* nyquist, QLabel* summary) {
    std::vector<widgets::FrequencyResponseSeries> t = {series(l.measured)};
    std::vector<widgets::FrequencyResponseSeries> open = {series(l.measuredLoop)};
    open.back().measured = true;
    for (const auto* s : {&l.model, &l.design}) {
      if (!s->empty()) t.push_back(series(*s));
    }
    for (const auto* s : {&l.modelLoop, &l.designLoop}) {
      if (!s->empty()) open.push_back(series(*s));
    }
    bode->setSeries(std::move(t));
    std::vector<std::pair<double, std::string>> marks = {
        {l.measuredBandwidthHz, "measured bandwidth"}};
    if (std::isfinite(l.designBandwidthHz)) marks.push_back({l.designBandwidthHz, "design"});
    bode->setMarks(marks);
    nyquist->setSeries(std::move(open));
    summary->setText(q(l.title) + QStringLiteral(". ") + q(l.summary));
  };
  if (o.forceLoop) loop(*o.forceLoop, forceBode_, forceNyquist_, forceSummary_);
  if (o.joint) loop(*o.joint, jointBode_, jointNyquist_, jointSummary_);
  for (int i = 0; i < tabs_->count(); ++i) {
    if (tabs_->isTabEnabled(i)) {
      tabs_->setCurrentIndex(i);
      break;
    }
  }
  saveRow_->save->setEnabled(savedId_ == 0);
  export_->setEnabled(true);
  if (savedId_ == 0) saveRow_->status->setText(QStringLiteral("Not saved yet."));
}

bool IdentificationWizard::save() {
  if (!outcome_ || savedId_ != 0) return false;
  savedId_ = saveOnce(
      *saveRow_,
      [this] {
        return saveIdentifiedModels(rig_, settings(), *outcome_,
                                    saveRow_->name->text().toStdString());
      },
      [this](db::ParameterSetId id) {
        return QStringLiteral("Saved as parameter set %1 (model) for rig '%2'.")
            .arg(id)
            .arg(q(rig_.resolvedRigName()));
      });
  return savedId_ != 0;
}

bool IdentificationWizard::exportTo(const QString& csvPath, const QString& jsonPath) {
  if (!outcome_ || !outcome_->completed) {
    saveRow_->status->setText(QStringLiteral("Nothing to export: nothing was identified."));
    return false;
  }
  try {
    exportResponsesCsv(*outcome_, csvPath.toStdString());
    exportArxJson(*outcome_, jsonPath.toStdString());
    showPlain(saveRow_->status, QStringLiteral("Wrote %1 and %2.").arg(csvPath, jsonPath));
    return true;
  } catch (const std::exception& e) {
    showRefusal(saveRow_->status, q(e.what()));
    return false;
  }
}

void IdentificationWizard::cancelRun() {
  if (!running()) return;
  worker_->cancelled.store(true);
  runLabel_->setText(runLabel_->text() +
                     QStringLiteral("\nCancelling after this step: nothing will be saved."));
}

void IdentificationWizard::emergencyStop() { cancelRun(); }

void IdentificationWizard::reject() {
  if (running()) {
    cancelRun();
    return;
  }
  QWizard::reject();
}

}  // namespace rigbench::app
