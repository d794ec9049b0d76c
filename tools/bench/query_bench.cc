// query_bench: default queries against brute-force DTW k-NN over the same
// captures, in one run, on one machine (issue: "queries that beat a scan").
//
//   query_bench DB [--queries N] [--top K] [--nodes body,left_arm_chain]
//                  [--threads T] [--baseline-band B] [--no-baseline] [--cli PATH]
//                  [--max-candidates M] [--preload] [--passes P] [--slowest S]
//
// For each node: N stored-sequence queries (the captures evenly spread over
// the database, each its own example over all its frames, itself left out)
// with QueryOptions' defaults but the node and top K, in process, after one
// warm-up query (which loads what an open Database keeps in memory; its time
// is printed apart; with --preload, every summary and shape is read before
// it, as a long-running process has them; with --passes P, the queries are
// asked P times and the last time is measured). Then the same examples as brute-force k-NN by DTW on
// heading-normalised joint positions at 10 fps (engine/eval/dtw_baseline.h:
// the node's joints; band B, LB_Kim-ordered pruning and early abandoning, T
// threads), its features computed beforehand like an index. Prints median and
// p99 latency of both and their ratio, and each stage's median time and
// counts. With --cli, also the wall time of whole `motiondb query` processes
// (start, open and exit included) for the first ten examples.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "engine/eval/dtw_baseline.h"
#include "motiondb/database.h"
#include "motiondb/query.h"

namespace {

using namespace motiondb;
using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point since) { return std::chrono::duration<double, std::milli>(Clock::now() - since).count(); }

struct Latency {
  double median = 0, p99 = 0;
};

Latency Percentiles(std::vector<double> v) {
  Latency l;
  if (v.empty()) return l;
  std::sort(v.begin(), v.end());
  l.median = v[v.size() / 2];
  l.p99 = v[std::min(v.size() - 1, v.size() * 99 / 100)];
  return l;
}

double Median(std::vector<double> v) { return Percentiles(std::move(v)).median; }

// The calling thread's CPU time: what a query costs whatever the machine's
// load (a shared machine stretches wall time, not this).
double CpuMs(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}
double ThreadCpuMs() { return CpuMs(CLOCK_THREAD_CPUTIME_ID); }
// The process's, all its threads': what the brute force's threads cost
// together (nothing else of the process runs while it searches).
double ProcessCpuMs() { return CpuMs(CLOCK_PROCESS_CPUTIME_ID); }

// `count` indices spread evenly over [0, n).
std::vector<size_t> Spread(size_t n, size_t count) {
  std::vector<size_t> out;
  count = std::min(count, n);
  for (size_t i = 0; i < count; ++i) out.push_back(i * n / count);
  return out;
}

