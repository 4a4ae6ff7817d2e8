#include "widgets/runBrowser.h"

#include <algorithm>
#include <stdexcept>

#include <QCoreApplication>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QProgressDialog>
#include <QPushButton>
#include <QScrollArea>
#include <QSortFilterProxyModel>
#include <QSplitter>
#include <QTableView>
#include <QVBoxLayout>

#include "db/calibrationStore.h"
#include "db/matExport.h"
#include "db/rigLogTransfer.h"
#include "widgets/channelPlot.h"
#include "widgets/nonModalDialogs.h"
#include "widgets/plotStyle.h"
#include "widgets/runTableModel.h"

namespace rigbench::widgets {

using detail::toQString;

struct RunBrowser::Impl {
  db::RunDatabase* database = nullptr;
  RunTableModel* model = nullptr;
  QSortFilterProxyModel* proxy = nullptr;
  QLineEdit* search = nullptr;
  QTableView* table = nullptr;
  ChannelPlot* plot = nullptr;
  QDoubleSpinBox* tolerance = nullptr;
  QLabel* title = nullptr;
  QLabel* details = nullptr;  ///< which calibrations the reviewed runs ran with
  std::vector<db::RunId> opened;

  void requireOpen(const char* what) const {
    if (opened.empty()) {
      throw std::logic_error(std::string("RunBrowser.") + what + ": no run is open");
    }
  }
};

RunBrowser::RunBrowser(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  auto* splitter = new QSplitter(Qt::Vertical, this);
  layout->addWidget(splitter);

  auto* top = new QWidget(splitter);
  auto* topLayout = new QVBoxLayout(top);
  topLayout->setContentsMargins(0, 0, 0, 0);
  impl_->search = new QLineEdit(top);
  impl_->search->setPlaceholderText(tr("Search runs (id, date, controller, outcome, tags, notes)"));
  impl_->search->setClearButtonEnabled(true);
  topLayout->addWidget(impl_->search);
  impl_->model = new RunTableModel(this);
  impl_->proxy = new QSortFilterProxyModel(this);
  impl_->proxy->setSourceModel(impl_->model);
  impl_->proxy->setFilterKeyColumn(-1);
  impl_->proxy->setFilterCaseSensitivity(Qt::CaseInsensitive);
  impl_->proxy->setSortCaseSensitivity(Qt::CaseInsensitive);
  connect(impl_->search, &QLineEdit::textChanged, impl_->proxy,
          &QSortFilterProxyModel::setFilterFixedString);
  impl_->table = new QTableView(top);
  impl_->table->setModel(impl_->proxy);
  impl_->table->setSortingEnabled(true);
  impl_->table->sortByColumn(RunTableModel::Id, Qt::DescendingOrder);
  impl_->table->setSelectionBehavior(QAbstractItemView::SelectRows);
  impl_->table->setSelectionMode(QAbstractItemView::ExtendedSelection);
  impl_->table->verticalHeader()->hide();
  impl_->table->horizontalHeader()->setStretchLastSection(true);
  impl_->table->setAlternatingRowColors(true);
  topLayout->addWidget(impl_->table);

  auto* buttons = new QHBoxLayout();
  auto* open = new QPushButton(tr("Review / overlay selected"), top);
  open->setToolTip(tr("One run: review it; several: overlay them and show their difference"));
  buttons->addWidget(open);
  buttons->addWidget(new QLabel(tr("tolerance:"), top));
  impl_->tolerance = new QDoubleSpinBox(top);
  impl_->tolerance->setRange(0.0, 1e9);
  impl_->tolerance->setDecimals(4);
  impl_->tolerance->setToolTip(tr("Absolute tolerance of the difference, in each channel's unit"));
  buttons->addWidget(impl_->tolerance);
  auto* annotateButton = new QPushButton(tr("Annotate at C1…"), top);
  auto* exportPlotButton = new QPushButton(tr("Export plot…"), top);
  auto* exportDataButton = new QPushButton(tr("Export data…"), top);
  buttons->addWidget(annotateButton);
  auto* diagnoseButton = new QPushButton(tr("Diagnose selected runs"), top);
  diagnoseButton->setToolTip(
      tr("Put the selected runs into the Diagnosis panel (sim-to-real gap diagnosis)"));
  buttons->addWidget(diagnoseButton);
  buttons->addStretch(1);
  buttons->addWidget(exportPlotButton);
  buttons->addWidget(exportDataButton);
  topLayout->addLayout(buttons);

  auto* bottom = new QWidget(splitter);
  auto* bottomLayout = new QVBoxLayout(bottom);
  bottomLayout->setContentsMargins(0, 0, 0, 0);
  impl_->title = new QLabel(tr("Select a run and press Review (or double-click it)."), bottom);
  bottomLayout->addWidget(impl_->title);
  impl_->details = new QLabel(bottom);
  impl_->details->setWordWrap(true);
  impl_->details->setTextInteractionFlags(Qt::TextSelectableByMouse);
  impl_->details->hide();
  bottomLayout->addWidget(impl_->details);
  impl_->plot = new ChannelPlot;
  // The review plots scroll: overlaying runs adds plots, and the browser must not force its
  // height on the window.
  auto* plots = new QScrollArea(bottom);
  plots->setWidget(impl_->plot);
  plots->setWidgetResizable(true);
  plots->setFrameShape(QFrame::NoFrame);
  bottomLayout->addWidget(plots, 1);
  splitter->setStretchFactor(0, 1);
  splitter->setStretchFactor(1, 3);
  splitter->setSizes({220, 680});
  impl_->table->setMinimumHeight(120);

  // Every dialog here is non-modal (widgets/nonModalDialogs.h): the main window's emergency stop
  // stays clickable while one is open.
  auto guarded = [this](auto action) {
    try {
      action();
    } catch (const std::exception& e) {
      showMessage(this, QMessageBox::Warning, tr("Run browser"), QString::fromStdString(e.what()));
    }
  };
  auto openSelected = [this, guarded] {
    guarded([this] {
      std::vector<db::RunId> ids;
      const QModelIndexList rows = impl_->table->selectionModel()->selectedRows();
      for (const QModelIndex& index : rows) {
        ids.push_back(index.data(Qt::UserRole).toLongLong());
      }
      std::sort(ids.begin(), ids.end());
      if (!ids.empty()) openRuns(ids);
    });
  };
  connect(open, &QPushButton::clicked, this, openSelected);
  connect(diagnoseButton, &QPushButton::clicked, this, [this] {
    const std::vector<db::RunId> ids = selectedRuns();
    if (!ids.empty()) emit diagnoseRequested(ids);
  });
  connect(impl_->table, &QTableView::doubleClicked, this, openSelected);
  connect(impl_->tolerance, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this, guarded](double v) { guarded([this, v] { impl_->plot->setTolerance(v); }); });
  connect(annotateButton, &QPushButton::clicked, this, [this, guarded] {
    guarded([this, guarded] {
      impl_->requireOpen("annotate");
      const auto t = impl_->plot->cursorReadout().t1;
      if (!t) throw std::logic_error("Place cursor C1 (left click on a plot) first.");
      const double at = *t;
      askText(this, tr("Annotate run %1").arg(impl_->opened[0]), tr("Note at t = %1 s:").arg(at),
              [this, guarded, at](const QString& text) {
                guarded([this, at, &text] { annotate(at, text.toStdString()); });
              });
    });
  });
  connect(exportPlotButton, &QPushButton::clicked, this, [this, guarded] {
    guarded([this, guarded] {
      impl_->requireOpen("exportPlot");
      askFile(this, true, tr("Export plot"), QStringLiteral("run%1.png").arg(impl_->opened[0]),
              tr("PNG image (*.png);;SVG drawing (*.svg);;PDF document (*.pdf)"),
              [this, guarded](const QString& path) {
                guarded([this, &path] { exportPlot(path.toStdString()); });
              });
    });
  });
  const auto exportData = [this](const QString& path) {
    // A long run takes seconds to export: show progress (after 0.4 s) and let Cancel stop it.
    // The progress box blocks no window; the browser is disabled until the export ends instead.
    QProgressDialog dialog(tr("Exporting run %1 to %2").arg(impl_->opened[0]).arg(path),
                           tr("Cancel"), 0, 1000, this);
    dialog.setWindowModality(Qt::NonModal);
    dialog.setMinimumDuration(400);
    setEnabled(false);
    QElapsedTimer sinceEvents;
    sinceEvents.start();
    const db::Progress progress = [&dialog, &sinceEvents](double f) {
      dialog.setValue(static_cast<int>(f * 1000.0));
      // A non-modal progress box does not process events itself: the GUI timer (telemetry, the
      // run's end) and Cancel need them, at the GUI's own pace.
      if (sinceEvents.elapsed() >= 20) {
        QCoreApplication::processEvents();
        sinceEvents.restart();
      }
      return !dialog.wasCanceled();
    };
    try {
      if (path.endsWith(QStringLiteral(".mat"), Qt::CaseInsensitive)) {
        exportMat(path.toStdString(), progress);
      } else {
        exportCsv(path.toStdString(), progress);
      }
      setEnabled(true);
    } catch (const db::Cancelled&) {
      setEnabled(true);
      dialog.reset();
      showMessage(this, QMessageBox::Information, tr("Export cancelled"),
                  tr("The export was cancelled: %1 was not written (a file of that "
                     "name from before is unchanged).")
                      .arg(path));
    } catch (...) {
      setEnabled(true);
      throw;
    }
  };
  connect(exportDataButton, &QPushButton::clicked, this, [this, guarded, exportData] {
    guarded([this, guarded, exportData] {
      impl_->requireOpen("exportData");
      askFile(this, true, tr("Export data"), QStringLiteral("run%1.csv").arg(impl_->opened[0]),
              tr("Rig log CSV (*.csv);;MATLAB file (*.mat)"),
              [guarded, exportData](const QString& path) {
                guarded([&exportData, &path] { exportData(path); });
              });
    });
  });
}

