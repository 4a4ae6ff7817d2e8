#pragma once
/// @file allocationCounter.h
/// Test-only counting of heap allocations, so a test can prove that a real-time call allocates
/// nothing:
///   AllocationCounter guard;  controller.update(...);  EXPECT_EQ(guard.allocations(), 0);
///
/// What is counted, on the thread that owns the guard: every call of malloc, calloc, realloc,
/// posix_memalign, aligned_alloc, memalign, valloc and pvalloc, and so every operator new
/// (plain, array, nothrow and aligned), which all allocate through them. In a plain build the
/// C allocation functions are replaced ([replacement.functions] for operator new; glibc's
/// documented malloc interposition for the C functions) and forward to glibc's own allocator;
/// under AddressSanitizer or ThreadSanitizer, whose runtimes own malloc, the sanitizer's
/// allocation hook counts instead. Checked: the probes of tests/realtime/allocationCounterTest.cpp
/// pass in the plain build and under ASan + UBSan; under ThreadSanitizer (GCC 12) the hook misses
/// posix_memalign and aligned_alloc, so the real-time tests are not part of the TSan run.
///
/// While a guard is alive Eigen's own heap check is armed as well
/// (Eigen::internal::set_is_malloc_allowed(false); realtime_tests is built with
/// EIGEN_RUNTIME_NO_MALLOC), so in builds with assertions (the sanitizer build) an Eigen
/// temporary on the heap in the Eigen code the tests instantiate stops at the line that made it;
/// everywhere else the malloc hook counts it. The Eigen flag is process-wide: a guard that counts
/// on one thread while others may legitimately use Eigen passes EigenHeap::Allowed.

#include <cstddef>

namespace rigbench::test {

/// Whether a guard also forbids Eigen's heap allocations (process-wide) while it is alive.
enum class EigenHeap { Forbidden, Allowed };

/// Counts the allocations made on this thread while it is alive.
class AllocationCounter {
 public:
  explicit AllocationCounter(EigenHeap eigen = EigenHeap::Forbidden);
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;
  std::size_t allocations() const;

 private:
  std::size_t start_;
  bool previous_;
  bool eigenForbidden_;
  bool eigenPrevious_ = true;
};

}  // namespace rigbench::test
