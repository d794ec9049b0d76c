// segment_bench: how long ISOMAP and SegmentSequence take per body node, by
// sequence length. Not run by ctest; prints one table row per measurement.
//
// Input is synthetic (no data folder needed): 18 feature values per frame, like
// a leaf node's 3 unit bone directions and their velocities, swinging at 1 Hz
// with noise, at 30 fps. Each figure is the median of `repeats` runs, as wall
// time and as this process' CPU time (the CPU figure is the one to trust on a
// machine shared with other jobs).
//
// Usage: segment_bench [repeats]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <functional>
#include <random>
#include <vector>

#include "engine/segment/isomap.h"
#include "engine/segment/segment.h"

namespace {

using motiondb::segment::SegmentOptions;

Eigen::MatrixXf SwingingFeatures(int frames) {
  std::mt19937 rng(1);
  std::normal_distribution<float> noise(0.f, 0.01f);
  Eigen::MatrixXf out(frames, 18);
  for (int t = 0; t < frames; ++t) {
    const double phi = 2 * M_PI * t / 30.0;
    for (int b = 0; b < 3; ++b) {
      const double a = 0.5 * std::sin(phi - 0.6 * b), s = 0.15 * std::cos(phi - 0.6 * b);
      const float dir[3] = {static_cast<float>(std::sin(s)), static_cast<float>(-std::cos(a) * std::cos(s)),
                            static_cast<float>(std::sin(a))};
      const float vel[3] = {static_cast<float>(-0.15 * std::sin(phi)), static_cast<float>(0.5 * std::sin(a)),
                            static_cast<float>(0.5 * std::cos(phi - 0.6 * b))};
      for (int c = 0; c < 3; ++c) out(t, 3 * b + c) = dir[c] + noise(rng), out(t, 9 + 3 * b + c) = vel[c];
    }
  }
  return out;
}

struct Millis {
  double wall, cpu;
};

Millis Measure(int repeats, const std::function<void()>& run) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    run();
    cpu.push_back(1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[wall.size() / 2], cpu[cpu.size() / 2]};
}

void Row(const char* what, int frames, Millis m) {
  std::printf("%-24s %8d %10.2f %10.2f\n", what, frames, m.wall, m.cpu);
}

// One row per step of SegmentSequence (segment/timings.h), CPU ms per call.
void StepRows(int frames, const SegmentOptions& o, int repeats) {
  const Eigen::MatrixXf f = SwingingFeatures(frames);
  std::vector<uint32_t> cuts;
  motiondb::segment::SegmentTimings t;
  for (int r = 0; r < repeats; ++r) (void)motiondb::segment::SegmentSequence(f, o, &cuts, &t);
  const double scale = 1000.0 / repeats;
  const bool full = frames <= static_cast<int>(o.landmark_threshold);
  std::printf("%-24s %8d %10.3f %10.3f %10.3f %10.3f\n", full ? "steps (full)" : "steps (landmarks)", frames, t.neighbour_graph * scale, t.geodesics * scale, t.eigen_solve * scale, t.cut_rule * scale);
}

}  // namespace

int main(int argc, char** argv) {
  const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
  const SegmentOptions o;
  std::printf("%-24s %8s %10s %10s\n", "what", "frames", "wall ms", "cpu ms");
  Eigen::MatrixXf embedding;
  std::vector<uint32_t> cuts;
  for (int n : {100, 200, 300, 400, 600, 800}) {
    const Eigen::MatrixXf f = SwingingFeatures(n);
    Row("Isomap (full)", n,
        Measure(repeats, [&] { (void)motiondb::segment::Isomap(f, o.neighbors, o.dims, &embedding); }));
  }
  for (int n : {100, 200, 300, 400, 600, 1000, 2000, 5000}) {
    const Eigen::MatrixXf f = SwingingFeatures(n);
    Row("LandmarkIsomap (m=40)", n, Measure(repeats, [&] {
          (void)motiondb::segment::LandmarkIsomap(f, o.neighbors, o.dims, o.landmarks, &embedding);
        }));
  }
  for (int n : {100, 200, 300, 600, 1000, 3000}) {
    const Eigen::MatrixXf f = SwingingFeatures(n);
    Row("SegmentSequence", n, Measure(repeats, [&] { (void)motiondb::segment::SegmentSequence(f, o, &cuts); }));
  }
  std::printf("\n%-24s %8s %10s %10s %10s %10s   (CPU ms per call)\n", "what", "frames", "graph", "geodesics",
              "eigen", "cut rule");
  for (int n : {100, 200, 300, 301, 600, 1000}) StepRows(n, o, repeats);
  return 0;
}
