// Where segmentation spends its time, step by step, for `index build
// --verbose` and the benchmarks (issue 22: the next bottleneck must be
// visible). Figures are CPU seconds of the calling thread, not wall time: on
// a machine shared with other work they stay what the step cost, and the
// steps of parallel workers add up to the build's CPU time.
#pragma once

#include <time.h>

namespace motiondb::segment {

struct SegmentTimings {
  double neighbour_graph = 0;  // the k-NN graph (and bridges between its components)
  double geodesics = 0;        // shortest paths over it
  double eigen_solve = 0;      // MDS: centring, eigenpairs, landmark triangulation
  double cut_rule = 0;         // smoothing, speed, novelty, key points, the cuts

  SegmentTimings& operator+=(const SegmentTimings& o) {
    neighbour_graph += o.neighbour_graph;
    geodesics += o.geodesics;
    eigen_solve += o.eigen_solve;
    cut_rule += o.cut_rule;
    return *this;
  }
};

// CPU time of the calling thread, in seconds.
inline double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// CPU time of the whole process (every thread), in seconds.
inline double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Adds the CPU time since the last Lap (or construction) to *into, when
// timing is on (a null target list turns every Lap into nothing).
class StageClock {
 public:
  explicit StageClock(bool on) : on_(on), last_(on ? ThreadCpuSeconds() : 0) {}
  void Lap(double* into) {
    if (!on_) return;
    const double now = ThreadCpuSeconds();
    *into += now - last_;
    last_ = now;
  }

 private:
  bool on_;
  double last_;
};

}  // namespace motiondb::segment
