#pragma once
/// @file livePlotCursors.h
/// Internal to rigbench_widgets (includes Qwt): the two measurement cursors shared by the live
/// plot and the stored-channel plot. Each cursor is a vertical line at one time across every plot
/// of a stack; a left click on a canvas places cursor 1, a right click cursor 2.

#include <array>
#include <optional>
#include <vector>

#include <QObject>
#include <QString>

#include "widgets/livePlot.h"

class QwtPlot;
class QwtPlotMarker;
class QwtPlotPicker;

namespace rigbench::widgets::detail {

class MeasurementCursors : public QObject {
  Q_OBJECT

 public:
  explicit MeasurementCursors(QObject* parent = nullptr);
  ~MeasurementCursors() override;

  /// The stack the cursors are drawn on: markers and pickers are made for every plot, which owns
  /// them. Pass only plots not passed before (the views rebuild their stack from new plots).
  void setPlots(const std::vector<QwtPlot*>& plots);
  /// Places cursor `index` (0 or 1) at `timeS`, or hides it (nullopt).
  /// @throws std::out_of_range for another index, naming `owner` (the view's class).
  void set(int index, std::optional<double> timeS, const char* owner = "MeasurementCursors");
  std::optional<double> time(int index) const { return times_.at(static_cast<std::size_t>(index)); }

 signals:
  /// A cursor moved (by set() or a click).
  void changed();

 private:
  void updateMarkers();

  std::array<std::optional<double>, 2> times_;
  std::vector<QwtPlot*> plots_;
  std::vector<std::array<QwtPlotMarker*, 2>> markers_;
};

/// A readout value for display: 5 significant digits, "—" for NaN or infinity.
QString formatReadoutValue(double v);

/// The two cursors' readout as shown under the live and the stored-run plots: C1 and C2 times,
/// their difference, and per channel the values at both and their difference, with units.
QString cursorReadoutText(const CursorReadout& readout);

}  // namespace rigbench::widgets::detail
