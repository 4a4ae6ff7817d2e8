// Jitter of the 1 kHz control loop under load, next to the machine's own wake-up latency.
//
// Two phases in one run, one after the other, each `--seconds` long, on threads with the same
// settings (SCHED_FIFO priority 80 and mlockall when permitted, optional pinning):
//   1. bare: clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME) to absolute deadlines, nothing else;
//   2. loop: hw::ControlLoop on the wall clock (hw::runExperiment) driving sim::SimulatedRig (the
//      full nonlinear joint simulator: the plant runs inside write()), PD on a 0.5 Hz sinusoid,
//      with a telemetry consumer drained at 25 Hz (a live plot's rate) and a db::RunRecorder
//      recording into a scratch SQLite file through a second consumer and a pump thread.
// Prints p50 / p99 / p99.9 / max wake-up latency of both (the same 1 us histogram,
// hw::JitterHistogram), their ratio, overruns, telemetry and recorder drops, the loop's compute
// time per tick as a fraction of the period, and the machine's conditions.
//
//   loopJitterBench [--seconds=10] [--rate=1000] [--cpu=-1] [--no-realtime]
//
// Asserts nothing; exits 1 only when the loop did not complete.
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <pthread.h>
#include <sched.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <sys/utsname.h>
#include <unistd.h>

#include "db/runRecorder.h"
#include "hw/experiment.h"
#include "hw/jitterStatistics.h"
#include "sim/actuatorConfig.h"
#include "sim/jointConfig.h"
#include "sim/jointExperiments.h"
#include "sim/simulatedRig.h"

namespace {

using namespace rigbench;

struct Options {
  double seconds = 10.0;
  double rateHz = 1000.0;
  int cpu = -1;
  bool realtime = true;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&a](const char* key) -> const char* {
      const std::size_t n = std::strlen(key);
      return a.compare(0, n, key) == 0 ? a.c_str() + n : nullptr;
    };
    if (const char* v = value("--seconds=")) {
      o.seconds = std::atof(v);
    } else if (const char* r = value("--rate=")) {
      o.rateHz = std::atof(r);
    } else if (const char* c = value("--cpu=")) {
      o.cpu = std::atoi(c);
    } else if (a == "--no-realtime") {
      o.realtime = false;
    } else {
      throw std::invalid_argument("loopJitterBench: unknown argument '" + a +
                                  "' (--seconds=S --rate=HZ --cpu=N --no-realtime)");
    }
  }
  if (!(o.seconds > 0.0) || !(o.rateHz > 0.0 && o.rateHz <= hw::kMaxControlRateHz)) {
    throw std::invalid_argument("loopJitterBench: --seconds must be > 0 and --rate in (0, 5000]");
  }
  return o;
}

double monotonic() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

/// Quantile of a sample set (sorted in place), nearest rank.
double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

// ---- phase 1: the bare loop --------------------------------------------------------------------

struct BareResult {
  hw::JitterStats jitter;
  std::uint64_t overruns = 0;
  bool fifo = false, locked = false, pinned = false;
};

BareResult bareLoop(const Options& o) {
  BareResult r;
  hw::JitterHistogram histogram;  // the control loop's own: 1 us bins, 20 ms range
  std::thread t([&] {
    if (o.realtime) {
      sched_param p{};
      p.sched_priority = 80;
      r.fifo = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
    }
    r.locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    if (o.cpu >= 0) {
      cpu_set_t set;
      CPU_ZERO(&set);
      CPU_SET(static_cast<std::size_t>(o.cpu), &set);
      r.pinned = pthread_setaffinity_np(pthread_self(), sizeof(set), &set) == 0;
    }
    const long long period = std::llround(1e9 / o.rateHz);
    const auto ticks = static_cast<long long>(std::llround(o.seconds * o.rateHz));
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    auto advance = [&next](long long ns) {
      next.tv_nsec += ns;
      while (next.tv_nsec >= 1000000000L) {
        next.tv_nsec -= 1000000000L;
        ++next.tv_sec;
      }
    };
    for (long long k = 0; k < ticks; ++k) {
      advance(period);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
      }
      timespec now{};
      clock_gettime(CLOCK_MONOTONIC, &now);
      const long long late =
          (now.tv_sec - next.tv_sec) * 1000000000LL + (now.tv_nsec - next.tv_nsec);
      histogram.record(1e-9 * static_cast<double>(late));
      if (late >= period) {  // as the control loop: skip the missed periods, keep the phase
        ++r.overruns;
        const long long missed = late / period;
        advance(missed * period);
        k += missed;
      }
    }
    if (r.locked) munlockall();
  });
  t.join();
  r.jitter = histogram.stats();
  return r;
}

// ---- phase 2: the control loop -----------------------------------------------------------------

