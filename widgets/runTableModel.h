#pragma once
/// @file runTableModel.h
/// The runs of a database as a table for the run browser.

#include <vector>

#include <QAbstractTableModel>

#include "db/runTypes.h"

namespace rigbench::widgets {

/// A read-only table over db::RunInfo values: id, date, controller, outcome, samples, tags,
/// notes (one row per run, in the order given). Display data are text, except id and samples,
/// which are numbers, so a QSortFilterProxyModel sorts them numerically; Qt::ToolTipRole of the
/// outcome gives the trip reason, Qt::UserRole of any column the run id.
class RunTableModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  enum Column { Id, Date, Controller, Outcome, Samples, Tags, Notes, ColumnCount };

  explicit RunTableModel(QObject* parent = nullptr);

  /// Replaces the rows (a model reset).
  void setRuns(std::vector<db::RunInfo> runs);
  const std::vector<db::RunInfo>& runs() const { return runs_; }
  /// The run of a row. @throws std::out_of_range for a row outside [0, rowCount()).
  const db::RunInfo& runAt(int row) const;
  /// The row of a run id, or -1.
  int rowOf(db::RunId id) const;

  int rowCount(const QModelIndex& parent = QModelIndex()) const override;
  int columnCount(const QModelIndex& parent = QModelIndex()) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation,
                      int role = Qt::DisplayRole) const override;

 private:
  std::vector<db::RunInfo> runs_;
};

}  // namespace rigbench::widgets
