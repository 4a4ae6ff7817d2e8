#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/kinematics/jointKinematics.h"
#include "sim/jointSimulator.h"

namespace rigbench::sim {
namespace {

JointSimulatorConfig nominal() { return loadJointSimulatorConfig(defaultRigFile()); }

/// What a run records every control period.
struct Trace {
  std::vector<JointSignals> signals;
  std::vector<SensorFrame> sensors;
};

/// Open-loop run: actuator 1 pushes while actuator 2 pulls (a torque turning the arm towards
/// +gamma), reversing every 100 ms, from rest at 0.3 rad.
Trace run(const JointSimulatorConfig& config, int periods = 400, double amplitude = 40.0) {
  JointSimulator sim(config);
  sim.reset(0.3);
  Trace t;
  for (int k = 0; k < periods; ++k) {
    CommandFrame c;
    const double s = (k / 100) % 2 == 0 ? 1.0 : -1.0;
    c.force = {s * amplitude, -s * amplitude};
    EXPECT_NE(sim.stepControlPeriod(c), Status::InvalidInput);
    t.signals.push_back(sim.signals());
    t.sensors.push_back(sim.sensors());
  }
  return t;
}

double maxDifference(const Trace& a, const Trace& b, double (*channel)(const JointSignals&)) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.signals.size(); ++k) {
    d = std::max(d, std::abs(channel(a.signals[k]) - channel(b.signals[k])));
  }
  return d;
}
double angleOf(const JointSignals& s) { return s.angle; }
double sensedForce1(const JointSignals& s) { return s.sensedForce[0]; }
double piston1(const JointSignals& s) { return s.pistonPosition[0]; }

TEST(JointSimulator, AtRestWithZeroCommandTheArmStaysPut) {
  JointSimulatorConfig c = nominal();
  JointSimulator sim(c);
  sim.reset(0.3);
  for (int k = 0; k < 500; ++k) sim.stepControlPeriod(CommandFrame{});
  EXPECT_NEAR(sim.signals().angle, 0.3, 2e-3);
  EXPECT_NEAR(sim.time(), 0.5, 1e-12);
  EXPECT_EQ(sim.controlTicks(), 500u);
}

TEST(JointSimulator, PistonsFollowTheInverseKinematicsOfTheArm) {
  const JointSimulatorConfig c = nominal();
  const Trace t = run(c);
  for (std::size_t k = 0; k < t.signals.size(); k += 37) {
    const JointSignals& s = t.signals[k];
    const Eigen::Vector2d rho = inverseKinematics(c.geometry, s.angle);
    // x_p is integrated over the last 0.2 ms from the start-of-step kinematics.
    EXPECT_NEAR(s.pistonPosition[0], rho(0) - c.geometry.rho10, 1e-6);
    EXPECT_NEAR(s.pistonPosition[1], rho(1) - c.geometry.rho20, 1e-6);
  }
}

TEST(JointSimulator, PistonVelocitiesAreTheJacobianTimesTheHubRateExactly) {
  // v_p,i = J_i(theta_h) theta_h' at the start of each plant step, to the bit of
  // rigbench::jacobian (the simulator reuses its lengths instead of calling it).
  const JointSimulatorConfig c = nominal();
  JointSimulator sim(c);
  sim.reset(0.3);
  for (int k = 0; k < 2000; ++k) {
    const double s = (k / 500) % 2 == 0 ? 1.0 : -1.0;
    const JointMechanicalState before = sim.mechanicalState();
    ASSERT_NE(sim.stepPlant({s * 60.0, -s * 60.0}), Status::InvalidInput);
    const Eigen::Vector2d j = jacobian(c.geometry, before[2]);
    ASSERT_EQ(sim.signals().pistonVelocity[0], j(0) * before[3]) << k;
    ASSERT_EQ(sim.signals().pistonVelocity[1], j(1) * before[3]) << k;
  }
  EXPECT_GT(std::abs(sim.mechanicalState()[1]), 1e-3);  // the arm did move
}

TEST(JointSimulator, MeasuredLvdtIsPistonPlusDeflectionWithinQuantisationAndNoise) {
  JointSimulatorConfig c = nominal();
  c.sensors.lvdtNoise = 0.0;
  const Trace t = run(c);
  const double q = c.actuator.sensors.lvdtResolution;
  const double ks = c.actuator.mechanics.sensorStiffness;
  for (std::size_t k = 0; k < t.signals.size(); ++k) {
    const JointSignals& s = t.signals[k];
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_NEAR(t.sensors[k].lvdt[i], s.pistonPosition[i] + s.sensedForce[i] / ks,
                  0.5 * q + 1e-12);
      EXPECT_NEAR(t.sensors[k].force[i], s.sensedForce[i],
                  0.5 * c.actuator.sensors.forceResolution + 1e-9);
    }
  }
}

