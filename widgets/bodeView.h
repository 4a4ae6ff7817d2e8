#pragma once
/// @file bodeView.h
/// Bode diagram of one or more designs overlaid (as the thesis's Fig. 5.13): magnitude [dB] and
/// unwrapped phase [deg] against frequency [rad/s, log axis], with the gain and phase margins of
/// each loop annotated at their crossover frequencies and a readout under the cursor. All numbers
/// come from core (lti::margins, lti::unwrappedPhaseDeg, disturbanceAdmittance).

#include <memory>
#include <string>
#include <vector>

#include <QWidget>

#include "widgets/designCurve.h"

namespace rigbench::widgets {

/// Which functions of each loop L are drawn. For unity negative feedback the closed loop is
/// T = L/(1+L), which is also the complementary sensitivity: one curve serves both.
struct ShownFunctions {
  bool openLoop = true;      ///< L
  bool closedLoop = false;   ///< T = L/(1+L) (closed loop = complementary sensitivity)
  bool sensitivity = false;  ///< S = 1/(1+L)
  bool impedance = false;    ///< s G/(1+L) [rad/s per N m] (continuous loops only)
};

class BodeView : public QWidget {
  Q_OBJECT

 public:
  explicit BodeView(QWidget* parent = nullptr);
  ~BodeView() override;

  /// Replaces the designs (drawn in palette order) and recomputes every curve and annotation.
  /// @throws std::invalid_argument if S or T of a loop is not proper (1 + L vanishes at infinity).
  void setDesigns(std::vector<DesignCurve> designs);
  /// Draws no design and says why under the plots, in red (e.g. the panel's design is invalid:
  /// the view must not keep showing the last valid one).
  void showNoDesign(const std::string& reason);
  void setShown(ShownFunctions shown);
  ShownFunctions shown() const;
  /// @throws std::invalid_argument for an invalid span (see FrequencySpan::isValid).
  void setFrequencySpan(FrequencySpan span);

  /// The margins annotated, one entry per design in order: lti::margins(loop) unchanged.
  const std::vector<DesignMargins>& annotatedMargins() const;
  /// The margin summary shown under the plots, one line per design, e.g.
  /// "PD: phase margin 65.68 deg at 39.18 rad/s; gain margin infinite".
  std::string annotationText() const;
  /// The readout shown for the cursor at frequency omega [rad/s] and magnitude/phase value y
  /// (dB in the magnitude plot, deg in the phase plot).
  static std::string readoutText(double omegaRadPerS, double y, bool phasePlot);
  /// Number of curves drawn (visible) in the magnitude plot.
  int visibleCurveCount() const;

 private:
  void rebuild();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigbench::widgets
