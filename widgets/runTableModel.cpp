#include "widgets/runTableModel.h"

#include <stdexcept>
#include <string>

#include "widgets/plotStyle.h"

namespace rigbench::widgets {

using detail::toQString;

RunTableModel::RunTableModel(QObject* parent) : QAbstractTableModel(parent) {}

void RunTableModel::setRuns(std::vector<db::RunInfo> runs) {
  beginResetModel();
  runs_ = std::move(runs);
  endResetModel();
}

const db::RunInfo& RunTableModel::runAt(int row) const {
  if (row < 0 || static_cast<std::size_t>(row) >= runs_.size()) {
    throw std::out_of_range("RunTableModel.runAt: row " + std::to_string(row) + " of " +
                            std::to_string(runs_.size()));
  }
  return runs_[static_cast<std::size_t>(row)];
}

int RunTableModel::rowOf(db::RunId id) const {
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    if (runs_[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

int RunTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(runs_.size());
}

int RunTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : ColumnCount;
}

QVariant RunTableModel::data(const QModelIndex& index, int role) const {
  if (!checkIndex(index, CheckIndexOption::IndexIsValid | CheckIndexOption::ParentIsInvalid)) {
    return {};
  }
  const db::RunInfo& run = runs_[static_cast<std::size_t>(index.row())];
  if (role == Qt::UserRole) return QVariant::fromValue<qlonglong>(run.id);
  if (role == Qt::ToolTipRole && index.column() == Outcome && !run.tripReason.empty()) {
    return toQString(run.tripReason);
  }
  if (role == Qt::ToolTipRole && index.column() == Id) {
    // The run's details: what made it (version, source revision) and with which calibration.
    return QStringLiteral("run %1 on %2\nsoftware %3\nrevision %4\ncalibration %5")
        .arg(run.id)
        .arg(toQString(run.spec.backend),
             toQString(run.spec.softwareVersion.empty() ? "-" : run.spec.softwareVersion),
             toQString(run.spec.sourceRevision.empty() ? "-" : run.spec.sourceRevision),
             run.spec.calibrationId ? QString::number(*run.spec.calibrationId)
                                    : QStringLiteral("none"));
  }
  if (role == Qt::TextAlignmentRole && (index.column() == Id || index.column() == Samples)) {
    return QVariant(Qt::AlignRight | Qt::AlignVCenter);
  }
  if (role != Qt::DisplayRole) return {};
  switch (index.column()) {
    case Id:
      return QVariant::fromValue<qlonglong>(run.id);
    case Date: {
      // ISO 8601 text sorts in time order; show it without the 'T' and milliseconds.
      QString date = toQString(run.spec.startedAt);
      date.replace(QLatin1Char('T'), QLatin1Char(' '));
      return date.left(19);
    }
    case Controller:
      return toQString(run.spec.controller);
    case Outcome:
      return run.tripReason.empty() ? QString::fromLatin1(db::toString(run.status))
                                    : QString::fromLatin1(db::toString(run.status)) +
                                          QStringLiteral(": ") + toQString(run.tripReason);
    case Samples:
      return QVariant::fromValue<qulonglong>(run.sampleCount);
    case Tags: {
      QStringList tags;
      for (const auto& t : run.spec.tags) tags << toQString(t);
      return tags.join(QStringLiteral(", "));
    }
    case Notes:
      return toQString(run.spec.notes);
    default:
      return {};
  }
}

QVariant RunTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (role != Qt::DisplayRole || orientation != Qt::Horizontal) return {};
  switch (section) {
    case Id:
      return tr("Id");
    case Date:
      return tr("Started (UTC)");
    case Controller:
      return tr("Controller");
    case Outcome:
      return tr("Outcome");
    case Samples:
      return tr("Samples");
    case Tags:
      return tr("Tags");
    case Notes:
      return tr("Notes");
    default:
      return {};
  }
}

}  // namespace rigbench::widgets
