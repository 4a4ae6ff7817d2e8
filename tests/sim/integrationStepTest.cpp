// The shipped integration step (rig.toml [actuator] integrator and substeps) and the opt-in
// exponential integrator with one step per period, each against a fine-step reference of 16
// RK4 substeps per 5 kHz plant period. The tolerance is the sensors' quantisation: a coarser step
// is acceptable when no response differs from the reference by more than one count of the
// 12-bit force A/D (0.37 N) or of the LVDT (1.78e-5 m, i.e. 1.78e-5 / J rad of arm angle).
#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/control/jointControlLaw.h"
#include "core/kinematics/jointKinematics.h"
#include "core/trajectory/standardTrajectory.h"
#include "sim/actuatorExperiments.h"
#include "sim/jointExperiments.h"
#include "sim/jointSimulator.h"

namespace rigbench::sim {
namespace {

constexpr int kReferenceSubsteps = 16;

double largestDifference(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    worst = std::max(worst, std::abs(a[k] - b[k]));
  }
  return worst;
}

// The schemes under test: the shipped one, and ETDRK4 with one step per period (opt-in).
std::vector<ActuatorConfig> schemesOf(const ActuatorConfig& shipped) {
  ActuatorConfig exponential = shipped;
  exponential.integrator = ActuatorIntegrator::Exponential;
  exponential.substeps = 1;
  return {shipped, exponential};
}

TEST(IntegrationStep, ShippedSubstepsAreCoarserThanTheReference) {
  const ActuatorConfig shipped = loadActuatorConfig(defaultRigFile());
  EXPECT_LT(shipped.substeps, kReferenceSubsteps);
}

TEST(IntegrationStep, LeadLagForceStepMatchesTheFineStepReferenceWithinOneForceCount) {
  const ActuatorConfig shipped = loadActuatorConfig(defaultRigFile());
  ActuatorConfig fine = shipped;
  fine.substeps = kReferenceSubsteps;
  fine.integrator = ActuatorIntegrator::RungeKutta4;
  for (const ActuatorConfig& scheme : schemesOf(shipped)) {
    for (const ForceLoop loop : {ForceLoop::Proportional, ForceLoop::LeadLag}) {
      for (const double step : {20.0, 200.0}) {
        const StepMetrics a = forceStep(scheme, loop, step, 0.3);
        const StepMetrics b = forceStep(fine, loop, step, 0.3);
        ASSERT_EQ(a.record.force.size(), b.record.force.size());
        EXPECT_LT(largestDifference(a.record.force, b.record.force),
                  shipped.sensors.forceResolution)
            << step << " N step, loop " << static_cast<int>(loop) << ", integrator "
            << static_cast<int>(scheme.integrator);
      }
    }
  }
}

TEST(IntegrationStep, LeadLagSineResponseMatchesTheFineStepReferenceWithinOneForceCount) {
  const ActuatorConfig shipped = loadActuatorConfig(defaultRigFile());
  ActuatorConfig fine = shipped;
  fine.substeps = kReferenceSubsteps;
  fine.integrator = ActuatorIntegrator::RungeKutta4;
  for (const ActuatorConfig& scheme : schemesOf(shipped)) {
    for (const double frequencyHz : {5.0, 50.0, 150.0}) {
      auto sine = [frequencyHz](double t) {
        return 200.0 * std::sin(6.283185307179586 * frequencyHz * t);
      };
      const Record a = simulate(scheme, ForceLoop::LeadLag, sine, 0.2);
      const Record b = simulate(fine, ForceLoop::LeadLag, sine, 0.2);
      EXPECT_LT(largestDifference(a.force, b.force), shipped.sensors.forceResolution)
          << frequencyHz << " Hz, integrator " << static_cast<int>(scheme.integrator);
    }
  }
}

TEST(IntegrationStep, ClosedLoopJointRunMatchesTheFineStepReferenceWithinOneSensorCount) {
  // The standard trajectory under PD with lead-lag force loops: arm angle within one LVDT count
  // (through the largest Jacobian entry along the run, the strictest) and load-cell forces within
  // one force count. The quantisers and the noise are off in both runs: in the loop they turn any
  // perturbation (even 8 against 16 substeps) into whole-count flips of the sampled signals, which
  // then diverge by several counts at isolated samples; that is the loop's sensitivity, not an
  // integration error, and the tolerance is already the size of one count.
  const JointSimulatorConfig shipped = loadJointSimulatorConfig(defaultRigFile());
  JointSimulatorConfig smooth = shipped;
  smooth.actuator.sensors.forceResolution = 0.0;
  smooth.actuator.sensors.lvdtResolution = 0.0;
  smooth.actuator.controller.currentResolution = 0.0;
  smooth.sensors.lvdtNoise = 0.0;
  JointSimulatorConfig fine = smooth;
  fine.actuator.substeps = kReferenceSubsteps;
  fine.actuator.integrator = ActuatorIntegrator::RungeKutta4;
  const JointControlLawConfig law = standardControlLaw(shipped, ControllerKind::Pd);
  const LinearParabolicBlend trajectory = standardTrajectory();
  auto runOnce = [&](const JointSimulatorConfig& c, std::vector<double>* angle,
                     std::vector<double>* force) {
    JointSimulator sim(c);
    JointControlLaw control(law, trajectory);
    sim.reset(0.0);
    control.reset(sim.sensors());
    JointControlOutput out;
    for (int k = 0; k < 2500; ++k) {
      control.step(sim.sensors(), &out);
      sim.stepControlPeriod(out.command);
      angle->push_back(sim.signals().angle);
      force->push_back(sim.signals().sensedForce[0]);
      force->push_back(sim.signals().sensedForce[1]);
    }
  };
  std::vector<double> angleA, forceA, angleB, forceB, angleC, forceC;
  runOnce(smooth, &angleA, &forceA);
  runOnce(fine, &angleB, &forceB);
  JointSimulatorConfig exponential = smooth;
  exponential.actuator.integrator = ActuatorIntegrator::Exponential;
  exponential.actuator.substeps = 1;
  runOnce(exponential, &angleC, &forceC);
  double largestJacobian = 0.0;
  for (const double g : angleB) {
    const Eigen::Vector2d j = jacobian(shipped.geometry, g);
    largestJacobian = std::max({largestJacobian, std::abs(j(0)), std::abs(j(1))});
  }
  const double angleCount = shipped.actuator.sensors.lvdtResolution / largestJacobian;
  EXPECT_LT(largestDifference(angleA, angleB), angleCount);
  EXPECT_LT(largestDifference(forceA, forceB), shipped.actuator.sensors.forceResolution);
  EXPECT_LT(largestDifference(angleC, angleB), angleCount) << "exponential, one step";
  EXPECT_LT(largestDifference(forceC, forceB), shipped.actuator.sensors.forceResolution)
      << "exponential, one step";
}

}  // namespace
}  // namespace rigbench::sim
