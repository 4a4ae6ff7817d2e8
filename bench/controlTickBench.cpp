// Cost of one full control tick: sensor frame -> lengths -> angle -> velocity filter ->
// trajectory sample -> controller -> allocation -> limits. Target: under 2 us on this machine
// (the thesis's DSP needed under 1 ms for the allocation alone). Prints figures; asserts nothing.
#include <benchmark/benchmark.h>

#include "core/allocation/forceAllocation.h"
#include "core/control/jointControlLaw.h"
#include "core/kinematics/jointKinematics.h"
#include "core/trajectory/standardTrajectory.h"

namespace rigbench {
namespace {

SensorFrame frameAt(const JointGeometry& g, double gamma, double t) {
  SensorFrame f;
  f.time = t;
  const Eigen::Vector2d rho = inverseKinematics(g, gamma);
  f.lvdt = {rho(0) - g.rho10, rho(1) - g.rho20};
  f.force = {10.0, -12.0};
  return f;
}

void fullControlTick(benchmark::State& state, ControllerKind kind, bool variableBandwidth) {
  JointControlLawConfig config;
  config.controller = kind;
  config.variableBandwidthFaN = variableBandwidth ? 200.0 : 0.0;
  const LinearParabolicBlend trajectory = standardTrajectory();
  JointControlLaw law(config, trajectory);
  // A ring of precomputed frames along the move, so the tick sees changing inputs.
  std::vector<SensorFrame> frames;
  for (int k = 0; k < 2500; ++k) {
    const double t = k * 1e-3;
    frames.push_back(frameAt(config.geometry, trajectory.sample(t).position + 0.001, t));
  }
  law.reset(frames.front());
  JointControlOutput out;
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(law.step(frames[k], &out));
    benchmark::DoNotOptimize(out.command.force[0]);
    k = (k + 1) % frames.size();
  }
  state.SetItemsProcessed(state.iterations());
}

void allocationOnly(benchmark::State& state) {
  const JointGeometry g = JointGeometry::thesisTable31();
  const Eigen::Vector2d j = jacobian(g, 0.3);
  Eigen::Vector2d f;
  double tau = 1.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(minimumTwoNorm(j, tau, &f));
    benchmark::DoNotOptimize(f);
    tau += 1e-6;
  }
}

BENCHMARK_CAPTURE(fullControlTick, pd, ControllerKind::Pd, false);
BENCHMARK_CAPTURE(fullControlTick, pid, ControllerKind::RobustPid, false);
BENCHMARK_CAPTURE(fullControlTick, hinf, ControllerKind::HInfLead, false);
BENCHMARK_CAPTURE(fullControlTick, pid_variable_bandwidth, ControllerKind::RobustPid, true);
BENCHMARK(allocationOnly);

}  // namespace
}  // namespace rigbench

BENCHMARK_MAIN();
