// Proves that the supervisor's checks allocate nothing, the limit-cycle detectors (sustained
// saturation, oscillation, tracking error) and the watchdog's start-up grace included, on the
// paths that trip as well as on those that do not.
#include <cmath>

#include <gtest/gtest.h>

#include "hw/idealJointRig.h"
#include "hw/safetySupervisor.h"

#include "support/allocationCounter.h"

namespace rigbench::hw {
namespace {

SensorFrame frame(std::uint64_t sequence) {
  SensorFrame f;
  f.sequence = sequence;
  f.time = static_cast<double>(sequence) * 1e-3;
  f.lvdt = {0.002, 0.018};
  f.force = {0.0, 0.0};
  return f;
}

enum class Drive { Saturated, Oscillating, Lagging, Quiet };

/// Ticks a supervisor at 1 kHz for 2 s with the given behaviour of the control law.
/// @return the trip reason (None when it did not trip).
TripReason drive(SafetySupervisor& s, Drive how) {
  s.acknowledge();
  s.beginRun(0.0);
  for (std::uint64_t k = 0; k < 2000; ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    JointControlOutput out;
    out.command.force = {100.0, -100.0};
    out.desired.position = 0.3;
    out.angle = 0.3;
    switch (how) {
      case Drive::Saturated:
        out.saturated = true;
        break;
      case Drive::Oscillating:
        out.angle = 0.3 + 0.02 * std::sin(2.0 * 3.141592653589793 * 20.0 * t);
        break;
      case Drive::Lagging:
        out.angle = 0.1;
        break;
      case Drive::Quiet:
        break;
    }
    if (k % 10 == 5) {  // a tick without a fresh frame now and then: the watchdog path
      if (s.noFreshFrame(t, k).tripped()) return s.lastTrip().what;
      continue;
    }
    const Trip trip = s.check(frame(k + 1), out, Status::Ok, t, k);
    if (trip.tripped()) return trip.what;
  }
  return TripReason::None;
}

TEST(SupervisorAllocation, TheLimitCycleDetectorsAllocateNothingWhetherTheyTripOrNot) {
  test::IdealJointRig rig;
  SupervisorLimits limits;
  limits.frozenSamples = 0;
  SafetySupervisor supervisor(limits, rig);
  TripReason saturated, oscillating, lagging, quiet;
  rigbench::test::AllocationCounter guard;
  saturated = drive(supervisor, Drive::Saturated);
  oscillating = drive(supervisor, Drive::Oscillating);
  lagging = drive(supervisor, Drive::Lagging);
  quiet = drive(supervisor, Drive::Quiet);
  const std::size_t allocations = guard.allocations();
  EXPECT_EQ(allocations, 0u);
  // Each path was the one meant.
  EXPECT_EQ(saturated, TripReason::ForceSaturation);
  EXPECT_EQ(oscillating, TripReason::Oscillation);
  EXPECT_EQ(lagging, TripReason::TrackingError);
  EXPECT_EQ(quiet, TripReason::None);
}

}  // namespace
}  // namespace rigbench::hw
