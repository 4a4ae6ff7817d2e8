#include "widgets/livePlot.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <QAction>
#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenu>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <qwt_plot.h>
#include <qwt_plot_canvas.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_directpainter.h>
#include <qwt_plot_marker.h>
#include <qwt_series_data.h>

#include "widgets/livePlotCursors.h"
#include "widgets/plotStyle.h"

namespace rigbench::widgets {

namespace {

using detail::cursorReadoutText;
using detail::toQString;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Fraction of the window kept as history when the time axis scrolls.
constexpr double kScrollKeep = 0.75;
// Extra room when a value leaves the y range, so that a growing signal does not refit every frame.
constexpr double kGrowthMargin = 0.25;
// Marks of run events are the plot items of this type (so they can be removed without the curves).
constexpr int kEventMarkerRtti = QwtPlotItem::Rtti_PlotUserItem + 17;

class EventMarker final : public QwtPlotMarker {
 public:
  int rtti() const override { return kEventMarkerRtti; }
};

// The supervisor's limits of a quantity: dashed red horizontal lines.
constexpr int kLimitLineRtti = QwtPlotItem::Rtti_PlotUserItem + 18;

class LimitLine final : public QwtPlotMarker {
 public:
  int rtti() const override { return kLimitLineRtti; }
};

/// QwtSeriesData over a vector of points the plot owns and appends to.
class PointVectorData : public QwtSeriesData<QPointF> {
 public:
  explicit PointVectorData(const std::vector<QPointF>& points) : points_(points) {}
  size_t size() const override { return points_.size(); }
  QPointF sample(size_t i) const override { return points_[i]; }
  // The plot sets its axes itself (no autoscale); a cheap rectangle keeps Qwt from scanning.
  QRectF boundingRect() const override {
    if (points_.empty()) return QRectF(0.0, 0.0, -1.0, -1.0);
    return QRectF(points_.front(), points_.back()).normalized();
  }

 private:
  const std::vector<QPointF>& points_;
};

}  // namespace

struct LivePlot::Impl {
  struct Curve {
    LiveChannel channel;
    QwtPlotCurve* curve = nullptr;  // owned by its plot
    std::vector<QPointF> points;
    MinMaxDecimator decimator{0.0, 1.0};
    std::size_t painted = 0;
  };
  struct Panel {
    std::string quantity;
    QwtPlot* plot = nullptr;
    std::unique_ptr<QwtPlotDirectPainter> painter;
    std::vector<std::unique_ptr<Curve>> curves;
    double yLow = 0.0;
    double yHigh = 1.0;
  };

  explicit Impl(LivePlot* owner) : self(owner) {}

  LivePlot* self;
  hw::Telemetry::Ring* ring = nullptr;
  double windowS = 10.0;
  double rateHz = 1000.0;
  std::unique_ptr<LiveChannelBuffer> buffer;
  std::unique_ptr<LiveChannelBuffer> frozenData;  // the view's data while frozen
  std::vector<LiveChannel> channels;
  std::vector<std::unique_ptr<Panel>> panels;
  QWidget* plotArea = nullptr;
  QVBoxLayout* plotLayout = nullptr;
  QLabel* statusLabel = nullptr;
  QLabel* cursorLabel = nullptr;
  QToolButton* freezeButton = nullptr;
  QDoubleSpinBox* windowBox = nullptr;
  QMenu* channelMenu = nullptr;
  QTimer timer;
  detail::MeasurementCursors* cursors = nullptr;
  bool frozen = false;
  bool needsRebuild = true;
  double axisLow = 0.0;
  std::size_t shownTotal = 0;  // buffer->appendedTotal() already in the curves
  std::size_t fullReplots = 0;
  std::size_t incrementalPaints = 0;
  int columnsUsed = 0;
  std::vector<MinMaxDecimator::Point> scratch;
  std::vector<std::pair<double, QString>> events;
  std::map<std::string, std::pair<double, double>> limits;  // quantity -> (low, high)

