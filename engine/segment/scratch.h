// Per-thread scratch arrays for the segmenter's large temporaries.
//
// Every node of every capture needs a few arrays of n x n doubles (ISOMAP's
// geodesics and Gram matrix) or ~3 w x n (the novelty score's bands), 0.1-1 MB
// each at the lengths captures have. Allocated afresh for each node, blocks
// that large come from the kernel as new pages (glibc serves them by mmap or
// trims them off the heap again when they are freed), and zeroing those pages
// on the first touch cost more CPU than some of the steps that use them
// (docs/experiments.md, "ISOMAP's CPU per node"). Leased from a
// per-thread array instead, they are the same memory from one node to the
// next. Either the lease sets every element, or its holder writes every
// element before reading it, so nothing depends on what an earlier call left.
//
// An array that has grown past kScratchKeepBytes is released when its lease
// ends, so one very long sequence does not pin its memory to the thread: 8 MiB
// holds the n x n arrays of full ISOMAP up to ~1,000 frames, three times the
// default landmark_threshold.
//
// Thread safety: each thread has its own arrays; a Tag names one array, and
// one thread holds at most one lease of a tag at a time (the segmenter's
// calls do not nest).
#pragma once

#include <cstddef>
#include <vector>

namespace motiondb::segment {

inline constexpr size_t kScratchKeepBytes = size_t{8} << 20;

template <class Tag>
class ScratchLease {
 public:
  // `count` doubles, each set to `value`.
  ScratchLease(size_t count, double value) : array_(Storage()) { array_.assign(count, value); }
  // `count` doubles of unspecified value (what an earlier lease left): for
  // callers that write every element before they read it.
  explicit ScratchLease(size_t count) : array_(Storage()) { array_.resize(count); }
  ~ScratchLease() {
    if (array_.capacity() * sizeof(double) > kScratchKeepBytes) std::vector<double>().swap(array_);
  }
  ScratchLease(const ScratchLease&) = delete;
  ScratchLease& operator=(const ScratchLease&) = delete;

  double* data() { return array_.data(); }
  std::vector<double>& array() { return array_; }

 private:
  static std::vector<double>& Storage() {
    thread_local std::vector<double> array;
    return array;
  }
  std::vector<double>& array_;
};

}  // namespace motiondb::segment
