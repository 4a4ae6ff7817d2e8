// Target X7: Nyquist verdicts of the thesis loops, cross-checked against the closed-loop poles
// computed from feedback().

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "core/lti/discretisation.h"
#include "core/lti/nyquist.h"

#include "jointLoops.h"

namespace rigbench::lti {
namespace {

using testing::hInfLoop;
using testing::pdLoop;
using testing::pidLoop;

int closedLoopPolesInRhp(const TransferFunction& loop) {
  const auto poles = unityFeedback(loop).poles();
  return static_cast<int>(std::count_if(poles.begin(), poles.end(), [&](std::complex<double> p) {
    return loop.isDiscrete() ? std::abs(p) > 1.0 : p.real() > 0.0;
  }));
}

TEST(NyquistStability, AllFiveThesisLoopsAreStable) {
  const struct {
    const char* name;
    TransferFunction loop;
    int axisPoles;
  } loops[] = {{"PD", pdLoop(), 2},
               {"PID", pidLoop(), 3},
               {"PID iHat 0.2", pidLoop(0.2), 3},
               {"PID iHat 0.36", pidLoop(0.36), 3},
               {"H-inf", hInfLoop(), 2}};
  for (const auto& l : loops) {
    const NyquistVerdict v = nyquistStability(l.loop);
    EXPECT_TRUE(v.closedLoopStable) << l.name << ": " << v.explanation;
    EXPECT_EQ(v.openLoopUnstablePoles, 0) << l.name;
    EXPECT_EQ(v.imaginaryAxisPoles, l.axisPoles) << l.name;
    EXPECT_EQ(v.encirclements, 0) << l.name;
    EXPECT_EQ(v.closedLoopUnstablePoles, 0) << l.name;
    EXPECT_EQ(closedLoopPolesInRhp(l.loop), 0) << l.name << ": closed-loop poles disagree";
  }
}

TEST(NyquistStability, PidLoopIsUnstableBelowTheCriticalInertiaEstimate) {
  // oracle-values.md: stable down to iHat = 0.0789.
  const NyquistVerdict unstable = nyquistStability(pidLoop(0.07));
  EXPECT_FALSE(unstable.closedLoopStable) << unstable.explanation;
  EXPECT_EQ(unstable.closedLoopUnstablePoles, 2) << unstable.explanation;
  EXPECT_EQ(unstable.encirclements, 2);
  EXPECT_EQ(closedLoopPolesInRhp(pidLoop(0.07)), 2);

  const NyquistVerdict stable = nyquistStability(pidLoop(0.08));
  EXPECT_TRUE(stable.closedLoopStable) << stable.explanation;
  EXPECT_EQ(closedLoopPolesInRhp(pidLoop(0.08)), 0);
}

TEST(NyquistStability, AgreesWithClosedLoopPolesOverASweepOfGains) {
  for (double iHat = 0.01; iHat < 3.0; iHat *= 1.17) {
    const TransferFunction loop = pidLoop(iHat);
    const NyquistVerdict v = nyquistStability(loop);
    EXPECT_EQ(v.closedLoopUnstablePoles, closedLoopPolesInRhp(loop)) << "iHat = " << iHat;
  }
}

TEST(NyquistStability, AgreesWithClosedLoopPolesForLightlyDampedResonances) {
  // L = k (s + w) / (s (s^2 + 2 zeta w s + w^2)) down to zeta = 1e-4, and its ZOH equivalent.
  for (double zeta : {1e-4, 1e-2, 0.3}) {
    for (double w : {0.5, 50.0, 3000.0}) {
      for (double k = 1e-3; k < 1e6; k *= 7.3) {
        const TransferFunction loop({k * w, k}, {0.0, w * w, 2.0 * zeta * w, 1.0});
        EXPECT_EQ(nyquistStability(loop).closedLoopUnstablePoles, closedLoopPolesInRhp(loop))
            << "zeta " << zeta << ", w " << w << ", k " << k;
        if (w == 50.0) {
          const TransferFunction loopZ = zeroOrderHold(loop, 0.01);
          EXPECT_EQ(nyquistStability(loopZ).closedLoopUnstablePoles, closedLoopPolesInRhp(loopZ))
              << "discrete: zeta " << zeta << ", k " << k;
        }
      }
    }
  }
}

TEST(NyquistStability, CountsOpenLoopUnstablePoles) {
  // L = k/(s - 1): closed-loop pole at 1 - k; stable iff k > 1 with one counter-clockwise
  // encirclement (N = -1, P = 1).
  const NyquistVerdict stable = nyquistStability(TransferFunction({2.0}, {-1.0, 1.0}));
  EXPECT_EQ(stable.openLoopUnstablePoles, 1);
  EXPECT_EQ(stable.encirclements, -1);
  EXPECT_TRUE(stable.closedLoopStable) << stable.explanation;
  const NyquistVerdict unstable = nyquistStability(TransferFunction({0.5}, {-1.0, 1.0}));
  EXPECT_EQ(unstable.encirclements, 0);
  EXPECT_EQ(unstable.closedLoopUnstablePoles, 1);
}

TEST(NyquistStability, IndentsAroundUndampedPolesOffTheOrigin) {
  // L = k (s + 1)/(s (s^2 + 4)): poles at 0 and +-2j.
  for (double k : {0.5, 3.0, 10.0}) {
    const TransferFunction loop({k, k}, {0.0, 4.0, 0.0, 1.0});
    const NyquistVerdict v = nyquistStability(loop);
    EXPECT_EQ(v.imaginaryAxisPoles, 3);
    EXPECT_EQ(v.closedLoopUnstablePoles, closedLoopPolesInRhp(loop))
        << "k = " << k << ": " << v.explanation;
  }
}

TEST(NyquistStability, ReportsAClosedLoopPoleOnTheAxisAsNotStable) {
  // L = 4/s^2: closed loop s^2 + 4, poles at +-2j.
  const NyquistVerdict v = nyquistStability(TransferFunction({4.0}, {0.0, 0.0, 1.0}));
  EXPECT_FALSE(v.closedLoopStable);
  EXPECT_EQ(v.closedLoopUnstablePoles, -1);
  EXPECT_NE(v.explanation.find("boundary"), std::string::npos) << v.explanation;
}

TEST(NyquistStability, DiscreteLoopsUseTheUnitCircle) {
  // Discretised H-inf loop: Tustin controller, exact ZOH double-integrator plant (poles at z = 1).
  const double ts = 1e-3;
  const TransferFunction plantZ = zeroOrderHold(testing::plant(), ts);
  const TransferFunction controllerZ = tustin(testing::hInfController(), ts);
  const NyquistVerdict v = nyquistStability(controllerZ * plantZ);
  EXPECT_TRUE(v.closedLoopStable) << v.explanation;
  EXPECT_EQ(v.imaginaryAxisPoles, 2);
  // At a slow sample rate (20 ms) raising the gain destabilises the loop: cross-check each verdict
  // against the closed-loop poles.
  for (double gain : {1.0, 10.0, 100.0, 1000.0}) {
    const TransferFunction loop =
        (tustin(testing::hInfController(), 0.02) * zeroOrderHold(testing::plant(), 0.02))
            .scaled(gain);
    const NyquistVerdict vg = nyquistStability(loop);
    EXPECT_EQ(vg.closedLoopUnstablePoles, closedLoopPolesInRhp(loop))
        << "gain " << gain << ": " << vg.explanation;
    if (gain == 1.0) {
      EXPECT_TRUE(vg.closedLoopStable) << vg.explanation;
    }
    if (gain == 1000.0) {
      EXPECT_FALSE(vg.closedLoopStable) << vg.explanation;
    }
  }
}

TEST(NyquistStability, DiscreteLoopWithAPoleAtMinusOne) {
  // L = k / ((z - 1)(z + 1)) has poles on the unit circle at z = 1 and z = -1 (the contour
  // starts between them); closed loop z^2 - 1 + k: poles +-sqrt(1 - k), stable for 0 < k < 2.
  for (double k : {0.5, 1.5, 2.5}) {
    const TransferFunction loop = TransferFunction::discrete({k}, {-1.0, 0.0, 1.0}, 0.01);
    const NyquistVerdict v = nyquistStability(loop);
    EXPECT_EQ(v.imaginaryAxisPoles, 2);
    EXPECT_EQ(v.closedLoopUnstablePoles, closedLoopPolesInRhp(loop))
        << "k = " << k << ": " << v.explanation;
  }
}

TEST(NyquistStability, ATriplePoleOnTheUnitCircleIsIndentedAroundAndCounted) {
  // L = k / (z - 1)^3: closed loop (z - 1)^3 + k, roots z = 1 + k^(1/3) w with w^3 = -1, i.e.
  // 1 - k^(1/3) and 1 + k^(1/3) exp(+-j pi / 3); the last two have |z|^2 = 1 + k^(1/3) +
  // k^(2/3) > 1 for every k > 0: Z = 2 whatever the gain. (Before the fix the contour's den was
  // evaluated below its rounding error on the indentation and N came out -1 or worse.)
  for (double k : {1e-6, 1e-3, 0.1}) {
    const TransferFunction loop = TransferFunction::discrete({k}, {-1.0, 3.0, -3.0, 1.0}, 1e-3);
    const NyquistVerdict v = nyquistStability(loop);
    EXPECT_EQ(v.imaginaryAxisPoles, 3) << v.explanation;
    EXPECT_EQ(v.openLoopUnstablePoles, 0);
    EXPECT_EQ(v.closedLoopUnstablePoles, 2) << "k = " << k << ": " << v.explanation;
    EXPECT_EQ(v.encirclements, 2) << v.explanation;
    EXPECT_FALSE(v.closedLoopStable);
  }
}

TEST(NyquistStability, ATriplePoleAtTheOriginIsIndentedAroundAndCounted) {
  // L = k (s + 1)^2 / s^3 (a PID on a double integrator): closed loop s^3 + k s^2 + 2 k s + k,
  // Hurwitz (Routh: k * 2k > k) exactly when k > 1/2.
  for (double k : {0.25, 2.0, 50.0}) {
    const TransferFunction loop({k, 2.0 * k, k}, {0.0, 0.0, 0.0, 1.0});
    const NyquistVerdict v = nyquistStability(loop);
    EXPECT_EQ(v.imaginaryAxisPoles, 3) << v.explanation;
    EXPECT_EQ(v.closedLoopUnstablePoles, closedLoopPolesInRhp(loop))
        << "k = " << k << ": " << v.explanation;
    EXPECT_EQ(v.closedLoopStable, k > 0.5) << "k = " << k << ": " << v.explanation;
  }
}

TEST(NyquistCurve, SamplesTheFrequencyResponseOnALogGrid) {
  const auto curve = nyquistCurve(hInfLoop(), 1.0, 100.0, 3);
  ASSERT_EQ(curve.size(), 3u);
  EXPECT_NEAR(curve[1].omega, 10.0, 1e-12);
  EXPECT_NEAR(std::abs(curve[1].value - hInfLoop().frequencyResponse(10.0)), 0.0, 1e-12);
  EXPECT_THROW(nyquistCurve(hInfLoop(), 0.0, 1.0, 10), std::invalid_argument);
  EXPECT_THROW(nyquistCurve(hInfLoop(), 1.0, 10.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench::lti
