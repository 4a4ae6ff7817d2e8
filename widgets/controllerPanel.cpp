#include "widgets/controllerPanel.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QLabel>
#include <QMessageBox>
#include <QStackedWidget>
#include <QVBoxLayout>

#include "core/lti/transferFunction.h"
#include "widgets/nonModalDialogs.h"
#include "widgets/plotStyle.h"
#include "widgets/readableSpinBox.h"

namespace rigbench::widgets {

namespace {

using detail::toQString;

std::string number(double v, int precision = 4) {
  if (std::isinf(v)) return v > 0 ? "infinite" : "-infinite";
  if (std::isnan(v)) return "none";
  std::ostringstream out;
  out.precision(precision);
  out << v;
  return out.str();
}

/// A spin box showing 4 significant digits and keeping the full value (ReadableSpinBox).
QDoubleSpinBox* makeSpin(double min, double max, double value, const QString& unit) {
  auto* s = new ReadableSpinBox;
  s->setRange(min, max);
  s->setValue(value);
  s->setSuffix(unit.isEmpty() ? unit : QLatin1Char(' ') + unit);
  s->setKeyboardTracking(false);
  return s;
}

/// The loop L = C G of the selected controller with estimate I^ and true inertia I.
lti::TransferFunction loopFor(const ControllerDesignParameters& p, const PdGains& pd,
                              const PidGains& pid) {
  switch (p.controller) {
    case ControllerKind::Pd:
      return pdLoop(pd, p.inertiaEstimate, p.inertia);
    case ControllerKind::RobustPid:
      return pidLoop(pid, p.inertiaEstimate, p.inertia);
    case ControllerKind::HInfLead:
    default:
      return lti::series(designHInfLead(HInfLeadSpec{p.omegaA}, p.inertiaEstimate).controller,
                         jointPlant(p.inertia));
  }
}

const char* designName(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::Pd:
      return "PD";
    case ControllerKind::RobustPid:
      return "Robust PID";
    case ControllerKind::HInfLead:
    default:
      return "H-inf lead";
  }
}

void fillLaw(const ControllerDesignParameters& p, const PdGains& pd, const PidGains& pid,
             hw::Experiment* e) {
  JointControlLawConfig& law = e->law;
  const double ts = 1.0 / e->loop.rateHz;
  law.controller = p.controller;
  law.pd.gains = pd;
  law.pd.inertiaEstimate = p.inertiaEstimate;
  law.pd.feedforward = p.feedforward;
  law.pid.gains = pid;
  law.pid.inertiaEstimate = p.inertiaEstimate;
  law.pid.feedforward = p.feedforward;
  law.pid.sampleTime = ts;
  law.hinf.spec = HInfLeadSpec{p.omegaA};
  law.hinf.inertiaEstimate = p.inertiaEstimate;
  law.hinf.feedforward = p.feedforward;
  law.hinf.sampleTime = ts;
  law.velocity.sampleTime = ts;
  law.allocation = p.allocation;
  law.preloadN = p.preloadN;
  law.variableBandwidthFaN = p.variableBandwidthFaN;
  law.contactRegulation = p.contactRegulation;
  law.contactTorque = p.contactTorque;
  e->forceLoop = p.forceLoop;
}

}  // namespace

