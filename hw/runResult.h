#pragma once
/// @file runResult.h
/// What one run of the control loop (one experiment) ends with.

#include <cstdint>
#include <string>
#include <vector>

#include "hw/jitterStatistics.h"
#include "hw/safetySupervisor.h"

namespace rigbench::hw {

/// How a run ended.
enum class RunOutcome : std::uint8_t {
  Completed,  ///< the duration was reached
  Aborted,    ///< the operator aborted it
  Tripped,    ///< the safety supervisor tripped (the trip record says why)
  Refused,    ///< never started: arming was refused (a latched trip, the emergency stop, or the
              ///< backend)
};

/// "completed", "aborted", "tripped", "refused".
const char* toString(RunOutcome outcome) noexcept;

/// One overrun: the loop woke a whole period (or more) late and skipped the missed periods.
struct OverrunRecord {
  double time = 0.0;                ///< [s] wall time since the run started, at the late wake-up
  std::uint64_t tick = 0;           ///< the tick that ran late
  std::uint64_t missedPeriods = 0;  ///< periods skipped (>= 1)
  double lateness = 0.0;            ///< [s] wake-up past the deadline
};

/// Telemetry samples one consumer lost during the run (0 in normal operation).
struct ConsumerDrops {
  std::string name;
  std::uint64_t drops = 0;
};

/// The result of one run. Counting rules: every period from the start to the end of the run is
/// either a tick or a skipped period, and either counts towards the run time or was paused:
/// ticks + skippedPeriods = runTime * rateHz + pausedPeriods.
struct ExperimentResult {
  RunOutcome outcome = RunOutcome::Refused;
  Trip trip;                         ///< tripped() true exactly when outcome == Tripped
  JitterStats jitter;                ///< wake-up latency (no samples when run as fast as possible)
  std::uint64_t ticks = 0;           ///< ticks executed
  std::uint64_t skippedPeriods = 0;  ///< periods skipped after overruns
  std::uint64_t overruns = 0;        ///< late wake-ups of a period or more
  std::uint64_t pausedTicks = 0;     ///< ticks run while paused
  std::uint64_t pausedPeriods = 0;   ///< periods elapsed while paused (ticks and skipped ones)
  std::uint64_t staleFrames = 0;     ///< ticks without a fresh sensor frame
  std::vector<OverrunRecord> overrunLog;  ///< the first overruns, up to the configured capacity
  std::vector<ConsumerDrops> drops;       ///< per telemetry consumer, in registration order
  double runTime = 0.0;                   ///< [s] run time reached (excludes pauses)
  double rateHz = 0.0;                    ///< loop rate
  bool asFastAsPossible = false;          ///< lockstep run without the wall clock
  bool realtimeScheduling = false;        ///< SCHED_FIFO was granted
  bool memoryLocked = false;              ///< mlockall succeeded
  bool pinned = false;                    ///< the thread was pinned to the requested CPU
  std::string warning;                    ///< what was refused at start (empty when all granted)
};

}  // namespace rigbench::hw
