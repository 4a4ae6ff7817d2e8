#pragma once
/// @file livePlot.h
/// The live plot: the last seconds of the control loop's telemetry, scrolling as it arrives.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <QWidget>

#include "hw/telemetry.h"
#include "widgets/livePlotBuffer.h"

namespace rigbench::widgets {

/// What the two measurement cursors read, per shown channel.
struct CursorReadout {
  std::optional<double> t1;  ///< [s] cursor 1
  std::optional<double> t2;  ///< [s] cursor 2
  struct Value {
    std::string channel;  ///< legend name
    std::string unit;
    double atT1 = 0.0;  ///< NaN when cursor 1 is unset or outside the data
    double atT2 = 0.0;  ///< NaN likewise
  };
  std::vector<Value> values;
  /// t2 - t1 [s], when both are set.
  std::optional<double> dt() const {
    if (t1 && t2) return *t2 - *t1;
    return std::nullopt;
  }
};

/// One or more stacked plots (one per quantity: angle, force, length, ...) of the shown telemetry
/// channels over the last windowSeconds() seconds, with units on every axis and a legend.
///
/// Data path: the plot is one consumer of hw::Telemetry (attach()); a QTimer on the GUI thread
/// (default 30 Hz) pops everything its ring holds into a rolling buffer sized for the window, so
/// the control thread never waits on the GUI; a full ring drops samples on the producer side and
/// drops() shows the count. Painting: new points are drawn incrementally onto the canvas
/// (QwtPlotDirectPainter); a full replot happens only when the time axis scrolls (the newest
/// sample passed the right edge: the window moves on by a quarter) or a value leaves the y range.
/// Each curve holds at most a few points per pixel column (min/max decimation), so a 60 s
/// window at 1 kHz costs the same to draw as a 1 s one.
///
/// Samples arrive in time order; one older than the newest (a new run, its clock restarted)
/// clears the buffer first.
///
/// freeze(true) stops the view (curves, axes, cursor values) while the buffer keeps filling;
/// freeze(false) shows the newest data again. Cursors: left click places cursor 1, right click
/// cursor 2; the readout under the plots gives time, value of every shown channel and the
/// difference. All methods must be called from the GUI thread.
class LivePlot : public QWidget {
  Q_OBJECT

 public:
  explicit LivePlot(QWidget* parent = nullptr);
  ~LivePlot() override;

  /// Registers this plot as a consumer of `telemetry` with a ring of `ringCapacity` samples
  /// (setup code: before the run, see hw::Telemetry::addConsumer, whose exceptions pass through).
  /// The telemetry must outlive this plot, or be detached first.
  void attach(hw::Telemetry& telemetry, std::size_t ringCapacity = 16384);
  /// Reads from a ring the caller registered; nullptr detaches. The ring must outlive the plot.
  void attachRing(hw::Telemetry::Ring* ring);

  /// Length of the time window, 1..60 s. Keeps the data already collected that fit.
  /// @throws std::invalid_argument outside [1, 60] or non-finite.
  void setWindowSeconds(double seconds);
  double windowSeconds() const;
  /// Rate the buffer is sized for (samples per second, > 0 and <= 100 kHz, default 1000): the
  /// buffer holds windowSeconds() * rate samples plus a margin; faster data shorten the history.
  /// @throws std::invalid_argument outside (0, 1e5].
  void setSampleRateHz(double rateHz);

  /// The channels shown, in legend order; one stacked plot per channelQuantity(), in the order of
  /// first appearance. @throws std::invalid_argument for an empty list or a channel given twice.
  void setChannels(const std::vector<LiveChannel>& channels);
  const std::vector<LiveChannel>& channels() const;

  /// Redraw rate of the timer, 1..100 Hz (default 30). @throws std::invalid_argument outside.
  void setRefreshRateHz(double hz);
  /// Starts (true, the default) or stops the refresh timer; tests call poll() themselves.
  void setRefreshing(bool on);

  /// Stops (true) or resumes (false) the view; data keep being collected either way.
  void freeze(bool frozen);
  bool isFrozen() const;

  /// Places measurement cursor `index` (0 or 1) at `timeS`, or hides it (nullopt).
  /// @throws std::out_of_range for another index.
  void setCursor(int index, std::optional<double> timeS);
  /// Values under the cursors, from the data the view shows (the frozen data while frozen).
  CursorReadout cursorReadout() const;
  /// The readout as shown under the plots.
  QString cursorText() const;

  /// Marks an event of the run (a parameter change, a contact) at `timeS` [s, run time] with a
  /// vertical line on every plot, labelled on the top one (keep `label` short: a few words). A new
  /// run (its clock restarting) clears the marks with the data.
  void addEventMarker(double timeS, const QString& label);
  /// Draws the supervisor's limits of `quantity` (a channelQuantity(): "angle", "force",
  /// "length", ...) as dashed red lines on its plot; they are not part of the y fit, so a line
  /// shows once the data come near it. Kept across channel changes and runs until cleared.
  /// @throws std::invalid_argument unless low < high, both finite.
  void setLimitLines(const std::string& quantity, double low, double high);
  void clearLimitLines();
  /// The limit lines drawn on the plot of `quantity`, ascending (empty if none or not shown).
  std::vector<double> limitLines(const std::string& quantity) const;
  /// The marks shown, oldest first.
  std::vector<std::pair<double, QString>> eventMarkers() const;

  /// Drains the ring and updates the view once (what the timer does).
  void poll();
  /// Appends a sample as if it came from the ring (for tests and replays; no ring needed).
  void pushForTest(const hw::TelemetrySample& sample);

  /// Samples dropped by the producer because this plot's ring was full (0 without a ring).
  std::uint64_t drops() const;
  /// Samples collected since construction.
  std::size_t collectedSamples() const;
  /// Samples currently held in the rolling buffer.
  std::size_t bufferedSamples() const;
  /// Points the curve of `channel` currently draws (after decimation); 0 if not shown.
  std::size_t curvePointCount(LiveChannel channel) const;
  /// Time range [s] of the x axis currently shown.
  std::pair<double, double> timeAxis() const;
  /// Number of full replots and of incremental paints since construction (for tests/bench).
  std::size_t fullReplots() const;
  std::size_t incrementalPaints() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigbench::widgets
