#include <gtest/gtest.h>

#include "core/design/hInfLeadDesign.h"
#include "core/design/impedance.h"
#include "core/design/pdDesign.h"
#include "core/design/robustPidDesign.h"

namespace rigbench {
namespace {

TEST(Impedance, LeadDesignDampingAndStaticComplianceMatchX6) {
  const double wa = 15.0, inertia = 0.71;
  const auto c = designHInfLead(HInfLeadSpec{wa}, inertia).controller * jointPlant(inertia);
  const auto y = disturbanceAdmittance(c, jointPlant(inertia));
  const SecondOrderApproximation approx = lowOrderApproximation(y.denominator());
  EXPECT_NEAR(approx.zeta, 0.866025403784, 1e-9);
  EXPECT_NEAR(approx.omegaNRadPerS, 8.660254038, 1e-8);
  EXPECT_NEAR(staticCompliance(c, jointPlant(inertia)), 0.018779342723, 1e-11);
  // Full denominator is (s + wa)^3 / (3 wa) (times I): a triple pole at -wa.
  for (const auto& p : y.poles()) EXPECT_NEAR(std::abs(p + wa), 0.0, 1e-3) << p;
}

TEST(Impedance, PdAdmittanceIsTheClosedFormOfSection5_4) {
  const double inertia = 0.71, kp = 632.0, kd = 35.7;
  const auto y =
      disturbanceAdmittance(pdLoop(PdGains{kp, kd}, inertia, inertia), jointPlant(inertia));
  for (double w : {0.5, 5.0, 50.0}) {
    const std::complex<double> s(0.0, w);
    const std::complex<double> expected = (1.0 / inertia) * s / (s * s + kd * s + kp);
    EXPECT_NEAR(std::abs(y.frequencyResponse(w) - expected), 0.0, 1e-12 * std::abs(expected));
  }
  EXPECT_NEAR(staticCompliance(pdLoop(PdGains{kp, kd}, inertia, inertia), jointPlant(inertia)),
              1.0 / (inertia * kp), 1e-15);
}

TEST(Impedance, PidIsInfinitelyStiffAtDc) {
  const double inertia = 0.71;
  const auto c = pidLoop(PidGains{118.4, 18.85, 248.1}, inertia, inertia);
  EXPECT_DOUBLE_EQ(staticCompliance(c, jointPlant(inertia)), 0.0);
  const auto y = disturbanceAdmittance(c, jointPlant(inertia));
  const std::complex<double> s(0.0, 2.0);
  const std::complex<double> expected =
      (1.0 / inertia) * s * s / (s * s * s + 18.85 * s * s + 118.4 * s + 248.1);
  EXPECT_NEAR(std::abs(y.frequencyResponse(2.0) - expected), 0.0, 1e-12);
}

}  // namespace
}  // namespace rigbench