ControllerPanel::ControllerPanel(QWidget* parent) : QWidget(parent) {
  const ControllerDesignParameters d;
  auto* top = new QVBoxLayout(this);

  controller_ = new QComboBox;
  controller_->addItem(QStringLiteral("PD computed torque"));
  controller_->addItem(QStringLiteral("Robust PID"));
  controller_->addItem(QStringLiteral("H-infinity lead"));
  auto* kindForm = new QFormLayout;
  kindForm->addRow(QStringLiteral("Controller"), controller_);
  top->addLayout(kindForm);

  pages_ = new QStackedWidget;
  {
    auto* page = new QWidget;
    auto* f = new QFormLayout(page);
    pdOmegaN_ = makeSpin(-1e4, 1e4, d.pdOmegaN, QStringLiteral("rad/s"));
    pdZeta_ = makeSpin(-100, 100, d.pdZeta, QString());
    f->addRow(QStringLiteral("\u03c9n (error dynamics)"), pdOmegaN_);
    f->addRow(QStringLiteral("\u03b6"), pdZeta_);
    pages_->addWidget(page);
  }
  {
    auto* page = new QWidget;
    auto* f = new QFormLayout(page);
    pidOmegaN_ = makeSpin(-1e4, 1e4, d.pidInnerOmegaN, QStringLiteral("rad/s"));
    pidZeta_ = makeSpin(-100, 100, d.pidInnerZeta, QString());
    pidPoleReal_ = makeSpin(-1e4, 1e4, d.pidPoleReal, QStringLiteral("rad/s"));
    pidPoleImag_ = makeSpin(-1e4, 1e4, d.pidPoleImag, QStringLiteral("rad/s"));
    pidPole3_ = makeSpin(-1e4, 1e4, d.pidPole3, QStringLiteral("rad/s"));
    f->addRow(QStringLiteral("Inner \u03c9n"), pidOmegaN_);
    f->addRow(QStringLiteral("Inner \u03b6"), pidZeta_);
    f->addRow(QStringLiteral("Poles p1,2 real"), pidPoleReal_);
    f->addRow(QStringLiteral("Poles p1,2 \u00b1imag"), pidPoleImag_);
    f->addRow(QStringLiteral("Pole p3"), pidPole3_);
    pages_->addWidget(page);
  }
  {
    auto* page = new QWidget;
    auto* f = new QFormLayout(page);
    omegaA_ = makeSpin(-1e4, 1e4, d.omegaA, QStringLiteral("rad/s"));
    f->addRow(QStringLiteral("\u03c9a (weighting corner)"), omegaA_);
    pages_->addWidget(page);
  }
  top->addWidget(pages_);
  // Only the shown page takes room (a stacked widget is as tall as its tallest page otherwise).
  const auto fitPage = [this](int shown) {
    for (int i = 0; i < pages_->count(); ++i) {
      pages_->widget(i)->setSizePolicy(QSizePolicy::Preferred,
                                       i == shown ? QSizePolicy::Maximum : QSizePolicy::Ignored);
    }
    pages_->adjustSize();
  };
  fitPage(0);
  connect(pages_, &QStackedWidget::currentChanged, this, fitPage);

  summary_ = new QLabel;
  summary_->setWordWrap(true);
  summary_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  summary_->setFrameShape(QFrame::StyledPanel);
  summary_->setMinimumWidth(260);
  top->addWidget(summary_);
  designCheck_ = new QLabel(QStringLiteral("Design check: \u2014"));
  designCheck_->setObjectName(QStringLiteral("designCheck"));
  designCheck_->setWordWrap(true);
  designCheck_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  designCheck_->setFrameShape(QFrame::StyledPanel);
  designCheck_->setMinimumWidth(260);
  top->addWidget(designCheck_);
  override_ = new QCheckBox(QStringLiteral("Override the design check (recorded with the run)"));
  override_->setObjectName(QStringLiteral("overrideDesignCheck"));
  override_->setToolTip(
      QStringLiteral("Arm a design whose sampled loop is unstable or whose crossover is beyond "
                     "what the loop rate supports. Asks first; the run records the override."));
  top->addWidget(override_);
  // Ticking asks first; the box stays clear until the operator says yes. Clearing never asks.
  connect(override_, &QCheckBox::clicked, this, [this](bool checked) {
    if (!checked) {
      setOverrideDesignCheck(false);
      return;
    }
    override_->setChecked(false);
    const QString question =
        QStringLiteral(
            "Override the design check? A design that fails it can be unstable at the loop rate "
            "or drive the actuators into saturation. The override is recorded with every "
            "run.\n\n") +
        designCheck_->text();
    if (overrideQuestion_) {
      setOverrideDesignCheck(overrideQuestion_(question));
      return;
    }
    QMessageBox* box = showMessage(this, QMessageBox::Warning,
                                   QStringLiteral("Override the design check"), question);
    box->setStandardButtons(QMessageBox::Yes | QMessageBox::No);
    box->setDefaultButton(QMessageBox::No);
    connect(box, &QMessageBox::finished, this,
            [this](int answer) { setOverrideDesignCheck(answer == QMessageBox::Yes); });
  });

  auto* common = new QGroupBox(QStringLiteral("Plant, allocation and force loops"));
  auto* cf = new QFormLayout(common);
  inertiaEstimate_ = makeSpin(-100, 100, d.inertiaEstimate, QStringLiteral("kg m\u00b2"));
  inertia_ = makeSpin(-100, 100, d.inertia, QStringLiteral("kg m\u00b2"));
  feedforward_ = new QCheckBox(QStringLiteral("feed \u03b3des'' forward"));
  feedforward_->setChecked(d.feedforward);
  allocation_ = new QComboBox;
  allocation_->addItem(QStringLiteral("minimum 2-norm"));
  allocation_->addItem(QStringLiteral("minimum \u221e-norm"));
  preload_ = makeSpin(-2000, 2000, d.preloadN, QStringLiteral("N"));
  fa_ = makeSpin(-2000, 2000, d.variableBandwidthFaN, QStringLiteral("N"));
  contact_ = new QCheckBox(QStringLiteral("force regulation after contact"));
  contactTorque_ = makeSpin(-100, 100, d.contactTorque, QStringLiteral("N m"));
  forceLoop_ = new QComboBox;
  for (const char* name : hw::kForceLoopNames) forceLoop_->addItem(QString::fromLatin1(name));
  forceLoop_->setCurrentText(toQString(d.forceLoop));
  cf->addRow(QStringLiteral("Inertia estimate I^"), inertiaEstimate_);
  cf->addRow(QStringLiteral("True inertia I (margins)"), inertia_);
  cf->addRow(QStringLiteral("Feedforward"), feedforward_);
  cf->addRow(QStringLiteral("Allocation"), allocation_);
  cf->addRow(QStringLiteral("Pre-load F_pl"), preload_);
  cf->addRow(QStringLiteral("Variable bandwidth F_a"), fa_);
  cf->addRow(QStringLiteral("Contact"), contact_);
  cf->addRow(QStringLiteral("Contact torque"), contactTorque_);
  cf->addRow(QStringLiteral("Force loop (K_f / lead-lag)"), forceLoop_);
  top->addWidget(common);
  top->addStretch(1);

  pdOmegaN_->setObjectName(QStringLiteral("pdOmegaN"));
  pdZeta_->setObjectName(QStringLiteral("pdZeta"));
  pidOmegaN_->setObjectName(QStringLiteral("pidInnerOmegaN"));
  pidZeta_->setObjectName(QStringLiteral("pidInnerZeta"));
  pidPoleReal_->setObjectName(QStringLiteral("pidPoleReal"));
  pidPoleImag_->setObjectName(QStringLiteral("pidPoleImag"));
  pidPole3_->setObjectName(QStringLiteral("pidPole3"));
  omegaA_->setObjectName(QStringLiteral("omegaA"));
  inertiaEstimate_->setObjectName(QStringLiteral("inertiaEstimate"));
  inertia_->setObjectName(QStringLiteral("inertia"));
  preload_->setObjectName(QStringLiteral("preloadN"));
  fa_->setObjectName(QStringLiteral("variableBandwidthFaN"));
  contactTorque_->setObjectName(QStringLiteral("contactTorque"));

  const auto changed = [this] { recompute(); };
  connect(controller_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this](int i) {
    pages_->setCurrentIndex(i);
    recompute();
  });
  for (QDoubleSpinBox* s :
       {pdOmegaN_, pdZeta_, pidOmegaN_, pidZeta_, pidPoleReal_, pidPoleImag_, pidPole3_, omegaA_,
        inertiaEstimate_, inertia_, preload_, fa_, contactTorque_}) {
    connect(s, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, changed);
  }
  for (QCheckBox* c : {feedforward_, contact_}) connect(c, &QCheckBox::toggled, this, changed);
  for (QComboBox* c : {allocation_, forceLoop_}) {
    connect(c, QOverload<int>::of(&QComboBox::currentIndexChanged), this, changed);
  }
  recompute();
}

