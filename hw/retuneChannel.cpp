#include "hw/retuneChannel.h"

namespace rigbench::hw {

RetuneChannel::RetuneChannel(const JointControlLawConfig& running) : offered_(running) {
  slotFree_.fill(true);
}

std::uint64_t RetuneChannel::offer(const JointControlLawConfig& next, std::string* error) {
  if (!isRetunable(offered_, next, error)) return 0;
  std::uint32_t slot = 0;
  while (slot < kSlots && !slotFree_[slot]) ++slot;
  if (slot == kSlots) {
    if (error) {
      *error = "RetuneChannel: " + std::to_string(kSlots) +
               " changes are still waiting for the control thread; try again";
    }
    return 0;
  }
  slots_[slot] = next;
  const Queued q{slot, nextId_};
  // Cannot fail: at most kSlots entries are ever queued and the ring holds twice that.
  if (!queued_.tryPush(q)) {
    if (error) *error = "RetuneChannel: hand-off ring full";
    return 0;
  }
  slotFree_[slot] = false;
  offered_ = next;
  ++inFlight_;
  return nextId_++;
}

int RetuneChannel::applyPending(JointControlLaw& law, std::uint64_t tick, double runTime) noexcept {
  int applied = 0;
  Queued q{};
  while (queued_.tryPop(&q, 1)) {
    law.retune(slots_[q.slot]);
    // Cannot fail for the same reason; a full ring would only lose the report, not the change.
    applied_.tryPush(Applied{q.slot, RetuneRecord{q.id, tick, runTime}});
    ++applied;
  }
  return applied;
}

bool RetuneChannel::collectApplied(RetuneRecord* out) noexcept {
  Applied a{};
  if (!applied_.tryPop(&a, 1)) return false;
  slotFree_[a.slot] = true;
  --inFlight_;
  *out = a.record;
  return true;
}

}  // namespace rigbench::hw
