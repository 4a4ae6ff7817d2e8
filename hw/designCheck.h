#pragma once
/// @file designCheck.h
/// The checks an experiment must pass before it is armed, that need no rig: the design of its
/// joint control law at the loop rate (core/design/sampledLoop.h) and a run long enough for its
/// move. Setup code.

#include <string>

#include "core/control/jointControlLaw.h"
#include "core/design/sampledLoop.h"

namespace rigbench::hw {

/// The rules of the pre-run checks. SI units.
struct RunChecks {
  /// [kg m^2] > 0: the true joint inertia I of the plant 1 / (I s^2) the design is checked
  /// against (resources/rig.toml [joint] inertia).
  double plantInertia = 0.71;
  /// In (0, 1]: the design crossover must lie below this fraction of pi/T (sampledLoop.h).
  double maxCrossoverFraction = 0.2;
  /// [s] >= 0: the run must last at least the trajectory's duration plus this, so that it ends
  /// with the arm at rest at the end of its move (the standard trajectory: 2.25 s + 0.25 s =
  /// the default 2.5 s run).
  double settleMargin = 0.25;

  /// @return false, with every broken rule (field, value, rule) in `error`.
  bool isValid(std::string* error) const;
};

/// The sampled loop of a joint control law's controller (config.controller: pd, pid or hinf) at
/// rateHz: C(z) as the control thread runs it (PD, PID: backward-difference velocity and
/// rectangular integral, as pdDiscreteEquivalent / pidDiscreteEquivalent; H-inf lead: Tustin, as
/// the law) with the joint through a zero-order hold. The reason names the controller, its
/// inertia estimate and the plant's inertia.
/// @throws std::invalid_argument for an invalid controller, rate or rules.
SampledLoopCheck checkDesign(const JointControlLawConfig& law, double rateHz,
                             const RunChecks& checks = {});

}  // namespace rigbench::hw
