#include "widgets/trajectoryDesigner.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFile>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QStackedWidget>
#include <QTableView>
#include <QUndoStack>
#include <QVBoxLayout>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_marker.h>
#include <qwt_scale_map.h>
#include <qwt_symbol.h>

#include "core/allocation/forceAllocation.h"
#include "core/kinematics/jointKinematics.h"
#include "widgets/plotStyle.h"
#include "widgets/viaPointModel.h"

namespace rigbench::widgets {

namespace {

using detail::toQString;

constexpr int kKindCount = 6;
const char* kKindLabels[kKindCount] = {
    "Standard (Fig. 5.15)", "Via points (LSPB)", "Step", "Sinusoid", "Chirp", "PRBS"};

/// One numeric parameter of a kind, bound to a field of TrajectorySpec.
struct Field {
  hw::TrajectoryKind kind;
  const char* key;  // JSON key and spec field
  const char* label;
  const char* unit;
  double min, max;
  int decimals;
  std::function<double&(hw::TrajectorySpec&)> ref;
};

const std::vector<Field>& numericFields() {
  using K = hw::TrajectoryKind;
  using S = hw::TrajectorySpec;
  static const std::vector<Field> fields = {
      {K::ViaPoints, "acceleration", "Blend acceleration", "rad/s\u00b2", -1e4, 1e4, 3,
       [](S& s) -> double& { return s.acceleration; }},
      {K::Step, "stepTime", "Step time", "s", -1e3, 1e3, 3,
       [](S& s) -> double& { return s.stepTime; }},
      {K::Step, "from", "From", "rad", -10, 10, 4, [](S& s) -> double& { return s.from; }},
      {K::Step, "to", "To", "rad", -10, 10, 4, [](S& s) -> double& { return s.to; }},
      {K::Sinusoid, "offset", "Offset", "rad", -10, 10, 4,
       [](S& s) -> double& { return s.offset; }},
      {K::Sinusoid, "amplitude", "Amplitude", "rad", -10, 10, 4,
       [](S& s) -> double& { return s.amplitude; }},
      {K::Sinusoid, "frequencyHz", "Frequency", "Hz", -1e3, 1e3, 3,
       [](S& s) -> double& { return s.frequencyHz; }},
      {K::Sinusoid, "phase", "Phase", "rad", -10, 10, 4, [](S& s) -> double& { return s.phase; }},
      {K::Chirp, "offset", "Offset", "rad", -10, 10, 4, [](S& s) -> double& { return s.offset; }},
      {K::Chirp, "amplitude", "Amplitude", "rad", -10, 10, 4,
       [](S& s) -> double& { return s.amplitude; }},
      {K::Chirp, "f0Hz", "Start frequency f0", "Hz", -1e3, 1e3, 3,
       [](S& s) -> double& { return s.f0Hz; }},
      {K::Chirp, "f1Hz", "End frequency f1", "Hz", -1e3, 1e3, 3,
       [](S& s) -> double& { return s.f1Hz; }},
      {K::Prbs, "offset", "Offset", "rad", -10, 10, 4, [](S& s) -> double& { return s.offset; }},
      {K::Prbs, "amplitude", "Amplitude", "rad", -10, 10, 4,
       [](S& s) -> double& { return s.amplitude; }},
      {K::Prbs, "bitPeriod", "Bit period", "s", -10, 10, 4,
       [](S& s) -> double& { return s.bitPeriod; }},
      {K::Step, "duration", "Duration", "s", -1e3, 1e3, 3,
       [](S& s) -> double& { return s.duration; }},
      {K::Sinusoid, "duration", "Duration", "s", -1e3, 1e3, 3,
       [](S& s) -> double& { return s.duration; }},
      {K::Chirp, "duration", "Duration", "s", -1e3, 1e3, 3,
       [](S& s) -> double& { return s.duration; }},
      {K::Prbs, "duration", "Duration", "s", -1e3, 1e3, 3,
       [](S& s) -> double& { return s.duration; }},
  };
  return fields;
}

/// A QwtPlot in the thesis style with its curves and the violation marker.
struct PreviewPlot {
  QwtPlot* plot = nullptr;
  std::vector<QwtPlotCurve*> curves;
  std::vector<QwtPlotMarker*> limits;
  QwtPlotMarker* violation = nullptr;
};

PreviewPlot makePlot(const std::string& yLabel, const std::vector<std::string>& names,
                     bool lastPlot) {
  PreviewPlot p;
  p.plot = new QwtPlot;
  detail::applyThesisStyle(*p.plot, lastPlot ? "time [s]" : "", yLabel, names.size() > 1);
  p.plot->setMinimumHeight(lastPlot ? 150 : 125);
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto* c = new QwtPlotCurve(toQString(names[i]));
    c->setPen(detail::stylePen(detail::seriesColor(i), 1.5, Qt::SolidLine));
    c->setRenderHint(QwtPlotItem::RenderAntialiased);
    detail::showStyleInLegend(*c);
    c->attach(p.plot);
    p.curves.push_back(c);
  }
  p.violation = new QwtPlotMarker;
  p.violation->setLineStyle(QwtPlotMarker::VLine);
  p.violation->setLinePen(QPen(QColor(200, 0, 0), 2.0));
  p.violation->setVisible(false);
  p.violation->attach(p.plot);
  return p;
}

void addLimitLine(PreviewPlot& p, double y) {
  auto* m = new QwtPlotMarker;
  m->setLineStyle(QwtPlotMarker::HLine);
  m->setLinePen(detail::stylePen(QColor(200, 0, 0), 1.0, Qt::DashLine));
  m->setYValue(y);
  m->attach(p.plot);
  p.limits.push_back(m);
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// JSON

QByteArray trajectoryToJson(const hw::TrajectorySpec& spec) {
  hw::TrajectorySpec s = spec;
  QJsonObject o;
  o[QStringLiteral("schema")] = QString::fromLatin1(kTrajectorySchema);
  o[QStringLiteral("kind")] = QString::fromLatin1(hw::toString(s.kind));
  QJsonArray times, positions;
  for (double t : s.times) times.append(t);
  for (double p : s.positions) positions.append(p);
  o[QStringLiteral("times")] = times;
  o[QStringLiteral("positions")] = positions;
  for (const Field& f : numericFields()) o[QString::fromLatin1(f.key)] = f.ref(s);
  o[QStringLiteral("logarithmic")] = s.logarithmic;
  o[QStringLiteral("registerLength")] = s.registerLength;
  o[QStringLiteral("seed")] = static_cast<double>(s.seed);
  return QJsonDocument(o).toJson(QJsonDocument::Indented);
}

hw::TrajectorySpec trajectoryFromJson(const QByteArray& json) {
  QJsonParseError parseError{};
  const QJsonDocument doc = QJsonDocument::fromJson(json, &parseError);
  if (doc.isNull() || !doc.isObject()) {
    throw std::invalid_argument("trajectory: not a JSON object (" +
                                parseError.errorString().toStdString() + ")");
  }
  const QJsonObject o = doc.object();
  if (o.value(QStringLiteral("schema")).toString() != QString::fromLatin1(kTrajectorySchema)) {
    throw std::invalid_argument("trajectory.schema: expected '" + std::string(kTrajectorySchema) +
                                "', got '" +
                                o.value(QStringLiteral("schema")).toString().toStdString() + "'");
  }
  hw::TrajectorySpec s;
  const std::string kind = o.value(QStringLiteral("kind")).toString().toStdString();
  if (!hw::trajectoryKindFromString(kind, &s.kind)) {
    throw std::invalid_argument("trajectory.kind: unknown kind '" + kind + "'");
  }
  const auto number = [&o](const char* key, double* out) {
    const QJsonValue v = o.value(QString::fromLatin1(key));
    if (v.isUndefined()) return;
    if (!v.isDouble()) {
      throw std::invalid_argument(std::string("trajectory.") + key + ": expected a number");
    }
    *out = v.toDouble();
  };
  const auto array = [&o](const char* key, std::vector<double>* out) {
    const QJsonValue v = o.value(QString::fromLatin1(key));
    if (v.isUndefined()) return;
    if (!v.isArray()) {
      throw std::invalid_argument(std::string("trajectory.") + key + ": expected an array");
    }
    out->clear();
    const QJsonArray a = v.toArray();
    for (int i = 0; i < a.size(); ++i) {
      if (!a[i].isDouble()) {
        throw std::invalid_argument(std::string("trajectory.") + key + "[" + std::to_string(i) +
                                    "]: expected a number");
      }
      out->push_back(a[i].toDouble());
    }
  };
  array("times", &s.times);
  array("positions", &s.positions);
  for (const Field& f : numericFields()) number(f.key, &f.ref(s));
  double registerLength = s.registerLength;
  double seed = s.seed;
  number("registerLength", &registerLength);
  number("seed", &seed);
  s.registerLength = static_cast<int>(registerLength);
  s.seed = static_cast<std::uint32_t>(std::max(0.0, seed));
  const QJsonValue log = o.value(QStringLiteral("logarithmic"));
  if (!log.isUndefined()) {
    if (!log.isBool()) throw std::invalid_argument("trajectory.logarithmic: expected a boolean");
    s.logarithmic = log.toBool();
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// Undo

class SetTrajectoryCommand : public QUndoCommand {
 public:
  SetTrajectoryCommand(TrajectoryDesigner* designer, hw::TrajectorySpec before,
                       hw::TrajectorySpec after)
      : designer_(designer), before_(std::move(before)), after_(std::move(after)) {
    setText(QStringLiteral("edit trajectory"));
  }
  void undo() override { designer_->applySpec(before_); }
  void redo() override { designer_->applySpec(after_); }

 private:
  TrajectoryDesigner* designer_;
  hw::TrajectorySpec before_;
  hw::TrajectorySpec after_;
};

// ---------------------------------------------------------------------------------------------
// Widget

struct TrajectoryDesigner::Ui {
  QComboBox* kind = nullptr;
  QStackedWidget* pages = nullptr;
  QTableView* table = nullptr;
  std::vector<QDoubleSpinBox*> fieldSpins;  // parallel to numericFields()
  QDoubleSpinBox* registerLength = nullptr;
  QDoubleSpinBox* seed = nullptr;
  QCheckBox* logarithmic = nullptr;
  QLabel* status = nullptr;
  std::vector<PreviewPlot> plots;      // gamma, gamma', gamma'', rho', force
  QwtPlotCurve* viaMarkers = nullptr;  // the draggable via points on the gamma plot
};

TrajectoryDesigner::TrajectoryDesigner(QWidget* parent)
    : QWidget(parent), ui_(std::make_unique<Ui>()) {
  model_ = new ViaPointModel(this);
  undo_ = new QUndoStack(this);
  // No rig until setRig(): widgets never read files (the application parses the rig once and
  // hands the same value to the designer, the simulator and the controller). No silent fallback:
  // every move is refused until then; these limits only draw the limit lines.
  rigError_ = "no rig to check the move against: none was given";
  limits_.maxVelocity = 0.035;
  limits_.maxPushForce = 900.0;
  limits_.maxPullForce = -700.0;
  const Eigen::Vector2d rho = inverseKinematics(geometry_, 0.3);
  limits_.minLength = rho.array() - 0.0365;
  limits_.maxLength = rho.array() + 0.0365;

  auto* top = new QHBoxLayout(this);
  auto* left = new QVBoxLayout;
  top->addLayout(left, 0);
  ui_->kind = new QComboBox;
  for (const char* label : kKindLabels) ui_->kind->addItem(QString::fromLatin1(label));
  auto* kindForm = new QFormLayout;
  kindForm->addRow(QStringLiteral("Move"), ui_->kind);
  left->addLayout(kindForm);

  ui_->pages = new QStackedWidget;
  std::vector<QFormLayout*> forms;
  for (int k = 0; k < kKindCount; ++k) {
    auto* page = new QWidget;
    auto* v = new QVBoxLayout(page);
    v->setContentsMargins(0, 0, 0, 0);
    auto* form = new QFormLayout;
    v->addLayout(form);
    forms.push_back(form);
    if (static_cast<hw::TrajectoryKind>(k) == hw::TrajectoryKind::Standard) {
      auto* note = new QLabel(QStringLiteral(
          "0 \u2192 0.5 rad in 1 s, dwell 0.25 s, back to 0 by 2.25 s (blends 10 rad/s\u00b2)."));
      note->setWordWrap(true);
      v->addWidget(note);
    }
    if (static_cast<hw::TrajectoryKind>(k) == hw::TrajectoryKind::ViaPoints) {
      ui_->table = new QTableView;
      ui_->table->setModel(model_);
      ui_->table->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
      ui_->table->setMinimumHeight(140);
      v->addWidget(ui_->table);
      auto* buttons = new QHBoxLayout;
      auto* add = new QPushButton(QStringLiteral("Add point"));
      auto* remove = new QPushButton(QStringLiteral("Remove point"));
      buttons->addWidget(add);
      buttons->addWidget(remove);
      v->addLayout(buttons);
      connect(add, &QPushButton::clicked, this, [this] {
        const int n = model_->rowCount();
        const double t = n > 0 ? model_->times().back() + 0.5 : 0.0;
        const double a = n > 0 ? model_->angles().back() : 0.0;
        model_->insertPoint(n, t, a);
        editedFromWidgets();
      });
      connect(remove, &QPushButton::clicked, this, [this] {
        const QModelIndex i = ui_->table->currentIndex();
        const int row = i.isValid() ? i.row() : model_->rowCount() - 1;
        if (row >= 0 && model_->removeRows(row, 1)) editedFromWidgets();
      });
    }
    v->addStretch(1);
    ui_->pages->addWidget(page);
  }
  for (const Field& f : numericFields()) {
    auto* s = new QDoubleSpinBox;
    s->setRange(f.min, f.max);
    s->setDecimals(f.decimals);
    s->setSuffix(QLatin1Char(' ') + QString::fromUtf8(f.unit));
    s->setKeyboardTracking(false);
    forms[static_cast<std::size_t>(f.kind)]->addRow(QString::fromLatin1(f.label), s);
    ui_->fieldSpins.push_back(s);
    connect(s, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
            [this] { editedFromWidgets(); });
  }
  auto& chirpForm = *forms[static_cast<std::size_t>(hw::TrajectoryKind::Chirp)];
  ui_->logarithmic = new QCheckBox(QStringLiteral("logarithmic sweep"));
  chirpForm.addRow(QStringLiteral("Sweep"), ui_->logarithmic);
  connect(ui_->logarithmic, &QCheckBox::toggled, this, [this] { editedFromWidgets(); });
  auto& prbsForm = *forms[static_cast<std::size_t>(hw::TrajectoryKind::Prbs)];
  ui_->registerLength = new QDoubleSpinBox;
  ui_->registerLength->setRange(-100, 100);
  ui_->registerLength->setDecimals(0);
  ui_->seed = new QDoubleSpinBox;
  ui_->seed->setRange(0, 4294967295.0);
  ui_->seed->setDecimals(0);
  prbsForm.addRow(QStringLiteral("Register length n"), ui_->registerLength);
  prbsForm.addRow(QStringLiteral("Seed"), ui_->seed);
  for (QDoubleSpinBox* s : {ui_->registerLength, ui_->seed}) {
    s->setKeyboardTracking(false);
    connect(s, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this,
            [this] { editedFromWidgets(); });
  }
  left->addWidget(ui_->pages, 1);

  auto* undoRow = new QHBoxLayout;
  auto* undoButton = new QPushButton(QStringLiteral("Undo"));
  auto* redoButton = new QPushButton(QStringLiteral("Redo"));
  connect(undoButton, &QPushButton::clicked, undo_, &QUndoStack::undo);
  connect(redoButton, &QPushButton::clicked, undo_, &QUndoStack::redo);
  connect(undo_, &QUndoStack::canUndoChanged, undoButton, &QPushButton::setEnabled);
  connect(undo_, &QUndoStack::canRedoChanged, redoButton, &QPushButton::setEnabled);
  undoButton->setEnabled(false);
  redoButton->setEnabled(false);
  undoRow->addWidget(undoButton);
  undoRow->addWidget(redoButton);
  left->addLayout(undoRow);

  auto* right = new QVBoxLayout;
  top->addLayout(right, 1);
  ui_->plots.push_back(makePlot("\u03b3 [rad]", {"\u03b3"}, false));
  {
    // The via points as draggable handles on the gamma plot (symbols only, not in the legend).
    QwtPlot* gamma = ui_->plots[0].plot;
    gamma->setObjectName(QStringLiteral("gammaPlot"));
    ui_->viaMarkers = new QwtPlotCurve(QStringLiteral("via points"));
    ui_->viaMarkers->setStyle(QwtPlotCurve::NoCurve);
    ui_->viaMarkers->setSymbol(new QwtSymbol(QwtSymbol::Ellipse, QBrush(Qt::white),
                                             QPen(detail::seriesColor(0), 1.5), QSize(9, 9)));
    ui_->viaMarkers->setRenderHint(QwtPlotItem::RenderAntialiased);
    ui_->viaMarkers->setItemAttribute(QwtPlotItem::Legend, false);
    ui_->viaMarkers->setZ(ui_->plots[0].curves[0]->z() + 1.0);
    ui_->viaMarkers->attach(gamma);
    gamma->canvas()->setMouseTracking(true);
    gamma->canvas()->installEventFilter(this);
    gamma->canvas()->setToolTip(QStringLiteral("Drag a via point to move it (one undo step)"));
  }
  ui_->plots.push_back(makePlot("\u03b3' [rad/s]", {"\u03b3'"}, false));
  ui_->plots.push_back(makePlot("\u03b3'' [rad/s\u00b2]", {"\u03b3''"}, true));
  ui_->plots.push_back(makePlot("\u03c1' [cm/s]", {"actuator 1", "actuator 2"}, false));
  ui_->plots.push_back(makePlot("force [N]", {"actuator 1", "actuator 2"}, true));
  // Two columns: the joint's motion on the left, what it asks of the actuators on the right.
  auto* columns = new QHBoxLayout;
  auto* motion = new QVBoxLayout;
  auto* actuators = new QVBoxLayout;
  for (std::size_t i = 0; i < ui_->plots.size(); ++i) {
    (i < 3 ? motion : actuators)->addWidget(ui_->plots[i].plot, 1);
  }
  columns->addLayout(motion, 1);
  columns->addLayout(actuators, 1);
  right->addLayout(columns, 1);
  addLimitLine(ui_->plots[3], 100.0 * limits_.maxVelocity);
  addLimitLine(ui_->plots[3], -100.0 * limits_.maxVelocity);
  addLimitLine(ui_->plots[4], limits_.maxPushForce);
  addLimitLine(ui_->plots[4], limits_.maxPullForce);
  ui_->status = new QLabel;
  ui_->status->setWordWrap(true);
  right->addWidget(ui_->status);

  connect(ui_->kind, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          [this] { editedFromWidgets(); });
  connect(model_, &QAbstractItemModel::dataChanged, this, [this] { editedFromWidgets(); });
  // Any other edit, undo or redo during a drag ends the drag (it then adds no undo step).
  connect(undo_, &QUndoStack::indexChanged, this, [this] {
    dragIndex_ = -1;
    mouseDragging_ = false;
  });

  hw::TrajectorySpec initial;
  initial.times = {0.0, 1.0, 1.25, 2.25};
  initial.positions = {0.0, 0.5, 0.5, 0.0};
  initial.stepTime = 0.1;
  initial.to = 0.2;
  initial.amplitude = 0.1;
  initial.offset = 0.3;
  initial.frequencyHz = 1.0;
  initial.f0Hz = 0.1;
  initial.f1Hz = 5.0;
  initial.duration = 2.0;
  applySpec(initial);
}

TrajectoryDesigner::~TrajectoryDesigner() {
  // The undo stack is a child, destroyed by ~QWidget after this object's own members: its last
  // signals must not reach the lambdas that use them.
  disconnect(undo_, nullptr, this, nullptr);
}

void TrajectoryDesigner::setRig(const JointGeometry& geometry, const ActuatorLimits& limits,
                                double inertia) {
  std::string error;
  if (!geometry.isValid(&error)) throw std::invalid_argument("TrajectoryDesigner: " + error);
  if (!limits.isValid(&error)) throw std::invalid_argument("TrajectoryDesigner: " + error);
  if (!(inertia > 0.0) || !std::isfinite(inertia)) {
    throw std::invalid_argument("TrajectoryDesigner.inertia = " + std::to_string(inertia) +
                                ": must be finite and > 0");
  }
  geometry_ = geometry;
  limits_ = limits;
  inertia_ = inertia;
  rigError_.clear();
  ui_->plots[3].limits[0]->setYValue(100.0 * limits.maxVelocity);
  ui_->plots[3].limits[1]->setYValue(-100.0 * limits.maxVelocity);
  ui_->plots[4].limits[0]->setYValue(limits.maxPushForce);
  ui_->plots[4].limits[1]->setYValue(limits.maxPullForce);
  recompute();
}

void TrajectoryDesigner::setRigUnavailable(const std::string& reason) {
  rigError_ = "no rig to check the move against: " + reason;
  recompute();
}

void TrajectoryDesigner::setSpec(const hw::TrajectorySpec& spec) {
  undo_->push(new SetTrajectoryCommand(this, spec_, spec));
}

void TrajectoryDesigner::applySpec(const hw::TrajectorySpec& spec) {
  spec_ = spec;
  showSpecInWidgets();
  recompute();
}

void TrajectoryDesigner::showSpecInWidgets() {
  updating_ = true;
  hw::TrajectorySpec s = spec_;
  ui_->kind->setCurrentIndex(static_cast<int>(s.kind));
  ui_->pages->setCurrentIndex(static_cast<int>(s.kind));
  if (model_->times() != s.times || model_->angles() != s.positions) {
    if (model_->rowCount() == static_cast<int>(s.times.size()) &&
        s.times.size() == s.positions.size()) {
      // Same points, other values (a drag or an undo of one): updated in place, so that the
      // table keeps its selection.
      for (std::size_t i = 0; i < s.times.size(); ++i) {
        if (model_->times()[i] != s.times[i] || model_->angles()[i] != s.positions[i]) {
          model_->setPoint(static_cast<int>(i), s.times[i], s.positions[i]);
        }
      }
    } else {
      model_->setPoints(s.times, s.positions);
    }
  }
  const auto& fields = numericFields();
  for (std::size_t i = 0; i < fields.size(); ++i) ui_->fieldSpins[i]->setValue(fields[i].ref(s));
  ui_->logarithmic->setChecked(s.logarithmic);
  ui_->registerLength->setValue(s.registerLength);
  ui_->seed->setValue(s.seed);
  updating_ = false;
}

void TrajectoryDesigner::editedFromWidgets() {
  if (updating_) return;
  hw::TrajectorySpec s = spec_;
  s.kind = static_cast<hw::TrajectoryKind>(ui_->kind->currentIndex());
  s.times = model_->times();
  s.positions = model_->angles();
  // Each field is shown once per kind; only the current kind's spin boxes are read, so that the
  // shared fields (offset, amplitude, duration) take the value edited on the visible page.
  const auto& fields = numericFields();
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (fields[i].kind == s.kind) fields[i].ref(s) = ui_->fieldSpins[i]->value();
  }
  s.logarithmic = ui_->logarithmic->isChecked();
  s.registerLength = static_cast<int>(ui_->registerLength->value());
  s.seed = static_cast<std::uint32_t>(ui_->seed->value());
  if (trajectoryToJson(s) == trajectoryToJson(spec_)) return;
  setSpec(s);
}

void TrajectoryDesigner::recompute() {
  preview_ = TrajectoryPreview{};
  feasible_ = false;
  report_ = FeasibilityReport{};
  try {
    const std::unique_ptr<Trajectory> trajectory = hw::makeTrajectory(spec_);
    report_ = checkFeasibility(*trajectory, geometry_, limits_, inertia_, 1e-3);
    if (!rigError_.empty()) {
      report_.feasible = false;
      report_.time = 0.0;
      report_.reason = rigError_;
    }
    feasible_ = report_.feasible;
    const double duration = trajectory->duration();
    const double end = duration * 1.05 + 0.05;
    const int n = 1500;
    for (int k = 0; k <= n; ++k) {
      const double t = end * k / n;
      const TrajectorySample s = trajectory->sample(t);
      preview_.time.push_back(t);
      preview_.position.push_back(s.position);
      preview_.velocity.push_back(s.velocity);
      preview_.acceleration.push_back(s.acceleration);
      const Eigen::Vector2d J = jacobian(geometry_, s.position);
      Eigen::Vector2d f = Eigen::Vector2d::Zero();
      if (minimumTwoNorm(J, inertia_ * s.acceleration, &f) != Status::Ok) {
        f.setConstant(std::numeric_limits<double>::quiet_NaN());
      }
      for (int i = 0; i < 2; ++i) {
        preview_.actuatorVelocity[i].push_back(J(i) * s.velocity);
        preview_.actuatorForce[i].push_back(f(i));
      }
    }
  } catch (const std::exception& e) {
    report_.feasible = false;
    report_.time = 0.0;
    report_.reason = e.what();
  }
  redraw();
  emit trajectoryChanged();
}

QString TrajectoryDesigner::statusText() const {
  if (feasible_) {
    return QStringLiteral(
               "Feasible: within the actuators' stroke, velocity and force limits "
               "(I = %1 kg m\u00b2).")
        .arg(inertia_);
  }
  // checkFeasibility's reason starts with the time ("t = 0.027 s: actuator 2 velocity ...").
  return toQString("Refused: " + report_.reason);
}

void TrajectoryDesigner::redraw() {
  const TrajectoryPreview& p = preview_;
  const std::vector<const std::vector<double>*> single = {&p.position, &p.velocity,
                                                          &p.acceleration};
  for (std::size_t i = 0; i < 3; ++i) {
    ui_->plots[i].curves[0]->setSamples(p.time.data(), single[i]->data(),
                                        static_cast<int>(p.time.size()));
  }
  for (int a = 0; a < 2; ++a) {
    std::vector<double> cm(p.actuatorVelocity[a].size());
    std::transform(p.actuatorVelocity[a].begin(), p.actuatorVelocity[a].end(), cm.begin(),
                   [](double v) { return 100.0 * v; });
    ui_->plots[3].curves[static_cast<std::size_t>(a)]->setSamples(p.time.data(), cm.data(),
                                                                  static_cast<int>(cm.size()));
    ui_->plots[4].curves[static_cast<std::size_t>(a)]->setSamples(
        p.time.data(), p.actuatorForce[a].data(), static_cast<int>(p.time.size()));
  }
  // The actuator plots always show their limit lines, so the margin to them can be read off.
  const auto fitWithLimits =
      [](PreviewPlot& plot, const std::vector<const std::vector<double>*>& series, double scale) {
        double low = std::numeric_limits<double>::infinity();
        double high = -low;
        for (const auto* v : series) {
          for (double y : *v) {
            if (std::isfinite(y)) {
              low = std::fmin(low, scale * y);
              high = std::fmax(high, scale * y);
            }
          }
        }
        for (const QwtPlotMarker* m : plot.limits) {
          low = std::fmin(low, m->yValue());
          high = std::fmax(high, m->yValue());
        }
        const double pad = 0.08 * (high - low);
        plot.plot->setAxisScale(QwtPlot::yLeft, low - pad, high + pad);
      };
  // While the mouse drags a via point the scales stay, so that the point stays under the mouse.
  if (!mouseDragging_ && !p.time.empty()) {
    fitWithLimits(ui_->plots[3], {&p.actuatorVelocity[0], &p.actuatorVelocity[1]}, 100.0);
    fitWithLimits(ui_->plots[4], {&p.actuatorForce[0], &p.actuatorForce[1]}, 1.0);
    // A margin round gamma and before t = 0, so that no via point's handle sits on the frame.
    const double end = p.time.back();
    for (PreviewPlot& plot : ui_->plots) {
      plot.plot->setAxisScale(QwtPlot::xBottom, -0.04 * end, end);
    }
    const auto [low, high] = std::minmax_element(p.position.begin(), p.position.end());
    const double pad = std::fmax(0.08 * (*high - *low), 0.01);
    ui_->plots[0].plot->setAxisScale(QwtPlot::yLeft, *low - pad, *high + pad);
  }
  const bool via = spec_.kind == hw::TrajectoryKind::ViaPoints;
  const std::size_t points = std::min(spec_.times.size(), spec_.positions.size());
  ui_->viaMarkers->setSamples(spec_.times.data(), spec_.positions.data(),
                              via ? static_cast<int>(points) : 0);
  ui_->viaMarkers->setVisible(via);
  const bool mark = !feasible_ && !p.time.empty();
  for (PreviewPlot& plot : ui_->plots) {
    plot.violation->setVisible(mark);
    plot.violation->setXValue(report_.time);
    plot.plot->replot();
  }
  ui_->status->setText(statusText());
  ui_->status->setStyleSheet(feasible_ ? QStringLiteral("QLabel { color: #006000; }")
                                       : QStringLiteral("QLabel { color: #b00000; "
                                                        "font-weight: bold; }"));
}

// ---------------------------------------------------------------------------------------------
// Dragging via points

bool TrajectoryDesigner::dragViaPoint(int index, double timeS, double angleRad) {
  const int n = static_cast<int>(std::min(spec_.times.size(), spec_.positions.size()));
  if (spec_.kind != hw::TrajectoryKind::ViaPoints || index < 0 || index >= n ||
      !std::isfinite(timeS) || !std::isfinite(angleRad) ||
      (dragIndex_ >= 0 && dragIndex_ != index)) {
    return false;
  }
  if (dragIndex_ < 0) {
    dragIndex_ = index;
    dragStart_ = spec_;
  }
  const auto i = static_cast<std::size_t>(index);
  const double low = index > 0 ? spec_.times[i - 1] + kMinViaPointGap : 0.0;
  const double high = index + 1 < n ? spec_.times[i + 1] - kMinViaPointGap
                                    : std::numeric_limits<double>::infinity();
  hw::TrajectorySpec s = spec_;
  // Neighbours closer than two gaps (typed into the table): the time stays where it is.
  s.times[i] = low <= high ? std::clamp(timeS, low, high) : spec_.times[i];
  s.positions[i] = angleRad;
  if (s.times[i] != spec_.times[i] || s.positions[i] != spec_.positions[i]) applySpec(s);
  return true;
}

void TrajectoryDesigner::finishViaPointDrag() {
  if (dragIndex_ < 0) return;
  const int index = dragIndex_;
  dragIndex_ = -1;
  if (trajectoryToJson(spec_) == trajectoryToJson(dragStart_)) return;
  auto* command = new SetTrajectoryCommand(this, dragStart_, spec_);
  command->setText(QStringLiteral("drag via point %1").arg(index + 1));
  undo_->push(command);  // redo() re-applies the spec already shown
}

int TrajectoryDesigner::viaPointAt(const QPoint& canvasPos) const {
  if (spec_.kind != hw::TrajectoryKind::ViaPoints) return -1;
  const QwtPlot* plot = ui_->plots[0].plot;
  const QwtScaleMap x = plot->canvasMap(QwtPlot::xBottom);
  const QwtScaleMap y = plot->canvasMap(QwtPlot::yLeft);
  int best = -1;
  double bestDistance = std::numeric_limits<double>::infinity();
  const std::size_t n = std::min(spec_.times.size(), spec_.positions.size());
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = x.transform(spec_.times[i]) - canvasPos.x();
    const double dy = y.transform(spec_.positions[i]) - canvasPos.y();
    if (std::fabs(dx) <= kPickRadiusPx && std::fabs(dy) <= kPickRadiusPx &&
        std::hypot(dx, dy) < bestDistance) {
      best = static_cast<int>(i);
      bestDistance = std::hypot(dx, dy);
    }
  }
  return best;
}

bool TrajectoryDesigner::eventFilter(QObject* watched, QEvent* event) {
  QWidget* canvas = ui_->plots[0].plot->canvas();
  if (watched != canvas) return QWidget::eventFilter(watched, event);
  const auto type = event->type();
  if (type != QEvent::MouseButtonPress && type != QEvent::MouseMove &&
      type != QEvent::MouseButtonRelease) {
    return QWidget::eventFilter(watched, event);
  }
  const auto* mouse = static_cast<QMouseEvent*>(event);
  const QPoint pos = mouse->pos();
  if (type == QEvent::MouseButtonPress && mouse->button() == Qt::LeftButton) {
    const int index = viaPointAt(pos);
    if (index < 0 || dragIndex_ >= 0) return false;
    dragIndex_ = index;
    dragStart_ = spec_;
    mouseDragging_ = true;
    canvas->setCursor(Qt::ClosedHandCursor);
    return true;
  }
  if (type == QEvent::MouseMove && mouseDragging_) {
    const QwtPlot* plot = ui_->plots[0].plot;
    dragViaPoint(dragIndex_, plot->canvasMap(QwtPlot::xBottom).invTransform(pos.x()),
                 plot->canvasMap(QwtPlot::yLeft).invTransform(pos.y()));
    return true;
  }
  if (type == QEvent::MouseButtonRelease && mouse->button() == Qt::LeftButton && mouseDragging_) {
    mouseDragging_ = false;
    finishViaPointDrag();
    redraw();  // the scales fit the move again
    if (viaPointAt(pos) >= 0) {
      canvas->setCursor(Qt::OpenHandCursor);
    } else {
      canvas->unsetCursor();
    }
    return true;
  }
  if (type == QEvent::MouseMove) {
    // Hover: an open hand over a via point says it can be dragged.
    if (viaPointAt(pos) >= 0) {
      canvas->setCursor(Qt::OpenHandCursor);
    } else {
      canvas->unsetCursor();
    }
  }
  return false;
}

void TrajectoryDesigner::saveToFile(const QString& path) const {
  QFile file(path);
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate) ||
      file.write(trajectoryToJson(spec_)) < 0) {
    throw std::runtime_error("TrajectoryDesigner: cannot write '" + path.toStdString() +
                             "': " + file.errorString().toStdString());
  }
}

void TrajectoryDesigner::loadFromFile(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    throw std::runtime_error("TrajectoryDesigner: cannot read '" + path.toStdString() +
                             "': " + file.errorString().toStdString());
  }
  setSpec(trajectoryFromJson(file.readAll()));
}

}  // namespace rigbench::widgets
