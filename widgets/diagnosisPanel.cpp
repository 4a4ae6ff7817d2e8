#include "widgets/diagnosisPanel.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QEvent>
#include <QFileDialog>
#include <QFontMetrics>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPainter>
#include <QProgressBar>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSpinBox>
#include <QSplitter>
#include <QTabWidget>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <qwt_graphic.h>
#include <qwt_legend.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_marker.h>
#include <qwt_plot_zoneitem.h>

#ifdef __linux__
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#endif

#include "widgets/diagnosisFigures.h"
#include "widgets/nonModalDialogs.h"
#include "widgets/plotStyle.h"

namespace rigbench::widgets {

using detail::toQString;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double num(const json& j, const char* key) {
  if (!j.is_object() || !j.contains(key) || !j.at(key).is_number()) return kNaN;
  return j.at(key).get<double>();
}

/// A number for a table cell: "-" for NaN, else `digits` significant digits.
QString fmt(double x, int digits = 3) {
  if (!std::isfinite(x)) return QStringLiteral("-");
  return QString::number(x, 'g', digits);
}

QString percent(double fraction) {
  if (!std::isfinite(fraction)) return QStringLiteral("-");
  return QString::number(100.0 * fraction, 'f', 1) + QStringLiteral(" %");
}

QString yesNo(const json& j, const char* key) {
  if (!j.contains(key) || !j.at(key).is_boolean()) return QStringLiteral("-");
  return j.at(key).get<bool>() ? QStringLiteral("yes") : QStringLiteral("no");
}

QTableWidget* makeTable(const QStringList& headers, QWidget* parent) {
  auto* t = new QTableWidget(0, headers.size(), parent);
  t->setHorizontalHeaderLabels(headers);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->setSelectionBehavior(QAbstractItemView::SelectRows);
  t->verticalHeader()->setVisible(false);
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  t->horizontalHeader()->setStretchLastSection(true);
  t->setWordWrap(false);
  return t;
}

/// Keeps one column of a table at the width the others leave (as QHeaderView::Stretch does), but
/// never below `minimum` px: below that the table scrolls sideways instead of squeezing the
/// column until its header is clipped (the candidates' parameters, "arameter gma [bo", at
/// 1366x768 with the Controller and frequency-response docks open). Owned by the table.
class ColumnFiller : public QObject {
 public:
  ColumnFiller(QTableWidget* table, int column, int minimum)
      : QObject(table), table_(table), viewport_(table->viewport()), column_(column),
        minimum_(minimum) {
    QHeaderView* header = table->horizontalHeader();
    header->setStretchLastSection(false);
    header->setSectionResizeMode(column, QHeaderView::Fixed);
    table->setHorizontalScrollMode(QAbstractItemView::ScrollPerPixel);
    viewport_->installEventFilter(this);
    connect(header, &QHeaderView::sectionResized, this, [this](int index, int, int) {
      if (index != column_) fit();
    });
  }
  void fit() {
    QHeaderView* header = table_->horizontalHeader();
    int others = 0;
    for (int c = 0; c < table_->columnCount(); ++c) {
      if (c != column_ && !table_->isColumnHidden(c)) others += header->sectionSize(c);
    }
    const int width = std::max(minimum_, table_->viewport()->width() - others);
    if (header->sectionSize(column_) != width) {
      header->resizeSection(column_, width);
      table_->resizeRowsToContents();  // the wrapped parameters take other heights
    }
  }

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override {
    // The type first, and the viewport as stored: while the table is being destroyed its viewport
    // still sends events, and the table is then no longer a QAbstractScrollArea to ask.
    if (event->type() == QEvent::Resize && watched == viewport_) fit();
    return QObject::eventFilter(watched, event);
  }

 private:
  QTableWidget* table_;
  QWidget* viewport_;
  int column_;
  int minimum_;
};

/// Width (px) that shows every line of a column's header text, with the header's margins.
int headerTextWidth(const QTableWidget& table, int column) {
  const QTableWidgetItem* item = table.horizontalHeaderItem(column);
  if (item == nullptr) return 0;
  const QFontMetrics metrics(table.horizontalHeader()->font());
  int widest = 0;
  for (const QString& line : item->text().split(QLatin1Char('\n'))) {
    widest = std::max(widest, metrics.horizontalAdvance(line));
  }
  return widest + 4 * metrics.averageCharWidth();
}

void setRow(QTableWidget& t, int row, const QStringList& cells) {
  for (int c = 0; c < cells.size() && c < t.columnCount(); ++c) {
    auto* item = new QTableWidgetItem(cells[c]);
    item->setToolTip(cells[c]);  // the whole text where a narrow column elides it
    // Numbers (and their "-" and "%" forms) right-aligned, words and lists left.
    bool number = false;
    QString text = cells[c];
    text.remove(QStringLiteral(" %"));
    text.toDouble(&number);
    if (number || cells[c] == QStringLiteral("-") || cells[c] == QStringLiteral("yes") ||
        cells[c] == QStringLiteral("no")) {
      item->setTextAlignment(Qt::AlignRight | Qt::AlignVCenter);
    } else {
      item->setTextAlignment(Qt::AlignLeft | Qt::AlignVCenter);
    }
    t.setItem(row, c, item);
  }
}

void appendRow(QTableWidget& t, const QStringList& cells) {
  const int row = t.rowCount();
  t.insertRow(row);
  setRow(t, row, cells);
}

QString boundsText(const std::map<std::string, ParameterBounds>& bounds, const std::string& key) {
  const auto b = bounds.find(key);
  if (b == bounds.end()) return QStringLiteral("-");
  const QString range =
      QStringLiteral("[%1, %2]").arg(fmt(b->second.low, 3), fmt(b->second.high, 3));
  return b->second.factorOfNominal ? range + QStringLiteral(" x nominal") : range;
}

/// "key = value +- sigma [bounds]" of every parameter of a candidate, one line each.
QString parameterSummary(const json& c, const std::map<std::string, ParameterBounds>& bounds) {
  QStringList parts;
  if (!c.contains("parameters") || !c.at("parameters").is_object()) return {};
  for (const auto& [k, v] : c.at("parameters").items()) {
    QString text =
        toQString(k) + QStringLiteral(" = ") + fmt(v.is_number() ? v.get<double>() : kNaN, 4);
    const double u = c.contains("uncertainty") ? num(c.at("uncertainty"), k.c_str()) : kNaN;
    if (std::isfinite(u)) text += QStringLiteral(" \u00b1 ") + fmt(u, 2);
    const QString b = boundsText(bounds, k);
    if (b != QStringLiteral("-")) text += QStringLiteral("  ") + b;
    parts << text;
  }
  return parts.join(QLatin1Char('\n'));
}

QColor verdictColor(const std::string& kind) {
  if (kind == "none") return QColor(0x1b, 0x7a, 0x2e);
  if (kind == "unexplained") return QColor(0xb3, 0x5c, 0x00);
  return QColor(0x1f, 0x4e, 0x9c);
}

/// A marked span (time window, frequency band) whose legend shows its fill.
class SpanItem : public QwtPlotZoneItem {
 public:
  SpanItem() { setLegendIconSize(QSize(16, 10)); }
  QwtGraphic legendIcon(int /*index*/, const QSizeF& size) const override {
    QwtGraphic icon;
    icon.setDefaultSize(size);
    QPainter painter(&icon);
    const QRectF box(0.0, 0.0, size.width() - 1.0, size.height() - 1.0);
    painter.fillRect(box, brush());
    painter.setPen(pen());
    painter.drawRect(box);
    return icon;
  }
};

/// One of the localisation plots: curves, floor lines and marked spans (Qwt zone items).
struct LocalisationPlot {
  QwtPlot* plot = nullptr;
  std::vector<QwtPlotItem*> items;

