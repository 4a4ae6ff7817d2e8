#include "widgets/nyquistView.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <QEvent>
#include <QLabel>
#include <QTimer>
#include <QVBoxLayout>
#include <qwt_picker_machine.h>
#include <qwt_plot.h>
#include <qwt_plot_canvas.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_marker.h>
#include <qwt_plot_picker.h>
#include <qwt_symbol.h>
#include <qwt_text.h>

#include "widgets/plotStyle.h"

namespace rigbench::widgets {

namespace {

using detail::toQString;

struct Branch {
  std::vector<double> re, im;
};

std::string number(double value) {
  std::ostringstream out;
  out << std::setprecision(4) << value;
  return out.str();
}

class PlanePicker : public QwtPlotPicker {
 public:
  explicit PlanePicker(QWidget* canvas)
      : QwtPlotPicker(QwtPlot::xBottom, QwtPlot::yLeft, QwtPicker::CrossRubberBand,
                      QwtPicker::AlwaysOn, canvas) {
    setStateMachine(new QwtPickerTrackerMachine());
    setRubberBandPen(QPen(QColor(120, 120, 120), 0.0, Qt::DotLine));
  }

 protected:
  QwtText trackerTextF(const QPointF& pos) const override {
    const double distance = std::hypot(pos.x() + 1.0, pos.y());
    QwtText text(toQString(number(pos.x()) + (pos.y() < 0.0 ? " - j" : " + j") +
                           number(std::abs(pos.y())) + ", |1 + L| = " + number(distance)));
    text.setBackgroundBrush(QColor(255, 255, 255, 230));
    text.setColor(Qt::black);
    return text;
  }
};

}  // namespace

struct NyquistView::Impl {
  QwtPlot* plot = nullptr;
  QLabel* verdictLabel = nullptr;
  std::vector<DesignCurve> designs;
  FrequencySpan span;
  double reLow = -3.0, reHigh = 1.5, imLow = -2.0, imHigh = 2.0;
  std::vector<DesignVerdict> verdicts;
  std::vector<std::unique_ptr<Branch>> branches;
  std::string verdictText;
  bool replotPending = false;
  std::string noDesignReason;  // shown (red) instead of "No design selected."

