#pragma once
/// @file controlLoop.h
/// The periodic control thread: absolute deadlines on steady_clock, overrun counting, jitter
/// statistics, SCHED_FIFO / mlockall / CPU pinning when permitted, pause and abort from any
/// thread, and an as-fast-as-possible mode for lockstep backends.

#include <atomic>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include "core/control/jointControlLaw.h"
#include "core/control/rigInterface.h"
#include "hw/controlTick.h"
#include "hw/jitterStatistics.h"
#include "hw/retuneChannel.h"
#include "hw/runResult.h"
#include "hw/safetySupervisor.h"
#include "hw/startRamp.h"
#include "hw/telemetry.h"

namespace rigbench::hw {

/// Largest control rate the loop accepts [Hz].
inline constexpr double kMaxControlRateHz = 5000.0;
/// Longest run the loop accepts [s] (one day; 4.3e8 ticks at 5 kHz, far from any overflow).
inline constexpr double kMaxRunDuration = 86400.0;
/// Largest overrun log (records of 32 bytes: 3.2 MB).
inline constexpr std::size_t kMaxOverrunLogCapacity = 100000;
/// Most jitter histogram bins (8 bytes each: 8 MB; 1 s of range at the default 1 us width).
inline constexpr std::size_t kMaxJitterBins = 1000000;

struct ControlLoopConfig {
  double rateHz = 1000.0;  ///< [Hz] in (0, 5000]; the control law's sample time must match
  double duration = 2.5;   ///< [s] in (0, kMaxRunDuration]: run time (pauses excluded)
  /// Run without the wall clock, one tick right after the other; only for lockstep backends.
  /// No real-time priority is requested in this mode (a busy loop at SCHED_FIFO would starve the
  /// machine) and no jitter is measured.
  bool asFastAsPossible = false;
  bool realtimePriority = true;  ///< request SCHED_FIFO at `priority` (warns when refused)
  int priority = 80;             ///< SCHED_FIFO priority, in [1, 99]
  bool lockMemory = true;  ///< mlockall(MCL_CURRENT | MCL_FUTURE) for the run (warns when refused)
  int cpu = -1;            ///< CPU to pin the control thread to; -1: no pinning
  std::size_t overrunLogCapacity =
      1024;  ///< overruns recorded with time stamps, [1, kMaxOverrunLogCapacity]; all are counted
  double jitterBinWidth = 1e-6;  ///< [s] > 0, histogram resolution
  /// [1, kMaxJitterBins]; range = bins * width (20 ms by default)
  std::size_t jitterBins = 20000;
  /// [rad] > 0, inf: off. At the run's first fresh frame the measured joint angle must lie within
  /// this of the trajectory's start; otherwise nothing is commanded, the rig goes to its safe
  /// state and the run ends with outcome Refused, the warning naming both angles (no move to the
  /// start at full force: an arm at rest at 0.4 rad was once driven to 0 rad with both actuators
  /// saturated).
  double startTolerance = 0.01;
  /// Instead of refusing an arm away from the start, prepend a slow move to it (needs a StartRamp
  /// attached with attachStartRamp(); the run is extended by the ramp's duration, and the warning
  /// says so).
  bool moveToStart = false;
  /// [rad/s] > 0: peak velocity of that move (a half cosine; for 0.4 rad at 0.1 rad/s it lasts
  /// 6.3 s with a peak acceleration of 0.05 rad/s^2, far from the force limits).
  double moveToStartVelocity = 0.1;

  /// @return false, with every broken rule (field, value, rule) in `error`.
  bool isValid(std::string* error) const;

