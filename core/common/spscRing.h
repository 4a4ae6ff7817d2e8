#pragma once
/// @file spscRing.h
/// A bounded lock-free ring buffer for exactly one producer thread and one consumer thread.
/// The producer (for example the 1 kHz control thread) never blocks and never allocates: when the
/// ring is full the push fails and is counted as a drop.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace rigbench {

/// Single-producer/single-consumer ring of trivially copyable values of type T.
///
/// Capacity is a power of two fixed at construction; no allocation happens afterwards. Pushes and
/// pops move blocks of values all-or-nothing, so a producer can push a whole frame (one value per
/// channel) and the consumer never sees half of it. Indices grow monotonically (64-bit, so they do
/// not wrap in practice); the producer publishes with a release store of the head, the consumer
/// with a release store of the tail, and each reads the other's index with acquire.
///
/// Copying and moving are deleted: the ring is shared by reference between two threads.
template <typename T>
class SpscRing {
  static_assert(std::is_trivially_copyable<T>::value, "SpscRing holds trivially copyable values");

 public:
  /// @param capacity number of values the ring holds; must be a power of two and >= 2.
  /// @throws std::invalid_argument naming the capacity when it is not a power of two >= 2.
  explicit SpscRing(std::size_t capacity) : capacity_(capacity), mask_(capacity - 1) {
    if (capacity < 2 || (capacity & (capacity - 1)) != 0) {
      throw std::invalid_argument("SpscRing.capacity = " + std::to_string(capacity) +
                                  ": must be a power of two >= 2");
    }
    buffer_ = std::make_unique<T[]>(capacity);
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;
  SpscRing(SpscRing&&) = delete;
  SpscRing& operator=(SpscRing&&) = delete;
  ~SpscRing() = default;

  /// Smallest power of two >= n (and >= 2), to size a ring for n values.
  static std::size_t roundUpCapacity(std::size_t n) {
    std::size_t c = 2;
    while (c < n) c *= 2;
    return c;
  }

  /// Producer: appends `count` values, all or none. Returns false (and counts one drop) when fewer
  /// than `count` slots are free, or when count exceeds the capacity.
  /// @note real-time safe: no allocation, no locks, no I/O; wait-free.
  bool tryPush(const T* values, std::size_t count) noexcept {
    const std::uint64_t head = head_.load(std::memory_order_relaxed);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    if (count > capacity_ - static_cast<std::size_t>(head - tail)) {
      drops_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    for (std::size_t i = 0; i < count; ++i) {
      buffer_[static_cast<std::size_t>(head + i) & mask_] = values[i];
    }
    head_.store(head + count, std::memory_order_release);
    return true;
  }

  /// Producer: appends one value; see tryPush(const T*, std::size_t).
  /// @note real-time safe: no allocation, no locks, no I/O; wait-free.
  bool tryPush(const T& value) noexcept { return tryPush(&value, 1); }

  /// Consumer: removes exactly `count` values into `out`, all or none. Returns false when fewer
  /// than `count` values are available.
  /// @note real-time safe: no allocation, no locks, no I/O; wait-free.
  bool tryPop(T* out, std::size_t count) noexcept {
    const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    if (static_cast<std::size_t>(head - tail) < count) return false;
    for (std::size_t i = 0; i < count; ++i) {
      out[i] = buffer_[static_cast<std::size_t>(tail + i) & mask_];
    }
    tail_.store(tail + count, std::memory_order_release);
    return true;
  }

  /// Number of values that can be popped now (exact for the consumer, a lower bound elsewhere).
  std::size_t size() const noexcept {
    const std::uint64_t head = head_.load(std::memory_order_acquire);
    const std::uint64_t tail = tail_.load(std::memory_order_acquire);
    return static_cast<std::size_t>(head - tail);
  }

  std::size_t capacity() const noexcept { return capacity_; }

  /// Number of pushes refused because the ring was full (any thread may read it).
  std::uint64_t drops() const noexcept { return drops_.load(std::memory_order_relaxed); }

 private:
  const std::size_t capacity_;
  const std::size_t mask_;
  std::unique_ptr<T[]> buffer_;
  // Producer and consumer indices on separate cache lines, so the two threads do not false-share.
  alignas(64) std::atomic<std::uint64_t> head_{0};
  alignas(64) std::atomic<std::uint64_t> tail_{0};
  alignas(64) std::atomic<std::uint64_t> drops_{0};
};

}  // namespace rigbench
