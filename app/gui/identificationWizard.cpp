#include "app/gui/identificationWizard.h"

#include <atomic>
#include <cmath>
#include <mutex>
#include <utility>

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTabWidget>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>
#include <QWizardPage>

#include "widgets/identificationPlots.h"
#include "widgets/nonModalDialogs.h"

namespace rigbench::app {

namespace {

QString q(const std::string& s) { return QString::fromStdString(s); }

QLabel* wrapped(const QString& text = {}) {
  auto* label = new QLabel(text);
  label->setWordWrap(true);
  label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  return label;
}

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

class IdentificationSettingsPage : public QWizardPage {
 public:
  explicit IdentificationSettingsPage(IdentificationWizard* w) : wizard_(w) {
    setTitle(QStringLiteral("Identification: what to measure"));
    auto* form = new QFormLayout;
    w->actuator_ = new QCheckBox(QStringLiteral("Actuator ARX model (A3)"));
    w->actuator_->setChecked(true);
    form->addRow(w->actuator_);
    w->prbsAmplitude_ = numberBox(0.001, 0.2, 0.02, 3, QStringLiteral(" A"));
    form->addRow(QStringLiteral("PRBS level on the valve current"), w->prbsAmplitude_);
    w->prbsDuration_ = numberBox(0.2, 20.0, 2.0, 1, QStringLiteral(" s"));
    form->addRow(QStringLiteral("PRBS record"), w->prbsDuration_);
    w->forceLoop_ = new QCheckBox(QStringLiteral("Force loop, proportional (A4)"));
    w->forceLoop_->setChecked(true);
    form->addRow(w->forceLoop_);
    w->forcePeak_ = numberBox(1.0, 1000.0, 120.0, 0, QStringLiteral(" N"));
    form->addRow(QStringLiteral("Multisine peak on the force command"), w->forcePeak_);
    w->forceRealisations_ = new QSpinBox;
    w->forceRealisations_->setRange(1, 32);
    w->forceRealisations_->setValue(4);
    form->addRow(QStringLiteral("Force multisine realisations"), w->forceRealisations_);
    w->joint_ = new QCheckBox(QStringLiteral("Joint under PD (J11)"));
    w->joint_->setChecked(true);
    form->addRow(w->joint_);
    w->jointPeak_ = numberBox(0.005, 0.3, 0.05, 3, QStringLiteral(" rad"));
    form->addRow(QStringLiteral("Multisine peak on the angle"), w->jointPeak_);
    w->jointRealisations_ = new QSpinBox;
    w->jointRealisations_->setRange(1, 32);
    w->jointRealisations_->setValue(6);
    form->addRow(QStringLiteral("Joint multisine realisations"), w->jointRealisations_);
    auto* layout = new QVBoxLayout(this);
    // The page's description, wrapped (a wizard's subtitle is clipped at one line).
    layout->addWidget(wrapped(QStringLiteral(
        "Actuator: piston locked at mid-stroke, a low-amplitude PRBS on the valve current at the "
        "plant rate and an ARX fit with order selection (the thesis found a tenth-order model "
        "with two delays, eq. 2.14). Force loop and joint: multisine excitation, the H1 frequency "
        "response with coherence (Welch averaging).")));
    layout->addLayout(form);
    auto* where = wrapped();
    where->setText(QStringLiteral("Backend: %1, rig '%2'.")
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
  IdentificationWizard* wizard_;
};

class IdentificationRunPage : public QWizardPage {
 public:
  explicit IdentificationRunPage(IdentificationWizard* w) : wizard_(w) {
    setTitle(QStringLiteral("Identification: measuring"));
    auto* layout = new QVBoxLayout(this);
    busy_ = new QProgressBar;
    busy_->setRange(0, 0);
    layout->addWidget(busy_);
    w->runLabel_ = wrapped();
    layout->addWidget(w->runLabel_);
    layout->addStretch(1);
  }
  bool isComplete() const override {
    return !wizard_->running() && wizard_->outcome_ && wizard_->outcome_->completed;
  }
  void changed() {
    busy_->setRange(0, wizard_->running() ? 0 : 1);
    busy_->setValue(wizard_->running() ? 0 : 1);
    emit completeChanged();
  }

 private:
  IdentificationWizard* wizard_;
  QProgressBar* busy_ = nullptr;
};

class IdentificationResultPage : public QWizardPage {
 public:
  explicit IdentificationResultPage(IdentificationWizard* w) : wizard_(w) {
    setTitle(QStringLiteral("Identification: result"));
    auto* layout = new QVBoxLayout(this);
    w->tabs_ = new QTabWidget;
    layout->addWidget(w->tabs_, 1);
    auto* row = new QHBoxLayout;
    row->addWidget(new QLabel(QStringLiteral("Name")));
    w->name_ = new QLineEdit;
    w->name_->setPlaceholderText(QStringLiteral("identification <date>"));
    row->addWidget(w->name_, 1);
    w->save_ = new QPushButton(QStringLiteral("Save as parameter set"));
    row->addWidget(w->save_);
    w->export_ = new QPushButton(QStringLiteral("Export CSV and JSON..."));
    row->addWidget(w->export_);
    layout->addLayout(row);
    w->saveLabel_ = wrapped();
    layout->addWidget(w->saveLabel_);
    connect(w->save_, &QPushButton::clicked, w, [w] { w->save(); });
    connect(w->export_, &QPushButton::clicked, w, [w] {
      widgets::askFile(w, true, QStringLiteral("Export the responses (CSV)"),
                       QStringLiteral("identification.csv"), QStringLiteral("CSV (*.csv)"),
                       [w](const QString& path) {
                         const QFileInfo info(path);
                         w->exportTo(path, info.path() + QLatin1Char('/') +
                                               info.completeBaseName() +
                                               QStringLiteral("_arx.json"));
                       });
    });
  }
  void initializePage() override { wizard_->showResult(); }

 private:
  IdentificationWizard* wizard_;
};

IdentificationWizard::IdentificationWizard(WizardRig rig, QWidget* parent)
    : QWizard(parent), rig_(std::move(rig)) {
  setWindowTitle(QStringLiteral("Identification"));
  setWindowModality(Qt::NonModal);
  setModal(false);
  setPage(SettingsPageId, new IdentificationSettingsPage(this));
  setPage(RunPageId, new IdentificationRunPage(this));
  setPage(ResultPageId, new IdentificationResultPage(this));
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
    *summary = wrapped();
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

  poll_ = new QTimer(this);
  poll_->setInterval(200);
  connect(poll_, &QTimer::timeout, this, [this] {
    if (!running()) return;
    std::lock_guard<std::mutex> lock(worker_->mutex);
    runLabel_->setText(q(worker_->step) + QStringLiteral("..."));
  });
}

IdentificationWizard::~IdentificationWizard() {
  if (thread_ != nullptr) {
    worker_->cancelled.store(true);
    thread_->wait();
    delete thread_;
  }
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

QString IdentificationWizard::runMessage() const { return runLabel_->text(); }
QString IdentificationWizard::saveText() const { return saveLabel_->text(); }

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
  thread_ = QThread::create([worker, rig, s] {
    worker->outcome = runIdentificationWizard(
        rig, s,
        [worker](const std::string& step) {
          std::lock_guard<std::mutex> lock(worker->mutex);
          worker->step = step;
        },
        [worker] { return worker->cancelled.load(); });
  });
  connect(thread_, &QThread::finished, this, [this] { runEnded(); });
  runLabel_->setStyleSheet(QString());
  runLabel_->setText(QStringLiteral("Starting on %1...").arg(q(rig_.backend)));
  thread_->start();
  poll_->start();
  static_cast<IdentificationRunPage*>(page(RunPageId))->changed();
  return true;
}

void IdentificationWizard::runEnded() {
  poll_->stop();
  thread_->wait();
  delete thread_;
  thread_ = nullptr;
  outcome_ = std::move(worker_->outcome);
  worker_.reset();
  if (outcome_->completed) {
    runLabel_->setStyleSheet(QString());
    runLabel_->setText(QStringLiteral("Done. Next shows the responses."));
  } else {
    runLabel_->setStyleSheet(QStringLiteral("color: #b00000; font-weight: bold"));
    runLabel_->setText(QStringLiteral("Nothing was identified or saved: %1\nGo Back to change the "
                                      "settings and run again.")
                           .arg(q(outcome_->error)));
  }
  static_cast<IdentificationRunPage*>(page(RunPageId))->changed();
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
  save_->setEnabled(savedId_ == 0);
  export_->setEnabled(true);
  if (savedId_ == 0) saveLabel_->setText(QStringLiteral("Not saved yet."));
}

bool IdentificationWizard::save() {
  if (!outcome_ || savedId_ != 0) return false;
  try {
    savedId_ = saveIdentifiedModels(rig_, settings(), *outcome_, name_->text().toStdString());
    saveLabel_->setStyleSheet(QString());
    saveLabel_->setText(QStringLiteral("Saved as parameter set %1 (model) for rig '%2'.")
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

bool IdentificationWizard::exportTo(const QString& csvPath, const QString& jsonPath) {
  if (!outcome_ || !outcome_->completed) {
    saveLabel_->setText(QStringLiteral("Nothing to export: nothing was identified."));
    return false;
  }
  try {
    exportResponsesCsv(*outcome_, csvPath.toStdString());
    exportArxJson(*outcome_, jsonPath.toStdString());
    saveLabel_->setStyleSheet(QString());
    saveLabel_->setText(QStringLiteral("Wrote %1 and %2.").arg(csvPath, jsonPath));
    return true;
  } catch (const std::exception& e) {
    saveLabel_->setStyleSheet(QStringLiteral("color: #b00000"));
    saveLabel_->setText(q(e.what()));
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
