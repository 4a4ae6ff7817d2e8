#include "widgets/identificationPlots.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include <QLabel>
#include <QResizeEvent>
#include <QTimer>
#include <QVBoxLayout>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_marker.h>
#include <qwt_symbol.h>

#include "widgets/plotStyle.h"

namespace rigbench::widgets {

namespace {

constexpr double kPi = 3.14159265358979323846;

void checkSeries(const FrequencyResponseSeries& s) {
  if (s.frequencyHz.size() != s.response.size() ||
      (!s.coherence.empty() && s.coherence.size() != s.frequencyHz.size())) {
    throw std::invalid_argument("response '" + s.name +
                                "': " + std::to_string(s.frequencyHz.size()) + " frequencies, " +
                                std::to_string(s.response.size()) + " values, " +
                                std::to_string(s.coherence.size()) + " coherences");
  }
}

// Phase in degrees, unwrapped along the series (no jumps over 180 deg between neighbours).
std::vector<double> unwrappedPhaseDeg(const std::vector<std::complex<double>>& h) {
  std::vector<double> deg(h.size());
  double offset = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    double p = std::arg(h[i]) * 180.0 / kPi + offset;
    if (i > 0) {
      while (p - deg[i - 1] > 180.0) {
        p -= 360.0;
        offset -= 360.0;
      }
      while (p - deg[i - 1] < -180.0) {
        p += 360.0;
        offset += 360.0;
      }
    }
    deg[i] = p;
  }
  return deg;
}

QwtPlotCurve* addCurve(QwtPlot& plot, const std::string& name, const std::vector<double>& x,
                       const std::vector<double>& y, std::size_t colour, bool points,
                       bool inLegend) {
  auto* curve = new QwtPlotCurve(detail::toQString(name));
  const QColor c = detail::seriesColor(colour);
  if (points) {
    curve->setStyle(QwtPlotCurve::NoCurve);
    curve->setSymbol(new QwtSymbol(QwtSymbol::Ellipse, QBrush(c), QPen(c), QSize(5, 5)));
  } else {
    curve->setPen(detail::stylePen(c, 1.8, colour % 2 == 0 ? Qt::SolidLine : Qt::DashLine));
  }
  curve->setRenderHint(QwtPlotItem::RenderAntialiased);
  curve->setSamples(x.data(), y.data(), static_cast<int>(x.size()));
  curve->setItemAttribute(QwtPlotItem::Legend, inLegend);
  if (inLegend) detail::showStyleInLegend(*curve);
  curve->attach(&plot);
  return curve;
}

// Shows at least [low, high] on both axes with equal units per pixel (a circle stays round).
void equalScales(QwtPlot& plot, double low, double high, double yLow, double yHigh) {
  const QSize canvas = plot.canvas()->size();
  double xl = low, xh = high, yl = yLow, yh = yHigh;
  if (canvas.width() > 10 && canvas.height() > 10) {
    const double perPixel = std::max((xh - xl) / canvas.width(), (yh - yl) / canvas.height());
    const double xc = 0.5 * (xl + xh), yc = 0.5 * (yl + yh);
    xl = xc - 0.5 * perPixel * canvas.width();
    xh = xc + 0.5 * perPixel * canvas.width();
    yl = yc - 0.5 * perPixel * canvas.height();
    yh = yc + 0.5 * perPixel * canvas.height();
  }
  plot.setAxisScale(QwtPlot::xBottom, xl, xh);
  plot.setAxisScale(QwtPlot::yLeft, yl, yh);
  plot.replot();
}

// The legend as a line of rich text above the plots: Qwt's legend entries made while a plot
// is hidden (a tab not shown) stay empty, and the curves here change with every result.
QString legendEntry(const std::string& name, std::size_t colour, bool points,
                    const QString& symbol = {}) {
  const QString mark = !symbol.isEmpty() ? symbol
                       : points          ? QStringLiteral("&#x25CF;")
                       : colour % 2 == 0 ? QStringLiteral("&#x2501;&#x2501;")
                                         : QStringLiteral("&#x2505;&#x2505;");
  return QStringLiteral("<span style=\"color:%1\">%2</span>&nbsp;%3")
      .arg(detail::seriesColor(colour).name(), mark, detail::toQString(name).toHtmlEscaped());
}

QLabel* legendLabel(QWidget* parent) {
  auto* label = new QLabel(parent);
  label->setWordWrap(true);
  label->setTextFormat(Qt::RichText);
  label->setFont(QFont(QStringLiteral("DejaVu Sans"), 9));
  label->setStyleSheet(QStringLiteral("background: white; padding: 2px"));
  return label;
}

void clearCurves(QwtPlot& plot) {
  plot.detachItems(QwtPlotItem::Rtti_PlotCurve, true);
  plot.detachItems(QwtPlotItem::Rtti_PlotMarker, true);
}

}  // namespace

