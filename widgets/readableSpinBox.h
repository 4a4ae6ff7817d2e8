#pragma once
/// @file readableSpinBox.h
/// A QDoubleSpinBox that shows what a person reads (at most 4 significant digits, trailing zeros
/// dropped: 25.14 rad/s, 0.71, -6.283) while it keeps the full value inside (10 decimals): the
/// value set by code stays exact, and leaving or confirming the field without an edit does not
/// round it to the text shown.

#include <QDoubleSpinBox>

namespace rigbench::widgets {

class ReadableSpinBox : public QDoubleSpinBox {
  Q_OBJECT
 public:
  explicit ReadableSpinBox(QWidget* parent = nullptr);

  /// The shown text of `value` (without suffix): 4 significant digits, at most 4 decimals.
  static QString readable(double value);

  QString textFromValue(double value) const override;
  double valueFromText(const QString& text) const override;
};

}  // namespace rigbench::widgets