  double period() const { return 1.0 / rateHz; }
};

/// Runs ControlTick periodically on its own thread.
///
/// Setup (constructor, start(), wait(), run()) may allocate and throw; the loop itself allocates
/// nothing, takes no lock and does no I/O: its storage (histogram, overrun log) is allocated by
/// the constructor. pause(), abort(), running(), ticks() and runTime() may be called from any
/// thread. Not copyable; the destructor aborts and joins a running loop.
class ControlLoop {
 public:
  /// References must outlive the loop. The control law must have been built with a sample time
  /// equal to the loop period.
  /// @throws std::invalid_argument for an invalid configuration, or asFastAsPossible with a
  ///   backend that is not lockstep.
  ControlLoop(const ControlLoopConfig& config, JointControlLaw& law, SafetySupervisor& supervisor,
              RigInterface& rig, Telemetry& telemetry);
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;
  ~ControlLoop();

  /// Arms the rig through the supervisor, seals the telemetry and starts the control thread.
  /// When arming is refused no thread starts and wait() returns outcome Refused.
  /// @return the warnings of the thread's set-up, e.g. "SCHED_FIFO refused (Operation not
  ///   permitted): running at normal priority" (empty when everything asked for was granted).
  /// @throws std::logic_error when a run is already active.
  std::string start();

  /// Waits for the run to end (joins the thread), disarms, and returns the result.
  /// @throws std::logic_error when start() was not called.
  ExperimentResult wait();

  /// start() then wait().
  ExperimentResult run();

  /// Parameter changes while armed: from the next start() on, every tick first applies the
  /// changes queued in `channel` (which must outlive the run), so a change takes effect at a tick
  /// boundary and never in the middle of one. nullptr detaches.
  /// @throws std::logic_error while a run is active.
  void attachRetuneChannel(RetuneChannel* channel);

  /// The ramp the control law's trajectory runs through (it must be the law's trajectory), used
  /// when moveToStart is set. nullptr detaches. @throws std::logic_error while a run is active.
  void attachStartRamp(StartRamp* ramp);
  /// A direct-command run (hw/directCommand.h): every tick writes `source`'s command instead of
  /// the law's (nullptr: the law's). Must outlive the run. @throws std::logic_error while a run
  /// is active.
  void attachDirectCommand(const DirectCommandSource* source);

  /// Pauses (true) or resumes (false): while paused the run time and the trajectory stop, the
  /// joint is held at the desired angle of the pause instant, and supervision and telemetry go
  /// on. Any thread.
  void pause(bool paused) noexcept { pause_.store(paused, std::memory_order_release); }
  /// Ends the run at the next tick with outcome Aborted (safe state, disarm). Any thread.
  void abort() noexcept { abort_.store(true, std::memory_order_release); }

  bool running() const noexcept { return running_.load(std::memory_order_acquire); }
  /// Ticks executed so far in this run (any thread).
  std::uint64_t ticks() const noexcept { return ticks_.load(std::memory_order_acquire); }
  /// Overruns of the current (or last) run so far (any thread).
  std::uint64_t overruns() const noexcept { return overruns_.load(std::memory_order_acquire); }
  /// Run time reached so far [s] (any thread).
  double runTime() const noexcept {
    return static_cast<double>(runPeriods_.load(std::memory_order_acquire)) * period_;
  }

  const ControlLoopConfig& config() const { return config_; }

 private:
  void threadMain();
  void setUpThread();  // scheduling, memory lock, pinning; fills result_ flags and warning
  void loop() noexcept;

  ControlLoopConfig config_;
  double period_;
  SafetySupervisor& supervisor_;
  RigInterface& rig_;
  Telemetry& telemetry_;
  JointControlLaw& law_;
  RetuneChannel* retune_ = nullptr;
  StartRamp* ramp_ = nullptr;
  ControlTick tick_;
  JitterHistogram jitter_;
  std::vector<OverrunRecord> overrunLog_;  // sized at construction; overrunCount_ entries used
  std::size_t overrunCount_ = 0;
  std::vector<std::uint64_t> dropsAtStart_;

  std::thread thread_;
  bool started_ = false;
  ExperimentResult result_;
  std::atomic<bool> pause_{false};
  std::atomic<bool> abort_{false};
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> ticks_{0};
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<std::uint64_t> runPeriods_{0};
};

}  // namespace rigbench::hw
