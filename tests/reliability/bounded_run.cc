#include "reliability/bounded_run.h"

#include <signal.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

namespace motiondb::reliability {

namespace {

int64_t PeakRssBytes() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return int64_t{usage.ru_maxrss} * 1024;  // Linux reports kilobytes
}

// What the child sends back through the pipe: two numbers, then the message.
struct Report {
  int64_t rss_growth;
  uint64_t largest_allocation;
};

void WriteAll(int fd, const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    ssize_t n = write(fd, p, size);
    if (n <= 0) return;
    p += n;
    size -= static_cast<size_t>(n);
  }
}

std::string ReadAll(int fd) {
  std::string out;
  char buf[4096];
  for (ssize_t n; (n = read(fd, buf, sizeof buf)) > 0;) out.append(buf, static_cast<size_t>(n));
  return out;
}

[[noreturn]] void RunChild(int fd, const std::function<std::string()>& body) {
  ResetLargestAllocation();
  const int64_t before = PeakRssBytes();
  std::string error = body();
  Report report{PeakRssBytes() - before, LargestAllocation()};
  WriteAll(fd, &report, sizeof report);
  WriteAll(fd, error.data(), error.size());
  close(fd);
  _exit(0);
}

}  // namespace

std::string BoundedResult::Describe() const {
  std::string s = completed ? "completed" : "did not complete";
  if (signal != 0) s += " (killed by signal " + std::to_string(signal) + ", " + strsignal(signal) + ")";
  s += "; peak RSS growth " + std::to_string(peak_rss_growth_bytes >> 10) + " KiB";
  s += "; largest allocation " + std::to_string(largest_allocation_bytes >> 10) + " KiB";
  if (!error.empty()) s += "; " + error;
  return s;
}

BoundedResult RunBounded(const std::function<std::string()>& body) {
  BoundedResult result;
  int fds[2];
  if (pipe(fds) != 0) {
    result.error = "pipe failed";
    return result;
  }
  std::fflush(nullptr);  // or the child would flush the parent's buffers again
  pid_t pid = fork();
  if (pid < 0) {
    result.error = "fork failed";
    return result;
  }
  if (pid == 0) {
    close(fds[0]);
    RunChild(fds[1], body);
  }
  close(fds[1]);
  std::string bytes = ReadAll(fds[0]);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || bytes.size() < sizeof(Report)) {
    if (result.error.empty()) result.error = "the child died before reporting";
    return result;
  }
  Report report;
  memcpy(&report, bytes.data(), sizeof report);
  result.completed = true;
  result.peak_rss_growth_bytes = report.rss_growth;
  result.largest_allocation_bytes = report.largest_allocation;
  result.error = bytes.substr(sizeof report);
  return result;
}

}  // namespace motiondb::reliability
