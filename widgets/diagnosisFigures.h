#pragma once
/// @file diagnosisFigures.h
/// The figures of the diagnosis panel (widgets/diagnosisPanel.h) as figure specifications for
/// renderFigure(): the residual against time with the time windows above the floor marked, the
/// residual spectrum before and after with the frequency bands marked, and the candidates'
/// held-out residual energy by rank. No Qt types.

#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "widgets/diagnosisPanel.h"
#include "widgets/figureRenderer.h"

namespace rigbench::widgets {

/// The SI unit of a rig-log channel ("gamma": "rad", "fs1": "N", "tau_cmd": "N m", "i1": "A",
/// "contact": "-"); "" for a channel it does not know.
std::string diagnosisChannelUnit(const std::string& channel);

// Reading the report: a missing or mistyped field gives the empty value, never throws.

/// The string field `key` of `j`, or "".
std::string reportText(const nlohmann::json& j, const char* key);
/// The numeric field `key` of `j`, or NaN (also for null: NaN is written as null).
double reportNumber(const nlohmann::json& j, const char* key);
/// The boolean field `key` of `j`, or false.
bool reportFlag(const nlohmann::json& j, const char* key);
/// The object field `key` of `j`, or an empty object.
nlohmann::json reportObject(const nlohmann::json& j, const char* key);

/// [start, end] (s) of the report's time windows of `channel` on `run` (runs[].localisation).
std::vector<std::pair<double, double>> reportWindows(const nlohmann::json& report,
                                                     const std::string& run,
                                                     const std::string& channel);
/// [fLowHz, fHighHz] of the report's frequency bands of `channel` on `run`.
std::vector<std::pair<double, double>> reportBands(const nlohmann::json& report,
                                                   const std::string& run,
                                                   const std::string& channel);

/// Residual before and after against time, the floor as +-1 sigma lines and every window as a
/// rectangle spanning the residual's range. Non-finite samples are left out.
/// @throws std::invalid_argument when the curves have no finite residual sample.
FigureSpec residualFigure(const DiagnosisChannelCurves& curves,
                          const std::vector<std::pair<double, double>>& windows);

/// Residual PSD before and after and the floor, in dB re 1 unit^2/Hz on a logarithmic frequency
/// axis, every band as a rectangle spanning the plotted range.
/// @throws std::invalid_argument when there is no positive frequency with positive densities.
FigureSpec spectrumFigure(const DiagnosisChannelCurves& curves,
                          const std::vector<std::pair<double, double>>& bands);

/// The candidates' held-out residual energy (1 = at the floor) against their rank.
/// @throws std::invalid_argument when the report has no candidate with a finite energy.
FigureSpec candidatesFigure(const nlohmann::json& report);

}  // namespace rigbench::widgets
