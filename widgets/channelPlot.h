#pragma once
/// @file channelPlot.h
/// Review of stored runs: their channels plotted over run time, several runs overlaid, their
/// difference against a tolerance, the run's events, measurement cursors, export to files.

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <QWidget>

#include "db/runDatabase.h"
#include "widgets/livePlot.h"

namespace rigbench::widgets {

/// How far one overlaid run is from the first (reference) run in one channel.
struct ChannelDifference {
  db::RunId run = 0;        ///< the compared run
  db::RunId reference = 0;  ///< the first run shown
  std::string channel;
  std::string unit;
  double maxAbs = 0.0;   ///< max |y_run(t) - y_ref(t)| over the common times, channel unit
  double atTimeS = 0.0;  ///< [s] where it occurs
  bool withinTolerance = true;
  std::size_t compared = 0;  ///< points compared (reference times where both are recorded)
};

/// Stacked plots (one per unit) of the chosen channels of one or more stored runs over run time,
/// with the first run's events (annotations, contacts, trips) as labelled vertical lines. With
/// two or more runs a difference panel shows every later run minus the first (run 1 times, the
/// other run linearly interpolated) with the tolerance band +-tolerance(); differences() reports
/// the largest deviation per run and channel.
///
/// Runs longer than decimationThreshold() samples are read as min/max buckets
/// (RunDatabase::readDecimated, decimationBuckets() buckets) and drawn as their envelope, so a
/// one-hour run opens as fast as a short one; cursor values and differences then come from the
/// bucket envelope (its upper edge is drawn at each bucket's middle, its lower edge at its start).
/// Cursors work as on the live plot (left click C1, right click C2).
///
/// The database is not owned and must outlive the plot (or be reset with setDatabase(nullptr)).
class ChannelPlot : public QWidget {
  Q_OBJECT

 public:
  explicit ChannelPlot(QWidget* parent = nullptr);
  ~ChannelPlot() override;

  void setDatabase(const db::RunDatabase* database);

  /// Shows `channels` (names; empty: every channel but "t") of `runs` (the first is the
  /// reference). A channel missing from a run is left out for that run.
  /// @throws std::logic_error without a database; std::out_of_range (from the database) for an
  ///   unknown run; std::invalid_argument when no run is given or no channel is found.
  void showRuns(const std::vector<db::RunId>& runs, const std::vector<std::string>& channels = {});
  const std::vector<db::RunId>& runs() const;
  /// The channel names shown (in the reference run's order).
  const std::vector<std::string>& channels() const;

  /// Absolute tolerance of the difference, in each channel's unit (>= 0, default 0).
  /// @throws std::invalid_argument for a negative or non-finite value.
  void setTolerance(double tolerance);
  double tolerance() const;
  std::vector<ChannelDifference> differences() const;
  /// One line per compared run and channel, as shown under the plots.
  QString differenceText() const;

  /// Runs with more samples than this are read decimated (default 20000, >= 1).
  void setDecimationThreshold(std::size_t samples);
  std::size_t decimationThreshold() const;
  /// Buckets of a decimated read (default 2000, >= 1).
  void setDecimationBuckets(std::size_t buckets);
  /// Whether run `run` was read decimated.
  bool isDecimated(db::RunId run) const;
  /// Points drawn for a run's channel (0 when not shown).
  std::size_t curvePointCount(db::RunId run, const std::string& channel) const;

  /// Places cursor `index` (0 or 1) at `timeS`, or hides it. @throws std::out_of_range otherwise.
  void setCursor(int index, std::optional<double> timeS);
  /// Values of every shown run and channel ("run 3: f1_cmd") under the cursors.
  CursorReadout cursorReadout() const;
  QString cursorText() const;

  /// Writes the shown plots as a figure (PNG, SVG or PDF by extension, see renderFigure), one
  /// panel per unit (and the difference panel); the height grows to at least 200 px per panel.
  /// @throws std::logic_error when nothing is shown; as renderFigure otherwise.
  void exportFigure(const std::string& path, int widthPx = 900, int heightPx = 600) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigbench::widgets