  /// Draws the limit lines of every panel whose quantity has limits (not part of the y fit: a
  /// line shows once the data come near it).
  void attachLimitLines() {
    for (auto& p : panels) {
      p->plot->detachItems(kLimitLineRtti, true);
      const auto it = limits.find(p->quantity);
      if (it == limits.end()) continue;
      for (double value : {it->second.first, it->second.second}) {
        auto* line = new LimitLine();  // owned by the plot
        line->setLineStyle(QwtPlotMarker::HLine);
        line->setLinePen(QColor(200, 0, 0), 1.0, Qt::DashLine);
        line->setYValue(value);
        line->setItemAttribute(QwtPlotItem::AutoScale, false);
        line->setZ(5.0);
        line->attach(p->plot);
      }
    }
  }

  /// Puts event `index`'s line on every panel (its label on the first).
  void attachEventMarker(std::size_t index) {
    for (std::size_t k = 0; k < panels.size(); ++k) {
      auto* m = new EventMarker();  // owned by the plot
      detail::styleEventLine(*m, *panels[k]->plot, events[index].first,
                             k == 0 ? events[index].second : QString());
      m->attach(panels[k]->plot);
    }
  }

  void clearEvents() {
    events.clear();
    for (auto& p : panels) p->plot->detachItems(kEventMarkerRtti, true);
  }

  const LiveChannelBuffer& viewData() const { return frozen && frozenData ? *frozenData : *buffer; }

  void resizeBuffer() {
    const auto capacity = static_cast<std::size_t>(std::ceil(windowS * rateHz * 1.25)) + 64;
    auto fresh = std::make_unique<LiveChannelBuffer>(capacity);
    if (buffer) {
      const std::size_t n = std::min(buffer->size(), capacity);
      for (std::size_t i = buffer->size() - n; i < buffer->size(); ++i) {
        hw::TelemetrySample s;
        s.time = buffer->time(i);
        // Rebuild the sample from the stored channels (the derived ones follow from these).
        s.desiredAngle = buffer->value(LiveChannel::DesiredAngle, i);
        s.angle = buffer->value(LiveChannel::Angle, i);
        s.desiredVelocity = buffer->value(LiveChannel::DesiredVelocity, i);
        s.velocity = buffer->value(LiveChannel::Velocity, i);
        s.desiredAcceleration = buffer->value(LiveChannel::DesiredAcceleration, i);
        s.torque = buffer->value(LiveChannel::Torque, i);
        s.forceCommand = {buffer->value(LiveChannel::ForceCommand1, i),
                          buffer->value(LiveChannel::ForceCommand2, i)};
        s.sensedForce = {buffer->value(LiveChannel::SensedForce1, i),
                         buffer->value(LiveChannel::SensedForce2, i)};
        s.lvdt = {buffer->value(LiveChannel::Length1, i), buffer->value(LiveChannel::Length2, i)};
        s.valveCurrent = {buffer->value(LiveChannel::ValveCurrent1, i),
                          buffer->value(LiveChannel::ValveCurrent2, i)};
        s.valveCurrentCommand = {buffer->value(LiveChannel::ValveCurrentCommand1, i),
                                 buffer->value(LiveChannel::ValveCurrentCommand2, i)};
        s.contact = buffer->value(LiveChannel::Contact, i) != 0.0;
        s.saturated = buffer->value(LiveChannel::Saturated, i) != 0.0;
        fresh->append(s);
      }
    }
    buffer = std::move(fresh);
    shownTotal = 0;
    needsRebuild = true;
  }

