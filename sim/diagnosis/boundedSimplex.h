#pragma once
/// @file boundedSimplex.h
/// A derivative-free bounded minimiser for small, noisy, non-smooth costs (the output-error cost
/// of a simulator with backlash, friction and a delay quantised to plant steps): Nelder-Mead on
/// the unit box, the box kept by projecting a vertex that leaves it onto the face it crossed; in
/// one dimension a grid scan followed by golden-section refinement. A hard evaluation budget. Setup
/// code.

#include <functional>
#include <vector>

namespace rigbench::diagnosis {

struct SimplexOptions {
  int maxEvaluations = 40;      ///< hard budget, >= 2
  double initialStep = 0.25;    ///< simplex edge in unit-box coordinates
  double tolerance = 1e-3;      ///< stop when the simplex is this small (unit box) ...
  double costTolerance = 1e-4;  ///< ... and its costs agree to this relative spread
  int gridPoints = 7;           ///< first scan in one dimension (>= 3)
  /// > 0: a local search around `start` (warm start): in one dimension golden-section in
  /// [start - localRadius, start + localRadius] without the grid scan.
  double localRadius = 0.0;
  /// In two or more dimensions without localRadius: scan the box before the simplex, and start
  /// it from the best point scanned (a simplex from the centre with a budget of a few dozen
  /// evaluations stays in the basin it starts in). Two dimensions: the 3 x 3 cell centres
  /// {1/6, 1/2, 5/6}^2 (9 evaluations); more: `start` and start +- 1/3 along each axis (2n + 1).
  /// The scan counts in maxEvaluations (scanEvaluations() says how many it takes).
  bool scanStart = false;
};

/// Evaluations the scan of SimplexOptions::scanStart takes in `dimensions` dimensions (0 below 2).
int scanEvaluations(int dimensions);

struct SimplexResult {
  std::vector<double> x;  ///< best point, unit-box coordinates in [0, 1]
  double cost = 0.0;
  int evaluations = 0;
  bool stopped = false;  ///< the cost function asked to stop (returned NaN)
};

/// Minimises cost(u) over u in [0, 1]^n from `start`. A NaN cost stops the search (used for
/// cancellation); the best point so far is returned.
SimplexResult minimiseInUnitBox(const std::function<double(const std::vector<double>&)>& cost,
                                std::vector<double> start, const SimplexOptions& options);

}  // namespace rigbench::diagnosis