  void clear() {
    for (QwtPlotItem* i : items) {
      i->detach();
      delete i;
    }
    items.clear();
  }
  void addCurve(const QString& name, const std::vector<double>& x, const std::vector<double>& y,
                const QColor& color, Qt::PenStyle style) {
    QVector<QPointF> points;
    points.reserve(static_cast<int>(std::min(x.size(), y.size())));
    for (std::size_t k = 0; k < x.size() && k < y.size(); ++k) {
      if (std::isfinite(x[k]) && std::isfinite(y[k])) points.append(QPointF(x[k], y[k]));
    }
    auto* c = new QwtPlotCurve(name);
    c->setPen(detail::stylePen(color, 1.5, style));
    c->setRenderHint(QwtPlotItem::RenderAntialiased, true);
    c->setSamples(points);
    c->setItemAttribute(QwtPlotItem::Legend, !name.isEmpty());
    detail::showStyleInLegend(*c);
    c->attach(plot);
    items.push_back(c);
  }
  void addSpan(double low, double high, const QString& name) {
    auto* z = new SpanItem;
    z->setOrientation(Qt::Vertical);
    z->setInterval(low, high);
    z->setBrush(QColor(0xe6, 0x9f, 0x00, 60));
    z->setPen(QPen(QColor(0xe6, 0x9f, 0x00), 1.0));
    z->setTitle(name);
    z->setItemAttribute(QwtPlotItem::Legend, !name.isEmpty());
    z->setZ(-1.0);
    z->attach(plot);
    items.push_back(z);
  }
};

}  // namespace

struct DiagnosisPanel::Impl {
  DiagnosisPanel* self = nullptr;
  db::RunDatabase* database = nullptr;
  DiagnosisRunner runner;
  State state = State::Idle;
  QString status = QStringLiteral("Choose runs in the run browser, then start.");
  QStringList lines;
  std::shared_ptr<std::atomic<bool>> cancelFlag;
  std::thread worker;
  QElapsedTimer elapsed;
  QTimer* tick = nullptr;
  bool hasOutcome = false;
  DiagnosisOutcome outcome;

  // Inputs.
  QTableWidget* runs = nullptr;  // run id, name, role (combo)
  QCheckBox* leaveOneOut = nullptr;
  QLineEdit* effects = nullptr;
  QSpinBox* jobs = nullptr;
  QDoubleSpinBox* fitSeconds = nullptr;
  QPushButton* start = nullptr;
  QPushButton* cancel = nullptr;
  QPushButton* remove = nullptr;
  QProgressBar* progress = nullptr;
  QLabel* statusLabel = nullptr;
  // Results.
  QLabel* verdict = nullptr;
  QLabel* summary = nullptr;
  QTabWidget* tabs = nullptr;
  QTableWidget* parameters = nullptr;
  QTableWidget* candidates = nullptr;
  ColumnFiller* candidateColumns = nullptr;  ///< owned by `candidates`
  QComboBox* runChoice = nullptr;
  QComboBox* channelChoice = nullptr;
  QTableWidget* channels = nullptr;
  QTableWidget* findings = nullptr;  // windows and bands
  QTableWidget* regions = nullptr;
  QTableWidget* heldOut = nullptr;
  LocalisationPlot residualPlot, spectrumPlot;
  QPushButton* exportButton = nullptr;
  QPushButton* saveFile = nullptr;
  QPushButton* saveSet = nullptr;

  int rowOf(db::RunId id) const {
    for (int r = 0; r < runs->rowCount(); ++r) {
      if (runs->item(r, 0)->data(Qt::UserRole).toLongLong() == id) return r;
    }
    return -1;
  }
  void setStatus(const QString& text) {
    status = text;
    statusLabel->setText(text);
  }
  void updateButtons() {
    const bool running = state == State::Running || state == State::Cancelling;
    start->setEnabled(!running && runs->rowCount() > 0);
    cancel->setEnabled(state == State::Running);
    remove->setEnabled(!running);
    runs->setEnabled(!running);
    exportButton->setEnabled(hasOutcome && !running);
    saveFile->setEnabled(hasOutcome && !running);
    saveSet->setEnabled(hasOutcome && !running && database != nullptr);
    progress->setVisible(running);
  }
  void joinWorker() {
    if (worker.joinable()) worker.join();
  }

  void showRunChoice();
  void showLocalisation();
  void showPlots();
};

