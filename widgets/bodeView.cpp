#include "widgets/bodeView.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include <QLabel>
#include <QTextDocumentFragment>
#include <QVBoxLayout>
#include <qwt_picker_machine.h>
#include <qwt_plot.h>
#include <qwt_plot_curve.h>
#include <qwt_plot_marker.h>
#include <qwt_plot_picker.h>
#include <qwt_symbol.h>
#include <qwt_text.h>

#include "core/design/impedance.h"
#include "widgets/plotStyle.h"

namespace rigbench::widgets {

namespace {

using detail::toQString;

enum Function { kOpenLoop, kClosedLoop, kSensitivity, kImpedance, kFunctionCount };

const char* functionLabel(int f) {
  switch (f) {
    case kOpenLoop:
      return "L";
    case kClosedLoop:
      return "T = L/(1+L)";
    case kSensitivity:
      return "S = 1/(1+L)";
    default:
      return "s G/(1+L) [dB re 1 rad/(N m s)]";
  }
}

Qt::PenStyle functionPen(int f) {
  switch (f) {
    case kOpenLoop:
      return Qt::SolidLine;
    case kClosedLoop:
      return Qt::DashLine;
    case kSensitivity:
      return Qt::DotLine;
    default:
      return Qt::DashDotLine;
  }
}

bool isShown(const ShownFunctions& shown, int f) {
  switch (f) {
    case kOpenLoop:
      return shown.openLoop;
    case kClosedLoop:
      return shown.closedLoop;
    case kSensitivity:
      return shown.sensitivity;
    default:
      return shown.impedance;
  }
}

std::string number(double value, int significant) {
  std::ostringstream out;
  out << std::setprecision(significant) << value;
  return out.str();
}

/// Frequency response data of one function of one design; the curves read it in place.
struct Trace {
  int function = kOpenLoop;
  std::vector<double> w, magnitudeDb, phaseDeg;
  QwtPlotCurve* magnitude = nullptr;
  QwtPlotCurve* phase = nullptr;
};

/// A two-point segment (margin bar) or single point (crossover symbol), drawn in place.
struct Segment {
  std::vector<double> x, y;
};

class ReadoutPicker : public QwtPlotPicker {
 public:
  ReadoutPicker(QWidget* canvas, bool phasePlot)
      : QwtPlotPicker(QwtPlot::xBottom, QwtPlot::yLeft, QwtPicker::CrossRubberBand,
                      QwtPicker::AlwaysOn, canvas),
        phasePlot_(phasePlot) {
    setStateMachine(new QwtPickerTrackerMachine());
    setRubberBandPen(QPen(QColor(120, 120, 120), 0.0, Qt::DotLine));
  }

 protected:
  QwtText trackerTextF(const QPointF& pos) const override {
    QwtText text(toQString(BodeView::readoutText(pos.x(), pos.y(), phasePlot_)));
    text.setBackgroundBrush(QColor(255, 255, 255, 230));
    text.setColor(Qt::black);
    return text;
  }

 private:
  bool phasePlot_;
};

}  // namespace

struct BodeView::Impl {
  QwtPlot* magnitude = nullptr;
  QwtPlot* phase = nullptr;
  QLabel* summary = nullptr;
  std::vector<DesignCurve> designs;
  std::string noDesignReason;  // shown (red) instead of "No design selected."
  ShownFunctions shown;
  FrequencySpan span;
  std::vector<DesignMargins> margins;
  std::vector<std::unique_ptr<Trace>> traces;
  std::vector<std::unique_ptr<Segment>> segments;

  void addSegment(QwtPlot* plot, const QColor& color, std::vector<double> x,
                  std::vector<double> y) {
    segments.push_back(std::make_unique<Segment>(Segment{std::move(x), std::move(y)}));
    auto* curve = new QwtPlotCurve();
    curve->setItemAttribute(QwtPlotItem::Legend, false);
    curve->setItemAttribute(QwtPlotItem::AutoScale, false);
    curve->setRenderHint(QwtPlotItem::RenderAntialiased, true);
    curve->setPen(color, 2.0);
    curve->setZ(30.0);
    curve->setData(new detail::VectorSeriesData(segments.back()->x, segments.back()->y));
    curve->attach(plot);
  }

