#include <cmath>

#include <gtest/gtest.h>

#include "sim/diagnosis/boundedSimplex.h"

namespace rigbench::diagnosis {
namespace {

TEST(BoundedSimplex, FindsTheMinimumOfAQuadraticInsideTheBox) {
  SimplexOptions o;
  o.maxEvaluations = 200;
  const SimplexResult r = minimiseInUnitBox(
      [](const std::vector<double>& u) {
        return std::pow(u[0] - 0.3, 2) + 4.0 * std::pow(u[1] - 0.7, 2);
      },
      {0.5, 0.5}, o);
  EXPECT_NEAR(r.x[0], 0.3, 5e-3);
  EXPECT_NEAR(r.x[1], 0.7, 5e-3);
  EXPECT_LE(r.evaluations, 200);
}

TEST(BoundedSimplex, StaysInTheBoxWhenTheMinimumIsOutside) {
  SimplexOptions o;
  o.maxEvaluations = 150;
  const SimplexResult r = minimiseInUnitBox(
      [](const std::vector<double>& u) { return std::pow(u[0] + 1.0, 2) + std::pow(u[1] - 2, 2); },
      {0.5, 0.5}, o);
  EXPECT_GE(r.x[0], 0.0);
  EXPECT_LE(r.x[1], 1.0);
  EXPECT_NEAR(r.x[0], 0.0, 2e-2);
  EXPECT_NEAR(r.x[1], 1.0, 2e-2);
}

TEST(BoundedSimplex, FindsTheStepOfAStaircaseInOneDimensionWithinItsBudget) {
  // A cost quantised like a delay in whole plant steps: flat treads, minimum on [0.60, 0.65).
  SimplexOptions o;
  o.maxEvaluations = 16;
  const SimplexResult r = minimiseInUnitBox(
      [](const std::vector<double>& u) { return std::abs(std::floor(u[0] * 20.0) - 12.0); }, {0.5},
      o);
  EXPECT_GE(r.x[0], 0.60);
  EXPECT_LT(r.x[0], 0.65);
  EXPECT_EQ(r.cost, 0.0);
  EXPECT_LE(r.evaluations, 16);
}

/// Two basins: a wide shallow one at (0.9, 0.9) (cost 1) that a simplex from the centre rolls
/// into, and the deep one at (0.1, 0.3) (cost 0), like mount_compliance's push and pull
/// stiffnesses in blind scenario s021 of seed 1 (a fit from the centre ended at the bounds).
double twoBasins(const std::vector<double>& u) {
  const double wide = 1.0 + 2.0 * (std::pow(u[0] - 0.9, 2) + std::pow(u[1] - 0.9, 2));
  const double deep = 10.0 * (std::pow(u[0] - 0.1, 2) + std::pow(u[1] - 0.3, 2));
  return std::min(wide, deep);
}

TEST(BoundedSimplex, AScanBeforeTheSimplexFindsTheDeepBasinTheCentreStartMisses) {
  SimplexOptions o;
  o.maxEvaluations = 24;  // the engine's budget for two parameters
  const SimplexResult fromCentre = minimiseInUnitBox(twoBasins, {0.5, 0.5}, o);
  EXPECT_GE(fromCentre.cost, 1.0);
  o.scanStart = true;
  o.maxEvaluations = 24 + scanEvaluations(2);
  const SimplexResult scanned = minimiseInUnitBox(twoBasins, {0.5, 0.5}, o);
  EXPECT_LT(scanned.cost, 1e-2);
  EXPECT_NEAR(scanned.x[0], 0.1, 0.03);
  EXPECT_NEAR(scanned.x[1], 0.3, 0.03);
  EXPECT_LE(scanned.evaluations, 33);
}

TEST(BoundedSimplex, TheScanTakesNineEvaluationsInTwoDimensionsAndTwoNPlusOneAbove) {
  EXPECT_EQ(scanEvaluations(1), 0);
  EXPECT_EQ(scanEvaluations(2), 9);
  EXPECT_EQ(scanEvaluations(4), 9);
  int calls = 0;
  SimplexOptions o;
  o.scanStart = true;
  o.maxEvaluations = scanEvaluations(3);  // the scan only
  const SimplexResult r = minimiseInUnitBox(
      [&](const std::vector<double>& u) {
        ++calls;
        return std::pow(u[0] - 0.2, 2) + std::pow(u[1] - 0.5, 2) + std::pow(u[2] - 0.5, 2);
      },
      {0.5, 0.5, 0.5}, o);
  EXPECT_EQ(calls, 7);
  EXPECT_NEAR(r.x[0], 0.5 - 1.0 / 3.0, 1e-12);  // the best axial point
}

TEST(BoundedSimplex, ANanCostStopsTheSearch) {
  int calls = 0;
  const SimplexResult r = minimiseInUnitBox(
      [&](const std::vector<double>&) { return ++calls > 3 ? std::nan("") : 1.0; }, {0.5, 0.5},
      SimplexOptions{});
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(calls, 4);
}

}  // namespace
}  // namespace rigbench::diagnosis
