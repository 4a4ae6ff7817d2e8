#include "support/allocationCounter.h"

#include <cerrno>
#include <cstdlib>
#include <new>

#include <Eigen/Core>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RIGBENCH_SANITIZER_ALLOCATOR 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define RIGBENCH_SANITIZER_ALLOCATOR 1
#endif
#endif

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error \
    "the real-time tests need EIGEN_RUNTIME_NO_MALLOC (tests/CMakeLists.txt sets it for realtime_tests)"
#endif

namespace {
// Static TLS of the executable (local-exec model): reading it never allocates, so the hooks
// below may use it from inside malloc.
thread_local std::size_t tAllocations = 0;
thread_local bool tCounting = false;

inline void count() noexcept {
  if (tCounting) ++tAllocations;
}
}  // namespace

#ifdef RIGBENCH_SANITIZER_ALLOCATOR
// The sanitizer runtime owns malloc; it calls this hook for every allocation it serves
// (malloc, calloc, realloc, the aligned forms and its own operator new).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*mallocHook)(const volatile void*,
                                                                            std::size_t),
                                                         void (*freeHook)(const volatile void*));
namespace {
void onMalloc(const volatile void*, std::size_t) { count(); }
void onFree(const volatile void*) {}
[[maybe_unused]] const int kHooksInstalled =
    __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree);
}  // namespace
#else
// glibc's allocator under its exported names; every C allocation function of the process
// (libstdc++, Eigen, SQLite and glibc's own strdup, fopen, ... included) resolves to the
// definitions below, which count and forward.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) noexcept {
  count();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  count();
  return __libc_realloc(p, size);
}
void free(void* p) noexcept { __libc_free(p); }
int posix_memalign(void** out, std::size_t alignment, std::size_t size) noexcept {
  // POSIX: a power of two multiple of sizeof(void*).
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  count();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) noexcept {
  count();
  return __libc_memalign(alignment, size);
}
void* valloc(std::size_t size) noexcept {
  count();
  return __libc_memalign(4096, size);
}
void* pvalloc(std::size_t size) noexcept {
  count();
  return __libc_memalign(4096, (size + 4095) & ~std::size_t{4095});
}
}  // extern "C"
#endif

namespace {
void* allocate(std::size_t size) {
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* allocateAligned(std::size_t size, std::align_val_t alignment) {
  const auto a = static_cast<std::size_t>(alignment);
  // aligned_alloc wants a size that is a multiple of the alignment.
  const std::size_t rounded = size == 0 ? a : (size + a - 1) / a * a;
  if (void* p = std::aligned_alloc(a, rounded)) return p;
  throw std::bad_alloc();
}
}  // namespace

// Replacements of the global allocation functions ([replacement.functions]); they allocate
// through malloc and aligned_alloc, which are counted above.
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
void* operator new(std::size_t size, std::align_val_t a) { return allocateAligned(size, a); }
void* operator new[](std::size_t size, std::align_val_t a) { return allocateAligned(size, a); }
void* operator new(std::size_t size, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return allocateAligned(size, a);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, std::align_val_t a, const std::nothrow_t& tag) noexcept {
  return operator new(size, a, tag);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace rigbench::test {

AllocationCounter::AllocationCounter(EigenHeap eigen)
    : start_(tAllocations), previous_(tCounting), eigenForbidden_(eigen == EigenHeap::Forbidden) {
  if (eigenForbidden_) {
    eigenPrevious_ = Eigen::internal::is_malloc_allowed();
    Eigen::internal::set_is_malloc_allowed(false);
  }
  tCounting = true;
}
AllocationCounter::~AllocationCounter() {
  tCounting = previous_;
  if (eigenForbidden_) Eigen::internal::set_is_malloc_allowed(eigenPrevious_);
}
std::size_t AllocationCounter::allocations() const { return tAllocations - start_; }

}  // namespace rigbench::test
