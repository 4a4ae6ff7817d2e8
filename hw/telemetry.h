#pragma once
/// @file telemetry.h
/// Telemetry from the control thread to its consumers (live plots, the run recorder): one
/// lock-free single-producer/single-consumer ring per consumer. A full ring drops that sample for
/// that consumer only and counts it; the control thread never waits.

#include <array>
#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/common/spscRing.h"
#include "core/common/status.h"

namespace rigbench::hw {

/// What the control thread publishes every tick. SI units; index 0 is actuator 1.
///
/// A tick without a fresh sensor frame (the read failed or brought the previous frame again)
/// commands nothing and is still published, with fresh = false: its time and tick are set, every
/// measured, desired and commanded value is NaN (not known at this tick; never 0), contact and
/// saturated are false, and staleTicks counts it.
struct TelemetrySample {
  double time = 0.0;                 ///< [s] run time (the trajectory's clock; stops while paused)
  std::uint64_t tick = 0;            ///< control tick index
  double desiredAngle = 0.0;         ///< [rad]
  double desiredVelocity = 0.0;      ///< [rad/s]
  double desiredAcceleration = 0.0;  ///< [rad/s^2]
  double angle = 0.0;                ///< [rad] measured gamma
  double velocity = 0.0;             ///< [rad/s] estimated gamma'
  double torque = 0.0;               ///< [N m] commanded joint torque
  std::array<double, 2> forceCommand{};  ///< [N] force set-points sent
  std::array<double, 2> sensedForce{};   ///< [N] load cells
  std::array<double, 2> lvdt{};          ///< [m]
  /// [A] valve currents, when the backend measures them (NaN otherwise).
  std::array<double, 2> valveCurrent{std::numeric_limits<double>::quiet_NaN(),
                                     std::numeric_limits<double>::quiet_NaN()};
  /// [A] valve currents commanded at this tick: the command's currents in a direct
  /// (CommandMode::ValveCurrent) run, 0 after a trip (the rig holds its safe state); NaN in a
  /// Force-mode run (the rig's analog force loops set the current, the program does not know it).
  std::array<double, 2> valveCurrentCommand{std::numeric_limits<double>::quiet_NaN(),
                                            std::numeric_limits<double>::quiet_NaN()};
  bool contact = false;        ///< contact detected
  bool saturated = false;      ///< a force command was clipped
  bool paused = false;         ///< the run was paused at this tick
  Status status = Status::Ok;  ///< the control law's status
  /// [s] the tick's wake-up past its deadline (NaN when run as fast as possible): consumers can
  /// show the jitter while the run goes (the loop's own histogram is read at its end).
  double wakeLatency = std::numeric_limits<double>::quiet_NaN();
  bool fresh = true;             ///< this tick had a fresh sensor frame (false: values are NaN)
  std::uint64_t staleTicks = 0;  ///< ticks of the run so far without a fresh frame (this one too)
};

/// The fan-out: consumers register before a run; during the run push() offers every sample to
/// every consumer's ring.
///
/// Threading: addConsumer() on the setup thread while not sealed; push() on the control thread;
/// each consumer pops its own ring from its own thread. Not copyable or movable (the rings are
/// shared by reference).
class Telemetry {
 public:
  using Ring = SpscRing<TelemetrySample>;

  Telemetry() = default;
  Telemetry(const Telemetry&) = delete;
  Telemetry& operator=(const Telemetry&) = delete;

  /// Registers a consumer with a ring of `capacity` samples (rounded up to a power of two).
  /// Setup code (allocates).
  /// @return the consumer's ring, valid as long as this Telemetry; the consumer pops from it.
  /// @throws std::invalid_argument for an empty name or capacity 0; std::logic_error while a run
  ///   is active (sealed).
  Ring& addConsumer(const std::string& name, std::size_t capacity) {
    if (sealed()) {
      throw std::logic_error("Telemetry.addConsumer('" + name +
                             "'): consumers must be registered before the run starts");
    }
    if (name.empty()) throw std::invalid_argument("Telemetry.addConsumer: name must not be empty");
    if (capacity == 0) {
      throw std::invalid_argument("Telemetry.addConsumer('" + name +
                                  "').capacity = 0: must be >= 1");
    }
    consumers_.push_back(std::make_unique<Consumer>(name, Ring::roundUpCapacity(capacity)));
    return consumers_.back()->ring;
  }

  /// Offers the sample to every consumer; a full ring drops it for that consumer (counted).
  /// @note real-time safe: no allocation, no locks, no I/O; wait-free.
  void push(const TelemetrySample& sample) noexcept {
    for (const auto& c : consumers_) c->ring.tryPush(sample);
  }

  /// Forbids (true) or allows (false) registration; the control loop seals for a run.
  void seal(bool sealed) noexcept { sealed_.store(sealed, std::memory_order_release); }
  bool sealed() const noexcept { return sealed_.load(std::memory_order_acquire); }

  std::size_t consumerCount() const noexcept { return consumers_.size(); }
  const std::string& consumerName(std::size_t i) const { return consumers_.at(i)->name; }
  Ring& ring(std::size_t i) { return consumers_.at(i)->ring; }
  /// Samples dropped for consumer i since it was registered (any thread).
  std::uint64_t drops(std::size_t i) const noexcept {
    return i < consumers_.size() ? consumers_[i]->ring.drops() : 0;
  }

 private:
  struct Consumer {
    Consumer(std::string n, std::size_t capacity) : name(std::move(n)), ring(capacity) {}
    std::string name;
    Ring ring;
  };
  std::vector<std::unique_ptr<Consumer>> consumers_;
  std::atomic<bool> sealed_{false};
};

}  // namespace rigbench::hw