  void addBranch(std::unique_ptr<Branch> branch, const QString& title, const QPen& pen,
                 bool legend) {
    auto* curve = new QwtPlotCurve(title);
    curve->setPen(pen);
    detail::showStyleInLegend(*curve);
    curve->setRenderHint(QwtPlotItem::RenderAntialiased, true);
    curve->setItemAttribute(QwtPlotItem::Legend, legend);
    curve->setItemAttribute(QwtPlotItem::AutoScale, false);
    curve->setData(new detail::VectorSeriesData(branch->re, branch->im));
    curve->setZ(20.0);
    curve->attach(plot);
    branches.push_back(std::move(branch));
  }
};

NyquistView::NyquistView(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  setMinimumSize(460, 460);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->setSpacing(0);
  impl_->plot = new QwtPlot(this);
  detail::applyThesisStyle(*impl_->plot, "Re L(j\u03c9)", "Im L(j\u03c9)", true);
  impl_->plot->setAutoReplot(false);
  layout->addWidget(impl_->plot, 1);
  new PlanePicker(impl_->plot->canvas());
  // Keep the scales equal whenever the canvas (not only this widget) changes size.
  impl_->plot->canvas()->installEventFilter(this);
  impl_->verdictLabel = new QLabel(this);
  impl_->verdictLabel->setWordWrap(true);
  impl_->verdictLabel->setTextInteractionFlags(Qt::TextSelectableByMouse);
  impl_->verdictLabel->setContentsMargins(8, 4, 8, 4);
  impl_->verdictLabel->setAutoFillBackground(true);
  QPalette palette = impl_->verdictLabel->palette();
  palette.setColor(QPalette::Window, Qt::white);
  palette.setColor(QPalette::WindowText, Qt::black);
  impl_->verdictLabel->setPalette(palette);
  impl_->verdictLabel->setFont(QFont(QStringLiteral("DejaVu Sans"), 9));
  layout->addWidget(impl_->verdictLabel);
  rebuild();
}

NyquistView::~NyquistView() {
  // The curves read impl_'s vectors: delete them while those still exist.
  for (QwtPlot* plot : {impl_->plot}) {
    plot->detachItems(QwtPlotItem::Rtti_PlotItem, true);
  }
}

void NyquistView::setDesigns(std::vector<DesignCurve> designs) {
  impl_->designs = std::move(designs);
  impl_->noDesignReason.clear();
  rebuild();
}

void NyquistView::showNoDesign(const std::string& reason) {
  impl_->designs.clear();
  impl_->noDesignReason = reason;
  rebuild();
}

void NyquistView::setFrequencySpan(FrequencySpan span) {
  std::string error;
  if (!span.isValid(&error)) {
    throw std::invalid_argument(error);
  }
  impl_->span = span;
  rebuild();
}

void NyquistView::setViewWindow(double reLow, double reHigh, double imLow, double imHigh) {
  const bool ok = std::isfinite(reLow) && std::isfinite(reHigh) && std::isfinite(imLow) &&
                  std::isfinite(imHigh) && reLow < reHigh && imLow < imHigh;
  if (!ok) {
    throw std::invalid_argument("NyquistView::setViewWindow: re [" + number(reLow) + ", " +
                                number(reHigh) + "], im [" + number(imLow) + ", " + number(imHigh) +
                                "]: each needs finite low < high");
  }
  impl_->reLow = reLow;
  impl_->reHigh = reHigh;
  impl_->imLow = imLow;
  impl_->imHigh = imHigh;
  applyWindow();
}

const std::vector<DesignVerdict>& NyquistView::verdicts() const { return impl_->verdicts; }

std::string NyquistView::verdictText() const { return impl_->verdictText; }

bool NyquistView::eventFilter(QObject* watched, QEvent* event) {
  if (watched == impl_->plot->canvas() && event->type() == QEvent::Resize) {
    // Never replot from inside a resize: a replot lays the axes out again, which can resize the
    // canvas again, and so on until the stack overflows (PD -> robust PID -> PD crashed the
    // workbench). The scales change here; the replot runs once, later, from the event loop.
    if (setEqualScales()) scheduleReplot();
  }
  return QWidget::eventFilter(watched, event);
}

void NyquistView::scheduleReplot() {
  if (impl_->replotPending) return;
  impl_->replotPending = true;
  QTimer::singleShot(0, this, [this] {
    impl_->replotPending = false;
    impl_->plot->replot();
  });
}

void NyquistView::applyWindow() {
  setEqualScales();
  impl_->plot->replot();
}

bool NyquistView::setEqualScales() {
  Impl& d = *impl_;
  // Equal scale: widen whichever interval is short for the canvas's aspect ratio.
  const QWidget* canvas = d.plot->canvas();
  const double width = std::max(1, canvas->width());
  const double height = std::max(1, canvas->height());
  double reLow = d.reLow, reHigh = d.reHigh, imLow = d.imLow, imHigh = d.imHigh;
  const double unitsPerPixel = std::max((reHigh - reLow) / width, (imHigh - imLow) / height);
  const double reMid = 0.5 * (reLow + reHigh);
  const double imMid = 0.5 * (imLow + imHigh);
  reLow = reMid - 0.5 * unitsPerPixel * width;
  reHigh = reMid + 0.5 * unitsPerPixel * width;
  imLow = imMid - 0.5 * unitsPerPixel * height;
  imHigh = imMid + 0.5 * unitsPerPixel * height;
  const QwtInterval re = d.plot->axisInterval(QwtPlot::xBottom);
  const QwtInterval im = d.plot->axisInterval(QwtPlot::yLeft);
  const double tolerance = 1e-9 * unitsPerPixel * std::max(width, height);
  const bool same = std::abs(re.minValue() - reLow) <= tolerance &&
                    std::abs(re.maxValue() - reHigh) <= tolerance &&
                    std::abs(im.minValue() - imLow) <= tolerance &&
                    std::abs(im.maxValue() - imHigh) <= tolerance;
  if (same) return false;
  d.plot->setAxisScale(QwtPlot::xBottom, reLow, reHigh);
  d.plot->setAxisScale(QwtPlot::yLeft, imLow, imHigh);
  return true;
}

void NyquistView::rebuild() {
  Impl& d = *impl_;
  d.plot->detachItems(QwtPlotItem::Rtti_PlotCurve, true);
  d.plot->detachItems(QwtPlotItem::Rtti_PlotMarker, true);
  d.branches.clear();
  d.verdicts.clear();

  auto circle = std::make_unique<Branch>();
  const int n = 361;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::acos(-1.0) * i / (n - 1);
    circle->re.push_back(std::cos(a));
    circle->im.push_back(std::sin(a));
  }
  d.addBranch(std::move(circle), QStringLiteral("unit circle"),
              detail::stylePen(QColor(120, 120, 120), 1.0, Qt::DashLine), true);
  for (auto line : {QwtPlotMarker::HLine, QwtPlotMarker::VLine}) {
    auto* axis = new QwtPlotMarker();
    axis->setLineStyle(line);
    axis->setLinePen(QColor(150, 150, 150), 1.0, Qt::SolidLine);
    axis->setValue(0.0, 0.0);
    axis->attach(d.plot);
  }
  auto* critical = new QwtPlotMarker(QStringLiteral("critical point -1"));
  critical->setValue(-1.0, 0.0);
  critical->setSymbol(
      new QwtSymbol(QwtSymbol::XCross, QBrush(), QPen(Qt::red, 2.5), QSize(10, 10)));
  critical->setItemAttribute(QwtPlotItem::Legend, true);
  QwtText label(QStringLiteral("\u22121"));
  label.setColor(Qt::red);
  label.setFont(QFont(QStringLiteral("DejaVu Sans"), 9, QFont::Bold));
  critical->setLabel(label);
  critical->setLabelAlignment(Qt::AlignBottom | Qt::AlignLeft);
  critical->setZ(50.0);
  critical->attach(d.plot);

