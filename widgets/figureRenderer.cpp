#include "widgets/figureRenderer.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <QApplication>
#include <QFile>
#include <QFont>
#include <QImage>
#include <QMarginsF>
#include <QPageSize>
#include <QPainter>
#include <QPdfWriter>
#include <QSvgGenerator>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_renderer.h>
#include <qwt_symbol.h>

#include "widgets/plotStyle.h"

namespace rigbench::widgets {

namespace {

using detail::toQString;

constexpr int kMaxSizePx = 20000;

enum class Format { Png, Svg, Pdf };

Format formatOf(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? std::string() : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == "png") return Format::Png;
  if (ext == "svg") return Format::Svg;
  if (ext == "pdf") return Format::Pdf;
  throw std::runtime_error("renderFigure: cannot write '" + path +
                           "': unknown extension (use .png, .svg or .pdf)");
}

std::string panelName(std::size_t panel) {
  return panel == 0 ? std::string("the first panel") : "panel " + std::to_string(panel);
}

void checkRange(const std::optional<AxisRange>& range, const std::string& where) {
  if (range &&
      !(std::isfinite(range->low) && std::isfinite(range->high) && range->low < range->high)) {
    throw std::invalid_argument("renderFigure: yRange of " + where + " is [" +
                                std::to_string(range->low) + ", " + std::to_string(range->high) +
                                "]; it must be finite with low < high");
  }
}

void checkSeries(const std::vector<FigureSeries>& series, const std::string& where, bool logX) {
  for (std::size_t s = 0; s < series.size(); ++s) {
    const FigureSeries& f = series[s];
    const std::string name = "series " + std::to_string(s) + " '" + f.name + "' of " + where;
    if (f.x.size() != f.y.size()) {
      throw std::invalid_argument("renderFigure: " + name + " has " + std::to_string(f.x.size()) +
                                  " x and " + std::to_string(f.y.size()) +
                                  " y values; they must be equal");
    }
    for (std::size_t i = 0; i < f.x.size(); ++i) {
      if (!std::isfinite(f.x[i]) || !std::isfinite(f.y[i])) {
        throw std::invalid_argument("renderFigure: " + name + " has a non-finite sample at index " +
                                    std::to_string(i));
      }
      if (logX && !(f.x[i] > 0.0)) {
        throw std::invalid_argument("renderFigure: " + name + " has x = " + std::to_string(f.x[i]) +
                                    " at index " + std::to_string(i) +
                                    "; a logarithmic x axis needs x > 0");
      }
    }
  }
}

void validate(const FigureSpec& figure, int widthPx, int heightPx) {
  if (widthPx <= 0 || heightPx <= 0 || widthPx > kMaxSizePx || heightPx > kMaxSizePx) {
    throw std::invalid_argument("renderFigure: size " + std::to_string(widthPx) + " x " +
                                std::to_string(heightPx) + " px must be within 1.." +
                                std::to_string(kMaxSizePx) + " each");
  }
  checkSeries(figure.series, panelName(0), figure.logX);
  checkRange(figure.yRange, panelName(0));
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    checkSeries(figure.panels[p].series, panelName(p + 1), figure.logX);
    checkRange(figure.panels[p].yRange, panelName(p + 1));
  }
}

void addCurve(QwtPlot& plot, const FigureSeries& series, std::size_t index) {
  auto* curve = new QwtPlotCurve(toQString(series.name));
  const QColor color = detail::seriesColor(index);
  curve->setRenderHint(QwtPlotItem::RenderAntialiased, true);
  curve->setItemAttribute(QwtPlotItem::Legend, !series.name.empty());
  switch (series.style) {
    case FigureSeries::Style::Line:
      curve->setPen(detail::stylePen(color, 1.5, Qt::SolidLine));
      break;
    case FigureSeries::Style::Dashed:
      curve->setPen(detail::stylePen(color, 1.5, Qt::DashLine));
      break;
    case FigureSeries::Style::Dots:
      curve->setStyle(QwtPlotCurve::NoCurve);
      curve->setSymbol(new QwtSymbol(QwtSymbol::Ellipse, QBrush(color), QPen(color), QSize(5, 5)));
      break;
  }
  detail::showStyleInLegend(*curve);
  curve->setData(new detail::VectorSeriesData(series.x, series.y));  // no copy
  curve->attach(&plot);
}

struct XSpan {
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();
  void add(const std::vector<FigureSeries>& series) {
    for (const FigureSeries& s : series) {
      for (double x : s.x) {
        low = std::min(low, x);
        high = std::max(high, x);
      }
    }
  }
};

std::unique_ptr<QwtPlot> makePanel(const std::string& xLabel, const std::string& yLabel,
                                   const std::vector<FigureSeries>& series,
                                   const std::optional<AxisRange>& yRange, bool logX) {
  auto plot = std::make_unique<QwtPlot>();
  plot->setAutoReplot(false);
  const bool legend = std::any_of(series.begin(), series.end(),
                                  [](const FigureSeries& s) { return !s.name.empty(); });
  detail::applyThesisStyle(*plot, xLabel, yLabel, legend);
  if (logX) {
    detail::setLogX(*plot);
  }
  for (std::size_t i = 0; i < series.size(); ++i) {
    addCurve(*plot, series[i], i);
  }
  if (yRange) {
    plot->setAxisScale(QwtPlot::yLeft, yRange->low, yRange->high);
  }
  return plot;
}