TEST(JointSimulator, PushOnOnePullOnTheOtherTurnsTheArmByTheJacobianTorque) {
  // At 0.3 rad, j1 > 0 and j2 < 0: f = (+40, -40) N gives tau = 40 (j1 - j2) > 0.
  const JointSimulatorConfig c = nominal();
  const Eigen::Vector2d j = jacobian(c.geometry, 0.3);
  ASSERT_GT(j(0), 0.0);
  ASSERT_LT(j(1), 0.0);
  const Trace t = run(c, 60);
  EXPECT_GT(t.signals.back().angle, 0.3 + 1e-3);
  EXPECT_GT(t.signals.back().actuatorTorque, 0.0);
}

TEST(JointSimulator, RunsAreDeterministicForASeed) {
  const JointSimulatorConfig c = nominal();
  const Trace a = run(c, 200);
  const Trace b = run(c, 200);
  for (std::size_t k = 0; k < a.sensors.size(); ++k) {
    ASSERT_EQ(a.sensors[k].lvdt[0], b.sensors[k].lvdt[0]);
    ASSERT_EQ(a.sensors[k].force[1], b.sensors[k].force[1]);
    ASSERT_EQ(a.signals[k].angle, b.signals[k].angle);
  }
}

TEST(JointSimulator, ANonFiniteCommandAdvancesNothing) {
  JointSimulator sim(nominal());
  CommandFrame c;
  c.force = {std::nan(""), 0.0};
  EXPECT_EQ(sim.stepControlPeriod(c), Status::InvalidInput);
  EXPECT_EQ(sim.time(), 0.0);
}

TEST(JointSimulator, InvalidConfigurationThrowsNamingTheField) {
  JointSimulatorConfig c = nominal();
  c.inertia = -1.0;
  try {
    JointSimulator sim(c);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("inertia"), std::string::npos) << e.what();
  }
}

// --- Unmodelled effects: on against off -------------------------------------------------------

TEST(JointEffects, SensorErrorsShiftOnlyTheMeasuredChannels) {
  JointSimulatorConfig off = nominal();
  off.sensors.lvdtNoise = 0.0;
  JointSimulatorConfig on = off;
  on.effects.sensorErrors.enabled = true;
  on.effects.sensorErrors.lvdtOffset = {1e-4, -5e-5};
  on.effects.sensorErrors.lvdtGain = {1.02, 1.0};
  on.effects.sensorErrors.forceOffset = {3.0, -2.0};
  on.effects.sensorErrors.forceGain = {1.0, 0.95};
  const Trace a = run(off);
  const Trace b = run(on);
  EXPECT_EQ(maxDifference(a, b, angleOf), 0.0);
  EXPECT_EQ(maxDifference(a, b, sensedForce1), 0.0);
  for (std::size_t k = 0; k < a.sensors.size(); ++k) {
    EXPECT_DOUBLE_EQ(b.sensors[k].lvdt[0], 1.02 * a.sensors[k].lvdt[0] + 1e-4);
    EXPECT_DOUBLE_EQ(b.sensors[k].lvdt[1], a.sensors[k].lvdt[1] - 5e-5);
    EXPECT_DOUBLE_EQ(b.sensors[k].force[0], a.sensors[k].force[0] + 3.0);
    EXPECT_DOUBLE_EQ(b.sensors[k].force[1], 0.95 * a.sensors[k].force[1] - 2.0);
  }
}

TEST(JointEffects, HigherLvdtNoiseChangesOnlyTheLvdtChannel) {
  JointSimulatorConfig off = nominal();
  JointSimulatorConfig on = off;
  on.effects.lvdtNoise.enabled = true;
  on.effects.lvdtNoise.noise = 3e-5;
  const Trace a = run(off);
  const Trace b = run(on);
  EXPECT_EQ(maxDifference(a, b, angleOf), 0.0);
  double sumSquares = 0.0;
  for (std::size_t k = 0; k < a.sensors.size(); ++k) {
    EXPECT_EQ(a.sensors[k].force[0], b.sensors[k].force[0]);
    const double e = b.sensors[k].lvdt[0] -
                     (b.signals[k].pistonPosition[0] +
                      b.signals[k].sensedForce[0] / on.actuator.mechanics.sensorStiffness);
    sumSquares += e * e;
  }
  const double rms = std::sqrt(sumSquares / static_cast<double>(a.sensors.size()));
  EXPECT_NEAR(rms, 3e-5, 0.6e-5);  // noise plus quantisation (q^2 / 12 adds about 1 %)
}