  std::ostringstream text;
  std::ostringstream rich;
  for (std::size_t k = 0; k < d.designs.size(); ++k) {
    const DesignCurve& design = d.designs[k];
    const QColor color = detail::seriesColor(k);
    auto positive = std::make_unique<Branch>();
    auto negative = std::make_unique<Branch>();
    for (double omega : viewFrequencies(d.span, design.loop)) {
      const std::complex<double> value = design.loop.frequencyResponse(omega);
      if (std::isfinite(value.real()) && std::isfinite(value.imag())) {
        positive->re.push_back(value.real());
        positive->im.push_back(value.imag());
        negative->re.push_back(value.real());
        negative->im.push_back(-value.imag());  // L(-jw) = conj L(jw)
      }
    }
    d.addBranch(std::move(positive), toQString(design.name + " (\u03c9 > 0; dashed \u03c9 < 0)"),
                detail::stylePen(color, 2.0, Qt::SolidLine), true);
    d.addBranch(std::move(negative), QString(), detail::stylePen(color, 1.5, Qt::DashLine), false);

    const lti::NyquistVerdict verdict = lti::nyquistStability(design.loop);
    d.verdicts.push_back({design.name, verdict});
    text << (k == 0 ? "" : "\n") << design.name << ": closed loop "
         << (verdict.closedLoopStable ? "stable" : "NOT stable") << " (" << verdict.explanation
         << ")";
    rich << (k == 0 ? "" : "<br>") << "<b><font color=\"" << color.name().toStdString() << "\">"
         << toQString(design.name).toHtmlEscaped().toStdString() << "</font>: closed loop "
         << (verdict.closedLoopStable ? "stable" : "<font color=\"#c00000\">NOT stable</font>")
         << "</b> <small>(" << toQString(verdict.explanation).toHtmlEscaped().toStdString()
         << ")</small>";
  }
  if (d.designs.empty() && d.noDesignReason.empty()) {
    text << "No design selected.";
    rich << "No design selected.";
  } else if (d.designs.empty()) {
    text << d.noDesignReason;
    rich << "<font color=\"#b00000\">" << toQString(d.noDesignReason).toHtmlEscaped().toStdString()
         << "</font>";
  }
  d.verdictText = text.str();
  d.verdictLabel->setText(toQString(rich.str()));
  d.plot->updateLegend();
  applyWindow();
}

}  // namespace rigbench::widgets