RunBrowser::~RunBrowser() = default;

void RunBrowser::setDatabase(db::RunDatabase* database) {
  impl_->database = database;
  impl_->plot->setDatabase(database);
  impl_->opened.clear();
  refresh();
}

void RunBrowser::refresh() {
  impl_->model->setRuns(impl_->database ? impl_->database->findRuns() : std::vector<db::RunInfo>{});
  impl_->table->resizeColumnsToContents();
}

void RunBrowser::setSearchText(const QString& text) { impl_->search->setText(text); }

QString runCalibrationsText(db::RunDatabase& database, db::RunId run) {
  std::vector<db::RunCalibration> calibrations;
  try {
    db::CalibrationStore store(database);
    calibrations = store.runCalibrationDetails(run);
  } catch (const std::invalid_argument&) {
    // An in-memory database has no calibration store: the run's own calibration id.
    const db::RunInfo info = database.run(run);
    if (info.spec.calibrationId) calibrations.push_back({*info.spec.calibrationId, "", "", ""});
  }
  if (calibrations.empty()) {
    return QObject::tr("Ran with no calibration (the parameter file's values).");
  }
  QStringList items;
  for (const db::RunCalibration& c : calibrations) {
    QString item = QObject::tr("calibration %1").arg(c.id);
    QStringList about;
    if (!c.kind.empty()) about << toQString(c.kind);
    if (!c.name.empty()) about << QStringLiteral("'%1'").arg(toQString(c.name));
    if (!about.isEmpty()) item += QStringLiteral(" (%1)").arg(about.join(QLatin1Char(' ')));
    items << item;
  }
  return QObject::tr("Ran with %1.").arg(items.join(QStringLiteral(", ")));
}

