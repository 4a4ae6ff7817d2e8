#include "app/gui/runPlot.h"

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

RunPlot::RunPlot(QWidget* parent) : QWidget(parent), values_(6) {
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
}

RunPlot::~RunPlot() {
  // The curves reference the vectors through setRawSamples: detach them first.
  for (QwtPlotCurve* c : curves_) delete c;
}

void RunPlot::append(const hw::TelemetrySample& s) {
  if (time_.size() >= kCapacity) {
    const auto half = static_cast<std::ptrdiff_t>(kCapacity / 2);
    time_.erase(time_.begin(), time_.begin() + half);
    for (auto& v : values_) v.erase(v.begin(), v.begin() + half);
  }
  time_.push_back(s.time);
  values_[0].push_back(s.desiredAngle);
  values_[1].push_back(s.angle);
  values_[2].push_back(s.forceCommand[0]);
  values_[3].push_back(s.sensedForce[0]);
  values_[4].push_back(s.forceCommand[1]);
  values_[5].push_back(s.sensedForce[1]);
}

void RunPlot::refresh() {
  const int n = static_cast<int>(time_.size());
  for (std::size_t i = 0; i < curves_.size(); ++i) {
    curves_[i]->setRawSamples(time_.data(), values_[i].data(), n);
  }
  anglePlot_->replot();
  forcePlot_->replot();
}

void RunPlot::clear() {
  time_.clear();
  for (auto& v : values_) v.clear();
  refresh();
}

}  // namespace rigbench::app
