#pragma once
/// @file loopAnalysis.h
/// Everything a control engineer reads off one loop L = C G: margins with crossovers, closed-loop
/// and sensitivity bandwidths, the peaks Ms and Mt, |S| at chosen frequencies, the closed-loop
/// poles and the Nyquist verdict. Used by `rigbench-cli design` and the Bode/Nyquist views.

#include <complex>
#include <vector>

#include "core/lti/frequencyAnalysis.h"
#include "core/lti/nyquist.h"
#include "core/lti/transferFunction.h"

namespace rigbench {

struct SensitivitySample {
  double frequencyRadPerS = 0.0;
  double magnitude = 0.0;  ///< |S(j w)|
};

struct LoopAnalysis {
  lti::Margins margins;
  double closedLoopBandwidthRadPerS = 0.0;   ///< -3 dB of |T| relative to DC
  double sensitivityBandwidthRadPerS = 0.0;  ///< where |S| first reaches -3 dB
  lti::Peak sensitivityPeak;                 ///< Ms
  lti::Peak complementaryPeak;               ///< Mt
  std::vector<SensitivitySample> sensitivity;
  std::vector<std::complex<double>> closedLoopPoles;
  lti::NyquistVerdict nyquist;
};

/// Analyses the loop. @param sensitivityFrequencies where |S| is reported [rad/s], each > 0.
/// @throws std::invalid_argument for a non-positive frequency.
LoopAnalysis analyseLoop(const lti::TransferFunction& loop,
                         const std::vector<double>& sensitivityFrequencies);

}  // namespace rigbench
