// qt_bench: wall time and peak memory of QT clustering on synthetic descriptors
// shaped like motion segments (a few hundred clusters of varied sizes, low
// intrinsic dimension, 5 % outliers), fast QtCluster against the plain rule
// where the plain rule finishes. Each measurement runs in a forked child so that
// its peak RSS is its own. Prints a table; not run by ctest.
//
//   qt_bench [--threads N] [--brute-max N] [--quick]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "engine/pattern/qt_cluster.h"
#include "engine/pattern/synthetic.h"

namespace {

using motiondb::pattern::Cluster;
using motiondb::pattern::SyntheticSpec;

struct Row {
  uint32_t n;
  int dim;
  int clusters;
};

struct Result {
  double seconds = -1;
  double cpu_seconds = 0;  // user + system of the child: meaningful on a busy machine
  long peak_rss_kb = 0;
  uint64_t clusters = 0;
  uint64_t checksum = 0;  // of the clustering, to compare fast and plain
};

SyntheticSpec SpecFor(const Row& row) {
  SyntheticSpec spec;
  spec.points = row.n;
  spec.dim = row.dim;
  spec.clusters = row.clusters;
  spec.outlier_fraction = 0.05;
  spec.seed = 7;
  return spec;
}

// Twice the RMS distance between two members of one synthetic cluster: a
// diameter that holds most of a pattern but not two of them.
float ThresholdFor(const SyntheticSpec& s) {
  const double var = s.latent_factors * s.latent_spread * s.latent_spread +
                     s.dim * s.jitter * s.jitter;
  return float(2.0 * std::sqrt(2.0 * var));
}

uint64_t Checksum(const std::vector<Cluster>& clusters) {
  uint64_t h = 1469598103934665603ull;
  for (const Cluster& c : clusters) {
    for (uint32_t m : c.members) h = (h ^ m) * 1099511628211ull;
    h = (h ^ (0x9e37u + c.representative)) * 1099511628211ull;
  }
  return h;
}

// Runs one clustering in a child process; the child reports through a pipe.
Result Measure(const Row& row, bool brute, int threads) {
  int fds[2];
  if (pipe(fds) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    const SyntheticSpec spec = SpecFor(row);
    const Eigen::MatrixXf points = motiondb::pattern::MakeSyntheticClusters(spec).points;
    std::vector<Cluster> clusters;
    motiondb::pattern::QtOptions options;
    options.threads = threads;
    const auto start = std::chrono::steady_clock::now();
    const motiondb::Status s =
        brute ? motiondb::pattern::QtClusterBruteForce(points, ThresholdFor(spec), &clusters)
              : motiondb::pattern::QtCluster(points, ThresholdFor(spec), &clusters, options);
    Result r;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!s.ok()) r.seconds = -1;
    r.clusters = clusters.size();
    r.checksum = Checksum(clusters);
    if (write(fds[1], &r, sizeof r) != sizeof r) _exit(1);
    _exit(0);
  }
  close(fds[1]);
  Result r;
  if (read(fds[0], &r, sizeof r) != sizeof r) r.seconds = -1;
  close(fds[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  r.peak_rss_kb = usage.ru_maxrss;
  r.cpu_seconds = usage.ru_utime.tv_sec + usage.ru_utime.tv_usec * 1e-6 +
                  usage.ru_stime.tv_sec + usage.ru_stime.tv_usec * 1e-6;
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  int threads = 2;
  uint32_t brute_max = 2000;
  bool quick = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--threads") && i + 1 < argc) threads = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--brute-max") && i + 1 < argc) brute_max = std::atoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--quick")) quick = true;
    else {
      std::fprintf(stderr, "usage: qt_bench [--threads N] [--brute-max N] [--quick]\n");
      return EXIT_FAILURE;
    }
  }
  std::vector<Row> rows = {{1000, 24, 30}, {2000, 48, 60}, {10000, 24, 300}, {10000, 96, 300},
                           {30000, 48, 300}, {100000, 48, 300}, {100000, 96, 300}};
  if (quick) rows.resize(4);
  std::printf("%8s %4s %9s %9s %10s %10s %10s %9s %s\n", "n", "dim", "threshold", "clusters",
              "seconds", "cpu_s", "peak_MiB", "method", "same");
  for (const Row& row : rows) {
    const float threshold = ThresholdFor(SpecFor(row));
    const Result fast = Measure(row, false, threads);
    std::printf("%8u %4d %9.3f %9llu %10.3f %10.3f %10.1f %9s %s\n", row.n, row.dim, threshold,
                (unsigned long long)fast.clusters, fast.seconds, fast.cpu_seconds,
                fast.peak_rss_kb / 1024.0, "fast", "");
    if (row.n <= brute_max) {
      const Result plain = Measure(row, true, threads);
      std::printf("%8u %4d %9.3f %9llu %10.3f %10.3f %10.1f %9s %s\n", row.n, row.dim,
                  threshold, (unsigned long long)plain.clusters, plain.seconds,
                  plain.cpu_seconds, plain.peak_rss_kb / 1024.0, "plain",
                  plain.checksum == fast.checksum ? "yes" : "NO");
    }
    std::fflush(stdout);
  }
  return EXIT_SUCCESS;
}