QString RunBrowser::detailsText() const { return impl_->details->text(); }

int RunBrowser::visibleRunCount() const { return impl_->proxy->rowCount(); }

db::RunId RunBrowser::visibleRunId(int row) const {
  if (row < 0 || row >= impl_->proxy->rowCount()) {
    throw std::out_of_range("RunBrowser.visibleRunId: row " + std::to_string(row) + " of " +
                            std::to_string(impl_->proxy->rowCount()));
  }
  return impl_->proxy->index(row, 0).data(Qt::UserRole).toLongLong();
}

void RunBrowser::openRuns(const std::vector<db::RunId>& runs) {
  impl_->plot->showRuns(runs);
  impl_->opened = runs;
  QStringList ids;
  for (db::RunId id : runs) ids << QString::number(id);
  const db::RunInfo first = impl_->database->run(runs[0]);
  impl_->title->setText(runs.size() == 1 ? tr("Run %1: %2, %3, started %4")
                                               .arg(runs[0])
                                               .arg(toQString(first.spec.controller),
                                                    QString::fromLatin1(db::toString(first.status)),
                                                    toQString(first.spec.startedAt))
                                         : tr("Runs %1 overlaid (differences against run %2)")
                                               .arg(ids.join(QStringLiteral(", ")))
                                               .arg(runs[0]));
  QStringList ranWith;
  for (db::RunId id : runs) {
    const QString text = runCalibrationsText(*impl_->database, id);
    ranWith << (runs.size() == 1 ? text : tr("Run %1: %2").arg(id).arg(text));
  }
  impl_->details->setText(ranWith.join(QLatin1Char('\n')));
  impl_->details->show();
  // Select the rows, without re-opening.
  QItemSelection selection;
  for (db::RunId id : runs) {
    const int row = impl_->model->rowOf(id);
    if (row < 0) continue;
    const QModelIndex index = impl_->proxy->mapFromSource(impl_->model->index(row, 0));
    selection.select(index, index);
  }
  impl_->table->selectionModel()->select(
      selection, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
}

std::vector<db::RunId> RunBrowser::selectedRuns() const {
  std::vector<db::RunId> ids;
  for (const QModelIndex& index : impl_->table->selectionModel()->selectedRows()) {
    ids.push_back(index.data(Qt::UserRole).toLongLong());
  }
  std::sort(ids.begin(), ids.end());
  return ids;
}

const std::vector<db::RunId>& RunBrowser::openedRuns() const { return impl_->opened; }

std::int64_t RunBrowser::annotate(double timeS, const std::string& text) {
  impl_->requireOpen("annotate");
  const std::int64_t id = impl_->database->annotate(impl_->opened[0], timeS, text);
  impl_->plot->showRuns(impl_->opened);
  return id;
}

void RunBrowser::exportPlot(const std::string& path) const {
  impl_->requireOpen("exportPlot");
  impl_->plot->exportFigure(path);
}

void RunBrowser::exportCsv(const std::string& path, const db::Progress& progress) const {
  impl_->requireOpen("exportCsv");
  db::exportRigLogFile(*impl_->database, impl_->opened[0], path, progress);
}

void RunBrowser::exportMat(const std::string& path, const db::Progress& progress) const {
  impl_->requireOpen("exportMat");
  db::exportRunMat(*impl_->database, impl_->opened[0], path, {}, progress);
}

ChannelPlot& RunBrowser::channelPlot() { return *impl_->plot; }

RunTableModel& RunBrowser::model() { return *impl_->model; }

QTableView& RunBrowser::table() { return *impl_->table; }

}  // namespace rigbench::widgets