/// Times each tick on the control thread: read() entry to write() entry is the loop's own
/// compute (velocity filter, trajectory, controller, allocation, supervisor); write() itself is
/// the simulated plant's step, which a real rig does not spend. Storage preallocated.
class TimingRig final : public RigInterface {
 public:
  TimingRig(RigInterface& inner, std::size_t capacity) : inner_(inner) {
    compute_.reserve(capacity);
    plant_.reserve(capacity);
  }
  Status read(SensorFrame* out) noexcept override {
    readAt_ = monotonic();
    return inner_.read(out);
  }
  Status write(const CommandFrame& command) noexcept override {
    const double start = monotonic();
    const Status s = inner_.write(command);
    if (compute_.size() < compute_.capacity()) {
      compute_.push_back(start - readAt_);
      plant_.push_back(monotonic() - start);
    }
    return s;
  }
  Status arm() override { return inner_.arm(); }
  Status disarm() noexcept override { return inner_.disarm(); }
  void safeState() noexcept override { inner_.safeState(); }
  const char* name() const override { return inner_.name(); }
  bool lockstep() const override { return inner_.lockstep(); }

  std::vector<double>& compute() { return compute_; }
  std::vector<double>& plant() { return plant_; }

 private:
  RigInterface& inner_;
  double readAt_ = 0.0;
  std::vector<double> compute_, plant_;
};

struct LoopRun {
  hw::ExperimentResult result;
  std::uint64_t plotSamples = 0;
  std::uint64_t recorderDrops = 0;
  std::uint64_t framesCommitted = 0;
  std::vector<double> compute, plant;
};