ControllerPanel::~ControllerPanel() = default;

void ControllerPanel::setParameters(const ControllerDesignParameters& p) {
  updating_ = true;
  controller_->setCurrentIndex(static_cast<int>(p.controller));
  pages_->setCurrentIndex(static_cast<int>(p.controller));
  pdOmegaN_->setValue(p.pdOmegaN);
  pdZeta_->setValue(p.pdZeta);
  pidOmegaN_->setValue(p.pidInnerOmegaN);
  pidZeta_->setValue(p.pidInnerZeta);
  pidPoleReal_->setValue(p.pidPoleReal);
  pidPoleImag_->setValue(p.pidPoleImag);
  pidPole3_->setValue(p.pidPole3);
  omegaA_->setValue(p.omegaA);
  inertiaEstimate_->setValue(p.inertiaEstimate);
  inertia_->setValue(p.inertia);
  feedforward_->setChecked(p.feedforward);
  allocation_->setCurrentIndex(static_cast<int>(p.allocation));
  preload_->setValue(p.preloadN);
  fa_->setValue(p.variableBandwidthFaN);
  contact_->setChecked(p.contactRegulation);
  contactTorque_->setValue(p.contactTorque);
  forceLoop_->setCurrentText(toQString(p.forceLoop));
  updating_ = false;
  recompute();
}

