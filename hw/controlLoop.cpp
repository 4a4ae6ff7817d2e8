#include "hw/controlLoop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <future>
#include <sstream>
#include <stdexcept>

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include "core/common/validation.h"

namespace rigbench::hw {

const char* toString(RunOutcome outcome) noexcept {
  switch (outcome) {
    case RunOutcome::Completed:
      return "completed";
    case RunOutcome::Aborted:
      return "aborted";
    case RunOutcome::Tripped:
      return "tripped";
    case RunOutcome::Refused:
      return "refused";
  }
  return "unknown";
}

bool ControlLoopConfig::isValid(std::string* error) const {
  Validator v("ControlLoopConfig");
  v.require(rateHz > 0.0 && rateHz <= kMaxControlRateHz, "rateHz", rateHz,
            "must lie in (0, 5000] Hz")
      .require(duration > 0.0 && duration <= kMaxRunDuration, "duration", duration,
               "must lie in (0, 86400] s (one day at most)")
      .require(priority >= 1 && priority <= 99, "priority", priority, "must lie in [1, 99]")
      .require(cpu >= -1, "cpu", cpu, "must be -1 (no pinning) or a CPU index >= 0")
      .require(overrunLogCapacity >= 1 && overrunLogCapacity <= kMaxOverrunLogCapacity,
               "overrunLogCapacity", static_cast<double>(overrunLogCapacity),
               "must lie in [1, 100000]")
      .positive("jitterBinWidth", jitterBinWidth)
      .require(jitterBins >= 1 && jitterBins <= kMaxJitterBins, "jitterBins",
               static_cast<double>(jitterBins), "must lie in [1, 1000000]")
      .require(startTolerance > 0.0, "startTolerance", startTolerance, "must be > 0 (inf: off)")
      .positive("moveToStartVelocity", moveToStartVelocity);
  return v.report(error);
}

namespace {
const ControlLoopConfig& validated(const ControlLoopConfig& c, const RigInterface& rig) {
  std::string error;
  if (!c.isValid(&error)) throw std::invalid_argument(error);
  if (c.asFastAsPossible && !rig.lockstep()) {
    throw std::invalid_argument(
        std::string("ControlLoopConfig.asFastAsPossible = true: backend '") + rig.name() +
        "' is not lockstep; only a lockstep backend may run "
        "without the wall clock");
  }
  return c;
}
}  // namespace

ControlLoop::ControlLoop(const ControlLoopConfig& config, JointControlLaw& law,
                         SafetySupervisor& supervisor, RigInterface& rig, Telemetry& telemetry)
    : config_(validated(config, rig)),
      period_(config.period()),
      supervisor_(supervisor),
      rig_(rig),
      telemetry_(telemetry),
      law_(law),
      tick_(law, supervisor, rig, telemetry),
      jitter_(config.jitterBinWidth, config.jitterBins),
      overrunLog_(config.overrunLogCapacity) {}

ControlLoop::~ControlLoop() {
  if (thread_.joinable()) {
    abort();
    thread_.join();
    supervisor_.disarm();
    telemetry_.seal(false);
  }
}

std::string ControlLoop::start() {
  if (running() || thread_.joinable()) {
    throw std::logic_error("ControlLoop.start: a run is already active");
  }
  result_ = ExperimentResult{};
  result_.rateHz = config_.rateHz;
  result_.asFastAsPossible = config_.asFastAsPossible;
  started_ = true;
  if (supervisor_.arm() != Status::Ok) {
    result_.outcome = RunOutcome::Refused;
    result_.warning = supervisor_.tripped()
                          ? "arm refused: a trip is latched (" + describe(supervisor_.lastTrip()) +
                                "); acknowledge it first"
                      : supervisor_.emergencyStopRequested()
                          ? "arm refused: the emergency stop is engaged; acknowledge it first"
                          : std::string("arm refused by backend '") + rig_.name() + "'";
    return result_.warning;
  }
  pause_.store(false);
  abort_.store(false);
  ticks_.store(0);
  overruns_.store(0);
  runPeriods_.store(0);
  jitter_.reset();
  overrunCount_ = 0;
  telemetry_.seal(true);
  dropsAtStart_.assign(telemetry_.consumerCount(), 0);
  for (std::size_t i = 0; i < telemetry_.consumerCount(); ++i) {
    dropsAtStart_[i] = telemetry_.drops(i);
  }

  // The thread owns the promise, so it may still be inside set_value() when start() returns.
  std::promise<void> setUpDone;
  std::future<void> setUp = setUpDone.get_future();
  running_.store(true, std::memory_order_release);
  try {
    thread_ = std::thread([this, done = std::move(setUpDone)]() mutable {
      setUpThread();
      done.set_value();
      loop();
      if (result_.memoryLocked) munlockall();
      running_.store(false, std::memory_order_release);
    });
  } catch (...) {  // the thread could not be created
    running_.store(false, std::memory_order_release);
    telemetry_.seal(false);
    supervisor_.disarm();
    started_ = false;
    throw;
  }
  setUp.wait();
  return result_.warning;
}

void ControlLoop::setUpThread() {
  std::string warning;
  auto add = [&warning](const std::string& w) {
    if (!warning.empty()) warning += "; ";
    warning += w;
  };
  if (config_.realtimePriority && !config_.asFastAsPossible) {
    sched_param param{};
    param.sched_priority = config_.priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
    result_.realtimeScheduling = err == 0;
    if (err != 0) {
      add("SCHED_FIFO priority " + std::to_string(config_.priority) + " refused (" +
          std::strerror(err) + "): running at normal priority, expect more jitter");
    }
  }
  if (config_.lockMemory) {
    result_.memoryLocked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    if (!result_.memoryLocked) {
      add(std::string("mlockall refused (") + std::strerror(errno) +
          "): memory may be paged out during the run");
    }
  }
  if (config_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    int err = EINVAL;
    if (config_.cpu < CPU_SETSIZE) {
      CPU_SET(static_cast<std::size_t>(config_.cpu), &set);
      err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    }
    result_.pinned = err == 0;
    if (err != 0) {
      add("pinning to CPU " + std::to_string(config_.cpu) + " refused (" + std::strerror(err) +
          "): the thread may migrate");
    }
  }
  result_.warning = warning;
}

namespace {

// Sleeps until `deadline` on an absolute timer. steady_clock is CLOCK_MONOTONIC with libstdc++ on
// Linux; std::this_thread::sleep_until converts to a relative sleep (libstdc++ 12), so a
// preemption between its clock read and the sleep would oversleep by that long.
void sleepUntil(std::chrono::steady_clock::time_point deadline) noexcept {
  const auto ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(deadline.time_since_epoch()).count();
  timespec at{};
  at.tv_sec = static_cast<time_t>(ns / 1000000000);
  at.tv_nsec = static_cast<long>(ns % 1000000000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {
  }
}

}  // namespace

void ControlLoop::loop() noexcept {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::nanoseconds(std::llround(1e9 / config_.rateHz));
  auto target =
      static_cast<std::uint64_t>(std::max(1LL, std::llround(config_.duration * config_.rateHz)));
  const bool fast = config_.asFastAsPossible;

  std::uint64_t tick = 0, elapsed = 0, runPeriods = 0;
  std::uint64_t skipped = 0, overruns = 0, pausedTicks = 0, pausedPeriods = 0;
  RunOutcome outcome = RunOutcome::Completed;
  Trip trip;
  const Clock::time_point start = Clock::now();
  Clock::time_point next = start;
  tick_.begin(0.0, config_.startTolerance, config_.moveToStart ? ramp_ : nullptr);
  bool extended = false;

  while (true) {
    if (abort_.load(std::memory_order_acquire)) {
      outcome = RunOutcome::Aborted;
      break;
    }
    const bool paused = pause_.load(std::memory_order_acquire);
    double now = static_cast<double>(elapsed) * period_;
    if (!fast) {
      sleepUntil(next);
      const Clock::time_point wake = Clock::now();
      const auto late = wake - next;
      now = std::chrono::duration<double>(wake - start).count();
      if (late >= period) {
        // Whole periods missed: skip them, keep the phase of the absolute deadlines.
        const auto missed = static_cast<std::uint64_t>(late / period);
        ++overruns;
        overruns_.store(overruns, std::memory_order_release);
        if (overrunCount_ < overrunLog_.size()) {
          overrunLog_[overrunCount_++] =
              OverrunRecord{now, tick, missed, std::chrono::duration<double>(late).count()};
        }
        // Periods past the end of the run are not counted: the run ends here.
        const std::uint64_t counted = paused ? missed : std::min(missed, target - runPeriods);
        elapsed += counted;
        skipped += counted;
        next += counted * period;
        if (paused) {
          pausedPeriods += counted;
        } else {
          runPeriods += counted;
        }
        runPeriods_.store(runPeriods, std::memory_order_release);
        if (runPeriods >= target) break;
      }
      // Only wake-ups that run a tick are measured (jitter.samples = ticks): one that skipped
      // past the end of the run above ran none.
      jitter_.record(std::chrono::duration<double>(late).count());
      tick_.setWakeLatency(std::chrono::duration<double>(late).count());
    }
    if (retune_ != nullptr)
      retune_->applyPending(law_, tick, static_cast<double>(runPeriods) * period_);
    trip = tick_.step(static_cast<double>(runPeriods) * period_, now, tick, paused);
    ++tick;
    ticks_.store(tick, std::memory_order_release);
    if (tick_.startRefused()) {  // the arm is not at the trajectory's start: nothing commanded
      outcome = RunOutcome::Refused;
      break;
    }
    if (!extended && ramp_ != nullptr && ramp_->rampDuration() > 0.0) {
      // A move to the start was prepended: the run lasts that much longer.
      extended = true;
      target += static_cast<std::uint64_t>(std::llround(ramp_->rampDuration() * config_.rateHz));
    }
    if (paused) {
      ++pausedTicks;
      ++pausedPeriods;
    }
    if (trip.tripped()) {
      outcome = RunOutcome::Tripped;
      break;
    }
    ++elapsed;
    if (!paused) ++runPeriods;
    runPeriods_.store(runPeriods, std::memory_order_release);
    next += period;
    if (runPeriods >= target) break;
  }

  if (outcome == RunOutcome::Aborted) rig_.safeState();
  result_.outcome = outcome;
  result_.trip = outcome == RunOutcome::Tripped ? trip : Trip{};
  result_.ticks = tick;
  result_.skippedPeriods = skipped;
  result_.overruns = overruns;
  result_.pausedTicks = pausedTicks;
  result_.pausedPeriods = pausedPeriods;
  result_.staleFrames = tick_.staleFrames();
  result_.runTime = static_cast<double>(runPeriods) * period_;
}

ExperimentResult ControlLoop::wait() {
  if (!started_) throw std::logic_error("ControlLoop.wait: start() was not called");
  started_ = false;
  if (!thread_.joinable()) return result_;  // refused at start
  thread_.join();
  supervisor_.disarm();
  telemetry_.seal(false);
  if (result_.outcome == RunOutcome::Refused && tick_.startRefused()) {
    std::ostringstream why;
    why << "refused at the start: the arm is at " << tick_.startAngle()
        << " rad and the trajectory starts at " << tick_.startTarget() << " rad, "
        << std::fabs(tick_.startAngle() - tick_.startTarget())
        << " rad apart (start tolerance loop.startTolerance = " << config_.startTolerance
        << " rad); nothing was commanded: move the arm to the start first";
    result_.warning = why.str() + (result_.warning.empty() ? "" : "; " + result_.warning);
  }
  if (ramp_ != nullptr && ramp_->rampDuration() > 0.0) {
    std::ostringstream moved;
    moved << "moved to the start first: " << ramp_->from() << " -> " << ramp_->to()
          << " rad at up to " << config_.moveToStartVelocity << " rad/s in "
          << ramp_->rampDuration() << " s; the run was extended by that long";
    result_.warning = moved.str() + (result_.warning.empty() ? "" : "; " + result_.warning);
  }
  result_.jitter = jitter_.stats();
  result_.overrunLog.assign(overrunLog_.begin(),
                            overrunLog_.begin() + static_cast<std::ptrdiff_t>(overrunCount_));
  result_.drops.clear();
  for (std::size_t i = 0; i < telemetry_.consumerCount(); ++i) {
    const std::uint64_t before = i < dropsAtStart_.size() ? dropsAtStart_[i] : 0;
    result_.drops.push_back({telemetry_.consumerName(i), telemetry_.drops(i) - before});
  }
  return result_;
}

void ControlLoop::attachRetuneChannel(RetuneChannel* channel) {
  if (running() || thread_.joinable()) {
    throw std::logic_error("ControlLoop.attachRetuneChannel: a run is active");
  }
  retune_ = channel;
}

void ControlLoop::attachDirectCommand(const DirectCommandSource* source) {
  if (running()) throw std::logic_error("ControlLoop.attachDirectCommand: a run is active");
  tick_.setDirectCommand(source);
}

void ControlLoop::attachStartRamp(StartRamp* ramp) {
  if (running() || thread_.joinable()) {
    throw std::logic_error("ControlLoop.attachStartRamp: a run is active");
  }
  ramp_ = ramp;
}

ExperimentResult ControlLoop::run() {
  start();
  return wait();
}

}  // namespace rigbench::hw
