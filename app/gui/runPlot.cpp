#include "app/gui/runPlot.h"

#include <algorithm>
#include <limits>

#include <QVBoxLayout>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>

#include "widgets/plotStyle.h"

namespace rigbench::app {

namespace {

QwtPlotCurve* addCurve(QwtPlot* plot, const char* name, std::size_t colour, Qt::PenStyle style) {
  auto* c = new QwtPlotCurve(QString::fromUtf8(name));
  c->setPen(widgets::detail::stylePen(widgets::detail::seriesColor(colour), 1.5, style));
  widgets::detail::showStyleInLegend(*c);
  c->attach(plot);
  return c;
}

}  // namespace

RunPlot::RunPlot(QWidget* parent) : QWidget(parent), envelopes_(6) {
  auto* layout = new QVBoxLayout(this);
  anglePlot_ = new QwtPlot;
  forcePlot_ = new QwtPlot;
  widgets::detail::applyThesisStyle(*anglePlot_, "", "joint angle \u03b3 [rad]", true);
  widgets::detail::applyThesisStyle(*forcePlot_, "time [s]", "force [N]", true);
  curves_.push_back(addCurve(anglePlot_, "desired", 0, Qt::DashLine));
  curves_.push_back(addCurve(anglePlot_, "measured", 1, Qt::SolidLine));
  curves_.push_back(addCurve(forcePlot_, "command 1", 0, Qt::DashLine));
  curves_.push_back(addCurve(forcePlot_, "load cell 1", 0, Qt::SolidLine));
  curves_.push_back(addCurve(forcePlot_, "command 2", 1, Qt::DashLine));
  curves_.push_back(addCurve(forcePlot_, "load cell 2", 1, Qt::SolidLine));
  layout->addWidget(anglePlot_, 1);
  layout->addWidget(forcePlot_, 1);
  widgets::detail::alignLeftAxes({anglePlot_, forcePlot_});
  for (Envelope& e : envelopes_) {
    e.time.reserve(2 * kMaxBuckets + 2);
    e.value.reserve(2 * kMaxBuckets + 2);
  }
}

RunPlot::~RunPlot() {
  for (QwtPlotCurve* c : curves_) delete c;
}

void RunPlot::append(const hw::TelemetrySample& s) {
  const double v[6] = {s.desiredAngle,   s.angle,           s.forceCommand[0],
                       s.sensedForce[0], s.forceCommand[1], s.sensedForce[1]};
  for (std::size_t i = 0; i < envelopes_.size(); ++i) {
    Envelope& e = envelopes_[i];
    if (open_ == 0) {
      e.firstTime = e.lowTime = e.highTime = s.time;
      e.low = e.high = v[i];
    } else if (v[i] < e.low) {
      e.low = v[i];
      e.lowTime = s.time;
    } else if (v[i] > e.high) {
      e.high = v[i];
      e.highTime = s.time;
    }
  }
  ++samples_;
  ++open_;
  dirty_ = true;
  if (open_ == bucketSamples_) closeBuckets();
}

void RunPlot::closeBuckets() {
  for (Envelope& e : envelopes_) {
    // The extremes in the order they occurred, so a rising edge is not drawn as falling.
    const bool lowFirst = e.lowTime <= e.highTime;
    e.time.push_back(lowFirst ? e.lowTime : e.highTime);
    e.value.push_back(lowFirst ? e.low : e.high);
    e.time.push_back(lowFirst ? e.highTime : e.lowTime);
    e.value.push_back(lowFirst ? e.high : e.low);
  }
  open_ = 0;
  if (envelopes_[0].time.size() >= 2 * kMaxBuckets) mergeBuckets();
}

void RunPlot::mergeBuckets() {
  // Two neighbouring buckets (four points) become one (its two extremes, in time order).
  for (Envelope& e : envelopes_) {
    const std::size_t buckets = e.time.size() / 2;
    std::size_t out = 0;
    for (std::size_t b = 0; b + 1 < buckets; b += 2) {
      std::size_t lo = 2 * b, hi = 2 * b;
      for (std::size_t k = 2 * b; k < 2 * b + 4; ++k) {
        if (e.value[k] < e.value[lo]) lo = k;
        if (e.value[k] > e.value[hi]) hi = k;
      }
      const std::size_t first = std::min(lo, hi), second = std::max(lo, hi);
      const double t0 = e.time[first], v0 = e.value[first];
      const double t1 = e.time[second == first ? first + 1 : second];
      const double v1 = e.value[second == first ? first + 1 : second];
      e.time[out] = t0;
      e.value[out] = v0;
      e.time[out + 1] = t1;
      e.value[out + 1] = v1;
      out += 2;
    }
    if (buckets % 2 == 1) {  // an odd last bucket stays as it is
      e.time[out] = e.time[2 * buckets - 2];
      e.value[out] = e.value[2 * buckets - 2];
      e.time[out + 1] = e.time[2 * buckets - 1];
      e.value[out + 1] = e.value[2 * buckets - 1];
      out += 2;
    }
    e.time.resize(out);
    e.value.resize(out);
  }
  bucketSamples_ *= 2;
}

void RunPlot::refresh() {
  if (!dirty_) return;
  dirty_ = false;
  for (std::size_t i = 0; i < curves_.size(); ++i) {
    const Envelope& e = envelopes_[i];
    // The completed buckets plus the open one's extremes (copied: at most 2 kMaxBuckets + 2).
    QVector<double> t(static_cast<int>(e.time.size())), y(static_cast<int>(e.value.size()));
    std::copy(e.time.begin(), e.time.end(), t.begin());
    std::copy(e.value.begin(), e.value.end(), y.begin());
    if (open_ > 0) {
      const bool lowFirst = e.lowTime <= e.highTime;
      t.push_back(lowFirst ? e.lowTime : e.highTime);
      y.push_back(lowFirst ? e.low : e.high);
      t.push_back(lowFirst ? e.highTime : e.lowTime);
      y.push_back(lowFirst ? e.high : e.low);
    }
    curves_[i]->setSamples(t, y);
  }
  anglePlot_->replot();
  forcePlot_->replot();
  ++replots_;
}

void RunPlot::clear() {
  for (Envelope& e : envelopes_) {
    e.time.clear();
    e.value.clear();
  }
  samples_ = 0;
  bucketSamples_ = 1;
  open_ = 0;
  dirty_ = true;
  refresh();
}

std::size_t RunPlot::drawnPoints(std::size_t curve) const { return curves_.at(curve)->dataSize(); }

double RunPlot::drawnMinimum(std::size_t curve) const {
  const QwtSeriesData<QPointF>* d = curves_.at(curve)->data();
  double m = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < d->size(); ++k) m = std::min(m, d->sample(k).y());
  return m;
}

double RunPlot::drawnMaximum(std::size_t curve) const {
  const QwtSeriesData<QPointF>* d = curves_.at(curve)->data();
  double m = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < d->size(); ++k) m = std::max(m, d->sample(k).y());
  return m;
}

}  // namespace rigbench::app
