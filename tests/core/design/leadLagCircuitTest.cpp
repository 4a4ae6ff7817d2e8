#include <cmath>

#include <gtest/gtest.h>

#include "core/design/leadLagCircuit.h"

namespace rigbench {
namespace {

constexpr double kPi = 3.141592653589793;

TEST(LeadLagCircuit, ComponentValuesGiveTheTimeConstantsOfEquation2_18) {
  const LeadLagTimeConstants t = leadLagTimeConstants(LeadLagCircuit{});
  EXPECT_NEAR(t.gain, 7.5, 0.03);  // 6.84 * 1.1 = 7.524, printed 7.5
  EXPECT_NEAR(t.leadZero, 0.008, 0.0002);
  EXPECT_NEAR(t.lagZero, 0.027, 0.0005);
  EXPECT_NEAR(t.leadPole, 0.0008, 0.00002);
  EXPECT_NEAR(t.lagPole, 0.3, 1e-12);
}

// oracle-values.md, "Actuator blocks", computed for the printed C(s) of eq. 2.18.
TEST(LeadLagCircuit, PrintedCompensatorMatchesOracleGainAndPhase) {
  using lti::Polynomial;
  const lti::TransferFunction printed(
      (Polynomial({1.0, 0.008}) * Polynomial({1.0, 0.027})).scaled(7.5),
      Polynomial({1.0, 0.0008}) * Polynomial({1.0, 0.3}));
  const double hz[] = {1, 5, 10, 20, 50, 100};
  const double mag[] = {3.56955, 1.0696, 0.874624, 0.992484, 1.78291, 3.09622};
  const double phaseDeg[] = {-49.8354, -30.9697, -3.6719, 24.5086, 48.0794, 48.9922};
  for (int k = 0; k < 6; ++k) {
    const std::complex<double> c = printed.frequencyResponse(2.0 * kPi * hz[k]);
    EXPECT_NEAR(std::abs(c), mag[k], mag[k] * 1e-5) << hz[k] << " Hz";
    EXPECT_NEAR(std::arg(c) * 180.0 / kPi, phaseDeg[k], 1e-3) << hz[k] << " Hz";
  }
  EXPECT_NEAR(printed.dcGain(), 7.5, 1e-12);
}

TEST(LeadLagCircuit, CircuitCompensatorIsWithinComponentRoundingOfThePrintedOne) {
  const lti::TransferFunction c = leadLagCompensator(LeadLagCircuit{});
  EXPECT_NEAR(std::abs(c.frequencyResponse(2.0 * kPi * 10.0)), 0.874624, 0.874624 * 0.05);
}

TEST(LeadLagCircuit, RejectsANonPositiveComponentNamingIt) {
  LeadLagCircuit bad;
  bad.c2 = 0.0;
  std::string error;
  EXPECT_FALSE(bad.isValid(&error));
  EXPECT_NE(error.find("LeadLagCircuit.c2 = 0"), std::string::npos) << error;
  EXPECT_THROW(leadLagCompensator(bad), std::invalid_argument);
}

}  // namespace
}  // namespace rigbench