TEST(JointEffects, TransportDelayShiftsTheWholeResponseByTheDelay) {
  JointSimulatorConfig off = nominal();
  JointSimulatorConfig on = off;
  on.effects.transportDelay.enabled = true;
  on.effects.transportDelay.delay = 0.003;  // three control periods
  const Trace a = run(off);
  const Trace b = run(on);
  double worst = 0.0;
  for (std::size_t k = 3; k < a.signals.size(); ++k) {
    worst = std::max(worst, std::abs(b.signals[k].angle - a.signals[k - 3].angle));
  }
  // Shifted by the delay the runs agree up to the actuators' own settling after reset (which the
  // delay does not shift), a small fraction of what the delay changes unshifted.
  const double unshifted = maxDifference(a, b, angleOf);
  EXPECT_GT(unshifted, 1e-4);
  EXPECT_LT(worst, 0.05 * unshifted);
}

TEST(JointEffects, BacklashLetsTheHubTravelThroughThePlayOnAReversal) {
  JointSimulatorConfig off = nominal();
  JointSimulatorConfig on = off;
  on.effects.backlash.enabled = true;
  on.effects.backlash.width = 0.004;
  const Trace a = run(off);
  const Trace b = run(on);
  double largestTwist = 0.0;
  for (const JointSignals& s : b.signals) {
    largestTwist = std::max(largestTwist, std::abs(s.hubAngle - s.angle));
  }
  // The hub travels to the end of the play (half the width) and slightly beyond (shaft spring).
  EXPECT_GT(largestTwist, 0.002);
  EXPECT_LT(largestTwist, 0.004);
  for (const JointSignals& s : a.signals) EXPECT_EQ(s.hubAngle, s.angle);
}

TEST(JointEffects, StructuralResonanceRingsAtItsConfiguredFrequency) {
  JointSimulatorConfig on = nominal();
  on.effects.resonance.enabled = true;
  on.effects.resonance.frequencyHz = 70.0;
  on.effects.resonance.dampingRatio = 0.02;
  JointSimulator sim(on);
  sim.reset(0.3);
  // A 5 ms push, then free: zero crossings of the shaft's twist (hub minus arm angle) at the
  // 5 kHz plant rate over the next 55 ms, while the ringing is still far above the quasi-static
  // twist of the slow arm motion.
  std::vector<double> rate;
  for (int k = 0; k < 300; ++k) {
    const double f = k < 25 ? 100.0 : 0.0;
    sim.stepPlant({f, -f});
    rate.push_back(sim.mechanicalState()[2] - sim.mechanicalState()[0]);
  }
  std::vector<double> crossings;  // interpolated, in plant steps
  for (std::size_t k = 26; k < rate.size(); ++k) {
    if (rate[k - 1] * rate[k] < 0.0) {
      crossings.push_back(static_cast<double>(k - 1) + rate[k - 1] / (rate[k - 1] - rate[k]));
    }
  }
  ASSERT_GE(crossings.size(), 3u);
  const double halfPeriods = static_cast<double>(crossings.size() - 1);
  const double seconds = (crossings.back() - crossings.front()) * on.actuator.samplePeriod;
  const double frequency = 0.5 * halfPeriods / seconds;
  // The actuators load the hub a little: within 15 % of the two-inertia mode.
  EXPECT_NEAR(frequency, 70.0, 10.5) << crossings.size() << " crossings";
}

TEST(JointEffects, SupplyPressureDropActsOnlyWhileTheActuatorsDrawFlow) {
  JointSimulatorConfig off = nominal();
  JointSimulatorConfig on = off;
  on.effects.supplyPressureDrop.enabled = true;
  const Trace a = run(off);
  const Trace b = run(on);
  double lowest = 1.0;
  for (const JointSignals& s : b.signals) lowest = std::min(lowest, s.pressureRatio);
  EXPECT_LT(lowest, 1.0);
  for (const JointSignals& s : a.signals) EXPECT_EQ(s.pressureRatio, 1.0);
  // At rest (the first sample, before any motion) there is no drop beyond the trace of flow the
  // load cells' settling after reset draws (v_rel = v_p + x_s'): under 0.01 %.
  JointSimulator sim(on);
  sim.reset(0.3);
  sim.stepControlPeriod(CommandFrame{});
  EXPECT_NEAR(sim.signals().pressureRatio, 1.0, 1e-4);
  EXPECT_GT(maxDifference(a, b, angleOf), 1e-5);
}

