// Running a piece of code in a forked child and measuring what it cost, so a
// test can assert that hostile input is handled in bounded memory and without
// crashing the test binary: a stack overflow or an abort kills only the child
// and is reported as a failure with its signal.
//
// Memory is measured two ways, because each misses something:
//  - peak RSS growth (getrusage ru_maxrss) catches memory actually touched;
//  - the largest single allocation request (operator new, replaced in
//    allocation_probe.cc) catches a reserve() sized from a header count, which
//    costs address space but no RSS until it is written.
// Both work under ASan, unlike setrlimit(RLIMIT_AS) (ASan reserves terabytes of
// shadow address space up front).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace motiondb::reliability {

struct BoundedResult {
  bool completed = false;       // the child returned normally (no signal, no crash)
  std::string error;            // what the body reported ("" when it passed)
  int signal = 0;               // the signal that killed the child, if any
  int64_t peak_rss_growth_bytes = 0;
  uint64_t largest_allocation_bytes = 0;
  std::string Describe() const;  // one line for test failure messages
};

// Runs `body` in a forked child. The body returns "" when its checks passed,
// else a description of what went wrong.
BoundedResult RunBounded(const std::function<std::string()>& body);

// The largest single operator new request since the last reset (this process).
uint64_t LargestAllocation();
void ResetLargestAllocation();

}  // namespace motiondb::reliability
