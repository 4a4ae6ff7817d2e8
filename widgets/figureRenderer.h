#pragma once
/// @file figureRenderer.h
/// Thesis-style figures (white background, grid, axis titles with units, legend) written to
/// PNG, SVG or PDF files, from a GUI or a command-line program alike. Qwt is an implementation
/// detail: this header has no Qt or Qwt types.

#include <optional>
#include <string>
#include <vector>

namespace rigbench::widgets {

/// One curve: y(x) for x[i], y[i] (equal sizes, finite values).
struct FigureSeries {
  enum class Style { Line, Dashed, Dots };
  std::string name;  ///< legend entry ("desired", "actual"); empty: not in the legend
  std::vector<double> x;
  std::vector<double> y;
  Style style = Style::Line;
};

/// Closed interval [low, high] of an axis, low < high.
struct AxisRange {
  double low = 0.0;
  double high = 1.0;
};

/// A further subplot stacked under the first one; it shares the figure's x axis.
struct FigurePanel {
  std::string yLabel;  ///< with its unit, e.g. "force [N]"
  std::vector<FigureSeries> series;
  std::optional<AxisRange> yRange;  ///< autoscaled when empty
};

/// A figure: the first panel is (yLabel, series, yRange); `panels` are stacked below it, all with
/// the same x range, the x label under the last one.
struct FigureSpec {
  std::string title;   ///< on top; may be empty
  std::string xLabel;  ///< with its unit, e.g. "time [s]"
  std::string yLabel;  ///< with its unit, e.g. "angle [rad]"
  std::vector<FigureSeries> series;
  std::vector<FigurePanel> panels;
  bool logX = false;                ///< base-10 logarithmic x axis (every x must be > 0)
  std::optional<AxisRange> yRange;  ///< of the first panel; autoscaled when empty
};

/// Writes the figure to `path`; the format follows the extension (case-insensitive): .png
/// (widthPx x heightPx pixels), .svg (viewBox of that size), .pdf (one page of that size at
/// 96 dpi, vector). Creates a QApplication first if there is none (ensureGuiApplication()), so
/// call it from the main thread.
/// @throws std::invalid_argument for a bad figure: size <= 0 or > 20000 px, a series with x and
///         y of different sizes or a non-finite sample, x <= 0 on a log axis, an empty or
///         inverted range (the message names the panel, series and index).
/// @throws std::runtime_error naming the path when the extension is not png/svg/pdf or the file
///         cannot be written.
void renderFigure(const FigureSpec& figure, const std::string& path, int widthPx = 900,
                  int heightPx = 600);

/// Creates a QApplication (kept for the rest of the process) when there is no Qt application
/// yet; with QT_QPA_PLATFORM unset it selects the "offscreen" platform, so that a command-line
/// program renders figures without a display. No-op when a QApplication exists.
/// @throws std::runtime_error when a Qt application without GUI support (QCoreApplication)
///         already exists.
void ensureGuiApplication();

}  // namespace rigbench::widgets
