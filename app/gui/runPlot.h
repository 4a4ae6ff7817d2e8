#pragma once
/// @file runPlot.h
/// The central plot of the main window: the running (or last) experiment's joint angle against
/// the desired angle [rad] and both actuators' forces against their commands [N], over time [s].
/// A stand-in until widgets/livePlot (scrolling window, decimation, cursors) is wired in.

#include <cstddef>
#include <vector>

#include <QWidget>

#include "hw/telemetry.h"

class QwtPlot;
class QwtPlotCurve;

namespace rigbench::app {

class RunPlot : public QWidget {
  Q_OBJECT
 public:
  explicit RunPlot(QWidget* parent = nullptr);
  ~RunPlot() override;
  /// Appends one sample (kept up to `capacity` samples; older ones are dropped in halves).
  void append(const hw::TelemetrySample& sample);
  /// Redraws with the samples appended so far.
  void refresh();
  void clear();
  std::size_t sampleCount() const { return time_.size(); }

 private:
  static constexpr std::size_t kCapacity = 600000;  // 10 min at 1 kHz
  QwtPlot* anglePlot_ = nullptr;
  QwtPlot* forcePlot_ = nullptr;
  std::vector<QwtPlotCurve*> curves_;  // desired, angle, f1 cmd, f1, f2 cmd, f2
  std::vector<double> time_;
  std::vector<std::vector<double>> values_;
};

}  // namespace rigbench::app