TEST(JointEffects, SupplyPressureDropReachesTheActuatorsAsTheirSupplyPressure) {
  JointSimulatorConfig on = nominal();
  on.effects.supplyPressureDrop.enabled = true;
  JointSimulator sim(on);
  sim.reset(0.3);
  const double ps = on.actuator.supplyPressure;
  double lowest = 1.0;
  for (int k = 0; k < 200; ++k) {
    CommandFrame c;
    c.force = {200.0, -200.0};
    sim.stepControlPeriod(c);
    const double ratio = sim.signals().pressureRatio;
    lowest = std::min(lowest, ratio);
    // Both actuators run at the one, dropped supply pressure (it acts through F~ and F_d).
    EXPECT_DOUBLE_EQ(sim.actuator(0).supplyPressure(), ratio * ps) << k;
    EXPECT_DOUBLE_EQ(sim.actuator(1).supplyPressure(), ratio * ps) << k;
  }
  EXPECT_LT(lowest, 0.999);
  sim.reset(0.3);
  EXPECT_EQ(sim.actuator(0).supplyPressure(), ps);
}

TEST(JointEffects, SupplyPressureDropChangesNothingWhileNoFlowIsDrawn) {
  // Holding zero commands from rest, the pistons barely move: the run with the drop on is the
  // nominal run to within the effect of that tiny flow (arm angle to 1e-9 rad, force to 1 mN).
  JointSimulatorConfig off = nominal();
  JointSimulatorConfig on = off;
  on.effects.supplyPressureDrop.enabled = true;
  auto hold = [](const JointSimulatorConfig& c) {
    JointSimulator sim(c);
    sim.reset(0.3);
    Trace t;
    for (int k = 0; k < 100; ++k) {
      sim.stepControlPeriod(CommandFrame{});
      t.signals.push_back(sim.signals());
      t.sensors.push_back(sim.sensors());
    }
    return t;
  };
  const Trace a = hold(off);
  const Trace b = hold(on);
  double lowest = 1.0;
  for (const JointSignals& s : b.signals) lowest = std::min(lowest, s.pressureRatio);
  EXPECT_GT(lowest, 1.0 - 1e-4);  // the load cells' settling draws a trace of flow
  EXPECT_LT(maxDifference(a, b, angleOf), 1e-9);
  EXPECT_LT(maxDifference(a, b, sensedForce1), 1e-3);
}

TEST(JointEffects, MountComplianceLengthensThePistonStrokeUnderPushOnly) {
  JointSimulatorConfig off = nominal();
  JointSimulatorConfig on = off;
  on.effects.mountCompliance.enabled = true;
  const Trace b = run(on);
  for (std::size_t k = 0; k < b.signals.size(); k += 23) {
    const JointSignals& s = b.signals[k];
    const Eigen::Vector2d rho = inverseKinematics(on.geometry, s.angle);
    const double stroke = s.pistonPosition[0] - (rho(0) - on.geometry.rho10);
    // The mount yields in the direction of the load force of the previous step.
    if (std::abs(s.loadForce[0]) > 5.0) {
      EXPECT_GT(stroke * s.loadForce[0], 0.0) << k;
      // Bounded by the initial (softest) push compliance; the deflection lags the load by one
      // plant step, hence the margin.
      EXPECT_LT(std::abs(stroke), 1.25 * std::abs(s.loadForce[0]) / 2e6) << k;
    }
  }
  const Trace a = run(off);
  EXPECT_GT(maxDifference(a, b, piston1), 1e-7);
}

TEST(JointEffects, PistonStictionSlowsTheArmUnderTheSameCommands) {
  JointSimulatorConfig off = nominal();
  JointSimulatorConfig on = off;
  on.effects.pistonFriction.enabled = true;
  const Trace a = run(off, 100, 20.0);
  const Trace b = run(on, 100, 20.0);
  const double travelOff = std::abs(a.signals.back().angle - 0.3);
  const double travelOn = std::abs(b.signals.back().angle - 0.3);
  EXPECT_LT(travelOn, travelOff);
}

TEST(JointEffects, EveryEffectOffReproducesTheNominalRunExactly) {
  JointSimulatorConfig c = nominal();
  JointSimulatorConfig same = c;
  same.effects.backlash.width = 0.01;  // parameters of switched-off effects do not matter
  same.effects.resonance.frequencyHz = 20.0;
  same.effects.transportDelay.delay = 0.01;
  const Trace a = run(c, 150);
  const Trace b = run(same, 150);
  EXPECT_EQ(maxDifference(a, b, angleOf), 0.0);
  EXPECT_EQ(maxDifference(a, b, sensedForce1), 0.0);
}

}  // namespace
}  // namespace rigbench::sim