  void buildPanels() {
    for (auto& p : panels) delete p->plot;
    panels.clear();
    std::vector<QwtPlot*> plots;
    for (LiveChannel c : channels) {
      const std::string q = channelQuantity(c);
      auto it = std::find_if(panels.begin(), panels.end(),
                             [&](const auto& p) { return p->quantity == q; });
      if (it == panels.end()) {
        auto panel = std::make_unique<Panel>();
        panel->quantity = q;
        panel->plot = new QwtPlot(plotArea);
        // The legend names the signals; the axis title is the unit only, so that it fits the
        // short plots of a stack of many.
        detail::applyThesisStyle(*panel->plot, "time [s]", "[" + channelUnit(c) + "]", true);
        panel->plot->setAxisMaxMajor(QwtPlot::yLeft, 4);
        panel->plot->setAxisMaxMinor(QwtPlot::yLeft, 2);
        panel->plot->setAutoReplot(false);
        // Until data arrive: the time window from 0 and a unit y range, not Qwt's 0..1000.
        panel->plot->setAxisScale(QwtPlot::xBottom, 0.0, windowS);
        panel->plot->setAxisScale(QwtPlot::yLeft, -1.0, 1.0);
        panel->plot->setMinimumHeight(120);
        panel->painter = std::make_unique<QwtPlotDirectPainter>();
        plotLayout->addWidget(panel->plot, 1);
        plots.push_back(panel->plot);
        panels.push_back(std::move(panel));
        it = std::prev(panels.end());
      }
      auto curve = std::make_unique<Curve>();
      curve->channel = c;
      curve->curve = new QwtPlotCurve(toQString(channelName(c)));
      const std::size_t index = (*it)->curves.size();
      curve->curve->setPen(detail::stylePen(
          detail::seriesColor(index), 1.5,
          c == LiveChannel::DesiredAngle || c == LiveChannel::DesiredVelocity ||
                  c == LiveChannel::ForceCommand1 || c == LiveChannel::ForceCommand2
              ? Qt::DashLine
              : Qt::SolidLine));
      curve->curve->setRenderHint(QwtPlotItem::RenderAntialiased, false);
      curve->curve->setPaintAttribute(QwtPlotCurve::ClipPolygons, true);
      curve->curve->setSamples(new PointVectorData(curve->points));
      detail::showStyleInLegend(*curve->curve);
      curve->curve->attach((*it)->plot);
      (*it)->curves.push_back(std::move(curve));
    }
    // Only the last plot carries the time axis title; the others keep their tick labels.
    for (std::size_t i = 0; i + 1 < panels.size(); ++i) {
      panels[i]->plot->setAxisTitle(QwtPlot::xBottom, QString());
    }
    detail::alignLeftAxes(plots);
    for (std::size_t i = 0; i < events.size(); ++i) attachEventMarker(i);
    attachLimitLines();
    cursors->setPlots(plots);
    needsRebuild = true;
  }

  int columns() const {
    int w = 0;
    for (const auto& p : panels) w = std::max(w, p->plot->canvas()->contentsRect().width());
    return std::max(w, 200);
  }

  void feed(Curve& c, const LiveChannelBuffer& data, std::size_t from) {
    std::vector<MinMaxDecimator::Point>& out = scratch;  // reused: no allocation per frame
    for (std::size_t i = from; i < data.size(); ++i) {
      out.clear();
      c.decimator.add(data.time(i), data.value(c.channel, i), out);
      for (const auto& p : out) c.points.emplace_back(p.t, p.v);
    }
  }