DiagnosisPanel::DiagnosisPanel(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.self = this;
  auto* layout = new QHBoxLayout(this);
  auto* splitter = new QSplitter(Qt::Horizontal, this);
  layout->addWidget(splitter);

  // Left: the runs and the controls, scrolling on their own (a short window keeps the results).
  auto* leftScroll = new QScrollArea(splitter);
  leftScroll->setWidgetResizable(true);
  leftScroll->setFrameShape(QFrame::NoFrame);
  auto* left = new QWidget(leftScroll);
  leftScroll->setWidget(left);
  auto* leftLayout = new QVBoxLayout(left);
  leftLayout->setContentsMargins(0, 0, 0, 0);
  auto* runsBox = new QGroupBox(QStringLiteral("Runs"), left);
  auto* runsLayout = new QVBoxLayout(runsBox);
  d.runs =
      makeTable({QStringLiteral("Run"), QStringLiteral("Name"), QStringLiteral("Role")}, runsBox);
  d.runs->setEditTriggers(QAbstractItemView::NoEditTriggers);
  d.runs->horizontalHeader()->setStretchLastSection(false);
  d.runs->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
  d.runs->setToolTip(
      QStringLiteral("Add runs with \"Diagnose selected runs\" in the run browser; "
                     "choose whether each is diagnosed on or held out."));
  runsLayout->addWidget(d.runs);
  auto* runButtons = new QHBoxLayout;
  d.remove = new QPushButton(QStringLiteral("Remove selected"), runsBox);
  auto* clear = new QPushButton(QStringLiteral("Clear"), runsBox);
  runButtons->addWidget(d.remove);
  runButtons->addWidget(clear);
  runButtons->addStretch();
  runsLayout->addLayout(runButtons);
  d.leaveOneOut = new QCheckBox(QStringLiteral("Leave-one-run-out (no held-out runs)"), runsBox);
  d.leaveOneOut->setToolTip(
      QStringLiteral("Every run is diagnosed on; each run is predicted by a fit made without it."));
  runsLayout->addWidget(d.leaveOneOut);
  leftLayout->addWidget(runsBox);

  auto* optionsBox = new QGroupBox(QStringLiteral("Options"), left);
  auto* form = new QFormLayout(optionsBox);
  d.effects = new QLineEdit(optionsBox);
  d.effects->setPlaceholderText(QStringLiteral("all of the catalogue"));
  d.effects->setToolTip(
      QStringLiteral("Catalogue effects to consider, comma-separated "
                     "(backlash, resonance, ...); empty: all."));
  form->addRow(QStringLiteral("Effects:"), d.effects);
  d.jobs = new QSpinBox(optionsBox);
  d.jobs->setRange(1, 64);
  d.jobs->setValue(static_cast<int>(std::max(
      1U, std::thread::hardware_concurrency() > 1 ? std::thread::hardware_concurrency() - 1 : 1U)));
  d.jobs->setToolTip(QStringLiteral(
      "Candidates fitted in parallel. One core is left to the control loop and the GUI."));
  form->addRow(QStringLiteral("Worker threads:"), d.jobs);
  d.fitSeconds = new QDoubleSpinBox(optionsBox);
  d.fitSeconds->setRange(0.0, 1e4);
  d.fitSeconds->setDecimals(1);
  d.fitSeconds->setValue(3.0);
  d.fitSeconds->setSuffix(QStringLiteral(" s"));
  d.fitSeconds->setToolTip(
      QStringLiteral("Each diagnosis run is fitted on its first seconds "
                     "(0: whole runs)."));
  form->addRow(QStringLiteral("Fit on the first:"), d.fitSeconds);
  leftLayout->addWidget(optionsBox);

  auto* controls = new QHBoxLayout;
  d.start = new QPushButton(QStringLiteral("Start diagnosis"), left);
  d.cancel = new QPushButton(QStringLiteral("Cancel"), left);
  controls->addWidget(d.start);
  controls->addWidget(d.cancel);
  leftLayout->addLayout(controls);
  d.progress = new QProgressBar(left);
  d.progress->setRange(0, 0);
  d.progress->setTextVisible(false);
  leftLayout->addWidget(d.progress);
  d.statusLabel = new QLabel(d.status, left);
  d.statusLabel->setWordWrap(true);
  d.statusLabel->setTextInteractionFlags(Qt::TextSelectableByMouse);
  leftLayout->addWidget(d.statusLabel);
  auto* saveBox = new QGroupBox(QStringLiteral("Save"), left);
  auto* saveLayout = new QVBoxLayout(saveBox);
  d.exportButton = new QPushButton(QStringLiteral("Export report (JSON, figures)..."), saveBox);
  d.saveFile = new QPushButton(QStringLiteral("Save augmented model as file..."), saveBox);
  d.saveSet = new QPushButton(QStringLiteral("Save augmented model as parameter set..."), saveBox);
  for (QPushButton* b : {d.exportButton, d.saveFile, d.saveSet}) saveLayout->addWidget(b);
  leftLayout->addWidget(saveBox);
  leftLayout->addStretch();

  // Right: the verdict and the results.
  auto* right = new QWidget(splitter);
  auto* rightLayout = new QVBoxLayout(right);
  rightLayout->setContentsMargins(0, 0, 0, 0);
  d.verdict = new QLabel(QStringLiteral("No diagnosis yet."), right);
  QFont big = d.verdict->font();
  big.setPointSizeF(big.pointSizeF() * 1.3);
  big.setBold(true);
  d.verdict->setFont(big);
  d.verdict->setWordWrap(true);
  d.verdict->setTextInteractionFlags(Qt::TextSelectableByMouse);
  rightLayout->addWidget(d.verdict);
  d.tabs = new QTabWidget(right);
  rightLayout->addWidget(d.tabs, 1);

  auto* verdictSplit = new QSplitter(Qt::Vertical, d.tabs);
  auto* verdictTop = new QWidget(verdictSplit);
  auto* verdictLayout = new QVBoxLayout(verdictTop);
  d.summary = new QLabel(verdictTop);
  d.summary->setWordWrap(true);
  d.summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
  verdictLayout->addWidget(d.summary);
  d.parameters = makeTable({QStringLiteral("Parameter"), QStringLiteral("Fitted value"),
                            QStringLiteral("\u00b1 1 sigma"), QStringLiteral("Search bounds")},
                           verdictTop);
  d.parameters->setMinimumHeight(60);
  verdictLayout->addWidget(new QLabel(QStringLiteral("Parameters of the verdict:"), verdictTop));
  verdictLayout->addWidget(d.parameters, 1);
  auto* verdictBottom = new QWidget(verdictSplit);
  auto* candidatesLayout = new QVBoxLayout(verdictBottom);
  d.candidates =
      makeTable({QStringLiteral("Rank"), QStringLiteral("Candidate"),
                 QStringLiteral("Parameters\n\u00b1 1 sigma [bounds]"), QStringLiteral("k"),
                 QStringLiteral("Fit\nenergy"), QStringLiteral("Held-out\nenergy"),
                 QStringLiteral("Held-out\nNRMSE"), QStringLiteral("Shrink\n(all ch.)"),
                 QStringLiteral("Gap\nexplained"), QStringLiteral("Criterion")},
                verdictBottom);
  d.candidates->setWordWrap(true);
  // The parameters take the width left over (wrapped), but at least their header's and about
  // two parameters a line; on a narrow panel the table scrolls sideways rather than clip it.
  d.candidateColumns =
      new ColumnFiller(d.candidates, 2,
                       std::max(headerTextWidth(*d.candidates, 2),
                                QFontMetrics(d.candidates->font()).averageCharWidth() * 34));
  d.candidates->setToolTip(QStringLiteral(
      "Energies are mean square residuals over the floor (1 = at the floor). Criterion: "
      "N_eff ln(held-out energy) + k ln(N_eff), lower is better. Shrink (all ch.): of the mean "
      "held-out NRMSE over every channel against the nominal model's."));
  candidatesLayout->addWidget(
      new QLabel(QStringLiteral("Ranked candidates (energy: mean square residual over the floor, "
                                "1 = at the floor):"),
                 verdictBottom));
  candidatesLayout->addWidget(d.candidates, 1);
  verdictSplit->setStretchFactor(0, 1);
  verdictSplit->setStretchFactor(1, 2);
  d.tabs->addTab(verdictSplit, QStringLiteral("Verdict and candidates"));

  auto* locTab = new QWidget(d.tabs);
  auto* locLayout = new QVBoxLayout(locTab);
  auto* choice = new QHBoxLayout;
  d.runChoice = new QComboBox(locTab);
  d.channelChoice = new QComboBox(locTab);
  choice->addWidget(new QLabel(QStringLiteral("Run:"), locTab));
  choice->addWidget(d.runChoice, 1);
  choice->addWidget(new QLabel(QStringLiteral("Plotted channel:"), locTab));
  choice->addWidget(d.channelChoice);
  locLayout->addLayout(choice);
  auto* locSplit = new QSplitter(Qt::Vertical, locTab);
  auto* tablesTabs = new QTabWidget(locSplit);
  d.channels = makeTable(
      {QStringLiteral("Channel"), QStringLiteral("Floor"), QStringLiteral("RMS/floor\nbefore"),
       QStringLiteral("RMS/floor\nafter"), QStringLiteral("Significant\nbefore"),
       QStringLiteral("Significant\nafter"), QStringLiteral("NRMSE\nbefore"),
       QStringLiteral("NRMSE\nafter"), QStringLiteral("White\nafter")},
      tablesTabs);
  tablesTabs->addTab(d.channels, QStringLiteral("Channels vs floor"));
  d.findings =
      makeTable({QStringLiteral("Where"), QStringLiteral("Channel"), QStringLiteral("From"),
                 QStringLiteral("To"), QStringLiteral("Peak/floor"), QStringLiteral("Score"),
                 QStringLiteral("Shrink after")},
                tablesTabs);
  tablesTabs->addTab(d.findings, QStringLiteral("Time windows and frequency bands"));
  d.regions =
      makeTable({QStringLiteral("Channel"), QStringLiteral("Region"), QStringLiteral("Range"),
                 QStringLiteral("Samples"), QStringLiteral("RMS/floor before"),
                 QStringLiteral("RMS/floor after"), QStringLiteral("Score")},
                tablesTabs);
  tablesTabs->addTab(d.regions, QStringLiteral("Operating regions"));
  auto* plots = new QWidget(locSplit);
  auto* plotsLayout = new QHBoxLayout(plots);
  plotsLayout->setContentsMargins(0, 0, 0, 0);
  d.residualPlot.plot = new QwtPlot(plots);
  d.spectrumPlot.plot = new QwtPlot(plots);
  detail::applyThesisStyle(*d.residualPlot.plot, "time [s]", "residual", true);
  detail::applyThesisStyle(*d.spectrumPlot.plot, "frequency [Hz]", "residual PSD [dB]", true);
  detail::setLogX(*d.spectrumPlot.plot);
  for (QwtPlot* p : {d.residualPlot.plot, d.spectrumPlot.plot}) {
    // Small enough minimum that the panel fits beside the docks at 1366x768 (two plots of 300
    // px made the results pane at least 620 px wide and the tab cut it off on the right).
    p->setMinimumSize(180, 200);
    plotsLayout->addWidget(p);
  }
  locLayout->addWidget(locSplit, 1);
  d.tabs->addTab(locTab, QStringLiteral("Localisation"));

  d.heldOut =
      makeTable({QStringLiteral("Run"), QStringLiteral("Channel"), QStringLiteral("NRMSE before"),
                 QStringLiteral("NRMSE after"), QStringLiteral("Fit % before"),
                 QStringLiteral("Fit % after"), QStringLiteral("Energy before"),
                 QStringLiteral("Energy after"), QStringLiteral("Gap localised (in the shrink)")},
                d.tabs);
  d.tabs->addTab(d.heldOut, QStringLiteral("Held-out runs before/after"));
  splitter->setStretchFactor(0, 0);
  splitter->setStretchFactor(1, 1);
  splitter->setSizes({330, 1000});
  // The controls scroll sideways below their natural width rather than take half a narrow
  // panel: the results are what a short window is for.
  leftScroll->setHorizontalScrollBarPolicy(Qt::ScrollBarAsNeeded);
  leftScroll->setMinimumWidth(std::min(left->sizeHint().width() + 16, 240));

  d.tick = new QTimer(this);
  d.tick->setInterval(500);
  connect(d.tick, &QTimer::timeout, this, [this] {
    Impl& i = *impl_;
    const QString last = i.lines.isEmpty() ? QStringLiteral("starting") : i.lines.back();
    i.setStatus(QStringLiteral("%1 (%2 s): %3")
                    .arg(i.state == State::Cancelling ? QStringLiteral("Cancelling")
                                                      : QStringLiteral("Running"))
                    .arg(i.elapsed.elapsed() / 1000)
                    .arg(last));
  });

  connect(d.start, &QPushButton::clicked, this, [this] { start(); });
  connect(d.cancel, &QPushButton::clicked, this, [this] { cancel(); });
  connect(d.remove, &QPushButton::clicked, this, [this] {
    Impl& i = *impl_;
    QList<int> rows;
    for (const QModelIndex& index : i.runs->selectionModel()->selectedRows()) {
      rows << index.row();
    }
    std::sort(rows.begin(), rows.end(), std::greater<>());
    for (int r : rows) i.runs->removeRow(r);
    i.updateButtons();
  });
  connect(clear, &QPushButton::clicked, this, [this] { clearRuns(); });
  connect(d.runChoice, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          [this](int) { impl_->showLocalisation(); });
  connect(d.channelChoice, QOverload<int>::of(&QComboBox::currentIndexChanged), this,
          [this](int) { impl_->showPlots(); });
  connect(d.exportButton, &QPushButton::clicked, this, [this] {
    // Non-modal like every dialog of the workbench: the emergency stop stays clickable.
    auto* dialog = new QFileDialog(this, QStringLiteral("Export the diagnosis report"));
    dialog->setAttribute(Qt::WA_DeleteOnClose);
    dialog->setFileMode(QFileDialog::Directory);
    dialog->setOption(QFileDialog::ShowDirsOnly);
    dialog->setOption(QFileDialog::DontUseNativeDialog);
    dialog->setWindowModality(Qt::NonModal);
    connect(dialog, &QFileDialog::fileSelected, this, [this](const QString& dir) {
      try {
        exportReport(dir.toStdString());
        impl_->setStatus(QStringLiteral("Report written to ") + dir);
      } catch (const std::exception& e) {
        showMessage(this, QMessageBox::Warning, QStringLiteral("Export failed"),
                    toQString(e.what()));
      }
    });
    dialog->show();
  });
  connect(d.saveFile, &QPushButton::clicked, this, [this] {
    askFile(this, true, QStringLiteral("Save the augmented model"),
            QStringLiteral("augmented.toml"), QStringLiteral("Parameter files (*.toml)"),
            [this](const QString& path) {
              try {
                saveAugmentedFile(path.toStdString());
                impl_->setStatus(QStringLiteral("Augmented model written to ") + path);
              } catch (const std::exception& e) {
                showMessage(this, QMessageBox::Warning, QStringLiteral("Save failed"),
                            toQString(e.what()));
              }
            });
  });
  connect(d.saveSet, &QPushButton::clicked, this, [this] {
    askText(this, QStringLiteral("Save as parameter set"),
            QStringLiteral("Name of the parameter set (the augmented model):"),
            [this](const QString& name) {
              try {
                const db::ParameterSetId id = saveAugmentedParameterSet(name.toStdString());
                impl_->setStatus(QStringLiteral("Saved as parameter set %1").arg(id));
              } catch (const std::exception& e) {
                showMessage(this, QMessageBox::Warning, QStringLiteral("Save failed"),
                            toQString(e.what()));
              }
            });
  });
  d.updateButtons();
}

