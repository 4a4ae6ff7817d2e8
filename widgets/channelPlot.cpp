#include "widgets/channelPlot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <QLabel>
#include <QVBoxLayout>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_marker.h>
#include <qwt_text.h>

#include "widgets/figureRenderer.h"
#include "widgets/livePlotCursors.h"
#include "widgets/plotStyle.h"

namespace rigbench::widgets {

namespace {

using detail::cursorReadoutText;
using detail::formatReadoutValue;
using detail::toQString;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const Qt::PenStyle kStyles[] = {Qt::SolidLine, Qt::DashLine, Qt::DotLine, Qt::DashDotLine};

std::string unitText(const std::string& unit) { return unit.empty() ? "-" : unit; }

}  // namespace

struct ChannelPlot::Impl {
  struct Series {
    db::RunId run = 0;
    std::size_t runIndex = 0;
    std::string channel;
    std::string unit;
    std::vector<double> t;
    std::vector<double> y;
  };
  struct Panel {
    std::string unit;
    std::vector<std::string> channels;
    std::vector<std::size_t> series;  // indices into Impl::series
    QwtPlot* plot = nullptr;
  };

  const db::RunDatabase* database = nullptr;
  std::vector<db::RunId> runs;
  std::vector<bool> decimated;
  std::vector<std::string> channels;
  std::vector<std::unique_ptr<Series>> series;
  std::vector<std::unique_ptr<Series>> differenceSeries;
  std::vector<ChannelDifference> differences;
  std::vector<Panel> panels;
  QwtPlot* differencePlot = nullptr;
  double tolerance = 0.0;
  std::size_t threshold = 20000;
  std::size_t buckets = 2000;
  QWidget* plotArea = nullptr;
  QVBoxLayout* plotLayout = nullptr;
  QLabel* differenceLabel = nullptr;
  QLabel* cursorLabel = nullptr;
  detail::MeasurementCursors* cursors = nullptr;

  std::string label(const Series& s) const {
    return runs.size() > 1 ? "run " + std::to_string(s.run) + ": " + s.channel : s.channel;
  }

  void read(db::RunId run, std::size_t runIndex, const std::vector<std::string>& wanted) {
    const db::RunInfo info = database->run(run);
    const std::vector<db::ChannelSpec> specs = database->channels(run);
    const bool decimate = info.sampleCount > threshold;
    decimated.push_back(decimate);
    std::vector<double> time;
    double from = 0.0;
    double to = 0.0;
    if (decimate) {
      from = database->readChannel(run, "t", 0, 1).at(0);
      const double last = database->readChannel(run, "t", info.sampleCount - 1, 1).at(0);
      to = last + std::max(1e-9, 1e-9 * std::abs(last - from));
    } else {
      time = database->readChannel(run, "t");
    }
    for (const std::string& name : wanted) {
      const auto spec = std::find_if(specs.begin(), specs.end(),
                                     [&](const db::ChannelSpec& c) { return c.name == name; });
      if (spec == specs.end()) continue;
      auto s = std::make_unique<Series>();
      s->run = run;
      s->runIndex = runIndex;
      s->channel = name;
      s->unit = spec->unit;
      if (decimate) {
        const db::DecimatedChannel d = database->readDecimated(run, name, from, to, buckets);
        for (std::size_t i = 0; i < d.bucketStartS.size(); ++i) {
          if (!std::isfinite(d.min[i]) || !std::isfinite(d.max[i])) continue;
          s->t.push_back(d.bucketStartS[i]);
          s->y.push_back(d.min[i]);
          s->t.push_back(d.bucketStartS[i] + 0.5 * d.widthS);
          s->y.push_back(d.max[i]);
        }
      } else {
        const std::vector<double> y = database->readChannel(run, name);
        for (std::size_t i = 0; i < y.size() && i < time.size(); ++i) {
          if (std::isfinite(y[i]) && std::isfinite(time[i])) {
            s->t.push_back(time[i]);
            s->y.push_back(y[i]);
          }
        }
      }
      series.push_back(std::move(s));
    }
  }