ControllerDesignParameters ControllerPanel::parameters() const {
  ControllerDesignParameters p;
  p.controller = static_cast<ControllerKind>(controller_->currentIndex());
  p.pdOmegaN = pdOmegaN_->value();
  p.pdZeta = pdZeta_->value();
  p.pidInnerOmegaN = pidOmegaN_->value();
  p.pidInnerZeta = pidZeta_->value();
  p.pidPoleReal = pidPoleReal_->value();
  p.pidPoleImag = pidPoleImag_->value();
  p.pidPole3 = pidPole3_->value();
  p.omegaA = omegaA_->value();
  p.inertiaEstimate = inertiaEstimate_->value();
  p.inertia = inertia_->value();
  p.feedforward = feedforward_->isChecked();
  p.allocation = static_cast<AllocationKind>(allocation_->currentIndex());
  p.preloadN = preload_->value();
  p.variableBandwidthFaN = fa_->value();
  p.contactRegulation = contact_->isChecked();
  p.contactTorque = contactTorque_->value();
  p.forceLoop = forceLoop_->currentText().toStdString();
  return p;
}

bool ControllerPanel::isValid(std::string* error) const {
  if (!valid_ && error) *error = error_;
  return valid_;
}

FirstOrderSection ControllerPanel::hInfLeadSection(double sampleTime) const {
  return hInfLeadTustin(HInfLeadSpec{omegaA_->value()}, inertiaEstimate_->value(), sampleTime);
}

DesignCurve ControllerPanel::designCurve() const {
  if (!valid_) throw std::logic_error("ControllerPanel.designCurve: invalid design: " + error_);
  const ControllerDesignParameters p = parameters();
  return {designName(p.controller), loopFor(p, pd_, pid_.gains), jointPlant(p.inertia)};
}

void ControllerPanel::applyTo(hw::Experiment* experiment) const {
  if (!valid_) throw std::invalid_argument(error_);
  fillLaw(parameters(), pd_, pid_.gains, experiment);
  experiment->overrideDesignCheck = overrideSet_;
}

void ControllerPanel::setDesignCheck(const QString& text, bool ok) {
  designCheckOk_ = ok;
  designCheck_->setText(text);
  designCheck_->setStyleSheet(ok ? QString() : QStringLiteral("QLabel { color: #b00000; }"));
}

