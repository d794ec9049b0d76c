// Running one piece of work on several threads, exception-safe: the calling
// thread runs work(0), new threads run work(1) .. work(threads - 1), and all
// are joined before anything leaves. An exception in any of them (a
// std::bad_alloc) is carried to the caller and rethrown there, where the API
// boundary turns it into a Status; left in a worker it would end the process
// (std::terminate), and one leaving the caller would destroy an unjoined
// std::thread (std::terminate again).
#pragma once

#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace motiondb {

template <typename Work>
void RunOnThreads(size_t threads, Work&& work) {
  std::exception_ptr first;
  std::mutex mutex;
  auto guarded = [&](size_t t) {
    try {
      work(t);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!first) first = std::current_exception();
    }
  };
  std::vector<std::thread> workers;
  try {
    for (size_t t = 1; t < threads; ++t) workers.emplace_back(guarded, t);
  } catch (...) {  // a thread that cannot start: the others still run, and the failure is reported
    std::lock_guard<std::mutex> lock(mutex);
    if (!first) first = std::current_exception();
  }
  guarded(0);
  for (std::thread& w : workers) w.join();
  if (first) std::rethrow_exception(first);
}

}  // namespace motiondb
