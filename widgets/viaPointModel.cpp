#include "widgets/viaPointModel.h"

#include <algorithm>
#include <cmath>

namespace rigbench::widgets {

ViaPointModel::ViaPointModel(QObject* parent) : QAbstractTableModel(parent) {}

void ViaPointModel::setPoints(const std::vector<double>& times, const std::vector<double>& angles) {
  beginResetModel();
  const std::size_t n = std::min(times.size(), angles.size());
  times_.assign(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(n));
  angles_.assign(angles.begin(), angles.begin() + static_cast<std::ptrdiff_t>(n));
  endResetModel();
}

bool ViaPointModel::setPoint(int row, double time, double angle) {
  if (row < 0 || row >= rowCount() || !std::isfinite(time) || !std::isfinite(angle)) return false;
  times_[static_cast<std::size_t>(row)] = time;
  angles_[static_cast<std::size_t>(row)] = angle;
  emit dataChanged(index(row, kTime), index(row, kAngle), {Qt::DisplayRole, Qt::EditRole});
  return true;
}

bool ViaPointModel::insertPoint(int row, double time, double angle) {
  if (row < 0 || row > rowCount()) return false;
  beginInsertRows(QModelIndex(), row, row);
  times_.insert(times_.begin() + row, time);
  angles_.insert(angles_.begin() + row, angle);
  endInsertRows();
  return true;
}

int ViaPointModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(times_.size());
}

int ViaPointModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : kColumnCount;
}

QVariant ViaPointModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rowCount() || index.column() >= kColumnCount) {
    return {};
  }
  const double v = index.column() == kTime ? times_[static_cast<std::size_t>(index.row())]
                                           : angles_[static_cast<std::size_t>(index.row())];
  if (role == Qt::DisplayRole) return QString::number(v, 'g', 6);
  if (role == Qt::EditRole) return v;
  if (role == Qt::TextAlignmentRole) return QVariant(Qt::AlignRight | Qt::AlignVCenter);
  return {};
}

QVariant ViaPointModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (role != Qt::DisplayRole) return {};
  if (orientation == Qt::Vertical) return section + 1;
  if (section == kTime) return QStringLiteral("time [s]");
  if (section == kAngle) return QStringLiteral("angle \u03b3 [rad]");
  return {};
}

Qt::ItemFlags ViaPointModel::flags(const QModelIndex& index) const {
  if (!index.isValid()) return Qt::NoItemFlags;
  return Qt::ItemIsSelectable | Qt::ItemIsEnabled | Qt::ItemIsEditable;
}

bool ViaPointModel::setData(const QModelIndex& index, const QVariant& value, int role) {
  if (role != Qt::EditRole || !index.isValid() || index.row() >= rowCount()) return false;
  bool ok = false;
  const double v = value.toDouble(&ok);
  if (!ok || !std::isfinite(v)) return false;
  auto& column = index.column() == kTime ? times_ : angles_;
  column[static_cast<std::size_t>(index.row())] = v;
  emit dataChanged(index, index, {Qt::DisplayRole, Qt::EditRole});
  return true;
}

bool ViaPointModel::removeRows(int row, int count, const QModelIndex& parent) {
  if (parent.isValid() || row < 0 || count <= 0 || row + count > rowCount()) return false;
  beginRemoveRows(parent, row, row + count - 1);
  times_.erase(times_.begin() + row, times_.begin() + row + count);
  angles_.erase(angles_.begin() + row, angles_.begin() + row + count);
  endRemoveRows();
  return true;
}

}  // namespace rigbench::widgets
