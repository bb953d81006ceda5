#pragma once
// Replaces the global allocation functions of a test executable with counting versions, so that
// a test can prove a hot path does not allocate. Include from exactly ONE source file per test
// executable (the replacements are definitions), and link that executable with
// -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc (tests/CMakeLists.txt does) so that direct
// malloc calls, e.g. Eigen's dynamic matrices, are counted too.
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

extern "C" void* __real_malloc(std::size_t size);
extern "C" void* __real_calloc(std::size_t count, std::size_t size);
extern "C" void* __real_realloc(void* p, std::size_t size);

namespace hilbench::testing {

inline std::atomic<long> g_allocation_count{0};

/// Number of allocations so far (all threads).
inline long allocation_count() { return g_allocation_count.load(std::memory_order_relaxed); }

inline void* counted_alloc(std::size_t size) {
  g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  if (void* p = __real_malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

inline void* counted_aligned_alloc(std::size_t size, std::align_val_t alignment) {
  g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  const auto align = static_cast<std::size_t>(alignment);
  const std::size_t rounded = (size + align - 1) / align * align;
  if (void* p = std::aligned_alloc(align, rounded == 0 ? align : rounded)) return p;
  throw std::bad_alloc();
}

}  // namespace hilbench::testing

extern "C" void* __wrap_malloc(std::size_t size) {
  hilbench::testing::g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(size);
}
extern "C" void* __wrap_calloc(std::size_t count, std::size_t size) {
  hilbench::testing::g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __real_calloc(count, size);
}
extern "C" void* __wrap_realloc(void* p, std::size_t size) {
  hilbench::testing::g_allocation_count.fetch_add(1, std::memory_order_relaxed);
  return __real_realloc(p, size);
}

void* operator new(std::size_t size) { return hilbench::testing::counted_alloc(size); }
void* operator new[](std::size_t size) { return hilbench::testing::counted_alloc(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try {
    return hilbench::testing::counted_alloc(size);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void* operator new(std::size_t size, std::align_val_t a) {
  return hilbench::testing::counted_aligned_alloc(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return hilbench::testing::counted_aligned_alloc(size, a);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