  void addPoint(QwtPlot* plot, const QColor& color, double x, double y, const std::string& label,
                Qt::Alignment alignment) {
    auto* marker = new QwtPlotMarker();
    marker->setValue(x, y);
    marker->setSymbol(
        new QwtSymbol(QwtSymbol::Ellipse, QBrush(Qt::white), QPen(color, 2.0), QSize(8, 8)));
    QwtText text(toQString(label));
    text.setColor(color.darker(130));
    text.setFont(QFont(QStringLiteral("DejaVu Sans"), 8, QFont::Bold));
    text.setBackgroundBrush(QColor(255, 255, 255, 200));
    marker->setLabel(text);
    marker->setLabelAlignment(alignment);
    marker->setZ(40.0);
    marker->attach(plot);
  }
};

BodeView::BodeView(QWidget* parent) : QWidget(parent), impl_(std::make_unique<Impl>()) {
  setMinimumSize(520, 460);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->setSpacing(0);
  impl_->magnitude = new QwtPlot(this);
  impl_->phase = new QwtPlot(this);
  detail::applyThesisStyle(*impl_->magnitude, std::string(), "magnitude [dB]", true);
  detail::applyThesisStyle(*impl_->phase, "frequency [rad/s]", "phase [deg]", false);
  for (QwtPlot* plot : {impl_->magnitude, impl_->phase}) {
    plot->setAutoReplot(false);
    detail::setLogX(*plot);
    layout->addWidget(plot, 1);
  }
  new ReadoutPicker(impl_->magnitude->canvas(), false);
  new ReadoutPicker(impl_->phase->canvas(), true);
  impl_->summary = new QLabel(this);
  impl_->summary->setWordWrap(true);
  impl_->summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
  impl_->summary->setContentsMargins(8, 4, 8, 4);
  impl_->summary->setAutoFillBackground(true);
  QPalette palette = impl_->summary->palette();
  palette.setColor(QPalette::Window, Qt::white);
  palette.setColor(QPalette::WindowText, Qt::black);
  impl_->summary->setPalette(palette);
  impl_->summary->setFont(QFont(QStringLiteral("DejaVu Sans"), 9));
  layout->addWidget(impl_->summary);
  rebuild();
}

BodeView::~BodeView() {
  // The curves read impl_'s vectors: delete them while those still exist.
  for (QwtPlot* plot : {impl_->magnitude, impl_->phase}) {
    plot->detachItems(QwtPlotItem::Rtti_PlotItem, true);
  }
}

void BodeView::setDesigns(std::vector<DesignCurve> designs) {
  impl_->designs = std::move(designs);
  impl_->noDesignReason.clear();
  rebuild();
}

void BodeView::showNoDesign(const std::string& reason) {
  impl_->designs.clear();
  impl_->noDesignReason = reason;
  rebuild();
}

void BodeView::setShown(ShownFunctions shown) {
  impl_->shown = shown;
  rebuild();
}

ShownFunctions BodeView::shown() const { return impl_->shown; }

void BodeView::setFrequencySpan(FrequencySpan span) {
  std::string error;
  if (!span.isValid(&error)) {
    throw std::invalid_argument(error);
  }
  impl_->span = span;
  rebuild();
}

const std::vector<DesignMargins>& BodeView::annotatedMargins() const { return impl_->margins; }

std::string BodeView::annotationText() const {
  return QTextDocumentFragment::fromHtml(impl_->summary->text()).toPlainText().toStdString();
}

std::string BodeView::readoutText(double omegaRadPerS, double y, bool phasePlot) {
  return "\u03c9 = " + number(omegaRadPerS, 4) + " rad/s, " + number(y, 4) +
         (phasePlot ? " deg" : " dB");
}

int BodeView::visibleCurveCount() const {
  int n = 0;
  for (const auto& trace : impl_->traces) {
    n += trace->magnitude->isVisible() ? 1 : 0;
  }
  return n;
}

void BodeView::rebuild() {
  Impl& d = *impl_;
  // Curves reference the traces' vectors: delete the items before the data.
  for (QwtPlot* plot : {d.magnitude, d.phase}) {
    plot->detachItems(QwtPlotItem::Rtti_PlotCurve, true);
    plot->detachItems(QwtPlotItem::Rtti_PlotMarker, true);
  }
  d.traces.clear();
  d.segments.clear();
  d.margins.clear();

  for (QwtPlot* plot : {d.magnitude, d.phase}) {
    auto* reference = new QwtPlotMarker();
    reference->setLineStyle(QwtPlotMarker::HLine);
    reference->setLinePen(QColor(90, 90, 90), 1.0, Qt::SolidLine);
    reference->setYValue(plot == d.magnitude ? 0.0 : -180.0);
    reference->attach(plot);
  }

  std::ostringstream summary;
  double phaseLow = std::numeric_limits<double>::infinity();
  double phaseHigh = -phaseLow;
  double wHigh = d.span.minRadPerS;
  for (std::size_t k = 0; k < d.designs.size(); ++k) {
    const DesignCurve& design = d.designs[k];
    const QColor color = detail::seriesColor(k);
    const lti::TransferFunction& loop = design.loop;
    const std::vector<double> w = viewFrequencies(d.span, loop);
    if (!w.empty()) wHigh = std::max(wHigh, w.back());

    const lti::TransferFunction one =
        lti::TransferFunction::gain(1.0, loop.domain(), loop.sampleTime());
    std::vector<std::pair<int, lti::TransferFunction>> functions{
        {kOpenLoop, loop},
        {kClosedLoop, lti::unityFeedback(loop)},
        {kSensitivity, lti::feedback(one, loop)}};
    if (!loop.isDiscrete() && !design.plant.isDiscrete()) {
      functions.emplace_back(kImpedance, disturbanceAdmittance(loop, design.plant));
    }
    for (const auto& [f, tf] : functions) {
      auto trace = std::make_unique<Trace>();
      trace->function = f;
      for (double omega : w) {
        const double magnitudeDb = 20.0 * std::log10(std::abs(tf.frequencyResponse(omega)));
        const double phaseDeg = lti::unwrappedPhaseDeg(tf, omega);
        if (std::isfinite(magnitudeDb) && std::isfinite(phaseDeg)) {
          trace->w.push_back(omega);
          trace->magnitudeDb.push_back(magnitudeDb);
          trace->phaseDeg.push_back(phaseDeg);
        }
      }
      const bool visible = isShown(d.shown, f);
      if (visible) {
        for (double p : trace->phaseDeg) {
          phaseLow = std::min(phaseLow, p);
          phaseHigh = std::max(phaseHigh, p);
        }
      }
      trace->magnitude = new QwtPlotCurve(toQString(design.name + ": " + functionLabel(f)));
      trace->phase = new QwtPlotCurve();
      // One design: a colour per function; several: a colour per design, a line style per function.
      const QColor traceColor = d.designs.size() == 1 ? detail::seriesColor(f) : color;
      for (QwtPlotCurve* curve : {trace->magnitude, trace->phase}) {
        curve->setPen(detail::stylePen(traceColor, 2.0, functionPen(f)));
        detail::showStyleInLegend(*curve);
        curve->setRenderHint(QwtPlotItem::RenderAntialiased, true);
        curve->setVisible(visible);
        curve->setZ(20.0);
      }
      trace->magnitude->setItemAttribute(QwtPlotItem::Legend, visible);
      trace->phase->setItemAttribute(QwtPlotItem::Legend, false);
      trace->magnitude->setData(new detail::VectorSeriesData(trace->w, trace->magnitudeDb));
      trace->phase->setData(new detail::VectorSeriesData(trace->w, trace->phaseDeg));
      trace->magnitude->attach(d.magnitude);
      trace->phase->attach(d.phase);
      d.traces.push_back(std::move(trace));
    }

    // Margins of L, annotated where they are read: the phase margin as the bar from -180 deg to
    // the phase at the gain crossover, the gain margin as the bar from |L| to 0 dB at the phase
    // crossover.
    const lti::Margins m = lti::margins(loop);
    d.margins.push_back({design.name, m});
    summary << (k == 0 ? "" : "<br>") << "<b><font color=\"" << color.name().toStdString() << "\">"
            << toQString(design.name).toHtmlEscaped().toStdString() << "</font></b>: ";
    // The bars and points lie on L: drawn only with it (the summary below always has them).
    const bool marks = d.shown.openLoop;
    const double wc = m.gainCrossoverRadPerS;
    if (std::isfinite(wc)) {
      const double phaseAtWc = lti::unwrappedPhaseDeg(loop, wc);
      const double reference = phaseAtWc - m.phaseMarginDeg;  // -180 deg (mod 360)
      if (marks) {
        d.addSegment(d.phase, color, {wc, wc}, {reference, phaseAtWc});
        d.addPoint(d.magnitude, color, wc, 0.0, "", Qt::AlignCenter);
        d.addPoint(d.phase, color, wc, phaseAtWc, "PM " + number(m.phaseMarginDeg, 4) + "\u00b0",
                   Qt::AlignTop | (k % 2 == 0 ? Qt::AlignRight : Qt::AlignLeft));
      }
      summary << "phase margin " << number(m.phaseMarginDeg, 4) << " deg at " << number(wc, 4)
              << " rad/s";
    } else {
      summary << "phase margin infinite (|L| never crosses 0 dB)";
    }
    const double wp = m.phaseCrossoverRadPerS;
    if (std::isfinite(m.gainMarginDb) && std::isfinite(wp)) {
      const double magnitudeAtWp = -m.gainMarginDb;
      if (marks) {
        d.addSegment(d.magnitude, color, {wp, wp}, {magnitudeAtWp, 0.0});
        d.addPoint(d.magnitude, color, wp, magnitudeAtWp, "GM " + number(m.gainMarginDb, 4) + " dB",
                   Qt::AlignTop | Qt::AlignRight);
        d.addPoint(d.phase, color, wp, lti::unwrappedPhaseDeg(loop, wp), "", Qt::AlignCenter);
      }
      summary << "; gain margin " << number(m.gainMarginDb, 4) << " dB ("
              << (m.gainMarginIsLower ? "lower: unstable if the gain drops by "
                                      : "unstable if the gain rises by ")
              << number(m.gainMargin, 4) << "x) at " << number(wp, 4) << " rad/s";
    } else {
      summary << "; gain margin infinite (phase never crosses -180 deg)";
    }
  }
  if (d.designs.empty()) {
    summary << (d.noDesignReason.empty()
                    ? std::string("No design selected.")
                    : toQString(d.noDesignReason).toHtmlEscaped().toStdString());
  }
  d.summary->setText(toQString(summary.str()));
  QPalette palette = d.summary->palette();
  palette.setColor(QPalette::WindowText, d.noDesignReason.empty() ? Qt::black : QColor(176, 0, 0));
  d.summary->setPalette(palette);

  for (QwtPlot* plot : {d.magnitude, d.phase}) {
    plot->setAxisScale(QwtPlot::xBottom, d.span.minRadPerS, wHigh);
  }
  if (phaseLow <= phaseHigh) {
    // Multiples of 45 deg with a little headroom, always including the -180 deg reference.
    const double low = std::min(-180.0, 45.0 * std::floor((phaseLow - 5.0) / 45.0));
    const double high = std::max(-135.0, 45.0 * std::ceil((phaseHigh + 5.0) / 45.0));
    const double step = high - low > 720.0 ? 180.0 : (high - low > 360.0 ? 90.0 : 45.0);
    d.phase->setAxisScale(QwtPlot::yLeft, low, high, step);
  } else {
    d.phase->setAxisScale(QwtPlot::yLeft, -270.0, 0.0, 45.0);
  }
  d.magnitude->setAxisAutoScale(QwtPlot::yLeft);
  d.magnitude->updateLegend();
  d.magnitude->replot();
  d.phase->replot();
  detail::alignLeftAxes({d.magnitude, d.phase});
  d.magnitude->replot();
  d.phase->replot();
}

}  // namespace rigbench::widgets