LoopRun controlLoop(const Options& o) {
  // The plant's control period follows --rate (the simulator refuses a rate that is not a whole
  // number of its 0.2 ms plant steps).
  sim::JointSimulatorConfig config = sim::loadJointSimulatorConfig(sim::defaultRigFile());
  config.controlPeriod = 1.0 / o.rateHz;
  sim::SimulatedRig simulated(config, 0.3);
  TimingRig rig(simulated, static_cast<std::size_t>(o.seconds * o.rateHz) + 16);

  hw::Experiment e;
  e.name = "loop jitter bench";
  e.backend = simulated.name();
  e.law = sim::standardControlLaw(config, ControllerKind::Pd);
  e.trajectory.kind = hw::TrajectoryKind::Sinusoid;
  e.trajectory.offset = 0.3;
  e.trajectory.amplitude = 0.2;
  e.trajectory.frequencyHz = 0.5;
  e.trajectory.duration = o.seconds;
  e.loop.rateHz = o.rateHz;
  e.loop.duration = o.seconds;
  e.checks.settleMargin = 0.0;  // the sinusoid runs to the end of the run: nothing to settle
  e.loop.realtimePriority = o.realtime;
  e.loop.cpu = o.cpu;

  hw::Telemetry telemetry;
  hw::Telemetry::Ring& plot = telemetry.addConsumer("live plot", 1 << 12);
  hw::Telemetry::Ring& record = telemetry.addConsumer("recorder", 1 << 15);

  namespace fs = std::filesystem;
  std::string dir = (fs::temp_directory_path() / "rigbench-jitter-XXXXXX").string();
  if (mkdtemp(dir.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  db::RunRecorder recorder(dir + "/runs.sqlite");
  db::RunSpec spec;
  spec.controller = "pd";
  spec.backend = simulated.name();
  spec.sampleRateHz = o.rateHz;
  const std::vector<db::ChannelSpec> channels = {
      {"t", "s", o.rateHz},      {"gamma_des", "rad", o.rateHz}, {"gamma", "rad", o.rateHz},
      {"f1_cmd", "N", o.rateHz}, {"f2_cmd", "N", o.rateHz},      {"lvdt1", "m", o.rateHz},
      {"lvdt2", "m", o.rateHz},  {"fs1", "N", o.rateHz},         {"fs2", "N", o.rateHz}};
  recorder.begin(spec, channels);

  LoopRun out;
  std::atomic<bool> done{false};
  std::thread plotter([&] {  // a live plot: wakes at 25 Hz and drains what arrived
    hw::TelemetrySample s;
    while (!done.load(std::memory_order_acquire)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(40));
      while (plot.tryPop(&s, 1)) ++out.plotSamples;
    }
  });
  std::thread pump([&] {  // the recorder's pump, as app/session/experimentSession.cpp runs it
    hw::TelemetrySample s;
    for (;;) {
      const bool last = done.load(std::memory_order_acquire);
      while (record.tryPop(&s, 1)) {
        const double frame[] = {
            s.time,    s.desiredAngle, s.angle,          s.forceCommand[0], s.forceCommand[1],
            s.lvdt[0], s.lvdt[1],      s.sensedForce[0], s.sensedForce[1]};
        recorder.appendFrame(frame, sizeof frame / sizeof frame[0]);
      }
      if (last) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  try {
    out.result = hw::runExperiment(e, rig, telemetry);
  } catch (...) {
    done.store(true);
    plotter.join();
    pump.join();
    throw;
  }
  done.store(true, std::memory_order_release);
  plotter.join();
  pump.join();
  db::RunOutcome outcome;
  outcome.status = out.result.outcome == hw::RunOutcome::Completed ? db::RunStatus::Completed
                                                                   : db::RunStatus::Aborted;
  recorder.finish(outcome);
  out.recorderDrops = recorder.framesDropped();
  out.framesCommitted = recorder.framesCommitted();
  out.compute = std::move(rig.compute());
  out.plant = std::move(rig.plant());
  std::error_code ignored;
  fs::remove_all(dir, ignored);
  return out;
}

// ---- report ------------------------------------------------------------------------------------

std::string yesNo(bool granted) { return granted ? "granted" : "refused"; }

void printLatency(const char* what, const hw::JitterStats& j, std::uint64_t overruns) {
  std::printf("  %-26s %8.1f %8.1f %8.1f %8.1f %8.1f %9llu\n", what, 1e6 * j.p50, 1e6 * j.p99,
              1e6 * j.p999, 1e6 * j.max, 1e6 * j.mean, static_cast<unsigned long long>(overruns));
}

void printTimes(const char* what, std::vector<double>& v, double period) {
  const double med = quantile(v, 0.5), p99 = quantile(v, 0.99), max = v.empty() ? 0.0 : v.back();
  std::printf("  %-46s %8.2f %8.2f %8.2f    %5.2f%% %5.2f%% %5.2f%%\n", what, 1e6 * med, 1e6 * p99,
              1e6 * max, 100.0 * med / period, 100.0 * p99 / period, 100.0 * max / period);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const Options o = parse(argc, argv);
    utsname u{};
    uname(&u);
    double load[3] = {0.0, 0.0, 0.0};
    getloadavg(load, 3);
    std::printf("loopJitterBench: %.1f s per phase at %.0f Hz (period %.0f us)\n", o.seconds,
                o.rateHz, 1e6 / o.rateHz);
    std::printf("machine: %s %s %s, %ld CPUs online, load average %.2f %.2f %.2f at start\n",
                u.sysname, u.release, u.machine, sysconf(_SC_NPROCESSORS_ONLN), load[0], load[1],
                load[2]);

    const BareResult bare = bareLoop(o);
    const LoopRun loop = controlLoop(o);
    const hw::ExperimentResult& r = loop.result;
    getloadavg(load, 3);

    std::printf(
        "conditions (bare / loop): SCHED_FIFO 80 %s / %s, mlockall %s / %s, CPU pinning %s\n",
        o.realtime ? yesNo(bare.fifo).c_str() : "not asked",
        o.realtime ? yesNo(r.realtimeScheduling).c_str() : "not asked", yesNo(bare.locked).c_str(),
        yesNo(r.memoryLocked).c_str(),
        o.cpu < 0 ? "none" : (std::to_string(o.cpu) + (r.pinned ? "" : " refused")).c_str());
    if (!r.warning.empty()) std::printf("loop warning: %s\n", r.warning.c_str());
    std::printf(
        "loop: sim::SimulatedRig (full joint simulator in write()), PD on a 0.5 Hz sinusoid, "
        "outcome %s, %llu ticks, %llu skipped periods; load average %.2f at the end\n",
        hw::toString(r.outcome), static_cast<unsigned long long>(r.ticks),
        static_cast<unsigned long long>(r.skippedPeriods), load[0]);
    std::printf("\nwake-up latency past the deadline [us]\n");
    std::printf("  %-26s %8s %8s %8s %8s %8s %9s\n", "", "p50", "p99", "p99.9", "max", "mean",
                "overruns");
    printLatency("bare clock_nanosleep", bare.jitter, bare.overruns);
    printLatency("control loop", r.jitter, r.overruns);
    auto ratio = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };
    std::printf("  %-26s %8.2f %8.2f %8.2f %8.2f %8.2f\n", "ratio loop / bare",
                ratio(r.jitter.p50, bare.jitter.p50), ratio(r.jitter.p99, bare.jitter.p99),
                ratio(r.jitter.p999, bare.jitter.p999), ratio(r.jitter.max, bare.jitter.max),
                ratio(r.jitter.mean, bare.jitter.mean));
    std::printf("\ntelemetry: ");
    for (const auto& d : r.drops) {
      std::printf("%s drops %llu; ", d.name.c_str(), static_cast<unsigned long long>(d.drops));
    }
    std::printf(
        "live plot drained %llu samples at 25 Hz; RunRecorder drops %llu, frames "
        "committed %llu\n",
        static_cast<unsigned long long>(loop.plotSamples),
        static_cast<unsigned long long>(loop.recorderDrops),
        static_cast<unsigned long long>(loop.framesCommitted));
    const double period = 1.0 / o.rateHz;
    std::printf("\ntime per tick [us] and as a fraction of the period\n");
    std::printf("  %-46s %8s %8s %8s    %6s %6s %6s\n", "", "median", "p99", "max", "median", "p99",
                "max");
    std::vector<double> compute = loop.compute, plant = loop.plant;
    std::vector<double> total(compute.size());
    for (std::size_t i = 0; i < compute.size(); ++i) total[i] = compute[i] + plant[i];
    printTimes("loop compute (read -> write: law, supervisor)", compute, period);
    printTimes("simulated plant step (inside write)", plant, period);
    printTimes("both", total, period);
    return r.outcome == hw::RunOutcome::Completed ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
