#pragma once
/// @file allocationCounter.h
/// Test-only replacement of the global operator new that counts heap allocations, so a test can
/// prove that a real-time call allocates nothing:
///   AllocationCounter guard;  controller.update(...);  EXPECT_EQ(guard.allocations(), 0);

#include <cstddef>

namespace rigbench::test {

/// Counts the allocations made on this thread while it is alive.
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  std::size_t allocations() const;

 private:
  std::size_t start_;
  bool previous_;
};

}  // namespace rigbench::test
