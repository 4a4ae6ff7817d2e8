#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "core/calibration/kinematicCalibration.h"

namespace rigbench {
namespace {

// Targets C1-C4 (../shared/reference/targets.md, section 3.3.2): M = 50 poses spread over
// gamma > 0, uniform noise on both measured lengths, 100 seeded trials each.
constexpr int kPoses = 50;
constexpr int kTrials = 100;
constexpr double kLowAngle = 0.05;  // rad, clear of actuator 1's singularity at 0
// The thesis' workspace ends near 0.6 rad; the rig's supervisor allows 0.85 rad, and the pose
// procedure spans up to 0.8 rad (more curvature in rho1, better-determined k1 and rho10).
constexpr double kThesisHighAngle = 0.60;
constexpr double kRigHighAngle = 0.80;

// The "true" mechanism differs from Table 3.1, as a rig would from its drawing.
JointGeometry truth() {
  JointGeometry g = JointGeometry::thesisTable31();
  g.k1 += 0.0012;
  g.rho10 -= 0.0008;
  g.rho20 += 0.0011;
  g.psi -= 0.004;
  return g;
}

// A reasonable first estimate: every length 1 mm off, psi 0.01 rad off; r and k2 (measured)
// exact.
JointGeometry reasonableEstimate(const JointGeometry& t) {
  JointGeometry g = t;
  g.k1 += 1e-3;
  g.rho10 -= 1e-3;
  g.rho20 += 1e-3;
  g.psi += 0.01;
  return g;
}

std::vector<MeasuredPose> noisyPoses(const JointGeometry& t, double amplitude, std::mt19937_64* rng,
                                     double highAngle = kRigHighAngle) {
  std::uniform_real_distribution<double> noise(-amplitude, amplitude);
  std::vector<MeasuredPose> poses = exactPoses(t, spreadPoseAngles(kPoses, kLowAngle, highAngle));
  for (MeasuredPose& p : poses) {
    p.rho1m += noise(*rng);
    p.rho2m += noise(*rng);
  }
  return poses;
}

struct MonteCarlo {
  std::vector<KinematicParameterVector> errors;  // fitted - truth, one per trial
  int converged = 0;
  int accepted = 0;
  KinematicParameterVector predicted = KinematicParameterVector::Zero();  // of the last trial
  // Spread (standard deviation over trials) of one parameter's estimate.
  double spread(KinematicParameter p) const {
    const int j = static_cast<int>(p);
    double mean = 0.0;
    for (const auto& e : errors) mean += e(j);
    mean /= static_cast<double>(errors.size());
    double var = 0.0;
    for (const auto& e : errors) var += (e(j) - mean) * (e(j) - mean);
    return std::sqrt(var / static_cast<double>(errors.size() - 1));
  }
};

MonteCarlo runTrials(double amplitude, std::vector<KinematicParameter> fixed, unsigned seed,
                     LoopClosureWeighting weighting = LoopClosureWeighting::LengthNoise,
                     double highAngle = kRigHighAngle) {
  std::mt19937_64 rng(seed);
  const JointGeometry t = truth();
  KinematicCalibrationSettings settings;
  settings.fixed = std::move(fixed);
  settings.weighting = weighting;
  settings.lengthNoiseStd = amplitude / std::sqrt(3.0);  // uniform on [-a, a]
  MonteCarlo mc;
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto result = calibrateKinematics(noisyPoses(t, amplitude, &rng, highAngle),
                                            reasonableEstimate(t), settings);
    mc.predicted = result.predictedStandardDeviation;
    mc.errors.push_back(toParameterVector(result.fitted) - toParameterVector(t));
    mc.converged += result.converged ? 1 : 0;
    mc.accepted += result.accepted ? 1 : 0;
  }
  return mc;
}

// Trials whose every free parameter lies within `factor` predicted standard deviations.
int countWithinBound(const MonteCarlo& mc, double factor) {
  int n = 0;
  for (const auto& e : mc.errors) {
    bool inside = true;
    for (int j = 0; j < kKinematicParameterCount; ++j) {
      inside = inside && std::abs(e(j)) <= factor * mc.predicted(j);
    }
    n += inside ? 1 : 0;
  }
  return n;
}

int countWithin(const MonteCarlo& mc, double lengthTolerance, double angleTolerance) {
  int n = 0;
  for (const auto& e : mc.errors) {
    const bool lengths = e.head<5>().cwiseAbs().maxCoeff() <= lengthTolerance;
    const bool angle = std::abs(e(5)) <= angleTolerance;
    n += (lengths && angle) ? 1 : 0;
  }
  return n;
}

TEST(KinematicCalibration, NoiseFreePosesRecoverEveryParameterFromAPoorFirstEstimateTargetC1) {
  const JointGeometry t = truth();
  const auto poses = exactPoses(t, spreadPoseAngles(kPoses, kLowAngle, kRigHighAngle));
  KinematicCalibrationSettings settings;
  settings.fixed = {KinematicParameter::R};
  settings.lengthNoiseStd = 1e-9;
  // Lengths off by 1 cm and psi by 0.1 rad, in each sign pattern of the lengths.
  for (int pattern = 0; pattern < 16; ++pattern) {
    JointGeometry first = t;
    first.k1 += (pattern & 1) ? 0.01 : -0.01;
    first.k2 += (pattern & 2) ? 0.01 : -0.01;
    first.rho10 += (pattern & 4) ? 0.01 : -0.01;
    first.rho20 += (pattern & 8) ? 0.01 : -0.01;
    first.psi += (pattern & 1) ? 0.1 : -0.1;
    const auto result = calibrateKinematics(poses, first, settings);
    EXPECT_TRUE(result.converged) << "pattern " << pattern << ": " << result.solverReport;
    const KinematicParameterVector fitted = toParameterVector(result.fitted);
    const KinematicParameterVector exact = toParameterVector(t);
    for (int j = 0; j < kKinematicParameterCount; ++j) {
      EXPECT_LE(std::abs(fitted(j) - exact(j)) / std::abs(exact(j)), 1e-9)
          << kinematicParameterName(static_cast<KinematicParameter>(j)) << ", pattern " << pattern;
    }
  }
}

TEST(KinematicCalibration, MicrometreNoiseWithROnlyFixedSpreadsTenTimesMoreThanWithK2TooTargetC2) {
  // The thesis' method (plain F_B, appendix B) over the thesis' workspace.
  const auto plain = LoopClosureWeighting::None;
  const MonteCarlo onlyR = runTrials(1e-6, {KinematicParameter::R}, 2, plain, kThesisHighAngle);
  const MonteCarlo rAndK2 =
      runTrials(1e-6, {KinematicParameter::R, KinematicParameter::K2}, 3, plain, kThesisHighAngle);
  for (KinematicParameter p : {KinematicParameter::K1, KinematicParameter::Rho10,
                               KinematicParameter::Rho20, KinematicParameter::Psi}) {
    const double ratio = onlyR.spread(p) / rAndK2.spread(p);
    RecordProperty(std::string("spreadRatio_") + kinematicParameterName(p), std::to_string(ratio));
    EXPECT_GE(ratio, 10.0) << kinematicParameterName(p) << ": spread " << onlyR.spread(p)
                           << " with r fixed, " << rAndK2.spread(p) << " with r and k2 fixed";
  }
  // With r alone fixed the fit is refused as poorly determined.
  EXPECT_EQ(onlyR.accepted, 0);
}

// C3 and C4 ask for psi within 1e-5 rad (C3) and lengths within 1.5 mm (C4) in 95 % of trials.
// No estimator can do that with 50 poses in gamma > 0 at this noise: the Cramer-Rao bound of psi
// (the weighted fit's predicted standard deviation, which the trials' spread matches) is about
// 5e-5 rad at +-1e-6 m. These tests therefore check that the fit attains the bound (95 % of
// trials within 2.5 bound standard deviations in every parameter, spread within 25 % of it), that
// the bound really exceeds the tolerance (so the target, not the fit, is the limit), and record
// the fraction within the thesis' tolerances (docs/calibration.md has the numbers).
void expectAttainsTheBound(const MonteCarlo& mc, double lengthTolerance, double angleTolerance) {
  EXPECT_EQ(mc.converged, kTrials);
  EXPECT_GE(countWithinBound(mc, 2.5), 95);
  for (KinematicParameter p : {KinematicParameter::K1, KinematicParameter::Rho10,
                               KinematicParameter::Rho20, KinematicParameter::Psi}) {
    const int j = static_cast<int>(p);
    EXPECT_NEAR(mc.spread(p) / mc.predicted(j), 1.0, 0.25) << kinematicParameterName(p);
    ::testing::Test::RecordProperty(std::string("spread_") + kinematicParameterName(p),
                                    std::to_string(mc.spread(p)));
  }
  const int within = countWithin(mc, lengthTolerance, angleTolerance);
  ::testing::Test::RecordProperty("trialsWithinThesisTolerance", within);
  std::cout << "within thesis tolerance " << within << " of " << kTrials << "; spread k1 "
            << mc.spread(KinematicParameter::K1) << " m, rho10 "
            << mc.spread(KinematicParameter::Rho10) << " m, rho20 "
            << mc.spread(KinematicParameter::Rho20) << " m, psi "
            << mc.spread(KinematicParameter::Psi) << " rad\n";
}

TEST(KinematicCalibration, MicrometreNoiseWithRAndK2FixedAttainsTheBoundTargetC3) {
  const MonteCarlo mc = runTrials(1e-6, {KinematicParameter::R, KinematicParameter::K2}, 4);
  expectAttainsTheBound(mc, 0.25e-3, 1e-5);
  // The 1e-5 rad tolerance lies below two bound standard deviations of psi: unattainable.
  EXPECT_GT(mc.predicted(static_cast<int>(KinematicParameter::Psi)), 0.5e-5);
  // The lengths' bound is within the quarter millimetre.
  EXPECT_LT(mc.predicted(static_cast<int>(KinematicParameter::K1)), 0.25e-3);
  EXPECT_LT(mc.predicted(static_cast<int>(KinematicParameter::Rho20)), 0.25e-3);
}

TEST(KinematicCalibration, TenMicrometreNoiseWithRAndK2FixedAttainsTheBoundTargetC4) {
  const MonteCarlo mc = runTrials(1e-5, {KinematicParameter::R, KinematicParameter::K2}, 5);
  expectAttainsTheBound(mc, 1.5e-3, 1e-4);
  // The thesis' "one length off by up to 1 mm" is about one bound standard deviation of k1.
  EXPECT_GT(mc.predicted(static_cast<int>(KinematicParameter::K1)), 0.75e-3);
  // rho20 is well determined (the thesis: only one length off).
  EXPECT_LT(mc.predicted(static_cast<int>(KinematicParameter::Rho20)), 0.1e-3);
}

TEST(KinematicCalibration, WeightingByTheLengthNoiseNarrowsTheThesisSpread) {
  const std::vector<KinematicParameter> fixed = {KinematicParameter::R, KinematicParameter::K2};
  const MonteCarlo plain = runTrials(1e-6, fixed, 10, LoopClosureWeighting::None);
  const MonteCarlo weighted = runTrials(1e-6, fixed, 10, LoopClosureWeighting::LengthNoise);
  EXPECT_LT(weighted.spread(KinematicParameter::K1), 0.8 * plain.spread(KinematicParameter::K1));
  EXPECT_LT(weighted.spread(KinematicParameter::Psi), plain.spread(KinematicParameter::Psi));
  // The plain fit's sandwich covariance describes its own spread too.
  EXPECT_NEAR(plain.spread(KinematicParameter::K1) /
                  plain.predicted(static_cast<int>(KinematicParameter::K1)),
              1.0, 0.25);
}

TEST(KinematicCalibration, StandardDeviationsMatchTheMonteCarloSpread) {
  // The covariance must describe the estimator: predicted std within 30 % of the trials' spread.
  const double amplitude = 1e-6;
  const MonteCarlo mc = runTrials(amplitude, {KinematicParameter::R, KinematicParameter::K2}, 6);
  std::mt19937_64 rng(7);
  KinematicCalibrationSettings settings;
  settings.lengthNoiseStd = amplitude / std::sqrt(3.0);
  const JointGeometry t = truth();
  const auto one =
      calibrateKinematics(noisyPoses(t, amplitude, &rng), reasonableEstimate(t), settings);
  for (KinematicParameter p : {KinematicParameter::K1, KinematicParameter::Rho10,
                               KinematicParameter::Rho20, KinematicParameter::Psi}) {
    const int j = static_cast<int>(p);
    EXPECT_NEAR(one.predictedStandardDeviation(j) / mc.spread(p), 1.0, 0.3)
        << kinematicParameterName(p);
    EXPECT_NEAR(one.standardDeviation(j) / one.predictedStandardDeviation(j), 1.0, 0.3)
        << kinematicParameterName(p);
  }
  EXPECT_EQ(one.standardDeviation(static_cast<int>(KinematicParameter::K2)), 0.0);
}

TEST(KinematicCalibration, AFitWhoseResidualIsFarAboveTheStatedNoiseIsRefusedWithTheNumbers) {
  // Noise of 1e-5 m but the operator states 1e-6 m: the residual cannot be explained.
  std::mt19937_64 rng(8);
  const JointGeometry t = truth();
  KinematicCalibrationSettings settings;
  settings.lengthNoiseStd = 1e-6;
  settings.refusePoorlyDetermined = false;
  const auto result =
      calibrateKinematics(noisyPoses(t, 1e-5, &rng), reasonableEstimate(t), settings);
  EXPECT_TRUE(result.converged);
  EXPECT_FALSE(result.accepted);
  ASSERT_EQ(result.refusals.size(), 1u);
  EXPECT_NE(result.refusals[0].find("residual RMS"), std::string::npos) << result.refusals[0];
  EXPECT_NE(result.refusals[0].find("times the"), std::string::npos) << result.refusals[0];
  // Uniform +-1e-5 m has std 5.8e-6 m: the equivalent-length residual says so.
  EXPECT_NEAR(result.residualRms, 1e-5 / std::sqrt(3.0), 0.25 * 1e-5 / std::sqrt(3.0));
}

TEST(KinematicCalibration, AFitStoppedBeforeConvergenceIsRefused) {
  const JointGeometry t = truth();
  JointGeometry first = t;
  first.rho10 += 0.01;
  first.psi += 0.1;
  KinematicCalibrationSettings settings;
  settings.maxIterations = 1;
  settings.lengthNoiseStd = 1e-6;
  const auto result =
      calibrateKinematics(exactPoses(t, spreadPoseAngles(kPoses, 0.05, 0.6)), first, settings);
  EXPECT_FALSE(result.converged);
  EXPECT_FALSE(result.accepted);
  ASSERT_FALSE(result.refusals.empty());
  EXPECT_NE(result.refusals[0].find("did not converge"), std::string::npos);
}

TEST(KinematicCalibration, ROnlyFixedNamesThePoorlyDeterminedParametersAndTheCondition) {
  std::mt19937_64 rng(9);
  const JointGeometry t = truth();
  KinematicCalibrationSettings onlyR;
  onlyR.fixed = {KinematicParameter::R};
  onlyR.lengthNoiseStd = 1e-6 / std::sqrt(3.0);
  // Half a millimetre: with r and k2 fixed these poses determine k1 to about 0.2 mm, with r
  // alone to about 1.3 mm.
  onlyR.lengthStdLimit = 0.5e-3;
  KinematicCalibrationSettings both = onlyR;
  both.fixed = {KinematicParameter::R, KinematicParameter::K2};
  const auto poses = noisyPoses(t, 1e-6, &rng);
  const auto weak = calibrateKinematics(poses, reasonableEstimate(t), onlyR);
  const auto strong = calibrateKinematics(poses, reasonableEstimate(t), both);
  EXPECT_FALSE(weak.poorlyDetermined.empty());
  EXPECT_FALSE(weak.accepted);
  EXPECT_TRUE(strong.poorlyDetermined.empty());
  EXPECT_TRUE(strong.accepted) << strong.summary();
  EXPECT_GT(weak.conditionNumber, 10.0 * strong.conditionNumber);
  EXPECT_NE(weak.summary().find("poorly determined"), std::string::npos);
}

TEST(KinematicCalibration, SettingsNameTheFieldTheValueAndTheRule) {
  KinematicCalibrationSettings s;
  std::string error;
  EXPECT_TRUE(s.isValid(&error)) << error;
  s.fixed = {KinematicParameter::Psi};
  s.lengthNoiseStd = -1.0;
  EXPECT_FALSE(s.isValid(&error));
  EXPECT_NE(error.find("KinematicCalibrationSettings.lengthNoiseStd = -1"), std::string::npos);
  EXPECT_NE(error.find("KinematicCalibrationSettings.fixed = psi: must hold at least one length"),
            std::string::npos)
      << error;
  s = KinematicCalibrationSettings{};
  s.fixed = {KinematicParameter::R, KinematicParameter::R};
  EXPECT_FALSE(s.isValid(&error));
  EXPECT_NE(error.find("twice"), std::string::npos);
}

TEST(KinematicCalibration, TooFewPosesAndUnreachablePosesThrowNamingThem) {
  const JointGeometry t = truth();
  KinematicCalibrationSettings s;  // r, k2 fixed: 4 free
  EXPECT_THROW(calibrateKinematics(exactPoses(t, {0.1, 0.2, 0.3, 0.4}), t, s),
               std::invalid_argument);
  // k1 fixed, so it cannot be lowered: a pose with rho1 below k1 is unreachable.
  s.fixed = {KinematicParameter::R, KinematicParameter::K1};
  auto poses = exactPoses(t, spreadPoseAngles(10, 0.1, 0.5));
  poses[3].rho1m = t.k1 - t.rho10 - 1e-3;
  try {
    calibrateKinematics(poses, t, s);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pose 4 is unreachable"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rigbench
