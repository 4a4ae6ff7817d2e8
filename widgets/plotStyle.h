#pragma once
/// @file plotStyle.h
/// Internal to rigbench_widgets (includes Qwt; not for other layers): the thesis plot style shared
/// by the figure renderer and the views, and the series adapter that feeds Qwt from the caller's
/// vectors without copying them.

#include <cstddef>
#include <string>
#include <vector>

#include <QColor>
#include <QPen>
#include <QPointF>
#include <QRectF>
#include <QString>
#include <qwt_series_data.h>

class QwtPlot;
class QwtPlotCurve;
class QwtPlotMarker;

namespace rigbench::widgets::detail {

/// QwtSeriesData over two caller-owned vectors of equal size (x[i], y[i]). The vectors must
/// outlive the adapter and must not be resized while it is attached to a curve.
class VectorSeriesData : public QwtSeriesData<QPointF> {
 public:
  VectorSeriesData(const std::vector<double>& x, const std::vector<double>& y);
  size_t size() const override;
  QPointF sample(size_t i) const override;
  /// The bounding box of the finite samples, computed once.
  QRectF boundingRect() const override;

 private:
  const std::vector<double>& x_;
  const std::vector<double>& y_;
};

/// The i-th colour of a palette readable on white and in greyscale print (wraps around).
QColor seriesColor(std::size_t i);

QString toQString(const std::string& s);

/// A cosmetic pen whose dashes and dots stay visible at plot resolution (Qt's default patterns are
/// too fine for 1.5 px lines).
QPen stylePen(const QColor& color, double width, Qt::PenStyle style);

/// Show the curve's line (or its symbol, for curves without a line) in the legend.
void showStyleInLegend(QwtPlotCurve& curve);

/// White background, plain frame, dotted grid, readable fonts, axis titles; the legend on top when
/// withLegend. Applies to a plot that is drawn on screen or by QwtPlotRenderer alike.
void applyThesisStyle(QwtPlot& plot, const std::string& xLabel, const std::string& yLabel,
                      bool withLegend);

/// Use a base-10 logarithmic scale on the bottom axis.
void setLogX(QwtPlot& plot);

/// Make the left axes of stacked plots equally wide so that their canvases line up.
void alignLeftAxes(const std::vector<QwtPlot*>& plots);

/// Styles `marker` as the mark of a run event at `timeS` on `plot`: a grey dotted vertical line,
/// with `label` (empty: none) written vertically from its bottom in the plot's tick-label font. The
/// caller attaches it. Keep labels short: they must fit the plot's height.
void styleEventLine(QwtPlotMarker& marker, const QwtPlot& plot, double timeS, const QString& label);

}  // namespace rigbench::widgets::detail
