#pragma once
/// @file controllerPanel.h
/// The controller panel: choice of position controller (PD computed torque, robust PID, H-infinity
/// lead) with its design parameters, the allocation (minimum 2-norm / infinity-norm) and pre-load,
/// the variable-bandwidth add-on F_a, post-contact force regulation, feedforward, the inertia
/// estimate and the analog force-loop type. The gains are computed live by the core design
/// functions (designPd, designRobustPid, designHInfLead) and shown with the margins of the loop
/// (lti::margins); invalid input shows the core's validation message instead.

#include <functional>
#include <string>

#include <QStringList>
#include <QVariantMap>
#include <QWidget>

#include "core/design/hInfLeadDesign.h"
#include "core/design/pdDesign.h"
#include "core/design/robustPidDesign.h"
#include "core/lti/frequencyAnalysis.h"
#include "hw/experiment.h"
#include "widgets/designCurve.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QStackedWidget;

namespace rigbench::widgets {

/// Every design parameter the panel shows. Angles of poles as real and imaginary parts [rad/s].
struct ControllerDesignParameters {
  ControllerKind controller = ControllerKind::Pd;
  double pdOmegaN = 25.13961018;        ///< [rad/s] PD error dynamics natural frequency (sqrt 632)
  double pdZeta = 0.7100348761;         ///< PD damping ratio (35.7 / (2 sqrt 632))
  double pidInnerOmegaN = 5.029910536;  ///< [rad/s] inner PD loop of the robust PID (Kp = 25.3)
  double pidInnerZeta = 0.7097541744;   ///< inner PD damping (Kd = 7.14)
  double pidPoleReal = -6.283185307179586;  ///< [rad/s] real part of the robust poles p1, p2
  double pidPoleImag = 0.0;                 ///< [rad/s] imaginary part of p1 (p2 its conjugate)
  double pidPole3 = -6.283185307179586;     ///< [rad/s] third (real) robust pole
  double omegaA = 15.0;                     ///< [rad/s] H-inf lead weighting corner
  double inertiaEstimate = 0.71;            ///< I^ [kg m^2]
  double inertia = 0.71;                    ///< I [kg m^2] assumed by the margins shown
  bool feedforward = true;
  AllocationKind allocation = AllocationKind::MinimumTwoNorm;
  double preloadN = 0.0;              ///< F_pl [N]
  double variableBandwidthFaN = 0.0;  ///< F_a [N], 0 = off
  bool contactRegulation = false;
  double contactTorque = -4.91;            ///< [N m] after contact
  std::string forceLoop = "lead_lag";  ///< one of hw::kForceLoopNames (standard: lead-lag)
};

class ControllerPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ControllerPanel(QWidget* parent = nullptr);
  ~ControllerPanel() override;

  /// Shows `p` and recomputes the design (the widgets' ranges clip out-of-range values).
  void setParameters(const ControllerDesignParameters& p);
  ControllerDesignParameters parameters() const;

  /// True when the current parameters give a valid design; otherwise `error` (if not null) gets
  /// the reason for the operator, also shown in red on the panel: each of the core's violations
  /// once, the field named as the panel labels it, with its unit (e.g. "Pole p3 = 1 rad/s: every
  /// robust pole must be finite with real part < 0").
  bool isValid(std::string* error = nullptr) const;

  /// The gains of the current design (valid only when isValid()).
  PdGains pdGains() const { return pd_; }
  PidGains pidGains() const { return pid_.gains; }
  FirstOrderSection hInfLeadSection(double sampleTime) const;
  /// lti::margins of the loop of the selected design with I^ and I (valid only when isValid()).
  const lti::Margins& margins() const { return margins_; }
  /// The loop and plant of the selected design, named, for the Bode and Nyquist views.
  /// @throws std::logic_error when the design is invalid.
  DesignCurve designCurve() const;
  /// Object names of the inputs the validation message names (marked red on the panel), e.g.
  /// "pdZeta" for the core's "designPd.zeta = 0: must be finite and > 0"; empty while valid.
  QStringList invalidFields() const;
  /// The text beside the design: gains and margins, or the validation message.
  std::string summaryText() const;