DiagnosisPanel::~DiagnosisPanel() {
  if (impl_->cancelFlag) *impl_->cancelFlag = true;
  impl_->joinWorker();
}

void DiagnosisPanel::setDatabase(db::RunDatabase* database) {
  // The listed ids belong to the previous database.
  if (database != impl_->database && !busy()) impl_->runs->setRowCount(0);
  impl_->database = database;
  impl_->updateButtons();
}

void DiagnosisPanel::setRunner(DiagnosisRunner runner) { impl_->runner = std::move(runner); }

void DiagnosisPanel::addRuns(const std::vector<db::RunId>& runs, bool diagnoseOn) {
  Impl& d = *impl_;
  for (db::RunId id : runs) {
    int row = d.rowOf(id);
    if (row < 0) {
      row = d.runs->rowCount();
      d.runs->insertRow(row);
      auto* idItem = new QTableWidgetItem(QString::number(id));
      idItem->setData(Qt::UserRole, static_cast<qlonglong>(id));
      d.runs->setItem(row, 0, idItem);
      QString name;
      if (d.database != nullptr) {
        try {
          const db::RunSpec spec = d.database->run(id).spec;
          name = toQString(spec.controller + ", " + spec.startedAt);
        } catch (const std::exception& e) {
          name = QStringLiteral("(not in the database)");
        }
      }
      d.runs->setItem(row, 1, new QTableWidgetItem(name));
      auto* role = new QComboBox(d.runs);
      role->addItems({QStringLiteral("diagnose on"), QStringLiteral("hold out")});
      d.runs->setCellWidget(row, 2, role);
    }
    auto* role = qobject_cast<QComboBox*>(d.runs->cellWidget(row, 2));
    role->setCurrentIndex(diagnoseOn ? 0 : 1);
  }
  d.updateButtons();
}