// -- Bode --------------------------------------------------------------------------------------

struct ResponseBodePlot::Impl {
  QLabel* legend = nullptr;
  QwtPlot* magnitude = nullptr;
  QwtPlot* phase = nullptr;
  QwtPlot* coherence = nullptr;
  std::vector<FrequencyResponseSeries> series;
  std::vector<std::pair<double, std::string>> marks;
};

ResponseBodePlot::ResponseBodePlot(QWidget* parent)
    : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  impl_->legend = legendLabel(this);
  layout->addWidget(impl_->legend);
  impl_->magnitude = new QwtPlot(this);
  impl_->phase = new QwtPlot(this);
  impl_->coherence = new QwtPlot(this);
  detail::applyThesisStyle(*impl_->magnitude, "", "magnitude [dB]", false);
  detail::applyThesisStyle(*impl_->phase, "", "phase [deg]", false);
  detail::applyThesisStyle(*impl_->coherence, "frequency [Hz]", "coherence", false);
  for (QwtPlot* p : {impl_->magnitude, impl_->phase, impl_->coherence}) {
    // Small enough for a wizard page on a 1366 x 768 screen (Qwt's own minimum is larger).
    p->setMinimumSize(200, p == impl_->coherence ? 110 : 80);
    detail::setLogX(*p);
    layout->addWidget(p, 1);
  }
  impl_->coherence->setAxisScale(QwtPlot::yLeft, 0.0, 1.05);
  detail::alignLeftAxes({impl_->magnitude, impl_->phase, impl_->coherence});
}

ResponseBodePlot::~ResponseBodePlot() = default;

void ResponseBodePlot::setSeries(std::vector<FrequencyResponseSeries> series) {
  for (const FrequencyResponseSeries& s : series) checkSeries(s);
  impl_->series = std::move(series);
  for (QwtPlot* p : {impl_->magnitude, impl_->phase, impl_->coherence}) clearCurves(*p);
  for (std::size_t i = 0; i < impl_->series.size(); ++i) {
    const FrequencyResponseSeries& s = impl_->series[i];
    std::vector<double> db(s.response.size());
    for (std::size_t k = 0; k < db.size(); ++k) db[k] = 20.0 * std::log10(std::abs(s.response[k]));
    addCurve(*impl_->magnitude, s.name, s.frequencyHz, db, i, s.measured, true);
    addCurve(*impl_->phase, s.name, s.frequencyHz, unwrappedPhaseDeg(s.response), i, s.measured,
             false);
    if (!s.coherence.empty()) {
      addCurve(*impl_->coherence, s.name, s.frequencyHz, s.coherence, i, s.measured, false);
    }
  }
  // One frequency axis for the three panels.
  double low = 0.0, high = 0.0;
  for (const FrequencyResponseSeries& s : impl_->series) {
    for (double f : s.frequencyHz) {
      if (!(f > 0.0)) continue;
      low = low > 0.0 ? std::min(low, f) : f;
      high = std::max(high, f);
    }
  }
  for (QwtPlot* p : {impl_->magnitude, impl_->phase, impl_->coherence}) {
    if (high > low) {
      p->setAxisScale(QwtPlot::xBottom, low / 1.1, high * 1.1);
    } else {
      p->setAxisAutoScale(QwtPlot::xBottom);
    }
  }
  QStringList entries;
  for (std::size_t i = 0; i < impl_->series.size(); ++i) {
    entries << legendEntry(impl_->series[i].name, i, impl_->series[i].measured);
  }
  impl_->legend->setText(entries.join(QStringLiteral("&nbsp;&nbsp;&nbsp; ")));
  setMarks(impl_->marks);
}

