#pragma once
/// @file rigStatusPanel.h
/// The rig at a glance while it runs: numeric readouts of the main channels (angle, velocity,
/// tracking error, forces, force commands, strokes, valve currents), each beside the
/// supervisor's limit and how much of it is used (red from 90 %); the ticks that had no fresh
/// sensor frame; the real-time priority the control thread got; the link's figures on a
/// networked rig.

#include <QString>
#include <QWidget>

#include "hw/safetySupervisor.h"
#include "hw/telemetry.h"

class QLabel;
class QProgressBar;

namespace rigbench::widgets {

class RigStatusPanel : public QWidget {
  Q_OBJECT
 public:
  /// The channels shown, in order.
  enum Channel {
    Angle,
    Velocity,
    TrackingError,
    Force1,
    Force2,
    Command1,
    Command2,
    Stroke1,
    Stroke2,
    Current1,
    Current2,
    kChannels
  };

  explicit RigStatusPanel(QWidget* parent = nullptr);

  void setLimits(const hw::SupervisorLimits& limits);
  /// The supervisor's limits the readouts are held against; clears the stale-tick count (a new
  /// run starts).
  /// The newest sample of the running experiment. One without a fresh frame (sample.fresh false)
  /// updates only the count of stale ticks: the readouts keep the last measured values.
  void showSample(const hw::TelemetrySample& sample);
  /// "granted" or the thread set-up's warning; `ok` false shows it in red.
  void setRealtime(const QString& text, bool ok);
  /// The link's figures (networked rig) or what the backend is.
  void setLink(const QString& text, bool ok);

  /// The readout of a channel as shown, e.g. "0.4999 rad"; "—" before a sample or unmeasured.
  QString valueText(Channel channel) const;
  /// The limit as shown, e.g. "-0.25 … 0.85 rad"; "—" for none.
  QString limitText(Channel channel) const;
  /// The fraction of the limit used [0, 1+] (NaN: no limit or no value).
  double usedFraction(Channel channel) const;
  /// Ticks without a fresh sensor frame, e.g. "0 of 2500 ticks" or "171 of 2500 ticks (6.8 %)"
  /// (red when any).
  QString staleText() const;
  QString realtimeText() const;
  QString linkText() const;

 private:
  struct Row {
    QLabel* value = nullptr;
    QLabel* limit = nullptr;
    QProgressBar* used = nullptr;
    double low = 0.0, high = 0.0;  // limit band in the shown unit (low == high: none)
    double scale = 1.0;            // SI -> shown unit
    QString unit;
    double fraction = 0.0;
    bool hasFraction = false;
  };
  void setValue(Channel channel, double siValue);
  Row rows_[kChannels];
  QLabel* stale_ = nullptr;
  QLabel* realtime_ = nullptr;
  QLabel* link_ = nullptr;
};

}  // namespace rigbench::widgets