QString ControllerPanel::designCheckText() const { return designCheck_->text(); }

bool ControllerPanel::overrideDesignCheck() const { return overrideSet_; }

void ControllerPanel::setOverrideDesignCheck(bool on) {
  const bool changed = on != overrideSet_;
  overrideSet_ = on;
  override_->setChecked(on);
  // Red while set: a deliberate decision the operator must not forget.
  override_->setStyleSheet(on ? QStringLiteral("QCheckBox { color: white; background: #d00000; "
                                               "font-weight: bold; }")
                              : QString());
  if (changed) emit designChanged();
}

void ControllerPanel::setOverrideQuestion(std::function<bool(const QString&)> ask) {
  overrideQuestion_ = std::move(ask);
}

std::string ControllerPanel::summaryText() const {
  if (!valid_) return "Invalid design: " + error_;
  const ControllerDesignParameters p = parameters();
  std::ostringstream out;
  switch (p.controller) {
    case ControllerKind::Pd:
      out << "Kp = " << number(pd_.kp) << " 1/s\u00b2, Kd = " << number(pd_.kd) << " 1/s";
      break;
    case ControllerKind::RobustPid:
      out << "Kp~ = " << number(pid_.gains.kp) << " 1/s\u00b2, Kd~ = " << number(pid_.gains.kd)
          << " 1/s, Ki~ = " << number(pid_.gains.ki) << " 1/s\u00b3 (K1 " << number(pid_.k1)
          << ", K2 " << number(pid_.k2) << ", K3 " << number(pid_.k3) << ")";
      break;
    case ControllerKind::HInfLead:
    default: {
      const FirstOrderSection c = hInfLeadSection(1e-3);
      out << "C(z) at 1 kHz: b0 = " << number(c.b0, 6) << ", b1 = " << number(c.b1, 6)
          << " N m/rad, a1 = " << number(c.a1, 6);
      break;
    }
  }
  out << "\nPhase margin " << number(margins_.phaseMarginDeg, 6) << " deg at "
      << number(margins_.gainCrossoverRadPerS) << " rad/s; gain margin ";
  if (std::isinf(margins_.gainMargin)) {
    out << "infinite";
  } else {
    out << number(margins_.gainMarginDb) << " dB at " << number(margins_.phaseCrossoverRadPerS)
        << " rad/s";
    if (margins_.gainMarginIsLower) out << " (lower margin: the loop gain may fall that far)";
  }
  return out.str();
}

QDoubleSpinBox* ControllerPanel::fieldNamed(const std::string& field) const {
  const ControllerKind kind = static_cast<ControllerKind>(controller_->currentIndex());
  const auto starts = [&field](const char* prefix) { return field.rfind(prefix, 0) == 0; };
  if (field == "omegaN" || field == "zeta") {
    // designPd: the PD's own error dynamics, or the robust PID's inner loop.
    if (kind == ControllerKind::Pd) return field == "omegaN" ? pdOmegaN_ : pdZeta_;
    if (kind == ControllerKind::RobustPid) return field == "omegaN" ? pidOmegaN_ : pidZeta_;
    return nullptr;
  }
  if (starts("robustPoles[0].imag")) return pidPoleImag_;
  if (starts("robustPoles[0]") || starts("robustPoles[1]")) return pidPoleReal_;
  if (starts("robustPoles[2]")) return pidPole3_;
  const std::vector<std::pair<const char*, QDoubleSpinBox*>> plain = {
      {"omegaA", omegaA_},           {"inertiaEstimate", inertiaEstimate_},
      {"inertia", inertia_},         {"preloadN", preload_},
      {"variableBandwidthFaN", fa_}, {"contactTorque", contactTorque_}};
  for (const auto& [name, spin] : plain) {
    if (field == name) return spin;
  }
  return nullptr;
}