// Wall time of one `motiondb query` process, in ms; -1 when it fails.
double CliQueryMs(const std::string& cli, const std::string& db, uint64_t id, const std::string& node, size_t top) {
  const Clock::time_point t = Clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string seq = std::to_string(id), k = std::to_string(top);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    execl(cli.c_str(), cli.c_str(), "query", db.c_str(), "--seq", seq.c_str(), "--node", node.c_str(), "--top",
          k.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0) return -1;
  return Ms(t);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Default queries against brute-force DTW k-NN over the same captures"};
  std::string db_path, cli, nodes_text = "body,left_arm_chain";
  size_t queries = 100, top = 10;
  int threads = 2;
  float band = 0.1f;
  bool no_baseline = false, preload = false;
  size_t max_candidates = QueryOptions().max_candidates;
  size_t slowest = 0, passes = 1;
  app.add_option("DB", db_path, "An indexed database")->required();
  app.add_option("--queries", queries, "Examples per node")->capture_default_str();
  app.add_option("--top", top, "k of every query")->capture_default_str();
  app.add_option("--nodes", nodes_text, "Comma-separated query nodes")->capture_default_str();
  app.add_option("--threads", threads, "Threads of the brute-force search")->capture_default_str();
  app.add_option("--baseline-band", band, "Sakoe-Chiba band of the brute force (>= 1: full DTW)")->capture_default_str();
  app.add_flag("--no-baseline", no_baseline, "Skip the brute force");
  app.add_option("--cli", cli, "The motiondb binary: also time whole CLI queries");
  app.add_option("--max-candidates", max_candidates, "QueryOptions::max_candidates (0: every sequence)")
      ->capture_default_str();
  app.add_flag("--preload", preload,
               "Read every sequence's summary and shape first (Database::Preload): a long-running process's state");
  app.add_option("--passes", passes, "Ask each node's queries this many times; the last pass is reported")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--slowest", slowest, "Also list each node's N slowest queries (CPU) with their stages' counts");
  CLI11_PARSE(app, argc, argv);

  std::vector<Node> nodes;
  std::stringstream list(nodes_text);
  for (std::string name; std::getline(list, name, ',');) {
    const auto n = ParseNode(name);
    if (!n) return std::fprintf(stderr, "query_bench: unknown node '%s'\n", name.c_str()), 2;
    nodes.push_back(*n);
  }
  std::unique_ptr<Database> db;
  Status s = Database::Open(db_path, {.read_only = true}, &db);
  std::vector<SequenceInfo> infos;
  if (s.ok()) s = db->List(&infos);
  if (!s.ok()) return std::fprintf(stderr, "query_bench: %s\n", s.ToString().c_str()), 1;
  const std::vector<size_t> examples = Spread(infos.size(), queries);
  std::printf("%s: %zu captures, %zu examples per node, top %zu\n", db_path.c_str(), infos.size(), examples.size(),
              top);
  if (preload) {
    const Clock::time_point t = Clock::now();
    s = db->Preload();
    if (!s.ok()) return std::fprintf(stderr, "query_bench: %s\n", s.ToString().c_str()), 1;
    std::printf("preloaded every summary and shape: %.1f ms\n", Ms(t));
  }
  std::printf("\n");
  std::printf("%-44s %9s %9s %8s | %8s %8s %8s | %10s %8s %8s\n", "method", "median ms", "p99 ms", "ratio",
              "index ms", "bound ms", "exact ms", "candidates", "visited", "aligned");

  for (Node node : nodes) {
    QueryOptions q;
    q.node = node;
    q.top_k = top;
    q.exclude_self = true;
    q.max_candidates = max_candidates;
    std::vector<QueryHit> hits;
    QueryStats stats;
    const Clock::time_point warm = Clock::now();
    s = db->QueryStored(infos[examples[0]].id, 0, UINT32_MAX, q, &hits, &stats);
    if (!s.ok()) return std::fprintf(stderr, "query_bench: %s\n", s.ToString().c_str()), 1;
    const double warm_ms = Ms(warm);
    std::vector<double> total, cpu, index, bound, exact, candidates, visited, aligned;
    struct Slow {
      double cpu_ms;
      size_t example;
      QueryStats stats;
    };
    std::vector<Slow> slow;
    for (size_t pass = 0; pass < passes; ++pass)
    for (size_t e : examples) {
      if (pass + 1 < passes) {  // an earlier pass: its queries warm what the last one reads
        s = db->QueryStored(infos[e].id, 0, UINT32_MAX, q, &hits, &stats);
        if (!s.ok()) return std::fprintf(stderr, "query_bench: %s\n", s.ToString().c_str()), 1;
        continue;
      }
      const Clock::time_point t = Clock::now();
      const double cpu_start = ThreadCpuMs();
      s = db->QueryStored(infos[e].id, 0, UINT32_MAX, q, &hits, &stats);
      cpu.push_back(ThreadCpuMs() - cpu_start);
      total.push_back(Ms(t));
      if (!s.ok()) return std::fprintf(stderr, "query_bench: %s\n", s.ToString().c_str()), 1;
      index.push_back(stats.index.seconds * 1e3), bound.push_back(stats.bound.seconds * 1e3);
      exact.push_back(stats.exact.seconds * 1e3);
      candidates.push_back(static_cast<double>(stats.index.passed));
      visited.push_back(static_cast<double>(stats.bound.passed));
      aligned.push_back(static_cast<double>(stats.exact.considered));
      if (slowest > 0) slow.push_back({cpu.back(), e, stats});
    }
    const Latency ours = Percentiles(total);
    Latency brute;
    if (!no_baseline) {
      eval::DtwBaseline baseline(eval::BaselineOptions{.node = node, .band = band});
      const Clock::time_point prep = Clock::now();
      s = baseline.Build(*db);
      if (!s.ok()) return std::fprintf(stderr, "query_bench: %s\n", s.ToString().c_str()), 1;
      const double prep_ms = Ms(prep);
      std::vector<double> times, brute_cpu;
      std::vector<eval::Neighbor> neighbors;
      for (size_t e : examples) {
        if (!baseline.Holds(infos[e].id)) continue;
        const Clock::time_point t = Clock::now();
        const double cpu_start = ProcessCpuMs();
        s = baseline.KNearest(infos[e].id, top, threads, &neighbors);
        brute_cpu.push_back(ProcessCpuMs() - cpu_start);
        times.push_back(Ms(t));
        if (!s.ok()) return std::fprintf(stderr, "query_bench: %s\n", s.ToString().c_str()), 1;
      }
      brute = Percentiles(times);
      std::printf("%-44s %9.3f %9.3f %8s |\n",
                  ("brute-force DTW k-NN, " + std::string(NodeName(node))).c_str(), brute.median, brute.p99, "1");
      std::printf("  (its features of %zu captures: %.0f ms, beforehand; its threads' CPU time: median %.3f ms)\n",
                  baseline.size(), prep_ms, Median(brute_cpu));
    }
    char ratio[32] = "-";
    if (brute.median > 0) std::snprintf(ratio, sizeof ratio, "%.1fx", brute.median / ours.median);
    std::printf("%-44s %9.3f %9.3f %8s | %8.3f %8.3f %8.3f | %10.0f %8.0f %8.0f\n",
                ("motiondb, " + std::string(NodeName(node))).c_str(), ours.median, ours.p99, ratio, Median(index),
                Median(bound), Median(exact), Median(candidates), Median(visited), Median(aligned));
    const Latency cpu_ms = Percentiles(cpu);
    std::printf("  (its first query, loading what the open database keeps: %.1f ms; the querying thread's CPU time: "
                "median %.3f ms, p99 %.3f ms)\n", warm_ms, cpu_ms.median, cpu_ms.p99);
    std::sort(slow.begin(), slow.end(), [](const Slow& a, const Slow& b) { return a.cpu_ms > b.cpu_ms; });
    for (size_t i = 0; i < std::min(slowest, slow.size()); ++i) {
      const SequenceInfo& info = infos[slow[i].example];
      const QueryStats& st = slow[i].stats;
      std::printf("  slow: %.3f ms CPU, sequence %llu (%s, %u frames): %zu windows, %zu visited, %zu aligned\n",
                  slow[i].cpu_ms, static_cast<unsigned long long>(info.id), info.name.c_str(), info.frame_count,
                  st.windows, st.bound.passed, st.exact.considered);
    }
    if (!cli.empty()) {
      std::vector<double> wall;
      for (size_t i = 0; i < std::min<size_t>(10, examples.size()); ++i) {
        const double ms = CliQueryMs(cli, db_path, infos[examples[i]].id, std::string(NodeName(node)), top);
        if (ms < 0) return std::fprintf(stderr, "query_bench: %s query failed\n", cli.c_str()), 1;
        wall.push_back(ms);
      }
      const Latency l = Percentiles(wall);
      std::printf("  a whole `motiondb query` process: median %.1f ms, max %.1f ms (%zu runs)\n", l.median,
                  *std::max_element(wall.begin(), wall.end()), wall.size());
    }
  }
  return 0;
}
