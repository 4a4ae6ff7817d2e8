#pragma once
/// @file nyquistView.h
/// Nyquist plot of one or more loops L: L(jw) for positive (solid) and negative (dashed)
/// frequencies, the unit circle, the critical point -1 and the encirclement verdict of
/// lti::nyquistStability for each loop, with a readout under the cursor.

#include <memory>
#include <string>
#include <vector>

#include <QWidget>

#include "core/lti/nyquist.h"
#include "widgets/designCurve.h"

namespace rigbench::widgets {

/// The verdict shown for one design: exactly lti::nyquistStability(loop).
struct DesignVerdict {
  std::string name;
  lti::NyquistVerdict verdict;
};

class NyquistView : public QWidget {
  Q_OBJECT

 public:
  explicit NyquistView(QWidget* parent = nullptr);
  ~NyquistView() override;

  /// Replaces the designs and recomputes the curves and verdicts (the plant is not used here).
  void setDesigns(std::vector<DesignCurve> designs);
  /// Draws no design and says why under the plot, in red (e.g. the panel's design is invalid).
  void showNoDesign(const std::string& reason);
  /// @throws std::invalid_argument for an invalid span (see FrequencySpan::isValid).
  void setFrequencySpan(FrequencySpan span);
  /// The visible part of the plane (kept at equal scale on both axes, so the unit circle is
  /// round): at least re in [reLow, reHigh] and im in [imLow, imHigh].
  /// @throws std::invalid_argument unless low < high (finite) for both.
  void setViewWindow(double reLow, double reHigh, double imLow, double imHigh);

  const std::vector<DesignVerdict>& verdicts() const;
  /// The verdict lines shown under the plot, e.g.
  /// "PD: closed loop stable (P = 0 ..., N = 0 ..., Z = 0 ...)".
  std::string verdictText() const;

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void rebuild();
  void applyWindow();     // equal scales and a replot, now (never from a resize)
  bool setEqualScales();  // the axis scales for the canvas's size; false when unchanged
  void scheduleReplot();  // one replot from the event loop
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigbench::widgets
