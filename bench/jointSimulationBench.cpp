// Real-time factor of the full two-actuator joint simulation with the controller in the loop:
// the 1 kHz joint control law (PD, minimum 2-norm allocation) on the standard trajectory, in
// lockstep with the 5 kHz plant (two actuators with lead-lag force loops, arm, sensors), one
// thread. Reports simulated seconds per wall second (target: at least 100), and per second of this
// thread's CPU time (the same on an idle machine; higher when other processes share the cores;
// target for the sim-to-real diagnosis, issue 11: 500). docs/model.md, "Real-time factor".
#include <chrono>
#include <cstdio>
#include <ctime>

#include <benchmark/benchmark.h>

#include "core/control/jointControlLaw.h"
#include "core/trajectory/standardTrajectory.h"
#include "sim/jointExperiments.h"
#include "sim/jointSimulator.h"

namespace {

double threadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

using namespace rigbench;
using namespace rigbench::sim;

void closedLoopJoint(benchmark::State& state) {
  const JointSimulatorConfig config = loadJointSimulatorConfig(defaultRigFile());
  const JointControlLawConfig law =
      standardControlLaw(config, static_cast<ControllerKind>(state.range(0)));
  const LinearParabolicBlend trajectory = standardTrajectory();
  JointSimulator sim(config);
  JointControlLaw control(law, trajectory);
  const int ticks = 2500;  // the 2.5 s standard run
  double wall = 0.0;
  double cpu = 0.0;
  double simulated = 0.0;
  for (auto _ : state) {
    sim.reset(0.0);
    control.reset(sim.sensors());
    JointControlOutput out;
    const auto start = std::chrono::steady_clock::now();
    const double cpuStart = threadCpuSeconds();
    for (int k = 0; k < ticks; ++k) {
      control.step(sim.sensors(), &out);
      sim.stepControlPeriod(out.command);
    }
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    cpu += threadCpuSeconds() - cpuStart;
    simulated += sim.time();
    benchmark::DoNotOptimize(out);
  }
  const double factor = simulated / wall;
  state.counters["realTimeFactor"] = factor;
  state.counters["realTimeFactorCpu"] = simulated / cpu;
  state.counters["usPerControlPeriod"] = 1e6 * wall / (simulated / config.controlPeriod);
  std::printf(
      "joint simulation (%s, controller in the loop): %.1f simulated s per wall s "
      "(target >= 100), %.1f per CPU s of this thread (target >= 500)\n",
      toString(law.controller), factor, simulated / cpu);
}
BENCHMARK(closedLoopJoint)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
