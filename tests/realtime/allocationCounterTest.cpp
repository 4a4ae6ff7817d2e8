// Probes of the allocation counter itself: every way a real-time call could reach the heap is
// counted, so the zero counts of the other tests of this folder mean something.
#include <cstdint>
#include <cstdlib>
#include <new>
#include <thread>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "support/allocationCounter.h"

namespace rigbench {
namespace {

// Called through volatile pointers so that the compiler cannot pair and drop an allocation and
// its release (GCC removes unused malloc/free and new/delete pairs).
void* (*volatile gMalloc)(std::size_t) = std::malloc;
void* (*volatile gCalloc)(std::size_t, std::size_t) = std::calloc;
void* (*volatile gRealloc)(void*, std::size_t) = std::realloc;
void* (*volatile gAlignedAlloc)(std::size_t, std::size_t) = std::aligned_alloc;
void (*volatile gFree)(void*) = std::free;

TEST(AllocationCounter, CountsAVectorsOperatorNew) {
  test::AllocationCounter guard;
  std::vector<double> v(16);
  v[3] = 1.0;
  EXPECT_GE(guard.allocations(), 1u);
}

TEST(AllocationCounter, CountsEachMallocCallocAndRealloc) {
  test::AllocationCounter guard;
  void* a = gMalloc(24);
  EXPECT_EQ(guard.allocations(), 1u);
  void* b = gCalloc(4, 8);
  EXPECT_EQ(guard.allocations(), 2u);
  a = gRealloc(a, 4096);
  EXPECT_EQ(guard.allocations(), 3u);
  gFree(a);
  gFree(b);
  EXPECT_EQ(guard.allocations(), 3u);  // releases are not allocations
}

TEST(AllocationCounter, CountsAlignedAllocations) {
  test::AllocationCounter guard;
  void* p = nullptr;
  ASSERT_EQ(posix_memalign(&p, 64, 100), 0);
  EXPECT_EQ(guard.allocations(), 1u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % 64, 0u);
  gFree(p);
  void* q = gAlignedAlloc(128, 256);
  EXPECT_EQ(guard.allocations(), 2u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(q) % 128, 0u);
  gFree(q);
}

struct alignas(256) Overaligned {
  double value[4];
};

TEST(AllocationCounter, CountsAlignedOperatorNew) {
  test::AllocationCounter guard;
  Overaligned* volatile o = new Overaligned{};
  EXPECT_EQ(guard.allocations(), 1u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(o) % 256, 0u);
  delete o;
}

TEST(AllocationCounter, CountsAnEigenDynamicMatrix) {
  // Allowed: with assertions on, Eigen's own check would stop the test at the allocation.
  test::AllocationCounter guard(test::EigenHeap::Allowed);
  Eigen::MatrixXd m = Eigen::MatrixXd::Identity(8, 8);
  EXPECT_GE(guard.allocations(), 1u);
  EXPECT_DOUBLE_EQ(m.trace(), 8.0);
}

TEST(AllocationCounter, ForbidsEigenHeapWhileAliveAndRestoresAfter) {
  ASSERT_TRUE(Eigen::internal::is_malloc_allowed());
  {
    test::AllocationCounter guard;
    EXPECT_FALSE(Eigen::internal::is_malloc_allowed());
    {
      test::AllocationCounter inner(test::EigenHeap::Allowed);
      EXPECT_FALSE(Eigen::internal::is_malloc_allowed());  // an inner guard leaves it as it is
    }
    EXPECT_FALSE(Eigen::internal::is_malloc_allowed());
  }
  EXPECT_TRUE(Eigen::internal::is_malloc_allowed());
}

TEST(AllocationCounter, CountsOnlyItsOwnThread) {
  test::AllocationCounter guard;
  std::thread other([] {
    for (int i = 0; i < 10; ++i) gFree(gMalloc(64));
  });
  const std::size_t before = guard.allocations();  // after std::thread's own state
  other.join();
  EXPECT_EQ(guard.allocations(), before);
}

}  // namespace
}  // namespace rigbench
