// An allocator for the large arrays a process reads on its first query (the
// hot index's shapes and tables): blocks of 256 KB or more are rounded up to
// whole 2 MB pages, aligned to 2 MB and marked for transparent huge pages
// (madvise MADV_HUGEPAGE), so filling 20 MB takes ten page faults instead of
// five thousand. Why from 256 KB: a page fault costs 20-40 us on this
// project's virtual machines and zeroing a huge page about 100 us, so 64
// ordinary pages already cost more than one huge page (the tables of a
// part query's chain nodes, 0.5-1.6 MB at 2,730 captures, were 500 of its
// 1,150 faults). Linux's default THP
// mode on Debian, "madvise", gives huge pages only to memory marked so; a
// machine where they are off, or another OS, gets ordinary pages and the
// same behaviour. Smaller blocks come from operator new as usual.
//
// Why it matters: first-touch page faults were most of a `motiondb query`
// process's time at 2,730 captures (docs/experiments.md, "Latency").
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace motiondb {

inline constexpr size_t kHugePageBytes = size_t{2} << 20;
inline constexpr size_t kHugePageFromBytes = size_t{256} << 10;

template <typename T>
struct HugePageAllocator {
  using value_type = T;

  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) {}

  T* allocate(size_t n) {
    if (n > static_cast<size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const size_t bytes = n * sizeof(T);
    if (bytes < kHugePageFromBytes) return static_cast<T*>(::operator new(bytes));
    const size_t rounded = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
    void* p = std::aligned_alloc(kHugePageBytes, rounded);
    if (p == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, rounded, MADV_HUGEPAGE);  // advice only: refused, the pages are ordinary ones
#endif
    return static_cast<T*>(p);
  }

  void deallocate(T* p, size_t n) {
    if (n * sizeof(T) < kHugePageFromBytes) ::operator delete(p);
    else std::free(p);
  }

  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const { return true; }
};

}  // namespace motiondb
