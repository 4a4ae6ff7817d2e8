#pragma once
/// @file retuneChannel.h
/// Parameter changes made while a run is armed: checked on the operator's side, handed to the
/// control thread through lock-free rings, applied at a tick boundary, and reported back with the
/// tick and run time at which they took effect (so each can be recorded as an event of the run).

#include <array>
#include <cstdint>
#include <string>

#include "core/common/spscRing.h"
#include "core/control/jointControlLaw.h"

namespace rigbench::hw {

/// Where and when a change took effect.
struct RetuneRecord {
  std::uint64_t id = 0;    ///< what offer() returned
  std::uint64_t tick = 0;  ///< the first tick that ran with the new configuration
  double runTime = 0.0;    ///< [s] the run (trajectory) time of that tick
};

/// The hand-off of JointControlLawConfig changes to a running control law.
///
/// Two parties: the operator's thread (one thread: offer(), collectApplied(), offered()) and the
/// control thread (applyPending()). Configurations travel in kSlots preallocated slots; a slot is
/// the operator side's again once its change has been applied and collected, so nothing is ever
/// overwritten in flight and no change is lost: when all slots are in flight, offer() refuses.
/// Not copyable or movable (both threads hold references).
class RetuneChannel {
 public:
  static constexpr std::size_t kSlots = 4;

  /// @param running the configuration the law was built with (the base of the first change).
  explicit RetuneChannel(const JointControlLawConfig& running);
  RetuneChannel(const RetuneChannel&) = delete;
  RetuneChannel& operator=(const RetuneChannel&) = delete;

  /// Operator side: checks `next` against the last configuration offered (isRetunable) and queues
  /// it for the control thread. Setup code: may allocate.
  /// @return the change's id (> 0), or 0 with the reason in `error`: `next` invalid, a part fixed
  ///   for the run changed, or kSlots changes still in flight.
  std::uint64_t offer(const JointControlLawConfig& next, std::string* error);

  /// Control thread, at a tick boundary: applies every queued change in order
  /// (JointControlLaw::retune) and records that it took effect at (`tick`, `runTime`).
  /// @return the number of changes applied.
  /// @note real-time safe: no allocation, no locks, no I/O; never throws.
  int applyPending(JointControlLaw& law, std::uint64_t tick, double runTime) noexcept;

  /// Operator side: the next change that took effect, oldest first; frees its slot.
  /// @return false when there is none (yet).
  bool collectApplied(RetuneRecord* out) noexcept;

  /// Operator side: the configuration after every change offered so far.
  const JointControlLawConfig& offered() const { return offered_; }
  /// Operator side: changes offered but not yet collected.
  std::size_t inFlight() const { return inFlight_; }

 private:
  struct Applied {
    std::uint32_t slot;
    RetuneRecord record;
  };
  struct Queued {
    std::uint32_t slot;
    std::uint64_t id;
  };

  std::array<JointControlLawConfig, kSlots> slots_;
  std::array<bool, kSlots> slotFree_{};  // operator side only
  SpscRing<Queued> queued_{8};           // operator -> control thread
  SpscRing<Applied> applied_{8};         // control thread -> operator
  JointControlLawConfig offered_;
  std::uint64_t nextId_ = 1;
  std::size_t inFlight_ = 0;
};

}  // namespace rigbench::hw