  void computeDifferences() {
    differenceSeries.clear();
    differences.clear();
    for (const auto& ref : series) {
      if (ref->runIndex != 0) continue;
      for (const auto& other : series) {
        if (other->runIndex == 0 || other->channel != ref->channel) continue;
        auto d = std::make_unique<Series>();
        d->run = other->run;
        d->runIndex = other->runIndex;
        d->channel = ref->channel;
        d->unit = ref->unit;
        ChannelDifference result;
        result.run = other->run;
        result.reference = ref->run;
        result.channel = ref->channel;
        result.unit = ref->unit;
        for (std::size_t i = 0; i < ref->t.size(); ++i) {
          const double v = interpolateAt(other->t, other->y, ref->t[i]);
          if (!std::isfinite(v)) continue;
          const double diff = v - ref->y[i];
          d->t.push_back(ref->t[i]);
          d->y.push_back(diff);
          ++result.compared;
          if (std::abs(diff) > result.maxAbs) {
            result.maxAbs = std::abs(diff);
            result.atTimeS = ref->t[i];
          }
        }
        result.withinTolerance = result.maxAbs <= tolerance;
        differences.push_back(result);
        differenceSeries.push_back(std::move(d));
      }
    }
  }

  QwtPlot* newPlot(const std::string& yLabel) {
    auto* plot = new QwtPlot(plotArea);
    detail::applyThesisStyle(*plot, "time [s]", yLabel, true);
    plot->setAxisMaxMajor(QwtPlot::yLeft, 4);
    plot->setAxisMaxMinor(QwtPlot::yLeft, 2);
    plot->setAutoReplot(false);
    plot->setMinimumHeight(140);
    plotLayout->addWidget(plot, 1);
    return plot;
  }

  void addCurve(QwtPlot* plot, const Series& s, const std::string& name, const QColor& color,
                Qt::PenStyle style) {
    auto* curve = new QwtPlotCurve(toQString(name));
    curve->setPen(detail::stylePen(color, 1.5, style));
    curve->setSamples(new detail::VectorSeriesData(s.t, s.y));
    detail::showStyleInLegend(*curve);
    curve->attach(plot);
  }

