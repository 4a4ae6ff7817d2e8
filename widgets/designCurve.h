#pragma once
/// @file designCurve.h
/// The input of the frequency-response views: one named design as its loop and plant.

#include <string>
#include <vector>

#include "core/lti/frequencyAnalysis.h"
#include "core/lti/transferFunction.h"

namespace rigbench::widgets {

/// One design shown by BodeView / NyquistView.
struct DesignCurve {
  std::string name;             ///< legend and annotation label, e.g. "PD"
  lti::TransferFunction loop;   ///< L = C G under unity negative feedback (continuous or discrete)
  lti::TransferFunction plant;  ///< G, angle per torque [rad/(N m)]; used by the impedance only
};

/// The frequencies the views sample, log-spaced [rad/s]. Discrete loops are drawn up to their
/// Nyquist frequency pi/T only.
struct FrequencySpan {
  double minRadPerS = 0.1;
  double maxRadPerS = 1000.0;
  int pointsPerDecade = 100;

  /// @return true when 0 < minRadPerS < maxRadPerS (finite) and 2 <= pointsPerDecade <= 10000;
  ///         otherwise `error` names the field, its value and the rule.
  bool isValid(std::string* error) const;
};

/// The margins a view annotates for one design: exactly lti::margins(loop).
struct DesignMargins {
  std::string name;
  lti::Margins margins;
};

}  // namespace rigbench::widgets

namespace rigbench::widgets {

/// The log-spaced frequencies of `span` [rad/s], truncated at pi/T (included) for a discrete loop.
/// @throws std::invalid_argument for an invalid span.
std::vector<double> viewFrequencies(const FrequencySpan& span, const lti::TransferFunction& loop);

}  // namespace rigbench::widgets
