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
