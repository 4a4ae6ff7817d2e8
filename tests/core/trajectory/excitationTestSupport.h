#pragma once
// Shared checks for the excitation trajectories' tests.

#include <gtest/gtest.h>

#include "core/trajectory/trajectory.h"

namespace rigbench::testsupport {

// Central differences of position and velocity against the reported derivatives on [t0, t1].
inline void expectDerivativesMatchFiniteDifferences(const Trajectory& trajectory, double t0,
                                                    double t1, double dt, double h,
                                                    double velocityTolerance,
                                                    double accelerationTolerance) {
  for (double t = t0; t <= t1; t += dt) {
    const TrajectorySample s = trajectory.sample(t);
    const TrajectorySample plus = trajectory.sample(t + h);
    const TrajectorySample minus = trajectory.sample(t - h);
    EXPECT_NEAR(s.velocity, (plus.position - minus.position) / (2 * h), velocityTolerance) << t;
    EXPECT_NEAR(s.acceleration, (plus.velocity - minus.velocity) / (2 * h), accelerationTolerance)
        << t;
  }
}

}  // namespace rigbench::testsupport