  /// Shows the verdict of the design check at the loop rate (hw::preRunCheck, run by the window
  /// on every change, and the reason a change during a run was refused) beside the gains; red
  /// when `ok` is false.
  void setDesignCheck(const QString& text, bool ok);
  QString designCheckText() const;
  bool designCheckOk() const { return designCheckOk_; }

  /// The operator's override of the design check (Experiment::overrideDesignCheck). Ticking the
  /// box asks first (the question below, or a non-modal Yes/No box); while set the box is red.
  /// Never saved in the settings: each session overrides deliberately.
  bool overrideDesignCheck() const;
  /// Sets the override without asking (scripts, tests, the window clearing it).
  void setOverrideDesignCheck(bool on);
  /// Replaces the confirmation asked when the box is ticked: `ask(question)` returns true to
  /// override. Without one a non-modal Yes/No box asks (the emergency stop stays clickable).
  void setOverrideQuestion(std::function<bool(const QString&)> ask);
  /// The override check box (for the window's layout checks and screenshots).
  QCheckBox* overrideCheckBox() const { return override_; }

  /// Writes the controller part of `experiment`: law (controller, gains, inertia estimate,
  /// feedforward, sample times = 1 / loop.rateHz, allocation, F_pl, F_a, contact regulation),
  /// forceLoop and overrideDesignCheck. Leaves every other field alone.
  /// @throws std::invalid_argument with the core's message when the design is invalid.
  void applyTo(hw::Experiment* experiment) const;

  /// For QSettings: every parameter as a map, and back (unknown or missing keys keep the shown
  /// value).
  QVariantMap saveState() const;
  void restoreState(const QVariantMap& state);

 signals:
  /// The parameters changed (valid or not); emitted after the design was recomputed.
  void designChanged();

 private:
  void recompute();
  /// error_ from coreError_: each violation once, named by the panel's label; marks the fields.
  void translateError();
  QDoubleSpinBox* fieldNamed(const std::string& field) const;  // the input a core field is

  QComboBox* controller_ = nullptr;
  QStackedWidget* pages_ = nullptr;
  QDoubleSpinBox* pdOmegaN_ = nullptr;
  QDoubleSpinBox* pdZeta_ = nullptr;
  QDoubleSpinBox* pidOmegaN_ = nullptr;
  QDoubleSpinBox* pidZeta_ = nullptr;
  QDoubleSpinBox* pidPoleReal_ = nullptr;
  QDoubleSpinBox* pidPoleImag_ = nullptr;
  QDoubleSpinBox* pidPole3_ = nullptr;
  QDoubleSpinBox* omegaA_ = nullptr;
  QDoubleSpinBox* inertiaEstimate_ = nullptr;
  QDoubleSpinBox* inertia_ = nullptr;
  QCheckBox* feedforward_ = nullptr;
  QComboBox* allocation_ = nullptr;
  QDoubleSpinBox* preload_ = nullptr;
  QDoubleSpinBox* fa_ = nullptr;
  QCheckBox* contact_ = nullptr;
  QDoubleSpinBox* contactTorque_ = nullptr;
  QComboBox* forceLoop_ = nullptr;
  QLabel* summary_ = nullptr;
  QLabel* designCheck_ = nullptr;
  QCheckBox* override_ = nullptr;
  std::function<bool(const QString&)> overrideQuestion_;
  bool designCheckOk_ = true;
  bool overrideSet_ = false;  // the confirmed state (the box is clear while the question is open)

  bool valid_ = false;
  std::string error_;      // for the operator: the panel's labels, each violation once
  std::string coreError_;  // the core's message, as thrown
  PdGains pd_;
  RobustPidDesign pid_;
  lti::Margins margins_{};
  bool updating_ = false;
};

}  // namespace rigbench::widgets