void ResponseBodePlot::setMarks(const std::vector<std::pair<double, std::string>>& marksHz) {
  impl_->marks = marksHz;
  impl_->magnitude->detachItems(QwtPlotItem::Rtti_PlotMarker, true);
  for (std::size_t i = 0; i < marksHz.size(); ++i) {
    if (!std::isfinite(marksHz[i].first) || marksHz[i].first <= 0.0) continue;
    auto* m = new QwtPlotMarker();
    m->setLineStyle(QwtPlotMarker::VLine);
    m->setXValue(marksHz[i].first);
    m->setLinePen(detail::stylePen(QColor(90, 90, 90), 1.0, Qt::DashLine));
    QwtText label(detail::toQString(marksHz[i].second));
    label.setFont(QFont(QStringLiteral("DejaVu Sans"), 8));
    m->setLabel(label);
    m->setLabelAlignment(Qt::AlignLeft | (i % 2 == 0 ? Qt::AlignBottom : Qt::AlignTop));
    m->setLabelOrientation(Qt::Vertical);
    m->attach(impl_->magnitude);
  }
  for (QwtPlot* p : {impl_->magnitude, impl_->phase, impl_->coherence}) p->replot();
}

void ResponseBodePlot::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  // Qwt lays out legend entries made while the plot was hidden (a tab not shown) as empty: make
  // them again now that it shows.
  std::vector<FrequencyResponseSeries> again = impl_->series;
  setSeries(std::move(again));
}

int ResponseBodePlot::seriesCount() const { return static_cast<int>(impl_->series.size()); }

// -- Nyquist -----------------------------------------------------------------------------------

struct ResponseNyquistPlot::Impl {
  QLabel* legend = nullptr;
  QwtPlot* plot = nullptr;
  std::vector<FrequencyResponseSeries> series;
};

ResponseNyquistPlot::ResponseNyquistPlot(QWidget* parent)
    : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  impl_->legend = legendLabel(this);
  layout->addWidget(impl_->legend);
  impl_->plot = new QwtPlot(this);
  detail::applyThesisStyle(*impl_->plot, "real part", "imaginary part", false);
  impl_->plot->setMinimumSize(160, 160);
  layout->addWidget(impl_->plot);
}

ResponseNyquistPlot::~ResponseNyquistPlot() = default;

void ResponseNyquistPlot::setSeries(std::vector<FrequencyResponseSeries> series) {
  for (const FrequencyResponseSeries& s : series) checkSeries(s);
  impl_->series = std::move(series);
  QwtPlot& plot = *impl_->plot;
  clearCurves(plot);
  std::vector<double> cx, cy;
  for (int k = 0; k <= 180; ++k) {
    cx.push_back(std::cos(2.0 * kPi * k / 180.0));
    cy.push_back(std::sin(2.0 * kPi * k / 180.0));
  }
  auto* circle = new QwtPlotCurve(QStringLiteral("unit circle"));
  circle->setPen(detail::stylePen(QColor(150, 150, 150), 1.0, Qt::DotLine));
  circle->setSamples(cx.data(), cy.data(), static_cast<int>(cx.size()));
  circle->setItemAttribute(QwtPlotItem::Legend, false);
  circle->attach(&plot);
  auto* critical = new QwtPlotMarker();
  critical->setValue(-1.0, 0.0);
  critical->setSymbol(new QwtSymbol(QwtSymbol::Cross, QBrush(), QPen(Qt::red, 2.0), QSize(12, 12)));
  critical->setLabel(QwtText(QStringLiteral("-1")));
  critical->setLabelAlignment(Qt::AlignLeft | Qt::AlignBottom);
  critical->attach(&plot);
  // The window: the critical region, not the loop's large low-frequency gain.
  for (std::size_t i = 0; i < impl_->series.size(); ++i) {
    const FrequencyResponseSeries& s = impl_->series[i];
    std::vector<double> re, im;
    for (const auto& h : s.response) {
      if (std::abs(h) > 20.0) continue;
      re.push_back(h.real());
      im.push_back(h.imag());
    }
    addCurve(plot, s.name, re, im, i, s.measured, true);
  }
  QStringList entries;
  for (std::size_t i = 0; i < impl_->series.size(); ++i) {
    entries << legendEntry(impl_->series[i].name, i, impl_->series[i].measured);
  }
  entries << QStringLiteral("(|L| &lt; 20 shown)");
  impl_->legend->setText(entries.join(QStringLiteral("&nbsp;&nbsp;&nbsp; ")));
  equalScales(plot, -3.0, 1.5, -3.0, 1.5);
}

void ResponseNyquistPlot::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  // After the plot has laid out its canvas for the new size.
  QTimer::singleShot(0, this, [this] { equalScales(*impl_->plot, -3.0, 1.5, -3.0, 1.5); });
}

void ResponseNyquistPlot::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  std::vector<FrequencyResponseSeries> again = impl_->series;  // as ResponseBodePlot::showEvent
  setSeries(std::move(again));
}

