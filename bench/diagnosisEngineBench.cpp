// Time to diagnose 6 + 4 simulator-made runs of 5 s with the whole effects catalogue (issue 11,
// target < 60 s on the 2-core machine), and the share of it spent simulating. Usage:
//   diagnosisEngineBench [effect|none] [key=value ...] [--jobs N] [--seconds S]
// e.g. `diagnosisEngineBench backlash width=0.005`. Prints the verdict, the time and the share.
// BENCH_RUNS_ONLY=1: make the runs and stop; BENCH_WRITE_DIR=DIR: write them as rig-log CSV.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "sim/actuatorConfig.h"
#include "sim/diagnosis/diagnosisEngine.h"
#include "sim/diagnosis/effectsCatalogue.h"
#include "sim/diagnosis/simulatedRecording.h"

using namespace rigbench;
using namespace rigbench::diagnosis;

int main(int argc, char** argv) {
  std::string effect = "none";
  std::vector<std::pair<std::string, double>> values;
  int jobs = 2;
  double seconds = 5.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--jobs" && i + 1 < argc) {
      jobs = std::atoi(argv[++i]);
    } else if (a == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (a.find('=') != std::string::npos) {
      values.emplace_back(a.substr(0, a.find('=')), std::atof(a.substr(a.find('=') + 1).c_str()));
    } else {
      effect = a;
    }
  }
  const sim::JointSimulatorConfig nominal = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  const EffectsCatalogue catalogue = loadEffectsCatalogue(defaultEffectsCataloguePath(), nominal);
  sim::JointSimulatorConfig truth = nominal;
  if (effect == "nominal") {
    // Slightly-off nominal parameters: inertia=, valveGain=, leadLagGain=.
    for (const auto& [k, v] : values) {
      if (k == "inertia") truth.inertia = v;
      if (k == "valveGain") truth.actuator.valve.gain = v;
      if (k == "leadLagGain") truth.actuator.controller.leadLagGain = v;
    }
  } else if (effect != "none") {
    const CandidateSpec* spec = catalogue.find(effect);
    if (spec == nullptr) {
      std::cerr << "unknown effect " << effect << "\n";
      return 2;
    }
    applyEffect(*spec, {}, &truth);
    for (const auto& [k, v] : values) setEffectParameter(effect, k, v, &truth);
  }
  JointControlLawConfig law;
  law.geometry = nominal.geometry;
  const char* diagKinds[] = {"standard", "step", "sine", "chirp", "reversals", "sine"};
  const char* heldKinds[] = {"prbs", "standard", "step", "chirp"};
  std::vector<RecordedRun> diagnosisRuns, heldOutRuns;
  for (int i = 0; i < 10; ++i) {
    const std::string kind = i < 6 ? diagKinds[i] : heldKinds[i - 6];
    sim::JointSimulatorConfig c = truth;
    c.sensors.seed = 100 + static_cast<std::uint64_t>(i);
    const auto trajectory = excitationTrajectory(kind, seconds, 1 + static_cast<unsigned>(i));
    const db::RigLog log =
        simulatedRigLog(c, law, *trajectory, seconds, trajectory->sample(0.0).position, kind);
    // BENCH_WRITE_DIR: also write the runs as rig-log CSV files (input for rigbench-cli diagnose).
    if (const char* dir = std::getenv("BENCH_WRITE_DIR")) {
      db::writeRigLogFile(log, std::string(dir) + "/" + kind + std::to_string(i) + ".csv");
    }
    RecordedRun run = recordedRunFromRigLog(log, kind + std::to_string(i) + ".csv", nominal);
    (i < 6 ? diagnosisRuns : heldOutRuns).push_back(std::move(run));
  }
  for (const auto& run : diagnosisRuns) {
    double peak = 0.0, peakGamma = 0.0;
    for (double v : run.measured.at("fs1")) peak = std::max(peak, std::abs(v));
    for (double v : run.measured.at("gamma")) peakGamma = std::max(peakGamma, std::abs(v));
    std::fprintf(stderr, "run %s: peak |fs1| %.1f N, peak |gamma| %.3f rad\n", run.name.c_str(),
                 peak, peakGamma);
  }
  if (std::getenv("BENCH_RUNS_ONLY") != nullptr) return 0;
  DiagnosisOptions options;
  options.jobs = jobs;
  options.progress = [](const std::string& line) { std::cerr << line << "\n"; };
  const auto start = std::chrono::steady_clock::now();
  const DiagnosisResult r = diagnose(diagnosisRuns, heldOutRuns, nominal, catalogue, options);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("truth: %s\nverdict: %s", effect.c_str(), r.verdict.kind.c_str());
  for (const auto& e : r.verdict.effects) std::printf(" %s", e.c_str());
  std::printf(" (confidence %.2f)\n", r.verdict.confidence);
  for (const auto& [k, v] : r.verdict.parameters) std::printf("  %s = %.6g\n", k.c_str(), v);
  for (const auto& c : r.candidates) {
    std::printf("  #%d %-32s fit %10.3f  held-out %10.3f  explained %6.2f  crit %10.1f\n", c.rank,
                c.name.c_str(), c.fitEnergy, c.heldOutEnergy, c.explained, c.criterion);
  }
  std::printf("held-out NRMSE %.4f -> %.4f (shrink %.2f)\n", r.heldOutNrmseBefore,
              r.heldOutNrmseAfter, r.heldOutShrink);
  std::printf(
      "diagnose 6 + 4 runs of %.1f s, %d jobs: %.1f s wall, %.1f s CPU; %lld "
      "simulations, %.0f simulated s; simulating %.1f CPU s = %.0f %% of the CPU time; "
      "%.0f simulated s per CPU s; on %d idle cores about %.1f s wall\n",
      seconds, jobs, wall, r.cpuSeconds, r.simulations, r.simulatedSeconds, r.simulationSeconds,
      100.0 * r.simulationSeconds / r.cpuSeconds, r.simulatedSeconds / r.simulationSeconds, jobs,
      r.cpuSeconds / jobs);
  return 0;
}
