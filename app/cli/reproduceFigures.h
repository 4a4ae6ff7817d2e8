#pragma once
/// @file reproduceFigures.h
/// The figures of the reproduction report: for each group of targets, the simulated experiment
/// behind it drawn in the thesis's style (desired vs actual, units on every axis).

#include <string>
#include <vector>

#include "sim/actuatorConfig.h"
#include "sim/actuatorExperiments.h"
#include "sim/jointExperiments.h"
#include "widgets/figureRenderer.h"

namespace rigbench::cli {

/// One figure of the report and the targets it illustrates.
struct ReportFigure {
  std::string stem;     ///< file name without extension, e.g. "a10_a14_lead_lag_step"
  std::string targets;  ///< e.g. "A10-A14"
  widgets::FigureSpec figure;
  int heightPx = 600;  ///< taller for stacked panels, so no axis title is clipped
};

/// Figures of the single-actuator experiments (A1-A18), simulated with `config`.
/// @param onsetGain the K_f of the measured limit-cycle onset (A7), drawn next to K_f nominal.
std::vector<ReportFigure> actuatorFigures(const sim::ActuatorConfig& config, double onsetGain);

/// The figure of one joint experiment (J1-J11): desired and measured angle of every run, the
/// force commands, and the beam force for the contact experiments.
ReportFigure jointFigure(const sim::JointExperiment& experiment);

/// Writes the figure's data as a long-format CSV (series,x,y) next to its PNG.
/// @throws std::runtime_error naming the path when it cannot be written.
void writeFigureCsv(const widgets::FigureSpec& figure, const std::string& path);

}  // namespace rigbench::cli
