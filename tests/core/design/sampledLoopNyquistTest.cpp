// The Nyquist verdict (core/lti/nyquist.h) of the sampled loops the design check builds
// (core/design/sampledLoop.h) against their closed-loop poles: PD, robust PID (a triple pole at
// z = 1: integrator and the held double integrator), H-inf lead, and the PID at I^ = 0.07 that
// the sampled check refuses as unstable.
#include <algorithm>
#include <complex>

#include <gtest/gtest.h>

#include "core/design/hInfLeadDesign.h"
#include "core/design/pdDesign.h"
#include "core/design/robustPidDesign.h"
#include "core/design/sampledLoop.h"
#include "core/lti/discretisation.h"
#include "core/lti/nyquist.h"

namespace rigbench {
namespace {

constexpr double kI = 0.71;  // kg m^2, the joint (resources/rig.toml)
constexpr double kT = 1e-3;  // s, 1 kHz

// G(z) = T^2 (z + 1) / (2 I (z - 1)^2), the joint through a zero-order hold (sampledLoop.h).
lti::TransferFunction heldJoint() {
  const double g = kT * kT / (2.0 * kI);
  return lti::TransferFunction::discrete({g, g}, {1.0, -2.0, 1.0}, kT);
}

int outsideUnitCircle(const std::vector<std::complex<double>>& poles) {
  return static_cast<int>(std::count_if(poles.begin(), poles.end(),
                                        [](std::complex<double> z) { return std::abs(z) > 1.0; }));
}

struct Case {
  const char* name;
  lti::TransferFunction controllerZ;
  lti::TransferFunction designLoop;
  int boundaryPoles;  // open-loop poles on |z| = 1
};

std::vector<Case> cases() {
  const PdGains pd{632.0, 35.7};
  const PidGains pid;  // the thesis gains
  const HInfLeadDesign hinf = designHInfLead(HInfLeadSpec{15.0}, kI);
  std::vector<Case> out;
  out.push_back({"PD", pdDiscreteEquivalent(pd, kI, kT), pdLoop(pd, kI, kI), 2});
  for (double estimate : {0.71, 0.36, 0.2, 0.07}) {
    out.push_back(
        {"robust PID", pidDiscreteEquivalent(pid, estimate, kT), pidLoop(pid, estimate, kI), 3});
  }
  out.push_back(
      {"H-inf lead", lti::tustin(hinf.controller, kT), hinf.controller * jointPlant(kI), 2});
  return out;
}

TEST(SampledLoopNyquist, TheVerdictCountsTheClosedLoopPolesOutsideTheUnitCircle) {
  for (const Case& c : cases()) {
    const SampledLoopCheck check = checkSampledLoop(c.controllerZ, c.designLoop, kI);
    const lti::NyquistVerdict v = lti::nyquistStability(c.controllerZ * heldJoint());
    SCOPED_TRACE(std::string(c.name) + ": " + v.explanation + " / " + check.reason);
    EXPECT_EQ(v.imaginaryAxisPoles, c.boundaryPoles);
    EXPECT_EQ(v.openLoopUnstablePoles, 0);
    EXPECT_GE(v.encirclements, 0);
    EXPECT_EQ(v.closedLoopUnstablePoles, outsideUnitCircle(check.closedLoopPoles));
    EXPECT_EQ(v.closedLoopStable, check.stable);
  }
}

TEST(SampledLoopNyquist, ThePidAtInertiaEstimate007IsUnstableWithTwoPolesOutside) {
  // The sampled check's refusal (|z| = 1.00009, a complex pair): N = 2 encirclements, Z = 2.
  const PidGains pid;
  const lti::TransferFunction c = pidDiscreteEquivalent(pid, 0.07, kT);
  const SampledLoopCheck check = checkSampledLoop(c, pidLoop(pid, 0.07, kI), kI);
  ASSERT_FALSE(check.stable) << check.reason;
  ASSERT_EQ(outsideUnitCircle(check.closedLoopPoles), 2) << check.reason;
  const lti::NyquistVerdict v = lti::nyquistStability(c * heldJoint());
  EXPECT_EQ(v.encirclements, 2) << v.explanation;
  EXPECT_EQ(v.closedLoopUnstablePoles, 2) << v.explanation;
  EXPECT_FALSE(v.closedLoopStable) << v.explanation;
}

}  // namespace
}  // namespace rigbench
