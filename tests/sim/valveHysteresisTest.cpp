#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/actuatorConfig.h"
#include "sim/actuatorExperiments.h"
#include "sim/valveHysteresis.h"

namespace rigbench::sim {
namespace {

HysteresisConfig rigLoop() { return loadActuatorConfig(defaultRigFile()).hysteresis; }

double range(const ValveHysteresis& h) {
  return h.ascendingBranch(h.span()) - h.ascendingBranch(-h.span());
}

TEST(ValveHysteresis, MajorLoopSpansFigure28b) {
  const ValveHysteresis h(rigLoop());
  // Fig. 2.8(b): about -3e-3 cm to +4e-3 cm over [-1, 1] A.
  EXPECT_NEAR(h.ascendingBranch(-1.0), -3.0e-5, 1e-7);
  EXPECT_NEAR(h.descendingBranch(1.0), 4.0e-5, 1e-7);
  EXPECT_DOUBLE_EQ(h.span(), 1.0);
}

TEST(ValveHysteresis, SweepFromSaturationFollowsTheGivenBranchPoints) {
  const HysteresisConfig config = rigLoop();
  ValveHysteresis h(config);
  h.update(-h.span());
  for (std::size_t i = 0; i < config.pointCount; ++i) {
    EXPECT_NEAR(h.update(config.currents[i]), config.positions[i], 1e-15) << "point " << i;
  }
  // And the way down is the point reflection about the loop centre.
  for (std::size_t i = 0; i < config.pointCount; ++i) {
    const double current = -config.currents[i];
    EXPECT_NEAR(h.update(current), 2.0 * h.centre() - config.positions[i], 1e-15);
  }
}

TEST(ValveHysteresis, LoopHasPositiveWidthEverywhereInside) {
  const ValveHysteresis h(rigLoop());
  for (double i = -0.99; i < 0.99; i += 0.01) {
    EXPECT_GT(h.descendingBranch(i) - h.ascendingBranch(i), 0.0) << i << " A";
  }
}

TEST(ValveHysteresis, MinorLoopsStayInsideTheMajorLoopAndClose) {
  const HysteresisCheck check = checkHysteresis(loadActuatorConfig(defaultRigFile()));
  EXPECT_GT(check.loopWidth, 0.0);
  EXPECT_TRUE(check.minorLoopsInside);
  EXPECT_TRUE(check.minorLoopsClose);
}

TEST(ValveHysteresis, ReversalWipesOutSmallerLoops) {
  ValveHysteresis h(rigLoop());
  h.update(-1.0);
  h.update(0.5);
  const double atHalf = h.output();
  h.update(-0.2);
  h.update(0.3);  // an inner loop ...
  h.update(0.0);
  h.update(0.5);  // ... is forgotten once the outer reversal point is passed again
  EXPECT_NEAR(h.output(), atHalf, 1e-12 * range(h));
  h.update(1.0);
  EXPECT_NEAR(h.output(), h.ascendingBranch(1.0), 1e-12 * range(h));
}

TEST(ValveHysteresis, MinorLoopIsTheMajorLoopShapeScaled) {
  // Masing's rule: after a reversal at u0 the branch is x(u0) +- 2 phi(|u - u0| / 2), with phi the
  // initial loading curve; the major ascending branch is the case u0 = -span.
  ValveHysteresis h(rigLoop());
  h.update(1.0);
  h.update(0.2);
  const double x0 = h.output();
  const double du = 0.3;
  const double majorRise = h.ascendingBranch(-1.0 + du) - h.ascendingBranch(-1.0);
  EXPECT_NEAR(h.update(0.2 + du) - x0, majorRise, 1e-12 * range(h));
}

/// Initial loading curve of the identified PI model, phi(s) = sum_j w_j max(0, s - r_j).
double loadingCurve(const ValveHysteresis& h, double s) {
  double phi = 0.0;
  for (std::size_t j = 0; j < h.operatorCount(); ++j) {
    phi += h.weight(j) * std::max(0.0, s - h.threshold(j));
  }
  return phi;
}

TEST(ValveHysteresis, MinorLoopWidthMatchesTheClosedFormOfTheConstruction) {
  // A symmetric minor loop of half-amplitude a about u0 (after one settling cycle) has, at u0,
  // descending minus ascending = 2 phi(a) - 4 phi(a / 2) (Masing's rules applied to the two
  // reversal points); it closes on itself and lies inside the major loop.
  ValveHysteresis h(rigLoop());
  const double scale = range(h);
  for (const double u0 : {-0.4, 0.0, 0.3}) {
    for (const double a : {0.002, 0.008, 0.015, 0.03, 0.1, 0.4}) {
      h.resetTo(1.0);
      h.update(u0 - a);
      h.update(u0 + a);
      const double top = h.output();
      h.update(u0);
      const double descending = h.output();
      h.update(u0 - a);
      const double bottom = h.output();
      h.update(u0);
      const double ascending = h.output();
      h.update(u0 + a);
      EXPECT_NEAR(h.output(), top, 1e-12 * scale) << "loop closes, u0 " << u0 << " a " << a;
      h.update(u0 - a);
      EXPECT_NEAR(h.output(), bottom, 1e-12 * scale) << "loop closes, u0 " << u0 << " a " << a;
      const double expected = 2.0 * loadingCurve(h, a) - 4.0 * loadingCurve(h, 0.5 * a);
      EXPECT_NEAR(descending - ascending, expected, 1e-12 * scale) << "u0 " << u0 << " a " << a;
      EXPECT_NEAR(top - bottom, 2.0 * loadingCurve(h, a), 1e-12 * scale);
      const double tol = 1e-12 * scale;
      const std::pair<double, double> points[] = {
          {u0 + a, top}, {u0 - a, bottom}, {u0, descending}, {u0, ascending}};
      for (const auto& [u, x] : points) {
        EXPECT_GE(x, h.ascendingBranch(u) - tol) << "inside the major loop at " << u << " A";
        EXPECT_LE(x, h.descendingBranch(u) + tol) << "inside the major loop at " << u << " A";
      }
    }
  }
}

TEST(ValveHysteresis, MinorLoopWidthGrowsWithAmplitudeToTheMajorLoopWidth) {
  // Zero below the smallest non-zero play threshold (a pure gain there), monotone in the
  // amplitude, and equal to the major loop's width once every operator saturates.
  const ValveHysteresis h(rigLoop());
  auto width = [&](double a) { return 2.0 * loadingCurve(h, a) - 4.0 * loadingCurve(h, 0.5 * a); };
  double previous = 0.0;
  for (double a = 0.0; a <= 1.0; a += 0.001) {
    EXPECT_GE(width(a), previous - 1e-18) << a;
    previous = width(a);
  }
  const double major = h.descendingBranch(0.0) - h.ascendingBranch(0.0);
  EXPECT_NEAR(width(1.0), major, 1e-12 * range(h));
}

TEST(ValveHysteresis, OutputIsClippedAtTheLoopSpan) {
  ValveHysteresis h(rigLoop());
  EXPECT_DOUBLE_EQ(h.update(5.0), h.update(1.0));
}

TEST(ValveHysteresis, BadLoopPointsThrowNamingTheField) {
  HysteresisConfig config = rigLoop();
  config.currents[0] = -0.5;  // not symmetric
  try {
    ValveHysteresis h(config);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("hysteresis.currents[0] = -0.5"));
  }
}

}  // namespace
}  // namespace rigbench::sim