void DiagnosisPanel::clearRuns() {
  if (busy()) return;
  impl_->runs->setRowCount(0);
  impl_->updateButtons();
}

DiagnosisRequest DiagnosisPanel::request() const {
  const Impl& d = *impl_;
  DiagnosisRequest r;
  const bool loro = d.leaveOneOut->isChecked();
  for (int row = 0; row < d.runs->rowCount(); ++row) {
    const db::RunId id = d.runs->item(row, 0)->data(Qt::UserRole).toLongLong();
    const auto* role = qobject_cast<QComboBox*>(d.runs->cellWidget(row, 2));
    if (loro || role->currentIndex() == 0) {
      r.diagnosis.push_back(id);
    } else {
      r.heldOut.push_back(id);
    }
  }
  for (const QString& e : d.effects->text().split(QLatin1Char(','), Qt::SkipEmptyParts)) {
    if (!e.trimmed().isEmpty()) r.effects.push_back(e.trimmed().toStdString());
  }
  r.jobs = d.jobs->value();
  r.fitSeconds = d.fitSeconds->value();
  return r;
}

void DiagnosisPanel::setLeaveOneRunOut(bool on) { impl_->leaveOneOut->setChecked(on); }

void DiagnosisPanel::setEffects(const std::vector<std::string>& effects) {
  QStringList list;
  for (const auto& e : effects) list << toQString(e);
  impl_->effects->setText(list.join(QStringLiteral(", ")));
}

void DiagnosisPanel::setJobs(int jobs) { impl_->jobs->setValue(jobs); }
void DiagnosisPanel::setFitSeconds(double seconds) { impl_->fitSeconds->setValue(seconds); }

bool DiagnosisPanel::start() {
  Impl& d = *impl_;
  if (busy()) {
    d.setStatus(QStringLiteral("A diagnosis is running: cancel it first."));
    return false;
  }
  if (!d.runner) {
    d.setStatus(QStringLiteral("The diagnosis is not available here (no runner)."));
    return false;
  }
  const DiagnosisRequest req = request();
  if (req.diagnosis.empty()) {
    d.setStatus(
        QStringLiteral("No run to diagnose on: add runs from the run browser and mark at "
                       "least one \"diagnose on\"."));
    return false;
  }
  if (req.diagnosis.size() == 1 && req.heldOut.empty()) {
    d.setStatus(
        QStringLiteral("One run and nothing held out: hold out a second run, or diagnose "
                       "on two or more runs with leave-one-run-out."));
    return false;
  }
  d.joinWorker();
  d.lines.clear();
  d.cancelFlag = std::make_shared<std::atomic<bool>>(false);
  d.state = State::Running;
  d.elapsed.start();
  d.tick->start();
  d.setStatus(QStringLiteral("Running: starting"));
  d.updateButtons();
  std::shared_ptr<std::atomic<bool>> flag = d.cancelFlag;
  DiagnosisRunner runner = d.runner;
  d.worker = std::thread([this, flag, runner, req] {
#ifdef __linux__
    // Below the GUI and far below the control thread; the engine's job threads inherit it.
    setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
#endif
    const DiagnosisProgress progress = [this](const std::string& line) {
      QMetaObject::invokeMethod(
          this,
          [this, text = QString::fromStdString(line)] {
            impl_->lines << text;
            emit progressed(text);
          },
          Qt::QueuedConnection);
    };
    auto outcome = std::make_shared<DiagnosisOutcome>();
    QString error;
    try {
      *outcome = runner(req, *flag, progress);
    } catch (const std::exception& e) {
      error = QString::fromStdString(e.what());
      if (error.isEmpty()) error = QStringLiteral("unknown error");
    } catch (...) {
      error = QStringLiteral("unknown error");
    }
    const bool cancelled = flag->load();
    QMetaObject::invokeMethod(
        this,
        [this, outcome, error, cancelled] {
          Impl& i = *impl_;
          i.joinWorker();
          i.tick->stop();
          const double seconds = static_cast<double>(i.elapsed.elapsed()) / 1000.0;
          if (cancelled) {
            i.state = State::Cancelled;
            i.setStatus(
                QStringLiteral("Cancelled after %1 s; nothing was saved.").arg(seconds, 0, 'f', 1));
          } else if (!error.isEmpty()) {
            i.state = State::Failed;
            i.setStatus(QStringLiteral("Diagnosis failed: ") + error);
          } else {
            try {
              showOutcome(*outcome);
              i.state = State::Finished;
              i.setStatus(QStringLiteral("Finished in %1 s.").arg(seconds, 0, 'f', 1));
            } catch (const std::exception& e) {
              i.state = State::Failed;
              i.setStatus(QStringLiteral("Diagnosis failed: ") + toQString(e.what()));
            }
          }
          i.updateButtons();
          emit diagnosisEnded();
        },
        Qt::QueuedConnection);
  });
  return true;
}

