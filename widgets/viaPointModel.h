#pragma once
/// @file viaPointModel.h
/// The via points of a linear-segments-with-parabolic-blends move as an editable table: one row
/// per point, column 0 the time [s], column 1 the joint angle [rad].

#include <vector>

#include <QAbstractTableModel>

namespace rigbench::widgets {

class ViaPointModel : public QAbstractTableModel {
  Q_OBJECT
 public:
  enum Column { kTime = 0, kAngle = 1, kColumnCount = 2 };

  explicit ViaPointModel(QObject* parent = nullptr);

  /// Replaces every point (model reset). times and angles have equal sizes (else the shorter one
  /// decides how many rows there are).
  void setPoints(const std::vector<double>& times, const std::vector<double>& angles);
  const std::vector<double>& times() const { return times_; }
  const std::vector<double>& angles() const { return angles_; }

  /// Sets both values of point `row` (one dataChanged for the row); @return false for a row out
  /// of range or a value that is not finite.
  bool setPoint(int row, double time, double angle);
  /// Inserts a point before `row` (0..rowCount()); @return false for a row out of range.
  bool insertPoint(int row, double time, double angle);

  int rowCount(const QModelIndex& parent = QModelIndex()) const override;
  int columnCount(const QModelIndex& parent = QModelIndex()) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation,
                      int role = Qt::DisplayRole) const override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;
  /// Accepts any finite number (the designer validates the move as a whole).
  bool setData(const QModelIndex& index, const QVariant& value, int role = Qt::EditRole) override;
  bool removeRows(int row, int count, const QModelIndex& parent = QModelIndex()) override;

 private:
  std::vector<double> times_;
  std::vector<double> angles_;
};

}  // namespace rigbench::widgets