  void rebuildPlots() {
    for (auto& p : panels) delete p.plot;
    panels.clear();
    delete differencePlot;
    differencePlot = nullptr;
    for (std::size_t i = 0; i < series.size(); ++i) {
      const Series& s = *series[i];
      auto it = std::find_if(panels.begin(), panels.end(),
                             [&](const Panel& p) { return p.unit == s.unit; });
      if (it == panels.end()) {
        panels.push_back(Panel{s.unit, {}, {}, nullptr});
        it = std::prev(panels.end());
      }
      if (std::find(it->channels.begin(), it->channels.end(), s.channel) == it->channels.end()) {
        it->channels.push_back(s.channel);
      }
      it->series.push_back(i);
    }
    std::vector<QwtPlot*> plots;
    const bool several = runs.size() > 1;
    for (auto& p : panels) {
      // The legend names the channels; the axis title is the unit only, so that it fits.
      p.plot = newPlot("[" + unitText(p.unit) + "]");
      for (std::size_t i : p.series) {
        const Series& s = *series[i];
        const auto channelIndex = static_cast<std::size_t>(
            std::find(p.channels.begin(), p.channels.end(), s.channel) - p.channels.begin());
        addCurve(p.plot, s, label(s), detail::seriesColor(several ? s.runIndex : channelIndex),
                 several ? kStyles[channelIndex % 4] : Qt::SolidLine);
      }
      plots.push_back(p.plot);
    }
    if (several) {
      bool oneUnit = true;
      for (const auto& d : differenceSeries) oneUnit = oneUnit && d->unit == series[0]->unit;
      differencePlot =
          newPlot(oneUnit ? "Δ [" + unitText(series[0]->unit) + "]" : std::string("Δ"));
      std::vector<std::string> names;
      for (const auto& d : differenceSeries) {
        if (std::find(names.begin(), names.end(), d->channel) == names.end()) {
          names.push_back(d->channel);
        }
        const auto channelIndex = static_cast<std::size_t>(
            std::find(names.begin(), names.end(), d->channel) - names.begin());
        addCurve(
            differencePlot, *d,
            "run " + std::to_string(d->run) + " - " + std::to_string(runs[0]) + ": " + d->channel,
            detail::seriesColor(d->runIndex), kStyles[channelIndex % 4]);
      }
      // Symmetric about 0, wide enough for the largest difference and the tolerance band.
      double extent = tolerance;
      for (const auto& d : differences) extent = std::max(extent, d.maxAbs);
      extent = extent > 0.0 ? 1.15 * extent : 1.0;
      differencePlot->setAxisScale(QwtPlot::yLeft, -extent, extent);
      // Many difference curves: the list under the plots names them, a legend would not fit.
      if (differenceSeries.size() > 6) differencePlot->insertLegend(nullptr);
      if (tolerance > 0.0) {
        for (double level : {tolerance, -tolerance}) {
          auto* band = new QwtPlotMarker();
          band->setLineStyle(QwtPlotMarker::HLine);
          band->setLinePen(QPen(QColor(200, 30, 30), 1.0, Qt::DashDotLine));
          band->setYValue(level);
          if (level > 0) {
            band->setLabel(
                QwtText(QStringLiteral("±tolerance %1").arg(formatReadoutValue(tolerance))));
            band->setLabelAlignment(Qt::AlignLeft | Qt::AlignTop);
          }
          band->attach(differencePlot);
        }
      }
      plots.push_back(differencePlot);
    }
    // Events of the reference run, labelled on the top plot.
    if (!runs.empty()) {
      const std::vector<db::Event> events = database->events(runs[0]);
      for (std::size_t k = 0; k < plots.size(); ++k) {
        for (const db::Event& e : events) {
          // A vertical label must fit a short plot's height: an annotation shows its text, other
          // events their kind first; long texts (a gain change lists every changed gain) are
          // cut, the whole text stays in the run's events.
          std::string label = e.kind == db::EventKind::Annotation ? e.text
                              : e.kind == db::EventKind::ParameterChange
                                  ? "gains: " + e.text
                                  : std::string(db::toString(e.kind)) + ": " + e.text;
          if (label.size() > 24) label = label.substr(0, 22) + "..";
          auto* m = new QwtPlotMarker();
          detail::styleEventLine(*m, *plots[k], e.timeS, k == 0 ? toQString(label) : QString());
          m->attach(plots[k]);
        }
      }
    }
    for (std::size_t i = 0; i + 1 < plots.size(); ++i) {
      plots[i]->setAxisTitle(QwtPlot::xBottom, QString());
    }
    // Same time axis everywhere.
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const auto& s : series) {
      if (s->t.empty()) continue;
      lo = std::min(lo, s->t.front());
      hi = std::max(hi, s->t.back());
    }
    for (QwtPlot* plot : plots) {
      if (lo < hi) plot->setAxisScale(QwtPlot::xBottom, lo, hi);
      plot->replot();
    }
    detail::alignLeftAxes(plots);
    cursors->setPlots(plots);
  }

  void updateTexts(const ChannelPlot& self) {
    differenceLabel->setText(self.differenceText());
    differenceLabel->setVisible(runs.size() > 1);
    cursorLabel->setText(self.cursorText());
  }
};

