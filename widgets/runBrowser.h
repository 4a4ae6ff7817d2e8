#pragma once
/// @file runBrowser.h
/// The run browser: find stored runs, review and compare their channels, annotate, export.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <QWidget>

#include "db/progress.h"
#include "db/runDatabase.h"

class QSortFilterProxyModel;
class QTableView;

namespace rigbench::widgets {

class ChannelPlot;
class RunTableModel;

/// Which calibrations run `run` ran with (db::CalibrationStore::runCalibrationDetails), e.g.
/// "Ran with calibration 3 (kinematic 'kinematic 2026-12-20'), calibration 5 (sensors1 'sensors
/// 1')." or "Ran with no calibration (the parameter file's values).". An in-memory database
/// (no calibration store) gives the run's calibration id alone.
/// @throws std::out_of_range for an unknown run; std::runtime_error from the database.
QString runCalibrationsText(db::RunDatabase& database, db::RunId run);

/// A search box and a sortable table of the database's runs (RunTableModel behind a
/// QSortFilterProxyModel: the text filters every column, case-insensitive), and a review pane
/// (ChannelPlot) for the selected runs: one run is reviewed, two or more are overlaid with their
/// difference against the tolerance. Buttons annotate the reviewed run at cursor 1 and export the
/// plot (PNG/SVG/PDF) and the data (rig-log CSV, MAT) through file dialogs; the same actions are
/// methods for scripts and tests.
///
/// The database is not owned and must outlive the browser. Errors of the database surface as
/// exceptions from the methods and as message boxes from the buttons.
class RunBrowser : public QWidget {
  Q_OBJECT

 public:
  explicit RunBrowser(QWidget* parent = nullptr);
  ~RunBrowser() override;

  /// Shows the runs of `database` (nullptr: none).
  void setDatabase(db::RunDatabase* database);
  /// Reads the run list again (after a run was recorded or edited).
  void refresh();

  void setSearchText(const QString& text);
  /// Runs passing the search text.
  int visibleRunCount() const;
  /// Run id of a visible row (in the current sort order). @throws std::out_of_range.
  db::RunId visibleRunId(int row) const;

  /// Reviews `runs` (the first is the reference) and selects them in the table.
  /// @throws as ChannelPlot::showRuns.
  void openRuns(const std::vector<db::RunId>& runs);
  /// The runs selected in the table, in increasing id.
  std::vector<db::RunId> selectedRuns() const;
  /// The runs in the review pane.
  const std::vector<db::RunId>& openedRuns() const;
  /// The review pane's details: which calibrations each reviewed run ran with
  /// (runCalibrationsText), one line per run; empty before a run is reviewed.
  QString detailsText() const;

  /// Adds an annotation to the reference run at `timeS` and shows it on the plots.
  /// @throws std::logic_error when no run is open; as RunDatabase::annotate.
  std::int64_t annotate(double timeS, const std::string& text);

  /// Writes the review plots (format by extension: .png, .svg, .pdf).
  /// @throws std::logic_error when no run is open; as renderFigure.
  void exportPlot(const std::string& path) const;
  /// Writes the reference run as a rig-log CSV (exportRigLogFile). The export button runs it
  /// with a progress dialog whose Cancel stops it (db::Cancelled, nothing written).
  void exportCsv(const std::string& path, const db::Progress& progress = {}) const;
  /// Writes the reference run as a MAT file (exportRunMat); progress as exportCsv().
  void exportMat(const std::string& path, const db::Progress& progress = {}) const;

  ChannelPlot& channelPlot();
  RunTableModel& model();
  QTableView& table();

 signals:
  /// "Diagnose selected runs": the selected runs, in increasing id, for the diagnosis panel.
  void diagnoseRequested(const std::vector<rigbench::db::RunId>& runs);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigbench::widgets
