#pragma once
/// @file identificationPlots.h
/// The identification wizard's figures: measured frequency responses (points, with their
/// coherence) overlaid on a model's and a design's sampled responses as Bode diagrams (magnitude
/// [dB] and unwrapped phase [deg] against frequency [Hz, log axis]) and Nyquist plots (with the
/// unit circle and -1), and a pole-zero map in the z plane. Styled as the other views (thesis
/// style, plotStyle.h).

#include <complex>
#include <memory>
#include <string>
#include <vector>

#include <QWidget>

class QResizeEvent;
class QShowEvent;

namespace rigbench::widgets {

/// One sampled response.
struct FrequencyResponseSeries {
  std::string name;
  std::vector<double> frequencyHz;             ///< ascending
  std::vector<std::complex<double>> response;  ///< one per frequency
  std::vector<double> coherence;               ///< measured only; drawn in the coherence panel
  bool measured = false;                       ///< points (true) or a line (false)
};

/// Magnitude, phase and (when a series has one) coherence against frequency.
class ResponseBodePlot : public QWidget {
  Q_OBJECT
 public:
  explicit ResponseBodePlot(QWidget* parent = nullptr);
  ~ResponseBodePlot() override;
  /// Replaces the series. @throws std::invalid_argument for a series whose vectors differ in
  /// length (naming it).
  void setSeries(std::vector<FrequencyResponseSeries> series);
  /// Vertical dashed marks (e.g. the measured and the designed bandwidth) at these frequencies.
  void setMarks(const std::vector<std::pair<double, std::string>>& marksHz);
  /// Series drawn.
  int seriesCount() const;

 protected:
  void showEvent(QShowEvent* event) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Nyquist plot of sampled loops L (positive frequencies only), the unit circle and -1.
class ResponseNyquistPlot : public QWidget {
  Q_OBJECT
 public:
  explicit ResponseNyquistPlot(QWidget* parent = nullptr);
  ~ResponseNyquistPlot() override;
  /// @throws std::invalid_argument as ResponseBodePlot::setSeries.
  void setSeries(std::vector<FrequencyResponseSeries> series);
  int seriesCount() const;

 protected:
  void resizeEvent(QResizeEvent* event) override;  // keeps equal scales on both axes
  void showEvent(QShowEvent* event) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Poles (x) and zeros (o) of one or more discrete models in the z plane with the unit circle.
class PoleZeroMap : public QWidget {
  Q_OBJECT
 public:
  explicit PoleZeroMap(QWidget* parent = nullptr);
  ~PoleZeroMap() override;
  /// Adds nothing for empty vectors; `name` labels the legend.
  /// @throws std::invalid_argument for fewer pole or zero lists than names.
  void setModels(const std::vector<std::string>& names,
                 const std::vector<std::vector<std::complex<double>>>& poles,
                 const std::vector<std::vector<std::complex<double>>>& zeros);
  /// Poles drawn (all models).
  int poleCount() const;

 protected:
  void resizeEvent(QResizeEvent* event) override;  // keeps equal scales on both axes
  void showEvent(QShowEvent* event) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigbench::widgets