void DiagnosisPanel::cancel() {
  Impl& d = *impl_;
  if (d.state != State::Running || !d.cancelFlag) return;
  *d.cancelFlag = true;
  d.state = State::Cancelling;
  d.setStatus(QStringLiteral("Cancelling: the diagnosis stops at its next simulation."));
  d.updateButtons();
}

DiagnosisPanel::State DiagnosisPanel::state() const { return impl_->state; }
bool DiagnosisPanel::busy() const {
  return impl_->state == State::Running || impl_->state == State::Cancelling;
}
QString DiagnosisPanel::statusText() const { return impl_->status; }
QStringList DiagnosisPanel::progressLines() const { return impl_->lines; }
bool DiagnosisPanel::hasOutcome() const { return impl_->hasOutcome; }
const DiagnosisOutcome& DiagnosisPanel::outcome() const { return impl_->outcome; }

void DiagnosisPanel::showOutcome(const DiagnosisOutcome& outcome) {
  const json& r = outcome.report;
  if (!r.is_object() || reportText(r, "schema") != "rigbench-diagnosis/1") {
    throw std::invalid_argument(
        "DiagnosisPanel: the report is not a rigbench-diagnosis/1 document");
  }
  if (!r.contains("verdict") || !r.at("verdict").is_object() || !r.at("verdict").contains("kind")) {
    throw std::invalid_argument("DiagnosisPanel: the report has no verdict.kind");
  }
  Impl& d = *impl_;
  d.outcome = outcome;
  d.hasOutcome = true;
  const json& v = d.outcome.report.at("verdict");
  const std::string kind = reportText(v, "kind");
  QStringList effects;
  if (v.contains("effects")) {
    for (const json& e : v.at("effects")) effects << toQString(e.get<std::string>());
  }
  QString headline = QStringLiteral("Verdict: ") + toQString(kind);
  if (!effects.isEmpty())
    headline += QStringLiteral(" \u2014 ") + effects.join(QStringLiteral(" + "));
  headline += QStringLiteral("  (confidence %1)").arg(fmt(num(v, "confidence"), 2));
  d.verdict->setText(headline);
  QPalette pal = d.verdict->palette();
  pal.setColor(QPalette::WindowText, verdictColor(kind));
  d.verdict->setPalette(pal);

  const json held = reportObject(r, "heldOut");
  const json energy = reportObject(r, "residualEnergy");
  QStringList heldRuns;
  if (held.contains("runs")) {
    for (const json& n : held.at("runs")) heldRuns << toQString(n.get<std::string>());
  }
  const std::string mode = reportText(held, "mode");
  d.summary->setText(
      toQString(reportText(v, "reason")) + QStringLiteral(".<br>") +
      QStringLiteral("Held out: <b>%1</b>%2 (%3). Held-out NRMSE shrink <b>%4</b> (%5). Mean "
                     "held-out NRMSE over every channel %6 (nominal) \u2192 %7 (augmented): "
                     "shrink %8. Residual energy of the nominal model (1 = at the floor): %9 on "
                     "the diagnosis runs, %10 held out. LVDT noise %11 \u00d7 the model's.")
          .arg(toQString(mode),
               mode == "leave-one-run-out"
                   ? QStringLiteral(", no held-out runs given: each run predicted by a fit "
                                    "made without it")
                   : QString(),
               heldRuns.join(QStringLiteral(", ")), percent(num(held, "shrink")),
               reportText(held, "shrinkBasis") == "localised"
                   ? QStringLiteral("over the %1 of %2 channels where the gap was localised: "
                                    "%3 \u2192 %4")
                         .arg(fmt(num(held, "localisedChannels"), 6),
                              fmt(num(held, "comparedChannels"), 6),
                              fmt(num(held, "nrmseBeforeLocalised"), 3),
                              fmt(num(held, "nrmseAfterLocalised"), 3))
                   : QStringLiteral("over every channel: no gap was localised"),
               fmt(num(held, "nrmseBefore"), 3), fmt(num(held, "nrmseAfter"), 3),
               percent(num(held, "shrinkAllChannels")), fmt(num(energy, "nominalDiagnosis"), 3),
               fmt(num(energy, "nominalHeldOut"), 3), fmt(num(r, "lvdtNoiseRatio"), 3)));
  d.summary->setTextFormat(Qt::RichText);

  d.parameters->setRowCount(0);
  if (v.contains("parameters") && v.at("parameters").is_object()) {
    for (const auto& [k, val] : v.at("parameters").items()) {
      appendRow(*d.parameters,
                {toQString(k), fmt(val.is_number() ? val.get<double>() : kNaN, 4),
                 fmt(v.contains("uncertainty") ? num(v.at("uncertainty"), k.c_str()) : kNaN, 2),
                 boundsText(d.outcome.bounds, k)});
    }
  }
  d.candidates->setRowCount(0);
  if (r.contains("candidates")) {
    for (const json& c : r.at("candidates")) {
      // Shrink of the mean held-out NRMSE against the nominal model's (heldOut.nrmseBefore).
      const double before = num(held, "nrmseBefore");
      const double shrink = before > 0.0 ? 1.0 - num(c, "heldOutNrmse") / before : kNaN;
      appendRow(*d.candidates,
                {fmt(reportNumber(c, "rank"), 6), toQString(reportText(c, "name")),
                 parameterSummary(c, d.outcome.bounds), fmt(reportNumber(c, "parameterCount"), 6),
                 fmt(num(c, "fitEnergy"), 4), fmt(num(c, "heldOutEnergy"), 4),
                 fmt(num(c, "heldOutNrmse"), 3), percent(shrink), percent(num(c, "explained")),
                 fmt(num(c, "criterion"), 6)});
    }
  }
  d.candidateColumns->fit();
  d.candidates->resizeRowsToContents();
  d.heldOut->setRowCount(0);
  if (r.contains("runs")) {
    for (const json& run : r.at("runs")) {
      const bool isHeld = reportFlag(run, "heldOut") || mode == "leave-one-run-out";
      if (!isHeld || !run.contains("channels")) continue;
      for (const json& c : run.at("channels")) {
        appendRow(*d.heldOut, {toQString(reportText(run, "name")),
                               toQString(reportText(c, "channel")), fmt(num(c, "nrmseBefore"), 3),
                               fmt(num(c, "nrmseAfter"), 3), fmt(num(c, "fitPercentBefore"), 3),
                               fmt(num(c, "fitPercentAfter"), 3), fmt(num(c, "energyBefore"), 3),
                               fmt(num(c, "energyAfter"), 3), yesNo(c, "significantBefore")});
      }
    }
  }
  d.showRunChoice();
  d.updateButtons();
}

