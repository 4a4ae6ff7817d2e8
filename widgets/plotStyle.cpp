#include "widgets/plotStyle.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <QFont>
#include <QFrame>
#include <QPalette>
#include <QPen>
#include <qwt_legend.h>
#include <qwt_painter.h>
#include <qwt_plot.h>
#include <qwt_plot_canvas.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_grid.h>
#include <qwt_plot_layout.h>
#include <qwt_plot_marker.h>
#include <qwt_scale_draw.h>
#include <qwt_scale_engine.h>
#include <qwt_scale_widget.h>
#include <qwt_text.h>

namespace rigbench::widgets::detail {

VectorSeriesData::VectorSeriesData(const std::vector<double>& x, const std::vector<double>& y)
    : x_(x), y_(y) {}

size_t VectorSeriesData::size() const { return std::min(x_.size(), y_.size()); }

QPointF VectorSeriesData::sample(size_t i) const { return {x_[i], y_[i]}; }

QRectF VectorSeriesData::boundingRect() const {
  if (d_boundingRect.width() >= 0.0) {
    return d_boundingRect;  // cached
  }
  double minX = std::numeric_limits<double>::infinity();
  double maxX = -minX;
  double minY = minX;
  double maxY = -minX;
  for (size_t i = 0; i < size(); ++i) {
    if (!std::isfinite(x_[i]) || !std::isfinite(y_[i])) {
      continue;
    }
    minX = std::min(minX, x_[i]);
    maxX = std::max(maxX, x_[i]);
    minY = std::min(minY, y_[i]);
    maxY = std::max(maxY, y_[i]);
  }
  if (minX > maxX) {
    return {0.0, 0.0, -1.0, -1.0};  // Qwt's "invalid": no finite sample
  }
  d_boundingRect = QRectF(minX, minY, maxX - minX, maxY - minY);
  return d_boundingRect;
}

QColor seriesColor(std::size_t i) {
  // Tableau-10 order: distinct hues with distinct lightness.
  static const std::array<QColor, 8> palette{
      {QColor(31, 119, 180), QColor(214, 39, 40), QColor(44, 160, 44), QColor(255, 127, 14),
       QColor(148, 103, 189), QColor(140, 86, 75), QColor(227, 119, 194), QColor(23, 190, 207)}};
  return palette[i % palette.size()];
}

QString toQString(const std::string& s) { return QString::fromStdString(s); }

QPen stylePen(const QColor& color, double width, Qt::PenStyle style) {
  QPen pen(color, width, Qt::SolidLine, Qt::FlatCap, Qt::RoundJoin);
  // Dash patterns are in units of the pen width.
  switch (style) {
    case Qt::DashLine:
      pen.setDashPattern({5.0, 3.0});
      break;
    case Qt::DotLine:
      pen.setCapStyle(Qt::RoundCap);
      pen.setDashPattern({0.8, 2.0});
      break;
    case Qt::DashDotLine:
      pen.setDashPattern({6.0, 2.5, 1.0, 2.5});
      break;
    default:
      break;
  }
  return pen;
}

void showStyleInLegend(QwtPlotCurve& curve) {
  const bool line = curve.style() != QwtPlotCurve::NoCurve;
  curve.setLegendAttribute(QwtPlotCurve::LegendShowLine, line);
  curve.setLegendAttribute(QwtPlotCurve::LegendShowSymbol, !line);
  curve.setLegendIconSize(QSize(28, 10));
}

namespace {

/// Tick labels as plain numbers ("1000", not the locale's "1,000"); no backbone, since the
/// canvas frame already draws the axis line.
class PlainScaleDraw : public QwtScaleDraw {
 public:
  PlainScaleDraw() {
    enableComponent(QwtAbstractScaleDraw::Backbone, false);
    setTickLength(QwtScaleDiv::MajorTick, 6.0);
    setTickLength(QwtScaleDiv::MediumTick, 4.0);
    setTickLength(QwtScaleDiv::MinorTick, 3.0);
  }
  QwtText label(double value) const override {
    if (std::abs(value) < 1e-12) value = 0.0;  // no "-0" or "1e-17" at the origin
    return QwtText(QString::number(value, 'g', 6));
  }
};

QwtText axisTitle(const std::string& label) {
  QwtText text(toQString(label));
  QFont font(QStringLiteral("DejaVu Sans"), 10);
  text.setFont(font);
  return text;
}

}  // namespace

void applyThesisStyle(QwtPlot& plot, const std::string& xLabel, const std::string& yLabel,
                      bool withLegend) {
  // Qwt splits polylines into 6-point chunks on raster devices, restarting the dash pattern each
  // time: dense dashed curves would look solid. (A global Qwt setting.)
  QwtPainter::setPolylineSplitting(false);
  QPalette palette = plot.palette();
  palette.setColor(QPalette::Window, Qt::white);
  palette.setColor(QPalette::WindowText, Qt::black);
  palette.setColor(QPalette::Text, Qt::black);
  plot.setPalette(palette);
  plot.setAutoFillBackground(true);
  plot.setFont(QFont(QStringLiteral("DejaVu Sans"), 9));

  auto* canvas = new QwtPlotCanvas();
  canvas->setFrameStyle(QFrame::Box | QFrame::Plain);
  canvas->setLineWidth(1);
  canvas->setPalette(QPalette(Qt::white));
  canvas->setAutoFillBackground(true);
  plot.setCanvas(canvas);
  plot.setCanvasBackground(Qt::white);

  for (int axis : {QwtPlot::xBottom, QwtPlot::yLeft}) {
    plot.setAxisFont(axis, QFont(QStringLiteral("DejaVu Sans"), 9));
    plot.setAxisScaleDraw(axis, new PlainScaleDraw());
    plot.axisWidget(axis)->setMargin(0);
  }
  plot.plotLayout()->setCanvasMargin(0);
  plot.setAxisTitle(QwtPlot::xBottom, axisTitle(xLabel));
  plot.setAxisTitle(QwtPlot::yLeft, axisTitle(yLabel));
  plot.plotLayout()->setAlignCanvasToScales(false);
  plot.setContentsMargins(8, 8, 16, 8);

  auto* grid = new QwtPlotGrid();
  grid->setMajorPen(QColor(190, 190, 190), 0.0, Qt::DotLine);
  grid->setMinorPen(QColor(225, 225, 225), 0.0, Qt::DotLine);
  grid->enableXMin(true);
  grid->attach(&plot);

  if (withLegend) {
    auto* legend = new QwtLegend();
    legend->setFont(QFont(QStringLiteral("DejaVu Sans"), 9));
    plot.insertLegend(legend, QwtPlot::TopLegend);
  }
}

void setLogX(QwtPlot& plot) {
  plot.setAxisScaleEngine(QwtPlot::xBottom, new QwtLogScaleEngine(10));
}

void alignLeftAxes(const std::vector<QwtPlot*>& plots) {
  double extent = 0.0;
  for (QwtPlot* p : plots) {
    p->updateAxes();
    QwtScaleWidget* w = p->axisWidget(QwtPlot::yLeft);
    w->scaleDraw()->setMinimumExtent(0.0);
    extent = std::max(extent, w->scaleDraw()->extent(w->font()));
  }
  for (QwtPlot* p : plots) {
    p->axisWidget(QwtPlot::yLeft)->scaleDraw()->setMinimumExtent(extent);
  }
}

void styleEventLine(QwtPlotMarker& marker, const QwtPlot& plot, double timeS,
                    const QString& label) {
  marker.setLineStyle(QwtPlotMarker::VLine);
  marker.setLinePen(QPen(QColor(110, 110, 110), 1.0, Qt::DotLine));
  marker.setXValue(timeS);
  if (label.isEmpty()) return;
  QwtText text(label);
  text.setFont(plot.axisFont(QwtPlot::xBottom));
  text.setColor(QColor(80, 80, 80));
  marker.setLabel(text);
  marker.setLabelAlignment(Qt::AlignRight | Qt::AlignBottom);  // the text starts at the bottom
  marker.setLabelOrientation(Qt::Vertical);
}

}  // namespace rigbench::widgets::detail