int ResponseNyquistPlot::seriesCount() const { return static_cast<int>(impl_->series.size()); }

// -- pole-zero map -----------------------------------------------------------------------------

struct PoleZeroMap::Impl {
  QLabel* legend = nullptr;
  QwtPlot* plot = nullptr;
  int poles = 0;
  double extent = 1.2;
  std::vector<std::string> names;
  std::vector<std::vector<std::complex<double>>> poles_;
  std::vector<std::vector<std::complex<double>>> zeros;
};

PoleZeroMap::PoleZeroMap(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  impl_->legend = legendLabel(this);
  layout->addWidget(impl_->legend);
  impl_->plot = new QwtPlot(this);
  detail::applyThesisStyle(*impl_->plot, "Re z", "Im z", false);
  impl_->plot->setMinimumSize(160, 160);
  layout->addWidget(impl_->plot);
}

PoleZeroMap::~PoleZeroMap() = default;

void PoleZeroMap::setModels(const std::vector<std::string>& names,
                            const std::vector<std::vector<std::complex<double>>>& poles,
                            const std::vector<std::vector<std::complex<double>>>& zeros) {
  if (poles.size() < names.size() || zeros.size() < names.size()) {
    throw std::invalid_argument("PoleZeroMap: " + std::to_string(names.size()) + " models but " +
                                std::to_string(poles.size()) + " pole and " +
                                std::to_string(zeros.size()) + " zero lists");
  }
  impl_->names = names;
  impl_->poles_ = poles;
  impl_->zeros = zeros;
  QwtPlot& plot = *impl_->plot;
  clearCurves(plot);
  std::vector<double> cx, cy;
  for (int k = 0; k <= 180; ++k) {
    cx.push_back(std::cos(2.0 * kPi * k / 180.0));
    cy.push_back(std::sin(2.0 * kPi * k / 180.0));
  }
  auto* circle = new QwtPlotCurve(QStringLiteral("unit circle"));
  circle->setPen(detail::stylePen(QColor(150, 150, 150), 1.0, Qt::DotLine));
  circle->setSamples(cx.data(), cy.data(), static_cast<int>(cx.size()));
  circle->setItemAttribute(QwtPlotItem::Legend, false);
  circle->attach(&plot);
  impl_->poles = 0;
  double extent = 1.2;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const QColor c = detail::seriesColor(i);
    for (int kind = 0; kind < 2; ++kind) {
      const auto& roots = kind == 0 ? poles.at(i) : zeros.at(i);
      if (roots.empty()) continue;
      std::vector<double> re, im;
      for (const auto& z : roots) {
        re.push_back(z.real());
        im.push_back(z.imag());
        extent = std::max(extent, std::min(3.0, 1.1 * std::abs(z)));
      }
      auto* curve =
          new QwtPlotCurve(detail::toQString(names[i] + (kind == 0 ? " poles" : " zeros")));
      curve->setStyle(QwtPlotCurve::NoCurve);
      curve->setSymbol(
          kind == 0
              ? new QwtSymbol(QwtSymbol::XCross, QBrush(), QPen(c, 2.0), QSize(9, 9))
              : new QwtSymbol(QwtSymbol::Ellipse, QBrush(Qt::white), QPen(c, 1.5), QSize(8, 8)));
      curve->setSamples(re.data(), im.data(), static_cast<int>(re.size()));
      detail::showStyleInLegend(*curve);
      curve->attach(&plot);
      if (kind == 0) impl_->poles += static_cast<int>(roots.size());
    }
  }
  impl_->extent = extent;
  QStringList entries;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (!poles[i].empty())
      entries << legendEntry(names[i] + " poles", i, false, QStringLiteral("&#x2715;"));
    if (!zeros[i].empty())
      entries << legendEntry(names[i] + " zeros", i, true, QStringLiteral("&#x25CB;"));
  }
  impl_->legend->setText(entries.join(QStringLiteral("&nbsp;&nbsp;&nbsp; ")));
  equalScales(plot, -extent, extent, -extent, extent);
}

void PoleZeroMap::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  QTimer::singleShot(0, this, [this] {
    equalScales(*impl_->plot, -impl_->extent, impl_->extent, -impl_->extent, impl_->extent);
  });
}

void PoleZeroMap::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  const auto names = impl_->names;  // as ResponseBodePlot::showEvent
  const auto poles = impl_->poles_;
  const auto zeros = impl_->zeros;
  setModels(names, poles, zeros);
}

int PoleZeroMap::poleCount() const { return impl_->poles; }

}  // namespace rigbench::widgets