ChannelPlot::ChannelPlot(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  impl_->plotArea = new QWidget(this);
  impl_->plotLayout = new QVBoxLayout(impl_->plotArea);
  impl_->plotLayout->setContentsMargins(0, 0, 0, 0);
  impl_->plotLayout->setSpacing(2);
  layout->addWidget(impl_->plotArea, 1);
  impl_->differenceLabel = new QLabel(this);
  impl_->differenceLabel->setWordWrap(true);
  impl_->differenceLabel->setVisible(false);
  layout->addWidget(impl_->differenceLabel);
  impl_->cursorLabel = new QLabel(this);
  impl_->cursorLabel->setWordWrap(true);
  impl_->cursorLabel->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(impl_->cursorLabel);
  impl_->cursors = new detail::MeasurementCursors(this);
  connect(impl_->cursors, &detail::MeasurementCursors::changed, this,
          [this] { impl_->cursorLabel->setText(cursorText()); });
  impl_->updateTexts(*this);
}

ChannelPlot::~ChannelPlot() = default;

void ChannelPlot::setDatabase(const db::RunDatabase* database) { impl_->database = database; }

void ChannelPlot::showRuns(const std::vector<db::RunId>& runs,
                           const std::vector<std::string>& channels) {
  if (!impl_->database) throw std::logic_error("ChannelPlot.showRuns: no database set");
  if (runs.empty()) throw std::invalid_argument("ChannelPlot.showRuns: no run given");
  std::vector<std::string> wanted = channels;
  if (wanted.empty()) {
    for (const auto& c : impl_->database->channels(runs[0])) {
      if (c.name != "t") wanted.push_back(c.name);
    }
  }
  impl_->runs = runs;
  impl_->decimated.clear();
  impl_->series.clear();
  for (std::size_t i = 0; i < runs.size(); ++i) impl_->read(runs[i], i, wanted);
  if (impl_->series.empty()) {
    std::string list;
    for (const auto& w : wanted) list += (list.empty() ? "" : ", ") + w;
    throw std::invalid_argument("ChannelPlot.showRuns: none of the channels {" + list +
                                "} is stored in run " + std::to_string(runs[0]));
  }
  impl_->channels.clear();
  for (const auto& w : wanted) {
    for (const auto& s : impl_->series) {
      if (s->channel == w) {
        impl_->channels.push_back(w);
        break;
      }
    }
  }
  impl_->computeDifferences();
  impl_->rebuildPlots();
  impl_->updateTexts(*this);
}

const std::vector<db::RunId>& ChannelPlot::runs() const { return impl_->runs; }

const std::vector<std::string>& ChannelPlot::channels() const { return impl_->channels; }

void ChannelPlot::setTolerance(double tolerance) {
  if (!std::isfinite(tolerance) || tolerance < 0.0) {
    throw std::invalid_argument("ChannelPlot.tolerance = " + std::to_string(tolerance) +
                                ": must be finite and >= 0");
  }
  impl_->tolerance = tolerance;
  if (!impl_->runs.empty()) {
    impl_->computeDifferences();
    impl_->rebuildPlots();
  }
  impl_->updateTexts(*this);
}

double ChannelPlot::tolerance() const { return impl_->tolerance; }

std::vector<ChannelDifference> ChannelPlot::differences() const { return impl_->differences; }

QString ChannelPlot::differenceText() const {
  QStringList lines;
  for (const ChannelDifference& d : impl_->differences) {
    lines << QStringLiteral("run %1 - run %2, %3: max |Δ| = %4 %5 at t = %6 s: %7")
                 .arg(d.run)
                 .arg(d.reference)
                 .arg(toQString(d.channel), formatReadoutValue(d.maxAbs),
                      toQString(unitText(d.unit)), formatReadoutValue(d.atTimeS),
                      d.withinTolerance ? QStringLiteral("within tolerance %1")
                                              .arg(formatReadoutValue(impl_->tolerance))
                                        : QStringLiteral("<b>exceeds tolerance %1</b>")
                                              .arg(formatReadoutValue(impl_->tolerance)));
  }
  return lines.join(QStringLiteral("<br>"));
}

void ChannelPlot::setDecimationThreshold(std::size_t samples) {
  if (samples < 1) throw std::invalid_argument("ChannelPlot.decimationThreshold = 0: must be >= 1");
  impl_->threshold = samples;
}

std::size_t ChannelPlot::decimationThreshold() const { return impl_->threshold; }

