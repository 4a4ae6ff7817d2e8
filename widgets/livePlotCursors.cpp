#include "widgets/livePlotCursors.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <QPen>
#include <qwt_picker_machine.h>
#include <qwt_plot.h>
#include <qwt_plot_canvas.h>
#include <qwt_plot_marker.h>
#include <qwt_plot_picker.h>
#include <qwt_text.h>

#include "widgets/plotStyle.h"

namespace rigbench::widgets::detail {

namespace {
const QColor kCursorColor[2] = {QColor(200, 30, 30), QColor(30, 90, 200)};
}

MeasurementCursors::MeasurementCursors(QObject* parent) : QObject(parent) {}

MeasurementCursors::~MeasurementCursors() = default;

void MeasurementCursors::setPlots(const std::vector<QwtPlot*>& plots) {
  plots_ = plots;
  markers_.clear();
  for (QwtPlot* plot : plots_) {
    std::array<QwtPlotMarker*, 2> pair{};
    for (int k = 0; k < 2; ++k) {
      auto* marker = new QwtPlotMarker();
      marker->setLineStyle(QwtPlotMarker::VLine);
      marker->setLinePen(QPen(kCursorColor[k], 1.0, Qt::DashLine));
      marker->setLabel(QwtText(k == 0 ? QStringLiteral("C1") : QStringLiteral("C2")));
      marker->setLabelAlignment(Qt::AlignRight | Qt::AlignTop);
      marker->setZ(50);
      marker->attach(plot);
      pair[static_cast<std::size_t>(k)] = marker;
    }
    markers_.push_back(pair);
    // One picker per button: left places cursor 1, right cursor 2.
    for (int k = 0; k < 2; ++k) {
      auto* picker = new QwtPlotPicker(QwtPlot::xBottom, QwtPlot::yLeft, QwtPicker::NoRubberBand,
                                       QwtPicker::AlwaysOff, plot->canvas());
      picker->setStateMachine(new QwtPickerClickPointMachine());
      picker->setMousePattern(QwtEventPattern::MouseSelect1,
                              k == 0 ? Qt::LeftButton : Qt::RightButton);
      connect(picker, qOverload<const QPointF&>(&QwtPlotPicker::selected), this,
              [this, k](const QPointF& p) { set(k, p.x()); });
    }
  }
  updateMarkers();
}

void MeasurementCursors::set(int index, std::optional<double> timeS, const char* owner) {
  if (index != 0 && index != 1) {
    throw std::out_of_range(std::string(owner) + ".setCursor: index " + std::to_string(index) +
                            " (cursors are 0 and 1)");
  }
  times_[static_cast<std::size_t>(index)] = timeS;
  updateMarkers();
  emit changed();
}

void MeasurementCursors::updateMarkers() {
  for (auto& pair : markers_) {
    for (std::size_t k = 0; k < 2; ++k) {
      pair[k]->setVisible(times_[k].has_value());
      if (times_[k]) pair[k]->setXValue(*times_[k]);
    }
  }
}

QString formatReadoutValue(double v) {
  if (!std::isfinite(v)) return QStringLiteral("—");
  return QString::number(v, 'g', 5);
}

QString cursorReadoutText(const CursorReadout& r) {
  if (!r.t1 && !r.t2) return QObject::tr("Cursors: left click places C1, right click C2.");
  const auto time = [](const std::optional<double>& t) {
    return t ? formatReadoutValue(*t) + QStringLiteral(" s") : QStringLiteral("—");
  };
  QString text = QStringLiteral("C1 t = %1   C2 t = %2").arg(time(r.t1), time(r.t2));
  if (r.dt()) text += QStringLiteral("   Δt = %1 s").arg(formatReadoutValue(*r.dt()));
  for (const auto& v : r.values) {
    const QString unit = detail::toQString(v.unit);
    text += QStringLiteral("\n%1: %2 / %3 %4")
                .arg(detail::toQString(v.channel), formatReadoutValue(v.atT1),
                     formatReadoutValue(v.atT2), unit);
    if (r.dt())
      text += QStringLiteral("   Δ = %1 %2").arg(formatReadoutValue(v.atT2 - v.atT1), unit);
  }
  return text;
}

}  // namespace rigbench::widgets::detail
