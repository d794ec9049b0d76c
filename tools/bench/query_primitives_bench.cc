// query_primitives_bench: time per call of the query scoring primitives
// (engine/query) on synthetic pattern lists and feature matrices of typical
// sizes. Prints a plain table; not run by ctest.
//
//   build-*/tools/bench/query_primitives_bench
//
// Pattern lists: a library of 200 patterns per node (what QT yields on a few
// hundred captures), queries of 10-50 symbols, stored lists of 100-500.
// Cases: "contained" (the query is a slice of the stored list with one symbol
// changed), "periodic" (a 4-symbol cycle, query of its cycles), "random" (a
// candidate that shares symbols by chance, as the inverted index admits).
#include <time.h>

#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "engine/query/dtw.h"
#include "engine/query/fusion.h"
#include "engine/query/similarity.h"

namespace mq = motiondb::query;

namespace {

struct List {
  std::vector<mq::Symbol> symbols;
  std::vector<mq::FrameRange> ranges;
  mq::PatternListView view() const { return {symbols, ranges}; }
};

List MakeList(std::vector<mq::Symbol> symbols, std::mt19937* rng) {
  // Segments of 8-40 frames at 30 fps: the clip lengths the segmenter allows.
  std::uniform_int_distribution<uint32_t> frames(8, 40);
  List l;
  l.symbols = std::move(symbols);
  uint32_t at = 0;
  for (size_t i = 0; i < l.symbols.size(); ++i) {
    const uint32_t len = frames(*rng);
    l.ranges.push_back({at, at + len});
    at += len;
  }
  return l;
}

// This thread's CPU time in ns: on a shared machine, wall time would count the
// time other processes hold the core.
double ThreadCpuNs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e9 + static_cast<double>(ts.tv_nsec);
}

// Runs fn repeatedly for at least 0.2 s of CPU; returns CPU ns per call.
template <typename Fn>
double NsPerCall(Fn&& fn) {
  size_t calls = 0;
  const double start = ThreadCpuNs();
  double now = start;
  while (now - start < 2e8) {
    for (int k = 0; k < 16; ++k) fn();
    calls += 16;
    now = ThreadCpuNs();
  }
  return (now - start) / static_cast<double>(calls);
}

volatile float g_sink = 0;

void BenchSimilarity() {
  std::printf("%-10s %4s %4s %12s %12s %8s\n", "case", "|Q|", "|S|", "ns/score", "ns/oneshot", "score");
  std::mt19937 rng(1);
  std::uniform_int_distribution<mq::Symbol> pattern(0, 199);
  for (const char* kind : {"contained", "periodic", "random"}) {
    for (size_t q : {10u, 25u, 50u}) {
      for (size_t s : {100u, 500u}) {
        std::vector<mq::Symbol> stored(s), query(q);
        const std::string k = kind;
        for (size_t j = 0; j < s; ++j) stored[j] = k == "periodic" ? static_cast<mq::Symbol>(j % 4) : pattern(rng);
        if (k == "contained") {
          for (size_t i = 0; i < q; ++i) query[i] = stored[s / 3 + i];
          query[q / 2] = 1000;  // one segment mapped to another pattern
        } else if (k == "periodic") {
          for (size_t i = 0; i < q; ++i) query[i] = static_cast<mq::Symbol>(i % 4);
        } else {
          for (auto& x : query) x = pattern(rng);
        }
        const List ql = MakeList(query, &rng), sl = MakeList(stored, &rng);
        mq::QueryScorer scorer(ql.view());
        const double scored = NsPerCall([&] { g_sink = g_sink + scorer.Score(sl.view()).score; });
        const double oneshot = NsPerCall([&] { g_sink = g_sink + mq::PatternSimilarity(ql.view(), sl.view()).score; });
        std::printf("%-10s %4zu %4zu %12.0f %12.0f %8.3f\n", kind, q, s, scored, oneshot,
                    scorer.Score(sl.view()).score);
      }
    }
  }
}

Eigen::MatrixXf RandomWalk(std::mt19937* rng, int rows, int cols) {
  std::normal_distribution<float> g(0.0f, 0.1f);
  Eigen::MatrixXf m(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int d = 0; d < cols; ++d) m(i, d) = g(*rng) + (i > 0 ? m(i - 1, d) : 0.0f);
  }
  return m;
}

void BenchDtw() {
  std::printf("\n%-12s %5s %5s %4s %12s %12s\n", "dtw", "n", "m", "dim", "ns/dtw10%", "ns/lbkeogh");
  std::mt19937 rng(2);
  for (int dim : {12, 59}) {
    for (int n : {32, 60, 150, 300}) {
      const Eigen::MatrixXf a = RandomWalk(&rng, n, dim), b = RandomWalk(&rng, n, dim);
      const mq::KeoghEnvelope env = mq::MakeKeoghEnvelope(a, mq::BandRadius(n, n, mq::kDefaultDtwBand));
      const double dtw = NsPerCall([&] { g_sink = g_sink + mq::DtwDistance(a, b); });
      const double lb = NsPerCall([&] { g_sink = g_sink + mq::LbKeogh(env, b); });
      std::printf("%-12s %5d %5d %4d %12.0f %12.0f\n", "equal", n, n, dim, dtw, lb);
    }
  }
}

void BenchFusion() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  mq::NodeScores raw;
  for (float& s : raw) s = u(rng);
  const double down = NsPerCall([&] { g_sink = g_sink + mq::FuseDown(raw)[11]; });
  const double up = NsPerCall([&] { g_sink = g_sink + mq::FuseUp(raw)[0]; });
  std::vector<mq::Hit> hits(10000);
  const double rank = NsPerCall([&] {
    for (size_t i = 0; i < hits.size(); ++i) hits[i] = {i, u(rng)};
    mq::RankHits(&hits, 50);
    hits.resize(10000);
  });
  std::printf("\nfusion: FuseDown %.0f ns, FuseUp %.0f ns; RankHits top-50 of 10000 (incl. refill) %.0f ns\n",
              down, up, rank);
}

}  // namespace

int main() {
  BenchSimilarity();
  BenchDtw();
  BenchFusion();
  return 0;
}
