#include "widgets/readableSpinBox.h"

#include <algorithm>
#include <cmath>

#include <QLocale>

namespace rigbench::widgets {

ReadableSpinBox::ReadableSpinBox(QWidget* parent) : QDoubleSpinBox(parent) { setDecimals(10); }

QString ReadableSpinBox::readable(double value) {
  QLocale locale;
  locale.setNumberOptions(QLocale::OmitGroupSeparator);
  if (value == 0.0 || !std::isfinite(value)) return locale.toString(value, 'f', 0);
  const int integerDigits = static_cast<int>(std::floor(std::log10(std::abs(value)))) + 1;
  const int decimals = std::clamp(4 - integerDigits, 0, 4);
  QString text = locale.toString(value, 'f', decimals);
  if (decimals > 0) {
    const QChar point = locale.decimalPoint();
    while (text.endsWith(QLatin1Char('0'))) text.chop(1);
    if (text.endsWith(point)) text.chop(1);
  }
  return text;
}

QString ReadableSpinBox::textFromValue(double value) const { return readable(value); }

double ReadableSpinBox::valueFromText(const QString& text) const {
  // Unedited text is the current value, shown rounded: keep the value, not its rounding. Qt
  // passes the text with or without prefix and suffix, depending on the caller.
  QString bare = text;
  if (!prefix().isEmpty() && bare.startsWith(prefix())) bare.remove(0, prefix().size());
  if (!suffix().isEmpty() && bare.endsWith(suffix())) bare.chop(suffix().size());
  if (bare.trimmed() == readable(value())) return value();
  return QDoubleSpinBox::valueFromText(text);
}

}  // namespace rigbench::widgets