void ControllerPanel::translateError() {
  // The core's messages read "<where>.<field> = <value>: <rule>", nested for a configuration
  // inside another ("JointControlLawConfig.pd = 0: PdComputedTorqueConfig.inertiaEstimate =
  // 0: ..."), "; "-separated. The operator gets each innermost violation once, named as the
  // panel labels the field, with its unit: "Pole p3 = 1 rad/s: every robust pole must be ...".
  static const std::regex violation(R"(([A-Za-z][\w ()]*?)\.([\w\[\]\.]+) = ([^:;]*): )");
  std::vector<std::string> texts;
  std::vector<QDoubleSpinBox*> bad;
  const std::string& core = coreError_;
  auto it = std::sregex_iterator(core.begin(), core.end(), violation);
  for (; it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    const std::size_t ruleStart = static_cast<std::size_t>(m.position(0) + m.length(0));
    const std::size_t ruleEnd = std::min(core.find("; ", ruleStart), core.size());
    const std::string rule = core.substr(ruleStart, ruleEnd - ruleStart);
    std::smatch nested;
    if (std::regex_search(rule, nested, violation, std::regex_constants::match_continuous)) {
      continue;  // not innermost: the nested violation is the next match
    }
    std::string text;
    if (QDoubleSpinBox* spin = fieldNamed(m[2].str())) {
      const auto* form = qobject_cast<QFormLayout*>(spin->parentWidget()->layout());
      const auto* label = form ? qobject_cast<QLabel*>(form->labelForField(spin)) : nullptr;
      const std::string name =
          label ? label->text().toStdString() : spin->objectName().toStdString();
      // Appended in place (one string, no temporaries:
      // performance-inefficient-string-concatenation).
      text = name;
      text.append(" = ").append(m[3].str()).append(spin->suffix().toStdString()).append(": ");
      text.append(rule);
      if (std::find(bad.begin(), bad.end(), spin) == bad.end()) bad.push_back(spin);
    } else {
      text = m[1].str();
      text.append(".").append(m[2].str()).append(" = ").append(m[3].str()).append(": ");
      text.append(rule);
    }
    if (std::find(texts.begin(), texts.end(), text) == texts.end()) texts.push_back(text);
  }
  error_.clear();
  for (const std::string& t : texts) error_ += (error_.empty() ? "" : "; ") + t;
  if (error_.empty()) error_ = core;  // not a validator message: as it is

  for (QDoubleSpinBox* spin : findChildren<QDoubleSpinBox*>()) {
    const bool marked = std::find(bad.begin(), bad.end(), spin) != bad.end();
    spin->setStyleSheet(marked ? QStringLiteral("QDoubleSpinBox { background: #ffd0d0; }")
                               : QString());
    spin->setToolTip(marked ? toQString(error_) : QString());
  }
}

QStringList ControllerPanel::invalidFields() const {
  QStringList fields;
  for (const QDoubleSpinBox* s : findChildren<QDoubleSpinBox*>()) {
    if (!s->styleSheet().isEmpty()) fields << s->objectName();
  }
  fields.sort();
  return fields;
}

QVariantMap ControllerPanel::saveState() const {
  const ControllerDesignParameters p = parameters();
  QVariantMap m;
  m[QStringLiteral("controller")] = static_cast<int>(p.controller);
  m[QStringLiteral("pdOmegaN")] = p.pdOmegaN;
  m[QStringLiteral("pdZeta")] = p.pdZeta;
  m[QStringLiteral("pidInnerOmegaN")] = p.pidInnerOmegaN;
  m[QStringLiteral("pidInnerZeta")] = p.pidInnerZeta;
  m[QStringLiteral("pidPoleReal")] = p.pidPoleReal;
  m[QStringLiteral("pidPoleImag")] = p.pidPoleImag;
  m[QStringLiteral("pidPole3")] = p.pidPole3;
  m[QStringLiteral("omegaA")] = p.omegaA;
  m[QStringLiteral("inertiaEstimate")] = p.inertiaEstimate;
  m[QStringLiteral("inertia")] = p.inertia;
  m[QStringLiteral("feedforward")] = p.feedforward;
  m[QStringLiteral("allocation")] = static_cast<int>(p.allocation);
  m[QStringLiteral("preloadN")] = p.preloadN;
  m[QStringLiteral("variableBandwidthFaN")] = p.variableBandwidthFaN;
  m[QStringLiteral("contactRegulation")] = p.contactRegulation;
  m[QStringLiteral("contactTorque")] = p.contactTorque;
  m[QStringLiteral("forceLoop")] = toQString(p.forceLoop);
  return m;
}

