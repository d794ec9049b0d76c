// Replaces the global operator new/delete of the reliability test binaries
// with malloc/free plus a record of the largest single request (see
// bounded_run.h). Only the size is recorded, never the pointer, so the cost is
// one relaxed atomic max per allocation. The aligned overloads are left to the
// library: they allocate and free through their own pair.
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <new>

#include "reliability/bounded_run.h"

namespace {

std::atomic<uint64_t> g_largest{0};

void Record(size_t size) {
  uint64_t seen = g_largest.load(std::memory_order_relaxed);
  while (size > seen && !g_largest.compare_exchange_weak(seen, size, std::memory_order_relaxed)) {
  }
}

void* Allocate(size_t size) {
  Record(size);
  void* p = std::malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

}  // namespace

namespace motiondb::reliability {
uint64_t LargestAllocation() { return g_largest.load(std::memory_order_relaxed); }
void ResetLargestAllocation() { g_largest.store(0, std::memory_order_relaxed); }
}  // namespace motiondb::reliability

void* operator new(size_t size) { return Allocate(size); }
void* operator new[](size_t size) { return Allocate(size); }
void* operator new(size_t size, const std::nothrow_t&) noexcept {
  Record(size);
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](size_t size, const std::nothrow_t&) noexcept {
  Record(size);
  return std::malloc(size == 0 ? 1 : size);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
