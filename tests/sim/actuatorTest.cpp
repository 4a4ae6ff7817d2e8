#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/actuator.h"
#include "sim/actuatorConfig.h"
#include "sim/actuatorExperiments.h"

namespace rigbench::sim {
namespace {

ActuatorConfig rig() { return loadActuatorConfig(defaultRigFile()); }

TEST(Actuator, TrimmedActuatorRestsAtZeroForce) {
  ActuatorConfig c = rig();
  c.controller.currentResolution = 0.0;
  c.controller.currentOffset = restCurrentOffset(c);
  Actuator actuator(c, ForceLoop::OpenLoop);
  ActuatorOutput out;
  for (int k = 0; k < 2000; ++k) actuator.step(ActuatorInput{}, &out);
  EXPECT_NEAR(out.sensedForce, 0.0, 1e-6);
}

TEST(Actuator, RigTrimIsTheComputedRestCurrentWithinOneDriverStep) {
  const ActuatorConfig c = rig();
  EXPECT_NEAR(c.controller.currentOffset, restCurrentOffset(c), c.controller.currentResolution);
}

TEST(Actuator, LockedStaticForceMatchesTheCharacteristicThroughTheDcGains) {
  // At rest with the piston locked, F_s = k_s x_s = F = D(1) F~(G(1) x~_v).
  const ActuatorConfig c = rig();
  Actuator actuator(c, ForceLoop::OpenLoop);
  ActuatorInput in;
  in.currentCommand = 0.05;
  ActuatorOutput out;
  for (int k = 0; k < 3000; ++k) actuator.step(in, &out);
  const double dGain = makeFluidFilter(c.fluid).dcGain();
  const double gGain = makeValveFilter(c.valve).dcGain();
  const double expected =
      dGain * actuator.forceCharacteristic().force(gGain * out.valveStaticPosition);
  // The Dahl friction keeps what the transient left it (at most F_c) and the load cell carries
  // the rest.
  EXPECT_NEAR(out.sensedForce + out.frictionForce, expected, 1e-6 * std::abs(expected) + 1e-6);
  EXPECT_LE(std::abs(out.frictionForce), c.friction.coulomb);
  EXPECT_NEAR(out.forceOnLoad, out.sensedForce, 1e-3);  // no motion: no damping, spring balances F
}

TEST(Actuator, ValveCurrentIsSaturatedAndQuantised) {
  const ActuatorConfig c = rig();
  Actuator actuator(c, ForceLoop::OpenLoop);
  ActuatorInput in;
  in.currentCommand = 3.0;
  ActuatorOutput out;
  EXPECT_EQ(actuator.step(in, &out), Status::Saturated);
  EXPECT_LE(out.valveCurrent, c.controller.currentLimit);
  EXPECT_NEAR(out.valveCurrent, c.controller.currentLimit, c.controller.currentResolution);
  in.currentCommand = 0.0123;
  EXPECT_EQ(actuator.step(in, &out), Status::Ok);
  const double counts = out.valveCurrent / c.controller.currentResolution;
  EXPECT_NEAR(counts, std::round(counts), 1e-9);
}

TEST(Actuator, IsDeterministicIncludingSeededNoise) {
  ActuatorConfig c = rig();
  c.sensors.forceNoise = 1.0;
  c.sensors.lvdtNoise = 2e-5;
  Actuator a(c, ForceLoop::Proportional);
  Actuator b(c, ForceLoop::Proportional);
  ActuatorOutput oa;
  ActuatorOutput ob;
  ActuatorInput in;
  in.forceCommand = 50.0;
  for (int k = 0; k < 500; ++k) {
    a.step(in, &oa);
    b.step(in, &ob);
    ASSERT_EQ(oa.measuredForce, ob.measuredForce);
    ASSERT_EQ(oa.measuredLength, ob.measuredLength);
  }
  a.reset();
  Actuator fresh(c, ForceLoop::Proportional);
  ActuatorOutput of;
  a.step(in, &oa);
  fresh.step(in, &of);
  EXPECT_EQ(oa.measuredForce, of.measuredForce);
}

TEST(Actuator, SensorOutputsAreQuantised) {
  const ActuatorConfig c = rig();
  Actuator actuator(c, ForceLoop::Proportional);
  ActuatorInput in;
  in.forceCommand = 123.0;
  in.pistonVelocity = 0.003;
  ActuatorOutput out;
  for (int k = 0; k < 100; ++k) actuator.step(in, &out);
  const double forceCounts = out.measuredForce / c.sensors.forceResolution;
  const double lengthCounts = out.measuredLength / c.sensors.lvdtResolution;
  EXPECT_NEAR(forceCounts, std::round(forceCounts), 1e-9);
  EXPECT_NEAR(lengthCounts, std::round(lengthCounts), 1e-9);
  EXPECT_NEAR(out.measuredForce, out.sensedForce, 0.5 * c.sensors.forceResolution + 1e-12);
  // LVDT reads the piston extension plus the load-cell deflection.
  EXPECT_NEAR(out.measuredLength, out.pistonPosition + out.deflection,
              0.5 * c.sensors.lvdtResolution + 1e-12);
}

TEST(Actuator, ImposedPistonVelocityIsOpposedByDampingAndFriction) {
  const ActuatorConfig c = rig();
  Actuator still(c, ForceLoop::OpenLoop);
  Actuator moving(c, ForceLoop::OpenLoop);
  ActuatorOutput os;
  ActuatorOutput om;
  ActuatorInput in;
  ActuatorInput push = in;
  push.pistonVelocity = 0.02;  // 2 cm/s extension
  for (int k = 0; k < 1000; ++k) {
    still.step(in, &os);
    moving.step(push, &om);
  }
  EXPECT_NEAR(om.pistonPosition, 0.02 * 1000 * c.samplePeriod, 1e-12);
  EXPECT_GT(om.dampingForce, 0.0);
  // Dahl closed form at constant velocity: gap = 2 F_c / (1 + sigma 2 F_c v t) after t = 0.2 s.
  const double gap =
      2.0 * c.friction.coulomb / (1.0 + c.friction.sigma * 2.0 * c.friction.coulomb * 0.02 * 0.2);
  EXPECT_NEAR(om.frictionForce, c.friction.coulomb - gap, 0.2 * gap);
  EXPECT_NEAR(om.forceOnLoad, om.hydraulicForce - om.dampingForce - om.frictionForce, 1e-9);
  EXPECT_LT(om.forceOnLoad, os.forceOnLoad - c.friction.coulomb);
  // The filtered velocity has converged (40 Hz pole, 0.2 s): F_d is the curve at 2 cm/s.
  const double opening = om.valvePosition - moving.nullPosition();
  EXPECT_NEAR(om.dampingForce, moving.damping().force(opening, 0.02), 1e-3 * om.dampingForce);
}

TEST(Actuator, SupplyPressureScalesTheStallForces) {
  ActuatorConfig c = rig();
  const double full = staticForce(c, 2.0);
  c.supplyPressure *= 0.5;
  // Up to the friction the transient leaves behind (at most F_c).
  EXPECT_NEAR(staticForce(c, 2.0), 0.5 * full, c.friction.coulomb);
}

TEST(Actuator, SupplyPressureSetAtRunTimeActsLikeTheConfiguredOne) {
  // Open loop at full current: running at half pressure via setSupplyPressure gives the same
  // response, step by step, as an actuator configured at half pressure (only F~ and F_d change).
  ActuatorConfig c = rig();
  ActuatorConfig half = c;
  half.supplyPressure *= 0.5;
  Actuator driven(c, ForceLoop::OpenLoop);
  Actuator configured(half, ForceLoop::OpenLoop);
  ActuatorOutput a;
  ActuatorOutput b;
  driven.step(ActuatorInput{}, &a);
  configured.step(ActuatorInput{}, &b);
  ASSERT_EQ(driven.setSupplyPressure(half.supplyPressure), Status::Ok);
  EXPECT_EQ(driven.supplyPressure(), half.supplyPressure);
  ActuatorInput in;
  in.currentCommand = 0.8;
  in.pistonVelocity = 0.005;
  for (int k = 0; k < 500; ++k) {
    driven.step(in, &a);
    configured.step(in, &b);
    EXPECT_NEAR(a.staticForce, b.staticForce, 1e-9) << k;
    // The two differ only by the rest state (F~ at the trim, well under 1 N, at two pressures):
    // within one force count.
    EXPECT_NEAR(a.sensedForce, b.sensedForce, c.sensors.forceResolution) << k;
    EXPECT_NEAR(a.dampingForce, b.dampingForce, c.sensors.forceResolution) << k;
    EXPECT_EQ(a.valvePosition, b.valvePosition) << k;
    EXPECT_EQ(a.supplyPressure, half.supplyPressure);
  }
  // Pushing, the fixed piston velocity draws A1 v_rel from the supply.
  EXPECT_NEAR(a.supplyFlow, c.force.pushArea * a.relativeVelocity, 1e-15);
  const double ratio =
      a.staticForce / ForceCharacteristic(c.force, c.supplyPressure).force(a.valvePosition);
  EXPECT_NEAR(ratio, 0.5, 1e-12);
  EXPECT_EQ(driven.setSupplyPressure(-1.0), Status::InvalidInput);
  EXPECT_EQ(driven.setSupplyPressure(std::nan("")), Status::InvalidInput);
  EXPECT_EQ(driven.supplyPressure(), half.supplyPressure);
  driven.reset();
  EXPECT_EQ(driven.supplyPressure(), c.supplyPressure);
}

TEST(Actuator, NonFiniteInputIsRejectedWithoutTouchingState) {
  Actuator actuator(rig(), ForceLoop::Proportional);
  ActuatorOutput out;
  out.sensedForce = 42.0;
  ActuatorInput in;
  in.forceCommand = std::nan("");
  EXPECT_EQ(actuator.step(in, &out), Status::InvalidInput);
  EXPECT_EQ(out.sensedForce, 42.0);
  EXPECT_EQ(actuator.time(), 0.0);
  EXPECT_EQ(actuator.step(ActuatorInput{}, nullptr), Status::InvalidInput);
}

void expectSameBits(const ActuatorOutput& a, const ActuatorOutput& b, int k) {
  // Every field, compared as bits (memcmp also tells -0 from +0).
  EXPECT_EQ(std::memcmp(&a, &b, sizeof(ActuatorOutput)), 0)
      << "step " << k << ": sensed " << a.sensedForce << " vs " << b.sensedForce << ", length "
      << a.measuredLength << " vs " << b.measuredLength;
}

TEST(Actuator, StepPairGivesTheBitsOfTwoSingleSteps) {
  // Two differently seeded noisy actuators with moving pistons, a varying supply and commands
  // that saturate the valve now and then: stepping them as a pair changes no bit of any output or
  // state against stepping each alone, with either integrator.
  for (const ActuatorIntegrator integrator :
       {ActuatorIntegrator::Exponential, ActuatorIntegrator::RungeKutta4}) {
    ActuatorConfig c1 = rig();
    c1.integrator = integrator;
    c1.substeps = integrator == ActuatorIntegrator::RungeKutta4 ? 2 : 1;
    c1.sensors.forceNoise = 0.5;
    c1.sensors.lvdtNoise = 1e-5;
    ActuatorConfig c2 = c1;
    c2.sensors.seed = 7;
    for (const ForceLoop loop :
         {ForceLoop::OpenLoop, ForceLoop::Proportional, ForceLoop::LeadLag}) {
      Actuator single1(c1, loop);
      Actuator single2(c2, loop);
      Actuator pair1(c1, loop);
      Actuator pair2(c2, loop);
      for (int k = 0; k < 2000; ++k) {
        const double t = 2e-4 * k;
        ActuatorInput in1;
        ActuatorInput in2;
        in1.forceCommand = 400.0 * std::sin(40.0 * t) + (k % 400 < 20 ? 900.0 : 0.0);
        in2.forceCommand = -300.0 * std::cos(25.0 * t);
        in1.currentCommand = 0.4 * std::sin(30.0 * t);
        in2.currentCommand = -0.2 + 0.001 * (k % 50);
        in1.pistonVelocity = 0.02 * std::sin(9.0 * t);
        in2.pistonVelocity = -0.015 * std::sin(7.0 * t);
        const double supply = (1.0 - 2e-4 * (k % 500)) * c1.supplyPressure;
        for (Actuator* a : {&single2, &pair2}) ASSERT_EQ(a->setSupplyPressure(supply), Status::Ok);
        ActuatorOutput s1;
        ActuatorOutput s2;
        ActuatorOutput p1;
        ActuatorOutput p2;
        const Status status1 = single1.step(in1, &s1);
        const Status status2 = single2.step(in2, &s2);
        const std::array<Status, 2> paired = Actuator::stepPair(pair1, in1, &p1, pair2, in2, &p2);
        ASSERT_EQ(paired[0], status1);
        ASSERT_EQ(paired[1], status2);
        expectSameBits(s1, p1, k);
        expectSameBits(s2, p2, k);
        ASSERT_EQ(std::memcmp(&single1.continuousState(), &pair1.continuousState(),
                              sizeof(ActuatorContinuousState)),
                  0);
        ASSERT_EQ(std::memcmp(&single2.continuousState(), &pair2.continuousState(),
                              sizeof(ActuatorContinuousState)),
                  0);
      }
    }
  }
}

TEST(Actuator, StepPairRefusesANonFiniteInputForThatActuatorOnly) {
  Actuator a(rig(), ForceLoop::LeadLag);
  Actuator b(rig(), ForceLoop::LeadLag);
  ActuatorInput good;
  good.forceCommand = 100.0;
  ActuatorInput bad;
  bad.pistonVelocity = std::nan("");
  ActuatorOutput outA;
  ActuatorOutput outB;
  outB.sensedForce = 42.0;
  const std::array<Status, 2> status = Actuator::stepPair(a, good, &outA, b, bad, &outB);
  EXPECT_EQ(status[0], Status::Ok);
  EXPECT_EQ(status[1], Status::InvalidInput);
  EXPECT_EQ(a.time(), 2e-4);
  EXPECT_EQ(b.time(), 0.0);
  EXPECT_EQ(outB.sensedForce, 42.0);
}

TEST(Actuator, StepPairOfActuatorsWithDifferentSubstepsStepsEachAlone) {
  ActuatorConfig fine = rig();
  fine.substeps = 2 * rig().substeps;
  Actuator single(fine, ForceLoop::LeadLag);
  Actuator pairFine(fine, ForceLoop::LeadLag);
  Actuator pairShipped(rig(), ForceLoop::LeadLag);
  ActuatorInput in;
  in.forceCommand = 200.0;
  for (int k = 0; k < 200; ++k) {
    ActuatorOutput s;
    ActuatorOutput p;
    ActuatorOutput q;
    single.step(in, &s);
    Actuator::stepPair(pairFine, in, &p, pairShipped, in, &q);
    expectSameBits(s, p, k);
  }
}

TEST(Actuator, InvalidConfigurationThrowsNamingTheField) {
  ActuatorConfig c = rig();
  c.substeps = 0;
  EXPECT_THAT([&] { Actuator a(c); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                          ::testing::HasSubstr("substeps = 0")));
}

TEST(Actuator, FinerIntegrationGivesTheSameResponse) {
  // The shipped RK4 step (100 us) resolves the continuous part: 16 substeps change a step
  // response by well under the force A/D resolution.
  ActuatorConfig coarse = rig();
  ActuatorConfig fine = coarse;
  fine.substeps = 16;
  const StepMetrics a = forceStep(coarse, ForceLoop::Proportional, 100.0, 0.1);
  const StepMetrics b = forceStep(fine, ForceLoop::Proportional, 100.0, 0.1);
  double worst = 0.0;
  for (std::size_t k = 0; k < a.record.force.size(); ++k) {
    worst = std::max(worst, std::abs(a.record.force[k] - b.record.force[k]));
  }
  EXPECT_LT(worst, 0.37);
}

}  // namespace
}  // namespace rigbench::sim
