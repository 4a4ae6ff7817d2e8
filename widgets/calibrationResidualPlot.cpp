#include "widgets/calibrationResidualPlot.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <QVBoxLayout>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_symbol.h>

#include "widgets/plotStyle.h"

namespace rigbench::widgets {

struct CalibrationResidualPlot::Impl {
  QwtPlot* plot = nullptr;
  QwtPlotCurve* residuals = nullptr;
  QwtPlotCurve* upper = nullptr;  // +3 sigma, in the legend
  QwtPlotCurve* lower = nullptr;
  int points = 0;
};

CalibrationResidualPlot::CalibrationResidualPlot(QWidget* parent)
    : QWidget(parent), impl_(std::make_unique<Impl>()) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  impl_->plot = new QwtPlot(this);
  detail::applyThesisStyle(*impl_->plot, "pose angle [rad]", "residual [um]", true);
  impl_->plot->setMinimumSize(200, 120);  // fits a wizard page on a 1366 x 768 screen
  layout->addWidget(impl_->plot);

  impl_->residuals = new QwtPlotCurve(QStringLiteral("residual per pose"));
  impl_->residuals->setStyle(QwtPlotCurve::Sticks);
  impl_->residuals->setBaseline(0.0);
  impl_->residuals->setPen(detail::stylePen(detail::seriesColor(0), 1.0, Qt::SolidLine));
  impl_->residuals->setSymbol(new QwtSymbol(QwtSymbol::Ellipse, QBrush(detail::seriesColor(0)),
                                            QPen(detail::seriesColor(0)), QSize(6, 6)));
  detail::showStyleInLegend(*impl_->residuals);
  impl_->residuals->attach(impl_->plot);

  for (QwtPlotCurve** c : {&impl_->upper, &impl_->lower}) {
    *c = new QwtPlotCurve(QStringLiteral("+-3 sigma of the sensor noise"));
    (*c)->setPen(detail::stylePen(detail::seriesColor(1), 1.5, Qt::DashLine));
    detail::showStyleInLegend(**c);
    (*c)->attach(impl_->plot);
  }
  impl_->lower->setItemAttribute(QwtPlotItem::Legend, false);
}

CalibrationResidualPlot::~CalibrationResidualPlot() = default;

void CalibrationResidualPlot::setResiduals(const std::vector<double>& angleRad,
                                           const std::vector<double>& residualM, double noiseRms) {
  if (angleRad.size() != residualM.size()) {
    throw std::invalid_argument("CalibrationResidualPlot: " + std::to_string(angleRad.size()) +
                                " angles but " + std::to_string(residualM.size()) + " residuals");
  }
  std::vector<double> um(residualM.size());
  for (std::size_t i = 0; i < um.size(); ++i) um[i] = residualM[i] * 1e6;
  impl_->residuals->setSamples(angleRad.data(), um.data(), static_cast<int>(um.size()));
  impl_->points = static_cast<int>(um.size());
  const double band = 3.0 * noiseRms * 1e6;
  double low = 0.0, high = 1.0;
  if (!angleRad.empty()) {
    low = *std::min_element(angleRad.begin(), angleRad.end());
    high = *std::max_element(angleRad.begin(), angleRad.end());
  }
  const double x[2] = {low, high};
  const double up[2] = {band, band};
  const double down[2] = {-band, -band};
  impl_->upper->setSamples(x, up, 2);
  impl_->lower->setSamples(x, down, 2);
  impl_->upper->setTitle(
      QStringLiteral("+-3 sigma of the sensor noise (%1 um)").arg(band, 0, 'g', 3));
  impl_->upper->setVisible(noiseRms > 0.0);
  impl_->lower->setVisible(noiseRms > 0.0);
  impl_->plot->updateLegend();
  // The band is part of the picture: the axis spans it as well as the residuals.
  double extent = band;
  for (double v : um) extent = std::max(extent, std::abs(v));
  if (extent > 0.0 && std::isfinite(extent)) {
    impl_->plot->setAxisScale(QwtPlot::yLeft, -1.15 * extent, 1.15 * extent);
  } else {
    impl_->plot->setAxisAutoScale(QwtPlot::yLeft);
  }
  impl_->plot->replot();
}

int CalibrationResidualPlot::pointCount() const { return impl_->points; }

}  // namespace rigbench::widgets