void DiagnosisPanel::Impl::showRunChoice() {
  const QSignalBlocker block(runChoice);
  runChoice->clear();
  const json& r = outcome.report;
  if (r.contains("runs")) {
    for (const json& run : r.at("runs")) {
      const std::string name = reportText(run, "name");
      runChoice->addItem(
          toQString(name) + (reportFlag(run, "heldOut") ? QStringLiteral(" (held out)")
                                                        : QStringLiteral(" (diagnosis)")),
          toQString(name));
    }
  }
  runChoice->setCurrentIndex(runChoice->count() > 0 ? 0 : -1);
  showLocalisation();
}

void DiagnosisPanel::Impl::showLocalisation() {
  channels->setRowCount(0);
  findings->setRowCount(0);
  regions->setRowCount(0);
  const std::string name = runChoice->currentData().toString().toStdString();
  const json* run = nullptr;
  if (outcome.report.contains("runs")) {
    for (const json& r : outcome.report.at("runs")) {
      if (reportText(r, "name") == name) run = &r;
    }
  }
  const QString previous = channelChoice->currentText();
  {
    const QSignalBlocker block(channelChoice);
    channelChoice->clear();
    for (const DiagnosisChannelCurves& c : outcome.curves) {
      if (c.run == name) channelChoice->addItem(toQString(c.channel));
    }
    int index = channelChoice->findText(previous.isEmpty() ? QStringLiteral("gamma") : previous);
    if (index < 0) index = channelChoice->findText(QStringLiteral("gamma"));
    channelChoice->setCurrentIndex(index >= 0 ? index : (channelChoice->count() > 0 ? 0 : -1));
  }
  if (run != nullptr) {
    if (run->contains("channels")) {
      for (const json& c : (*run).at("channels")) {
        const std::string ch = reportText(c, "channel");
        const std::string unit = diagnosisChannelUnit(ch);
        appendRow(*channels,
                  {toQString(ch),
                   fmt(num(c, "floor"), 3) + (unit.empty() || unit == "-"
                                                  ? QString()
                                                  : QString(QStringLiteral(" ") + toQString(unit))),
                   fmt(num(c, "ratioToFloorBefore"), 3), fmt(num(c, "ratioToFloorAfter"), 3),
                   yesNo(c, "significantBefore"), yesNo(c, "significantAfter"),
                   fmt(num(c, "nrmseBefore"), 3), fmt(num(c, "nrmseAfter"), 3),
                   c.contains("whitenessAfter") ? yesNo(c.at("whitenessAfter"), "white")
                                                : QStringLiteral("-")});
      }
    }
    const json loc = reportObject(*run, "localisation");
    if (loc.contains("windows")) {
      for (const json& w : loc.at("windows")) {
        appendRow(*findings,
                  {QStringLiteral("time window"), toQString(reportText(w, "channel")),
                   fmt(num(w, "start"), 4) + QStringLiteral(" s"),
                   fmt(num(w, "end"), 4) + QStringLiteral(" s"), fmt(num(w, "peakRatio"), 3),
                   fmt(num(w, "score"), 3), percent(num(w, "shrink"))});
      }
    }
    if (loc.contains("bands")) {
      for (const json& b : loc.at("bands")) {
        appendRow(*findings,
                  {QStringLiteral("frequency band"), toQString(reportText(b, "channel")),
                   fmt(num(b, "fLowHz"), 4) + QStringLiteral(" Hz"),
                   fmt(num(b, "fHighHz"), 4) + QStringLiteral(" Hz"), fmt(num(b, "peakRatio"), 3),
                   fmt(num(b, "score"), 3), percent(num(b, "powerShrink"))});
      }
    }
    if (loc.contains("regions")) {
      for (const json& g : loc.at("regions")) {
        const std::string var = reportText(g, "variable");
        QString range;
        if (var == "high_flow" || var == "contact") {
          range = num(g, "low") > 0.5 ? QStringLiteral("yes") : QStringLiteral("no");
        } else {
          const char* unit = var == "angle" ? "rad" : var == "velocity" ? "rad/s" : "N";
          range = QStringLiteral("%1 to %2 %3")
                      .arg(fmt(num(g, "low"), 3), fmt(num(g, "high"), 3), toQString(unit));
        }
        appendRow(*regions, {toQString(reportText(g, "channel")), toQString(var), range,
                             fmt(num(g, "samples"), 6), fmt(num(g, "ratioToFloorBefore"), 3),
                             fmt(num(g, "ratioToFloorAfter"), 3), fmt(num(g, "score"), 3)});
      }
    }
    if (loc.contains("error")) {
      appendRow(*findings, {QStringLiteral("not localised"), QString(),
                            toQString(loc.at("error").get<std::string>())});
    }
  }
  showPlots();
}