  /// Sets the y axis of a panel from its points (`margin` of the span on both sides; a flat
  /// signal gets +-1 or +-10 %).
  void fitY(Panel& p, double margin = 0.05) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (const auto& c : p.curves) {
      for (const auto& pt : c->points) {
        lo = std::min(lo, pt.y());
        hi = std::max(hi, pt.y());
      }
    }
    if (!(lo <= hi)) {
      lo = -1.0;
      hi = 1.0;
    } else if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
      const double pad = lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
      lo -= pad;
      hi += pad;
    } else {
      const double pad = margin * (hi - lo);
      lo -= pad;
      hi += pad;
    }
    p.yLow = lo;
    p.yHigh = hi;
    p.plot->setAxisScale(QwtPlot::yLeft, lo, hi);
  }

  void rebuild() {
    const LiveChannelBuffer& data = *buffer;
    const double newest = data.time(data.size() - 1);
    const double oldest = data.time(0);
    if (newest - oldest <= windowS) {
      axisLow = oldest;
    } else {
      axisLow = newest - kScrollKeep * windowS;
    }
    columnsUsed = columns();
    const double width = windowS / columnsUsed;
    const std::size_t from = data.lowerBound(axisLow);
    for (auto& p : panels) {
      for (auto& c : p->curves) {
        c->points.clear();
        c->decimator = MinMaxDecimator(axisLow, width);
        feed(*c, data, from);
        c->painted = c->points.size();
      }
      fitY(*p);
      p->plot->setAxisScale(QwtPlot::xBottom, axisLow, axisLow + windowS);
      p->plot->replot();
    }
    shownTotal = data.appendedTotal();
    needsRebuild = false;
    ++fullReplots;
  }

  void update() {
    if (frozen || !buffer || buffer->empty() || panels.empty()) return;
    const LiveChannelBuffer& data = *buffer;
    const std::size_t fresh = data.appendedTotal() - shownTotal;
    if (fresh == 0 && !needsRebuild) return;
    const double newest = data.time(data.size() - 1);
    if (needsRebuild || fresh > data.size() || newest > axisLow + windowS || newest < axisLow ||
        columns() != columnsUsed) {
      rebuild();
      return;
    }
    const std::size_t from = data.size() - fresh;
    for (auto& p : panels) {
      bool outside = false;
      for (auto& c : p->curves) {
        feed(*c, data, from);
        for (std::size_t i = c->painted; i < c->points.size() && !outside; ++i) {
          outside = c->points[i].y() < p->yLow || c->points[i].y() > p->yHigh;
        }
      }
      if (outside) {
        fitY(*p, kGrowthMargin);
        p->plot->replot();
        for (auto& c : p->curves) c->painted = c->points.size();
        ++fullReplots;
        continue;
      }
      for (auto& c : p->curves) {
        if (c->points.size() > c->painted) {
          const int first = static_cast<int>(c->painted > 0 ? c->painted - 1 : 0);
          const int last = static_cast<int>(c->points.size() - 1);
          p->painter->drawSeries(c->curve, first, last);
          c->painted = c->points.size();
          ++incrementalPaints;
        }
      }
    }
    shownTotal = data.appendedTotal();
  }

  void drain() {
    if (!ring) return;
    hw::TelemetrySample batch[64];
    for (;;) {
      const std::size_t n = std::min<std::size_t>(ring->size(), 64);
      if (n == 0 || !ring->tryPop(batch, n)) break;
      for (std::size_t i = 0; i < n; ++i) append(batch[i]);
    }
  }

  /// Appends in time order; a sample older than the newest one starts a new run (the run clock
  /// restarts at 0), so the buffer is cleared first.
  void append(const hw::TelemetrySample& s) {
    if (!s.fresh) return;  // a tick without a fresh frame measured nothing (its values are NaN)
    if (!buffer->empty() && s.time < buffer->time(buffer->size() - 1)) {
      buffer->clear();
      clearEvents();
      needsRebuild = true;
    }
    buffer->append(s);
  }

  void updateStatus() {
    const std::uint64_t dropped = ring ? ring->drops() : 0;
    QString text = QStringLiteral("telemetry drops: %1   buffered: %2 samples")
                       .arg(dropped)
                       .arg(buffer->size());
    if (frozen) text += QStringLiteral("   FROZEN (still recording)");
    statusLabel->setText(text);
    statusLabel->setStyleSheet(dropped > 0 ? QStringLiteral("color: #b00000; font-weight: bold")
                                           : QString());
  }

  void updateCursorText() { cursorLabel->setText(self->cursorText()); }
};

LivePlot::LivePlot(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>(this)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  auto* bar = new QHBoxLayout();
  impl_->freezeButton = new QToolButton(this);
  impl_->freezeButton->setText(tr("Freeze"));
  impl_->freezeButton->setCheckable(true);
  impl_->freezeButton->setToolTip(tr("Stop the view; data keep being recorded"));
  connect(impl_->freezeButton, &QToolButton::toggled, this, [this](bool on) { freeze(on); });
  bar->addWidget(impl_->freezeButton);
  bar->addWidget(new QLabel(tr("window:"), this));
  impl_->windowBox = new QDoubleSpinBox(this);
  impl_->windowBox->setRange(1.0, 60.0);
  impl_->windowBox->setDecimals(0);
  impl_->windowBox->setSuffix(QStringLiteral(" s"));
  impl_->windowBox->setValue(impl_->windowS);
  connect(impl_->windowBox, qOverload<double>(&QDoubleSpinBox::valueChanged), this,
          [this](double s) { setWindowSeconds(s); });
  bar->addWidget(impl_->windowBox);
  auto* channelButton = new QToolButton(this);
  channelButton->setText(tr("Channels"));
  channelButton->setPopupMode(QToolButton::InstantPopup);
  impl_->channelMenu = new QMenu(channelButton);
  for (LiveChannel c : allLiveChannels()) {
    QAction* action =
        impl_->channelMenu->addAction(toQString(channelName(c) + " [" + channelUnit(c) + "]"));
    action->setCheckable(true);
    action->setData(static_cast<int>(c));
    connect(action, &QAction::toggled, this, [this] {
      std::vector<LiveChannel> chosen;
      for (QAction* a : impl_->channelMenu->actions()) {
        if (a->isChecked()) chosen.push_back(static_cast<LiveChannel>(a->data().toInt()));
      }
      if (!chosen.empty() && chosen != impl_->channels) setChannels(chosen);
    });
  }
  channelButton->setMenu(impl_->channelMenu);
  bar->addWidget(channelButton);
  impl_->statusLabel = new QLabel(this);
  bar->addWidget(impl_->statusLabel, 1);
  layout->addLayout(bar);

  impl_->plotArea = new QWidget(this);
  impl_->plotLayout = new QVBoxLayout(impl_->plotArea);
  impl_->plotLayout->setContentsMargins(0, 0, 0, 0);
  impl_->plotLayout->setSpacing(2);
  layout->addWidget(impl_->plotArea, 1);
  impl_->cursorLabel = new QLabel(this);
  impl_->cursorLabel->setWordWrap(true);
  impl_->cursorLabel->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(impl_->cursorLabel);

  impl_->cursors = new detail::MeasurementCursors(this);
  connect(impl_->cursors, &detail::MeasurementCursors::changed, this,
          [this] { impl_->updateCursorText(); });
  impl_->resizeBuffer();
  setChannels({LiveChannel::DesiredAngle, LiveChannel::Angle, LiveChannel::TrackingError,
               LiveChannel::ForceCommand1, LiveChannel::SensedForce1, LiveChannel::ForceCommand2,
               LiveChannel::SensedForce2});
  connect(&impl_->timer, &QTimer::timeout, this, [this] { poll(); });
  setRefreshRateHz(30.0);
  impl_->timer.start();
  impl_->updateStatus();
  impl_->updateCursorText();
}

