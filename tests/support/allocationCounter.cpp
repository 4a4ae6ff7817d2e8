#include "support/allocationCounter.h"

#include <cstdlib>
#include <new>

namespace {
thread_local std::size_t tAllocations = 0;
thread_local bool tCounting = false;

void* allocate(std::size_t size) {
  if (tCounting) ++tAllocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
}  // namespace

// Replacements of the global allocation functions ([replacement.functions]); every other form
// forwards to these.
void* operator new(std::size_t size) { return allocate(size); }
void* operator new[](std::size_t size) { return allocate(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return allocate(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace rigbench::test {

AllocationCounter::AllocationCounter() : start_(tAllocations), previous_(tCounting) {
  tCounting = true;
}
AllocationCounter::~AllocationCounter() { tCounting = previous_; }
std::size_t AllocationCounter::allocations() const { return tAllocations - start_; }

}  // namespace rigbench::test