void DiagnosisPanel::Impl::showPlots() {
  residualPlot.clear();
  spectrumPlot.clear();
  const std::string run = runChoice->currentData().toString().toStdString();
  const std::string channel = channelChoice->currentText().toStdString();
  const DiagnosisChannelCurves* curves = nullptr;
  for (const DiagnosisChannelCurves& c : outcome.curves) {
    if (c.run == run && c.channel == channel) curves = &c;
  }
  const std::string unit = diagnosisChannelUnit(channel);
  const std::string unitText = unit.empty() ? std::string() : " [" + unit + "]";
  residualPlot.plot->setAxisTitle(QwtPlot::yLeft, toQString("residual " + channel + unitText));
  residualPlot.plot->setTitle(QString());
  const std::string psdUnit = unit.empty() || unit == "-" ? std::string("1") : unit;
  spectrumPlot.plot->setAxisTitle(QwtPlot::yLeft,
                                  toQString("residual PSD [dB re 1 " + psdUnit + "^2/Hz]"));
  if (curves != nullptr) {
    residualPlot.addCurve(QStringLiteral("nominal"), curves->t, curves->residualBefore,
                          detail::seriesColor(0), Qt::SolidLine);
    residualPlot.addCurve(QStringLiteral("augmented"), curves->t, curves->residualAfter,
                          detail::seriesColor(1), Qt::SolidLine);
    if (curves->floorSigma > 0.0 && !curves->t.empty()) {
      const std::vector<double> x{curves->t.front(), curves->t.back()};
      residualPlot.addCurve(QStringLiteral("floor (\u00b11 sigma)"), x,
                            {curves->floorSigma, curves->floorSigma}, QColor(Qt::darkGray),
                            Qt::DashLine);
      residualPlot.addCurve(QString(), x, {-curves->floorSigma, -curves->floorSigma},
                            QColor(Qt::darkGray), Qt::DashLine);
    }
    bool named = false;
    for (const auto& [a, b] : reportWindows(outcome.report, run, channel)) {
      residualPlot.addSpan(a, b, named ? QString() : QStringLiteral("windows above the floor"));
      named = true;
    }
    const auto db = [&](const std::vector<double>& s) {
      std::vector<double> out(s.size(), kNaN);
      for (std::size_t k = 0; k < s.size(); ++k) {
        if (s[k] > 0.0 && k < curves->frequencyHz.size() && curves->frequencyHz[k] > 0.0) {
          out[k] = 10.0 * std::log10(s[k]);
        }
      }
      return out;
    };
    spectrumPlot.addCurve(QStringLiteral("nominal"), curves->frequencyHz,
                          db(curves->spectrumBefore), detail::seriesColor(0), Qt::SolidLine);
    spectrumPlot.addCurve(QStringLiteral("augmented"), curves->frequencyHz,
                          db(curves->spectrumAfter), detail::seriesColor(1), Qt::SolidLine);
    spectrumPlot.addCurve(QStringLiteral("floor"), curves->frequencyHz, db(curves->floorSpectrum),
                          QColor(Qt::darkGray), Qt::DashLine);
    named = false;
    for (const auto& [a, b] : reportBands(outcome.report, run, channel)) {
      spectrumPlot.addSpan(std::max(a, 1e-3), b,
                           named ? QString() : QStringLiteral("bands above the floor"));
      named = true;
    }
  }
  for (QwtPlot* p : {residualPlot.plot, spectrumPlot.plot}) {
    p->setAxisAutoScale(QwtPlot::xBottom);
    p->setAxisAutoScale(QwtPlot::yLeft);
    p->replot();
  }
}

bool DiagnosisPanel::selectCurves(const std::string& run, const std::string& channel) {
  Impl& d = *impl_;
  const int r = d.runChoice->findData(toQString(run));
  if (r < 0) return false;
  d.runChoice->setCurrentIndex(r);
  const int c = d.channelChoice->findText(toQString(channel));
  if (c < 0) return false;
  d.channelChoice->setCurrentIndex(c);
  return true;
}

namespace {

void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path.string());
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

std::string fileStem(const std::string& name) {
  std::string s;
  for (char c : name) s += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return s;
}

}  // namespace

void DiagnosisPanel::exportReport(const std::string& dir) const {
  const Impl& d = *impl_;
  if (!d.hasOutcome) throw std::logic_error("DiagnosisPanel.exportReport: no diagnosis to export");
  const std::filesystem::path out(dir);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw std::runtime_error("cannot create " + out.string() + ": " + ec.message());
  writeText(out / "diagnosis.json", d.outcome.report.dump(2) + "\n");
  writeText(out / "augmented.toml", d.outcome.augmentedToml);
  const std::string channel = d.channelChoice->currentText().isEmpty()
                                  ? std::string("gamma")
                                  : d.channelChoice->currentText().toStdString();
  for (const char* ext : {".png", ".svg"}) {
    try {
      renderFigure(candidatesFigure(d.outcome.report),
                   (out / (std::string("candidates") + ext)).string(), 900, 450);
    } catch (const std::invalid_argument&) {
      // A report without candidates (a verdict read back from an older file): no figure.
    }
    for (const DiagnosisChannelCurves& c : d.outcome.curves) {
      if (c.channel != channel) continue;
      const std::string stem = fileStem(c.run) + "_" + fileStem(c.channel);
      try {
        renderFigure(residualFigure(c, reportWindows(d.outcome.report, c.run, c.channel)),
                     (out / ("residual_" + stem + ext)).string(), 900, 500);
        renderFigure(spectrumFigure(c, reportBands(d.outcome.report, c.run, c.channel)),
                     (out / ("spectrum_" + stem + ext)).string(), 900, 500);
      } catch (const std::invalid_argument&) {
        // A channel without finite samples has nothing to draw.
      }
    }
  }
}

void DiagnosisPanel::saveAugmentedFile(const std::string& path) const {
  if (!impl_->hasOutcome) {
    throw std::logic_error("DiagnosisPanel.saveAugmentedFile: no diagnosis to save");
  }
  writeText(path, impl_->outcome.augmentedToml);
}

db::ParameterSetId DiagnosisPanel::saveAugmentedParameterSet(const std::string& name) {
  const Impl& d = *impl_;
  if (!d.hasOutcome) {
    throw std::logic_error("DiagnosisPanel.saveAugmentedParameterSet: no diagnosis to save");
  }
  if (d.database == nullptr) {
    throw std::logic_error("DiagnosisPanel.saveAugmentedParameterSet: no run database");
  }
  db::ParameterSet set;
  // Runs recorded without a rig name: the set goes to the workbench's default rig.
  set.rigId = d.outcome.rigId != 0 ? d.outcome.rigId : d.database->findOrAddRig("rigbench");
  set.kind = db::ParameterSetKind::Model;
  set.name = name;
  set.content = d.outcome.augmentedToml;
  set.provenance = d.outcome.provenance;
  return d.database->addParameterSet(set);
}

QLabel& DiagnosisPanel::verdictLabel() { return *impl_->verdict; }
QLabel& DiagnosisPanel::summaryLabel() { return *impl_->summary; }
QTableWidget& DiagnosisPanel::runTable() { return *impl_->runs; }
QTableWidget& DiagnosisPanel::parameterTable() { return *impl_->parameters; }
QTableWidget& DiagnosisPanel::candidateTable() { return *impl_->candidates; }
QTableWidget& DiagnosisPanel::channelTable() { return *impl_->channels; }
QTableWidget& DiagnosisPanel::regionTable() { return *impl_->regions; }
QTableWidget& DiagnosisPanel::heldOutTable() { return *impl_->heldOut; }
QTabWidget& DiagnosisPanel::resultTabs() { return *impl_->tabs; }
QPushButton& DiagnosisPanel::startButton() { return *impl_->start; }
QPushButton& DiagnosisPanel::cancelButton() { return *impl_->cancel; }

}  // namespace rigbench::widgets