LivePlot::~LivePlot() = default;

void LivePlot::attach(hw::Telemetry& telemetry, std::size_t ringCapacity) {
  attachRing(&telemetry.addConsumer("live plot", ringCapacity));
}

void LivePlot::attachRing(hw::Telemetry::Ring* ring) {
  impl_->ring = ring;
  impl_->updateStatus();
}

void LivePlot::setWindowSeconds(double seconds) {
  if (!std::isfinite(seconds) || seconds < 1.0 || seconds > 60.0) {
    throw std::invalid_argument("LivePlot.windowSeconds = " + std::to_string(seconds) +
                                ": must be in [1, 60] s");
  }
  if (seconds == impl_->windowS) return;
  impl_->windowS = seconds;
  impl_->resizeBuffer();
  const QSignalBlocker block(impl_->windowBox);
  impl_->windowBox->setValue(seconds);
}

double LivePlot::windowSeconds() const { return impl_->windowS; }

void LivePlot::setSampleRateHz(double rateHz) {
  if (!std::isfinite(rateHz) || !(rateHz > 0.0) || rateHz > 1e5) {
    throw std::invalid_argument("LivePlot.sampleRateHz = " + std::to_string(rateHz) +
                                ": must be in (0, 100000] Hz");
  }
  impl_->rateHz = rateHz;
  impl_->resizeBuffer();
}

void LivePlot::setChannels(const std::vector<LiveChannel>& channels) {
  if (channels.empty()) throw std::invalid_argument("LivePlot.channels: must not be empty");
  for (std::size_t i = 0; i < channels.size(); ++i) {
    for (std::size_t j = i + 1; j < channels.size(); ++j) {
      if (channels[i] == channels[j]) {
        throw std::invalid_argument("LivePlot.channels: '" + channelName(channels[i]) +
                                    "' is given twice");
      }
    }
  }
  impl_->channels = channels;
  for (QAction* a : impl_->channelMenu->actions()) {
    const QSignalBlocker block(a);
    a->setChecked(std::find(channels.begin(), channels.end(),
                            static_cast<LiveChannel>(a->data().toInt())) != channels.end());
  }
  impl_->buildPanels();
  if (!impl_->buffer->empty()) impl_->rebuild();
  impl_->updateCursorText();
}

const std::vector<LiveChannel>& LivePlot::channels() const { return impl_->channels; }

void LivePlot::setRefreshRateHz(double hz) {
  if (!std::isfinite(hz) || hz < 1.0 || hz > 100.0) {
    throw std::invalid_argument("LivePlot.refreshRateHz = " + std::to_string(hz) +
                                ": must be in [1, 100] Hz");
  }
  impl_->timer.setInterval(static_cast<int>(std::lround(1000.0 / hz)));
}