void ControllerPanel::restoreState(const QVariantMap& m) {
  ControllerDesignParameters p = parameters();
  const auto num = [&m](const char* key, double* v) {
    const auto it = m.find(QString::fromLatin1(key));
    if (it != m.end() && it->canConvert<double>()) *v = it->toDouble();
  };
  const auto flag = [&m](const char* key, bool* v) {
    const auto it = m.find(QString::fromLatin1(key));
    if (it != m.end()) *v = it->toBool();
  };
  const auto kind = m.value(QStringLiteral("controller"), static_cast<int>(p.controller)).toInt();
  if (kind >= 0 && kind <= 2) p.controller = static_cast<ControllerKind>(kind);
  const auto alloc = m.value(QStringLiteral("allocation"), static_cast<int>(p.allocation)).toInt();
  if (alloc >= 0 && alloc <= 1) p.allocation = static_cast<AllocationKind>(alloc);
  num("pdOmegaN", &p.pdOmegaN);
  num("pdZeta", &p.pdZeta);
  num("pidInnerOmegaN", &p.pidInnerOmegaN);
  num("pidInnerZeta", &p.pidInnerZeta);
  num("pidPoleReal", &p.pidPoleReal);
  num("pidPoleImag", &p.pidPoleImag);
  num("pidPole3", &p.pidPole3);
  num("omegaA", &p.omegaA);
  num("inertiaEstimate", &p.inertiaEstimate);
  num("inertia", &p.inertia);
  num("preloadN", &p.preloadN);
  num("variableBandwidthFaN", &p.variableBandwidthFaN);
  num("contactTorque", &p.contactTorque);
  flag("feedforward", &p.feedforward);
  flag("contactRegulation", &p.contactRegulation);
  if (m.contains(QStringLiteral("forceLoop"))) {
    p.forceLoop = m.value(QStringLiteral("forceLoop")).toString().toStdString();
  }
  setParameters(p);
}

void ControllerPanel::recompute() {
  if (updating_) return;
  const ControllerDesignParameters p = parameters();
  valid_ = false;
  try {
    switch (p.controller) {
      case ControllerKind::Pd:
        pd_ = designPd(p.pdOmegaN, p.pdZeta);
        break;
      case ControllerKind::RobustPid: {
        RobustPidSpec spec;
        spec.inner = designPd(p.pidInnerOmegaN, p.pidInnerZeta);
        spec.robustPoles = {std::complex<double>(p.pidPoleReal, p.pidPoleImag),
                            std::complex<double>(p.pidPoleReal, -p.pidPoleImag),
                            std::complex<double>(p.pidPole3, 0.0)};
        pid_ = designRobustPid(spec);
        break;
      }
      case ControllerKind::HInfLead:
        designHInfLead(HInfLeadSpec{p.omegaA}, p.inertiaEstimate);
        break;
    }
    hw::Experiment probe;
    fillLaw(p, pd_, pid_.gains, &probe);
    std::string error;
    if (!probe.law.isValid(&error)) throw std::invalid_argument(error);
    margins_ = lti::margins(loopFor(p, pd_, pid_.gains));
    valid_ = true;
    coreError_.clear();
  } catch (const std::exception& e) {
    coreError_ = e.what();
  }
  translateError();
  summary_->setText(toQString(summaryText()));
  summary_->setStyleSheet(valid_ ? QString() : QStringLiteral("QLabel { color: #b00000; }"));
  emit designChanged();
}

}  // namespace rigbench::widgets
