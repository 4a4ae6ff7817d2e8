// Targets X3 and X4: margins, bandwidths, peaks and |S(jw)| of the thesis loops against the
// independent values of oracle-values.md (GNU Octave control 3.4), 1e-6 relative.

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "core/lti/discretisation.h"
#include "core/lti/frequencyAnalysis.h"

#include "jointLoops.h"

namespace rigbench::lti {
namespace {

using testing::hInfLoop;
using testing::pdLoop;
using testing::pidLoop;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRel = 1e-6;

// Expected values of one row of the oracle's margins table.
struct Expected {
  const char* name;
  TransferFunction loop;
  double gainMargin;  // inf if none
  double gainMarginDb;
  double phaseCrossover;  // NaN if none
  double phaseMarginDeg;
  double gainCrossover;
  double closedLoopBandwidth;
  double sensitivityBandwidth;
  double ms;
  double msFrequency;  // inf when approached as w -> inf
  double mt;
  double mtFrequency;
  double frequencyTolerance;  // the oracle gives peak frequencies to fewer digits
};

std::vector<Expected> oracle() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return {
      {"PD", pdLoop(), kInf, kInf, nan, 65.68235916, 39.17581409, 51.83756527, 25.24414316, 1.0,
       kInf, 1.27022931, 19.7409, 1e-4},
      {"PID", pidLoop(), 0.1111638827, -19.080726, 3.627920026, 71.25501213, 19.1947394, 24.496283,
       12.32485217, 1.0, kInf, 1.28570923, 7.25307, 1e-5},
      {"PID iHat 0.2", pidLoop(0.2), 0.3946317836, -8.076159, nan, 34.28036525, 6.353237176,
       9.956412151, 3.71811618, 1.805417332, 5.5999, 2.361498142, 4.99916, 1e-4},
      {"PID iHat 0.36", pidLoop(0.36), 0.2192398798, -13.181609, nan, 54.86074843, 10.21293364,
       14.74019988, 5.447365646, 1.085551604, 10.0027, 1.609962624, 5.98139, 1e-4},
      {"H-inf", hInfLoop(), kInf, kInf, nan, 53.13010235, 15.0, 24.63701529, 9.132599763,
       1.299038106, 25.98076211, 1.299038106, 8.660254, 1e-6},
  };
}

void expectRelative(double actual, double expected, double rel, const std::string& what) {
  if (std::isinf(expected)) {
    EXPECT_EQ(actual, expected) << what;
  } else {
    EXPECT_NEAR(actual, expected, rel * std::abs(expected)) << what;
  }
}

TEST(Margins, MatchTheOracleForTheFiveThesisLoops) {
  for (const auto& e : oracle()) {
    const Margins m = margins(e.loop);
    const std::string name = e.name;
    expectRelative(m.gainMargin, e.gainMargin, kRel, name + " gain margin");
    // The dB figures are given to 6 decimals.
    if (std::isinf(e.gainMarginDb)) {
      EXPECT_EQ(m.gainMarginDb, kInf) << name;
      EXPECT_TRUE(std::isnan(m.phaseCrossoverRadPerS)) << name;
      EXPECT_TRUE(m.allGainMargins.empty()) << name;
    } else {
      EXPECT_NEAR(m.gainMarginDb, e.gainMarginDb, 1e-6) << name;
      EXPECT_TRUE(m.gainMarginIsLower) << name << ": a PID loop has a lower gain margin";
    }
    if (!std::isnan(e.phaseCrossover)) {
      expectRelative(m.phaseCrossoverRadPerS, e.phaseCrossover, kRel, name + " phase crossover");
    }
    expectRelative(m.phaseMarginDeg, e.phaseMarginDeg, kRel, name + " phase margin");
    expectRelative(m.gainCrossoverRadPerS, e.gainCrossover, kRel, name + " gain crossover");
  }
}

TEST(Margins, PidLowerGainMarginIsTheCriticalInertiaRatio) {
  // Routh: s^3 + g (Kd s^2 + Kp s + Ki) is stable iff g > Ki / (Kd Kp); g = iHat / I.
  const Margins m = margins(pidLoop());
  ASSERT_EQ(m.allGainMargins.size(), 1u);
  EXPECT_NEAR(m.gainMargin, 248.1 / (18.85 * 118.4), 1e-12);
  EXPECT_NEAR(0.71 * m.gainMargin, 0.0789, 5e-5);  // "stable down to iHat = 0.0789"
}

TEST(Margins, HInfPhaseMarginIsAtanThreeMinusAtanThird) {
  const Margins m = margins(hInfLoop());
  const double pi = std::acos(-1.0);
  EXPECT_NEAR(m.phaseMarginDeg, (std::atan(3.0) - std::atan(1.0 / 3.0)) * 180.0 / pi, 1e-9);
  EXPECT_NEAR(m.gainCrossoverRadPerS, 15.0, 1e-9);
}

TEST(Margins, UpperGainMarginOfAThirdOrderLagIsEight) {
  // L = k/(s+1)^3 crosses -180 deg at w = sqrt(3) with |L| = k/8.
  const TransferFunction loop = TransferFunction::fromZPK({}, {-1.0, -1.0, -1.0}, 2.0);
  const Margins m = margins(loop);
  EXPECT_NEAR(m.gainMargin, 4.0, 1e-10);
  EXPECT_FALSE(m.gainMarginIsLower);
  EXPECT_NEAR(m.phaseCrossoverRadPerS, std::sqrt(3.0), 1e-10);
}

TEST(Margins, DiscreteIntegratorHasItsGainMarginAtTheNyquistFrequency) {
  // L = k/(z - 1): closed-loop pole 1 - k, stable for 0 < k < 2; L(-1) = -k/2 at w = pi/Ts.
  const double ts = 0.01;
  const Margins m = margins(TransferFunction::discrete({0.5}, {-1.0, 1.0}, ts));
  EXPECT_NEAR(m.gainMargin, 4.0, 1e-12);
  EXPECT_FALSE(m.gainMarginIsLower);
  EXPECT_NEAR(m.phaseCrossoverRadPerS, std::acos(-1.0) / ts, 1e-9);
  // |L| = 1 where |z - 1| = 2 sin(wT/2) = 0.5; the phase there is -90 deg - wT/2.
  const double wc = 2.0 * std::asin(0.25) / ts;
  EXPECT_NEAR(m.gainCrossoverRadPerS, wc, 1e-9 * wc);
  EXPECT_NEAR(m.phaseMarginDeg, 90.0 - wc * ts / 2.0 * 180.0 / std::acos(-1.0), 1e-9);
}

TEST(Margins, PhaseMarginIsInfiniteWhenTheGainNeverCrossesOne) {
  const Margins m = margins(TransferFunction({0.5}, {1.0, 1.0}));
  EXPECT_EQ(m.phaseMarginDeg, kInf);
  EXPECT_TRUE(std::isnan(m.gainCrossoverRadPerS));
}

TEST(Margins, DiscretisedHInfLoopKeepsItsMarginsAtLowFrequency) {
  // The Tustin controller with the exact ZOH plant: crossover moves little at 1 kHz, and the
  // phase drops by about half a sample of delay (wc Ts / 2 = 0.43 deg).
  const TransferFunction loop =
      tustin(testing::hInfController(), 1e-3) *
      TransferFunction::discrete({1e-6 / (2 * 0.71), 1e-6 / (2 * 0.71)}, {1.0, -2.0, 1.0}, 1e-3);
  const Margins m = margins(loop);
  EXPECT_NEAR(m.gainCrossoverRadPerS, 15.0, 0.05);
  EXPECT_NEAR(m.phaseMarginDeg, 53.13010235 - 15.0 * 1e-3 / 2.0 * 180.0 / std::acos(-1.0), 0.05);
}

TEST(UnwrappedPhase, DoubleIntegratorStartsAtMinus180Degrees) {
  const TransferFunction g({1.0}, {0.0, 0.0, 0.71});
  EXPECT_NEAR(unwrappedPhaseDeg(g, 1e-3), -180.0, 1e-12);
  EXPECT_NEAR(unwrappedPhaseDeg(g, 1e3), -180.0, 1e-12);
  // PID loop: -270 deg at low frequency (three integrators), rising through -180.
  EXPECT_NEAR(unwrappedPhaseDeg(pidLoop(), 1e-4), -270.0, 1e-2);
  EXPECT_NEAR(unwrappedPhaseDeg(pidLoop(), 3.627920026), -180.0, 1e-6);
}

TEST(UnwrappedPhase, IsContinuousForRightHalfPlaneAndDiscreteRoots) {
  const TransferFunction rhp =
      TransferFunction::fromZPK({{1.0, 2.0}, {1.0, -2.0}}, {-1.0, -3.0}, 1.0);
  const TransferFunction dz =
      TransferFunction::fromZPK({{0.0, 0.5}, {0.0, -0.5}}, {0.9, 0.2}, 1.0, Domain::Discrete, 1e-3);
  for (const TransferFunction* tf : {&rhp, &dz}) {
    double previous = unwrappedPhaseDeg(*tf, 1e-2);
    for (double w = 1e-2; w < 3000.0; w *= 1.01) {
      const double phase = unwrappedPhaseDeg(*tf, w);
      EXPECT_LT(std::abs(phase - previous), 10.0) << "at w = " << w;
      const double wrapped = std::remainder(
          phase - std::arg(tf->frequencyResponse(w)) * 180.0 / std::acos(-1.0), 360.0);
      EXPECT_NEAR(wrapped, 0.0, 1e-9) << "phase agrees with arg H mod 360 at w = " << w;
      previous = phase;
    }
  }
}

TEST(Bandwidths, MatchTheOracleForTheFiveThesisLoops) {
  for (const auto& e : oracle()) {
    expectRelative(closedLoopBandwidth(e.loop), e.closedLoopBandwidth, kRel,
                   std::string(e.name) + " -3 dB closed-loop bandwidth");
    expectRelative(sensitivityBandwidth(e.loop), e.sensitivityBandwidth, kRel,
                   std::string(e.name) + " |S| -3 dB frequency");
  }
}

TEST(Bandwidths, FirstOrderClosedLoopHasItsPoleAsBandwidth) {
  // L = a/s: T = a/(s + a), S = s/(s + a); both -3 dB points are at w = a.
  const TransferFunction loop({7.0}, {0.0, 1.0});
  EXPECT_NEAR(closedLoopBandwidth(loop), 7.0, 1e-12);
  EXPECT_NEAR(sensitivityBandwidth(loop), 7.0, 1e-12);
}

TEST(Peaks, MatchTheOracleForTheFiveThesisLoops) {
  for (const auto& e : oracle()) {
    const Peak ms = sensitivityPeak(e.loop);
    const Peak mt = complementaryPeak(e.loop);
    const std::string name = e.name;
    expectRelative(ms.value, e.ms, kRel, name + " Ms");
    expectRelative(ms.frequencyRadPerS, e.msFrequency, e.frequencyTolerance,
                   name + " Ms frequency");
    expectRelative(mt.value, e.mt, kRel, name + " Mt");
    expectRelative(mt.frequencyRadPerS, e.mtFrequency, e.frequencyTolerance,
                   name + " Mt frequency");
  }
}

TEST(Peaks, HInfPeaksHaveTheirClosedForms) {
  const Peak ms = sensitivityPeak(hInfLoop());
  const Peak mt = complementaryPeak(hInfLoop());
  EXPECT_NEAR(ms.value, 3.0 * std::sqrt(3.0) / 4.0, 1e-12);
  EXPECT_NEAR(mt.value, 3.0 * std::sqrt(3.0) / 4.0, 1e-12);
  EXPECT_NEAR(ms.frequencyRadPerS, 15.0 * std::sqrt(3.0), 1e-5);
  EXPECT_NEAR(mt.frequencyRadPerS, 15.0 / std::sqrt(3.0), 1e-5);
}

TEST(Sensitivity, MagnitudesMatchTheOracleTable) {
  struct Row {
    const char* name;
    TransferFunction loop;
    double s[4];
  };
  const Row rows[] = {
      {"PD", pdLoop(), {1.582278273e-05, 0.001582255723, 0.1560837542, 0.9974878779}},
      {"PID", pidLoop(), {4.029105867e-06, 0.003882556258, 0.6070874903, 0.9941030917}},
      {"PID iHat 0.2", pidLoop(0.2), {1.430333284e-05, 0.01384501417, 1.233904205, 1.001929196}},
      {"PID iHat 0.36", pidLoop(0.36), {7.946293612e-06, 0.007670417758, 1.085551572, 1.001432924}},
      {"H-inf", hInfLoop(), {0.0001333247741, 0.01324820567, 0.7867820184, 1.060590097}},
  };
  const double w[4] = {0.1, 1.0, 10.0, 100.0};
  for (const auto& row : rows) {
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(std::abs(sensitivity(row.loop, w[i])), row.s[i], kRel * row.s[i])
          << row.name << " at w = " << w[i];
      // S + T = 1 everywhere.
      const auto sum = sensitivity(row.loop, w[i]) + complementary(row.loop, w[i]);
      EXPECT_NEAR(std::abs(sum - 1.0), 0.0, 1e-12);
    }
  }
}

TEST(FrequencyGrid, BadGridIsRejectedWithItsNumbers) {
  FrequencyGrid grid;
  grid.minRadPerS = -1.0;
  try {
    static_cast<void>(margins(pdLoop(), grid));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("minRadPerS (-1)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigbench::lti
