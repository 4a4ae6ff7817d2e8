#pragma once
/// @file calibrationResidualPlot.h
/// The residual per pose of a kinematic calibration (the wizard's result page): each pose's
/// loop-closure residual as an equivalent actuator length [um] against the pose angle [rad], with
/// the band +-3 sigma of what the stated sensor noise explains.

#include <memory>
#include <vector>

#include <QWidget>

namespace rigbench::widgets {

class CalibrationResidualPlot : public QWidget {
  Q_OBJECT
 public:
  explicit CalibrationResidualPlot(QWidget* parent = nullptr);
  ~CalibrationResidualPlot() override;

  /// Shows residuals [m] (one per pose) at the pose angles [rad]; `noiseRms` [m] (>= 0) draws the
  /// band +-3 noiseRms. Empty vectors clear the plot.
  /// @throws std::invalid_argument for vectors of different lengths.
  void setResiduals(const std::vector<double>& angleRad, const std::vector<double>& residualM,
                    double noiseRms);
  /// Points drawn.
  int pointCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rigbench::widgets
