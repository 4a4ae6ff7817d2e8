#pragma once
/// @file reproduceFit.h
/// Target fit for `rigbench-cli reproduce --fit-targets ...`: fits a few parameters of a rig
/// parameter file to a subset of the reproduction targets (the targets are the data) with the
/// diagnosis's bounded simplex (sim/diagnosis/boundedSimplex.h), and judges the result on the
/// targets held out of the fit. Setup code: allocates, throws std::invalid_argument for bad input
/// (messages name the option and the value).

#include <string>
#include <vector>

#include "sim/actuatorExperiments.h"

namespace rigbench::cli {

/// One fitted parameter: a number of the rig file at a dotted key path, searched in [low, high].
struct FitParameter {
  std::string key;  ///< e.g. "actuator.asBuilt.driverBandwidthHz"; must exist in the file
  double low = 0.0;
  double high = 0.0;
};

/// Parses "key=low:high" (low < high, both finite).
/// @throws std::invalid_argument naming the text and what is wrong.
FitParameter parseFitParameter(const std::string& text);

/// How far a target's value lies outside its band, in band widths (0 inside; a non-finite value
/// counts as 1). Targets with a one-sided band (infinite low or high) use the finite side's
/// magnitude (or 1) as the width.
double bandDistance(const sim::TargetResult& result);

/// Runs the experiments behind `targets` (IDs A1-A18, J1-J11) on the parameters of `file` and
/// returns their results in the order of `targets` (actuator targets are run together when any
/// is asked for). @throws std::invalid_argument for an unknown ID or an invalid file.
std::vector<sim::TargetResult> runTargets(const std::string& file,
                                          const std::vector<std::string>& targets);

struct TargetFitResult {
  std::vector<double> values;  ///< fitted value of each parameter, in order
  double cost = 0.0;           ///< sum of squared band distances over the fit targets
  int evaluations = 0;
};

/// Fits `parameters` of `baseFile` to `targets`: minimises the sum of squared band distances
/// (plus 1e-3 of the squared distances from the band centres, so that the fit prefers the middle
/// of a band) with at most `budget` runs of the fit targets, from the file's own values (clamped to
/// the ranges). Writes the fitted file to `fittedFile` (the base file with the fitted numbers).
/// Progress lines go to stderr. With `retrim`, every evaluated file (and the fitted one) gets the
/// trim of its own parameters: actuator.controller.currentOffset = sim::restCurrentOffset() (F~ = 0
/// at rest), so that a fitted orifice geometry does not leave the actuator off zero at rest.
TargetFitResult fitToTargets(const std::string& baseFile,
                             const std::vector<FitParameter>& parameters,
                             const std::vector<std::string>& targets, int budget,
                             const std::string& fittedFile, bool retrim = false);

}  // namespace rigbench::cli