QFont titleFont() { return QFont(QStringLiteral("DejaVu Sans"), 11, QFont::Bold); }

/// The title on top (drawn here so that it sits above the legend), then the panels stacked.
void paintFigure(const std::vector<std::unique_ptr<QwtPlot>>& plots, const std::string& title,
                 QPainter& painter, const QRectF& area) {
  painter.fillRect(area, Qt::white);
  QRectF body = area;
  if (!title.empty()) {
    painter.setFont(titleFont());
    painter.setPen(Qt::black);
    const double h = 1.8 * painter.fontMetrics().height();
    painter.drawText(QRectF(area.left(), area.top(), area.width(), h), Qt::AlignCenter,
                     toQString(title));
    body.setTop(area.top() + h);
  }
  QwtPlotRenderer renderer;
  // The first panel also carries the legend: give it a little more room.
  const double n = static_cast<double>(plots.size());
  const double firstShare = plots.size() == 1 ? 1.0 : 1.15 / (n + 0.15);
  const double otherShare = plots.size() == 1 ? 0.0 : (1.0 - firstShare) / (n - 1.0);
  double top = body.top();
  for (std::size_t i = 0; i < plots.size(); ++i) {
    const double h = body.height() * (i == 0 ? firstShare : otherShare);
    renderer.render(plots[i].get(), &painter, QRectF(body.left(), top, body.width(), h));
    top += h;
  }
}

}  // namespace

void ensureGuiApplication() {
  if (QCoreApplication::instance() != nullptr) {
    if (qobject_cast<QApplication*>(QCoreApplication::instance()) == nullptr) {
      throw std::runtime_error(
          "ensureGuiApplication: a QCoreApplication without GUI support already exists");
    }
    return;
  }
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) {
    qputenv("QT_QPA_PLATFORM", "offscreen");
  }
  static int argc = 1;
  static char name[] = "rigbench";
  static char* argv[] = {name, nullptr};
  // Kept for the life of the process: Qt objects may be used until exit.
  static QApplication* application = new QApplication(argc, argv);
  static_cast<void>(application);
}

void renderFigure(const FigureSpec& figure, const std::string& path, int widthPx, int heightPx) {
  const Format format = formatOf(path);
  validate(figure, widthPx, heightPx);
  ensureGuiApplication();

  std::vector<std::unique_ptr<QwtPlot>> plots;
  const bool stacked = !figure.panels.empty();
  plots.push_back(makePanel(stacked ? std::string() : figure.xLabel, figure.yLabel, figure.series,
                            figure.yRange, figure.logX));
  for (std::size_t p = 0; p < figure.panels.size(); ++p) {
    const FigurePanel& panel = figure.panels[p];
    const bool last = p + 1 == figure.panels.size();
    plots.push_back(makePanel(last ? figure.xLabel : std::string(), panel.yLabel, panel.series,
                              panel.yRange, figure.logX));
  }
  XSpan span;
  span.add(figure.series);
  for (const FigurePanel& panel : figure.panels) {
    span.add(panel.series);
  }
  for (auto& plot : plots) {
    if (span.low < span.high) {
      plot->setAxisScale(QwtPlot::xBottom, span.low, span.high);
    }
  }
  std::vector<QwtPlot*> raw;
  for (auto& plot : plots) {
    raw.push_back(plot.get());
  }
  detail::alignLeftAxes(raw);

  QFile file(toQString(path));
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
    throw std::runtime_error("renderFigure: cannot write '" + path +
                             "': " + file.errorString().toStdString());
  }
  const QRectF area(0.0, 0.0, widthPx, heightPx);
  bool ok = true;
  switch (format) {
    case Format::Png: {
      QImage image(widthPx, heightPx, QImage::Format_ARGB32);
      image.setDotsPerMeterX(3780);  // 96 dpi
      image.setDotsPerMeterY(3780);
      image.fill(Qt::white);
      {
        QPainter painter(&image);
        paintFigure(plots, figure.title, painter, area);
      }
      ok = image.save(&file, "PNG");
      break;
    }
    case Format::Svg: {
      QSvgGenerator generator;
      generator.setOutputDevice(&file);
      generator.setSize(QSize(widthPx, heightPx));
      generator.setViewBox(area);
      generator.setResolution(96);
      generator.setTitle(toQString(figure.title));
      QPainter painter;
      ok = painter.begin(&generator);
      if (ok) {
        paintFigure(plots, figure.title, painter, area);
        ok = painter.end();
      }
      break;
    }
    case Format::Pdf: {
      QPdfWriter writer(&file);
      writer.setResolution(96);
      writer.setPageSize(QPageSize(QSizeF(widthPx * 72.0 / 96.0, heightPx * 72.0 / 96.0),
                                   QPageSize::Point, QString(), QPageSize::ExactMatch));
      writer.setPageMargins(QMarginsF(0.0, 0.0, 0.0, 0.0));
      writer.setTitle(toQString(figure.title));
      QPainter painter;
      ok = painter.begin(&writer);
      if (ok) {
        paintFigure(plots, figure.title, painter, QRectF(painter.viewport()));
        ok = painter.end();
      }
      break;
    }
  }
  file.close();
  if (!ok || file.error() != QFileDevice::NoError) {
    throw std::runtime_error("renderFigure: cannot write '" + path +
                             "': " + file.errorString().toStdString());
  }
}

}  // namespace rigbench::widgets