void LivePlot::setRefreshing(bool on) {
  if (on) {
    impl_->timer.start();
  } else {
    impl_->timer.stop();
  }
}

void LivePlot::freeze(bool frozen) {
  if (frozen == impl_->frozen) return;
  if (frozen) {
    impl_->frozenData = std::make_unique<LiveChannelBuffer>(*impl_->buffer);
  } else {
    impl_->frozenData.reset();
    impl_->needsRebuild = true;
  }
  impl_->frozen = frozen;
  {
    const QSignalBlocker block(impl_->freezeButton);
    impl_->freezeButton->setChecked(frozen);
  }
  if (!frozen) impl_->update();
  impl_->updateStatus();
  impl_->updateCursorText();
}

bool LivePlot::isFrozen() const { return impl_->frozen; }

void LivePlot::setCursor(int index, std::optional<double> timeS) {
  impl_->cursors->set(index, timeS, "LivePlot");
}

CursorReadout LivePlot::cursorReadout() const {
  CursorReadout r;
  r.t1 = impl_->cursors->time(0);
  r.t2 = impl_->cursors->time(1);
  const LiveChannelBuffer& shown = impl_->viewData();
  for (LiveChannel c : impl_->channels) {
    CursorReadout::Value v;
    v.channel = channelName(c);
    v.unit = channelUnit(c);
    v.atT1 = r.t1 ? shown.valueAt(c, *r.t1) : kNaN;
    v.atT2 = r.t2 ? shown.valueAt(c, *r.t2) : kNaN;
    r.values.push_back(v);
  }
  return r;
}

QString LivePlot::cursorText() const { return cursorReadoutText(cursorReadout()); }

void LivePlot::poll() {
  impl_->drain();
  impl_->update();
  impl_->updateStatus();
  if (!impl_->frozen && (impl_->cursors->time(0) || impl_->cursors->time(1))) {
    impl_->updateCursorText();
  }
}

void LivePlot::pushForTest(const hw::TelemetrySample& sample) { impl_->append(sample); }

void LivePlot::setLimitLines(const std::string& quantity, double low, double high) {
  if (!(std::isfinite(low) && std::isfinite(high) && low < high)) {
    throw std::invalid_argument("LivePlot.setLimitLines: " + quantity + " [" + std::to_string(low) +
                                ", " + std::to_string(high) + "]: needs finite low < high");
  }
  impl_->limits[quantity] = {low, high};
  impl_->attachLimitLines();
  for (auto& p : impl_->panels) p->plot->replot();
}

void LivePlot::clearLimitLines() {
  impl_->limits.clear();
  impl_->attachLimitLines();
  for (auto& p : impl_->panels) p->plot->replot();
}

std::vector<double> LivePlot::limitLines(const std::string& quantity) const {
  std::vector<double> values;
  for (const auto& p : impl_->panels) {
    if (p->quantity != quantity) continue;
    for (const QwtPlotItem* item : p->plot->itemList(kLimitLineRtti)) {
      values.push_back(static_cast<const QwtPlotMarker*>(item)->yValue());
    }
  }
  std::sort(values.begin(), values.end());
  return values;
}

void LivePlot::addEventMarker(double timeS, const QString& label) {
  impl_->events.emplace_back(timeS, label);
  impl_->attachEventMarker(impl_->events.size() - 1);
  impl_->needsRebuild = true;  // a full replot draws the line
}

std::vector<std::pair<double, QString>> LivePlot::eventMarkers() const { return impl_->events; }

std::uint64_t LivePlot::drops() const { return impl_->ring ? impl_->ring->drops() : 0; }

std::size_t LivePlot::collectedSamples() const { return impl_->buffer->appendedTotal(); }

std::size_t LivePlot::bufferedSamples() const { return impl_->buffer->size(); }

std::size_t LivePlot::curvePointCount(LiveChannel channel) const {
  for (const auto& p : impl_->panels) {
    for (const auto& c : p->curves) {
      if (c->channel == channel) return c->points.size();
    }
  }
  return 0;
}

std::pair<double, double> LivePlot::timeAxis() const {
  return {impl_->axisLow, impl_->axisLow + impl_->windowS};
}

std::size_t LivePlot::fullReplots() const { return impl_->fullReplots; }

std::size_t LivePlot::incrementalPaints() const { return impl_->incrementalPaints; }

}  // namespace rigbench::widgets
