#pragma once
/// @file runPlot.h
/// The central plot of the main window: the running (or last) experiment's joint angle against
/// the desired angle [rad] and both actuators' forces against their commands [N], over the whole
/// run's time [s].
///
/// Drawing cost does not grow with the run: every curve keeps a min/max envelope of at most
/// kMaxBuckets buckets (each bucket's smallest and largest sample, in the order they came); when
/// the buckets run out, neighbours merge and a bucket spans twice as many samples. A 10-minute
/// run at 1 kHz (600,000 samples x 6 curves) is drawn from at most 2 x kMaxBuckets points per
/// curve, and every extreme (a one-sample spike) stays visible. refresh() replots only when
/// samples came in since the last one.

#include <cstddef>
#include <cstdint>
#include <vector>

#include <QWidget>

#include "hw/telemetry.h"

class QwtPlot;
class QwtPlotCurve;

namespace rigbench::app {

class RunPlot : public QWidget {
  Q_OBJECT
 public:
  static constexpr std::size_t kMaxBuckets = 2048;

  explicit RunPlot(QWidget* parent = nullptr);
  ~RunPlot() override;
  /// Appends one sample; O(1) amortised, keeps the whole run.
  void append(const hw::TelemetrySample& sample);
  /// Redraws with the samples appended so far (nothing to do when none came in).
  void refresh();
  void clear();
  /// Samples appended since the last clear().
  std::size_t sampleCount() const { return samples_; }
  /// Points curve `curve` (0 desired, 1 angle, 2 f1 command, 3 f1, 4 f2 command, 5 f2) draws.
  std::size_t drawnPoints(std::size_t curve) const;
  /// Smallest and largest value curve `curve` draws.
  double drawnMinimum(std::size_t curve) const;
  double drawnMaximum(std::size_t curve) const;
  /// Full replots since construction (for tests).
  std::uint64_t replots() const { return replots_; }

 private:
  /// One curve's envelope: completed buckets as (time, value) points, two per bucket.
  struct Envelope {
    std::vector<double> time, value;
    double firstTime = 0.0, lowTime = 0.0, highTime = 0.0;  // the open bucket
    double low = 0.0, high = 0.0;
  };
  void closeBuckets();
  void mergeBuckets();

  QwtPlot* anglePlot_ = nullptr;
  QwtPlot* forcePlot_ = nullptr;
  std::vector<QwtPlotCurve*> curves_;  // desired, angle, f1 cmd, f1, f2 cmd, f2
  std::vector<Envelope> envelopes_;
  std::size_t samples_ = 0;
  std::size_t bucketSamples_ = 1;  // samples per completed bucket
  std::size_t open_ = 0;           // samples in the open bucket
  bool dirty_ = false;
  std::uint64_t replots_ = 0;
};

}  // namespace rigbench::app