void ChannelPlot::setDecimationBuckets(std::size_t buckets) {
  if (buckets < 1) throw std::invalid_argument("ChannelPlot.decimationBuckets = 0: must be >= 1");
  impl_->buckets = buckets;
}

bool ChannelPlot::isDecimated(db::RunId run) const {
  for (std::size_t i = 0; i < impl_->runs.size() && i < impl_->decimated.size(); ++i) {
    if (impl_->runs[i] == run) return impl_->decimated[i];
  }
  return false;
}

std::size_t ChannelPlot::curvePointCount(db::RunId run, const std::string& channel) const {
  for (const auto& s : impl_->series) {
    if (s->run == run && s->channel == channel) return s->t.size();
  }
  return 0;
}

void ChannelPlot::setCursor(int index, std::optional<double> timeS) {
  impl_->cursors->set(index, timeS, "ChannelPlot");
}

CursorReadout ChannelPlot::cursorReadout() const {
  CursorReadout r;
  r.t1 = impl_->cursors->time(0);
  r.t2 = impl_->cursors->time(1);
  for (const auto& s : impl_->series) {
    CursorReadout::Value v;
    v.channel = impl_->label(*s);
    v.unit = unitText(s->unit);
    v.atT1 = r.t1 ? interpolateAt(s->t, s->y, *r.t1) : kNaN;
    v.atT2 = r.t2 ? interpolateAt(s->t, s->y, *r.t2) : kNaN;
    r.values.push_back(v);
  }
  return r;
}

QString ChannelPlot::cursorText() const { return cursorReadoutText(cursorReadout()); }

void ChannelPlot::exportFigure(const std::string& path, int widthPx, int heightPx) const {
  if (impl_->series.empty()) {
    throw std::logic_error("ChannelPlot.exportFigure('" + path + "'): no run is shown");
  }
  const bool several = impl_->runs.size() > 1;
  auto toFigureSeries = [&](const Impl::Series& s, const std::string& name, std::size_t style) {
    FigureSeries f;
    f.name = name;
    f.x = s.t;
    f.y = s.y;
    f.style = style % 2 == 0 ? FigureSeries::Style::Line : FigureSeries::Style::Dashed;
    return f;
  };
  FigureSpec figure;
  figure.xLabel = "time [s]";
  figure.title = several ? "runs" : "run " + std::to_string(impl_->runs[0]);
  if (several) {
    for (std::size_t i = 0; i < impl_->runs.size(); ++i) {
      figure.title += (i ? ", " : " ") + std::to_string(impl_->runs[i]);
    }
  }
  for (std::size_t p = 0; p < impl_->panels.size(); ++p) {
    const auto& panel = impl_->panels[p];
    FigurePanel out;
    out.yLabel = "[" + unitText(panel.unit) + "]";  // the legend names the channels
    for (std::size_t i : panel.series) {
      const auto& s = *impl_->series[i];
      if (s.t.empty()) continue;  // a channel never recorded in this run
      out.series.push_back(toFigureSeries(s, impl_->label(s), several ? s.runIndex : 0));
    }
    if (p == 0) {
      figure.yLabel = out.yLabel;
      figure.series = std::move(out.series);
    } else {
      figure.panels.push_back(std::move(out));
    }
  }
  if (several && !impl_->differenceSeries.empty()) {
    FigurePanel out;
    out.yLabel = "Δ to run " + std::to_string(impl_->runs[0]);
    for (const auto& d : impl_->differenceSeries) {
      if (d->t.empty()) continue;
      out.series.push_back(
          toFigureSeries(*d, "run " + std::to_string(d->run) + ": " + d->channel, 0));
    }
    figure.panels.push_back(std::move(out));
  }
  // At least 200 px per panel, so that stacked panels keep readable tick labels.
  const int panelCount = 1 + static_cast<int>(figure.panels.size());
  renderFigure(figure, path, widthPx, std::max(heightPx, 60 + 200 * panelCount));
}

}  // namespace rigbench::widgets
