// scale_bench: how motiondb scales with database size, through the public API
// only. For each size N it builds a database of N short synthetic captures
// (tools/synth; plus a row for the Bandai Namco dataset-2 folder when present)
// and measures, each phase in its own forked child so that getrusage gives that
// phase's own CPU time and peak RSS:
//   ingest   N captures into an empty database (no index yet): frames/s
//   build    Database::BuildIndex: wall, CPU, peak RSS
//   grow     M more captures into the indexed database, each indexed in its
//            own ingest transaction: frames/s
//   query    Q queries by stored sequence and by example motion, whole body
//            and left_arm_chain: median and p99 latency
//   brute    brute-force DTW k-NN (engine/eval/dtw_baseline.h) over the same sequences
//            for a few of the same queries: median latency, and its ratio to
//            motiondb's whole-body query
// Prints one table; not run by ctest. Numbers depend on the machine and its
// load: CPU seconds are printed next to wall seconds for that reason.
//
//   scale_bench [--sizes 1000,10000,100000] [--extra 200] [--queries 100]
//               [--brute-queries 5] [--bandai DIR | --no-bandai] [--tmp DIR] [--keep]
//               [--reuse DIR]   (query and brute force on a --keep run's databases)
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "engine/eval/dtw_baseline.h"
#include "engine/ingest/pipeline.h"
#include "engine/segment/timings.h"
#include "motiondb/database.h"
#include "tools/bench/scale_corpus.h"

namespace fs = std::filesystem;
using namespace motiondb;
using motiondb::bench::Corpus;

namespace {

// What a phase child reports through its pipe (plain data).
struct PhaseResult {
  bool ok = false;
  char error[240] = {};
  uint64_t items = 0, frames = 0;
  uint64_t exact = 0;        // build: segments clustered by exact QT
  double seconds = 0;        // of the measured calls only (generation excluded)
  double median_ms[4] = {}, p99_ms[4] = {};
  double extra_seconds = 0;  // phase-specific (brute: feature preparation; ingest: generation CPU)
  // build: CPU seconds of each stage (IndexBuildReport), in kStageNames order.
  double stage_cpu[10] = {};
  // Filled in by the parent from wait4:
  double wall_seconds = 0, cpu_seconds = 0;
  long peak_rss_kb = 0;
};

void SetError(PhaseResult* r, const std::string& what) {
  r->ok = false;
  std::snprintf(r->error, sizeof r->error, "%s", what.c_str());
}

double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Runs `phase` in a forked child; its result comes back through a pipe and its
// own CPU time and peak RSS from wait4.
PhaseResult RunInChild(const std::function<void(PhaseResult*)>& phase) {
  PhaseResult r;
  int fds[2];
  if (pipe(fds) != 0) return SetError(&r, "pipe failed"), r;
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    PhaseResult child;
    phase(&child);
    if (write(fds[1], &child, sizeof child) != sizeof child) _exit(1);
    _exit(0);
  }
  close(fds[1]);
  if (read(fds[0], &r, sizeof r) != sizeof r) SetError(&r, "phase child died");
  close(fds[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  r.wall_seconds = Since(t0);
  r.peak_rss_kb = usage.ru_maxrss;
  r.cpu_seconds = usage.ru_utime.tv_sec + usage.ru_utime.tv_usec * 1e-6 + usage.ru_stime.tv_sec +
                  usage.ru_stime.tv_usec * 1e-6;
  return r;
}

// Median and 99th percentile (nearest rank) of `ms`.
void Percentiles(std::vector<double> ms, double* median, double* p99) {
  if (ms.empty()) return;
  std::sort(ms.begin(), ms.end());
  *median = ms[ms.size() / 2];
  *p99 = ms[std::min(ms.size() - 1, size_t(0.99 * ms.size()))];
}

Status OpenDb(const fs::path& dir, std::unique_ptr<Database>* db) {
  OpenOptions open;
  open.create_if_missing = true;
  return Database::Open(dir, open, db);
}

// Ingests corpus items [first, first + count) through the pipeline of
// `motiondb ingest` (ingest/pipeline.h: prepared on every core, stored in
// group commits). The pipeline's wall time is timed, generation included (it
// stands where parsing a file would); extra_seconds gets the generation's
// CPU seconds, summed over the workers.
void IngestPhase(const Corpus& corpus, const fs::path& dir, size_t first, size_t count, PhaseResult* r) {
  std::unique_ptr<Database> db;
  Status s = OpenDb(dir, &db);
  if (!s.ok()) return SetError(r, s.ToString());
  std::mutex mutex;
  double generation_cpu = 0;
  Status failure;
  const auto t0 = std::chrono::steady_clock::now();
  s = ingest::RunIngestPipeline(
      *db, count,
      [&](size_t i, std::vector<ingest::PipelineItem>* items) {
        items->resize(1);
        ingest::FileOutcome& outcome = (*items)[0].outcome;
        bench::CorpusItem item;
        const double c0 = segment::ThreadCpuSeconds();
        outcome.status = corpus.Load(first + i, &item);
        const double generated = segment::ThreadCpuSeconds() - c0;
        {
          std::lock_guard<std::mutex> lock(mutex);
          generation_cpu += generated;
        }
        if (!outcome.status.ok()) return;
        outcome.name = item.name;
        outcome.frames = item.motion.frame_count;
        IngestOptions options;
        options.name = item.name;
        outcome.status = db->Prepare(std::move(item.motion), options, &(*items)[0].prepared);
      },
      [&](const ingest::PipelineItem& item, size_t) {
        if (!item.outcome.status.ok() && failure.ok()) failure = item.outcome.status;
        r->items += 1;
        r->frames += item.outcome.frames;
      });
  r->seconds = Since(t0);
  r->extra_seconds = generation_cpu;
  if (s.ok()) s = failure;
  if (!s.ok()) return SetError(r, s.ToString());
  r->ok = true;
}

const char* const kStageNames[10] = {"decode",      "features",   "neighbour graph", "geodesics", "eigen-solve",
                                     "cut rule",    "descriptors", "clustering",     "joins",     "write"};

void BuildPhase(const fs::path& dir, PhaseResult* r) {
  std::unique_ptr<Database> db;
  Status s = OpenDb(dir, &db);
  IndexBuildReport report;
  const auto t0 = std::chrono::steady_clock::now();
  if (s.ok()) s = db->BuildIndex({}, &report);
  r->seconds = Since(t0);
  if (!s.ok()) return SetError(r, s.ToString());
  r->items = report.patterns;
  r->frames = report.segments;
  r->median_ms[0] = report.analysis_seconds;
  r->median_ms[1] = report.clustering_seconds;
  r->median_ms[2] = report.write_seconds;
  r->median_ms[3] = report.assign_seconds;
  r->exact = report.exact_segments;
  const double stages[10] = {report.decode_cpu_seconds,       report.features_cpu_seconds,
                             report.neighbour_graph_cpu_seconds, report.geodesics_cpu_seconds,
                             report.eigen_solve_cpu_seconds,  report.cut_rule_cpu_seconds,
                             report.descriptors_cpu_seconds,  report.clustering_cpu_seconds,
                             report.assign_cpu_seconds,       report.write_cpu_seconds};
  std::copy(std::begin(stages), std::end(stages), r->stage_cpu);
  r->ok = true;
}

// Queries by example: the corpus items `examples` (stored ones, so the same
// examples serve QueryStored and brute force). Columns: stored/body,
// stored/part, motion/body, motion/part.
void QueryPhase(const Corpus& corpus, const fs::path& dir, const std::vector<size_t>& examples, PhaseResult* r) {
  std::unique_ptr<Database> db;
  Status s = OpenDb(dir, &db);
  std::vector<double> ms[4];
  const Node nodes[2] = {Node::kBody, Node::kLeftArmChain};
  for (size_t i : examples) {
    bench::CorpusItem item;
    if (s.ok()) s = corpus.Load(i, &item);
    SequenceInfo info;
    if (s.ok()) s = db->Find(item.name, &info);
    for (int k = 0; s.ok() && k < 4; ++k) {
      QueryOptions q;
      q.node = nodes[k % 2];
      q.exclude_self = true;
      std::vector<QueryHit> hits;
      const auto t0 = std::chrono::steady_clock::now();
      s = k < 2 ? db->QueryStored(info.id, 0, UINT32_MAX, q, &hits) : db->Query(item.motion, q, &hits);
      ms[k].push_back(Since(t0) * 1e3);
    }
    if (!s.ok()) break;
    r->items += 1;
  }
  if (!s.ok()) return SetError(r, s.ToString());
  for (int k = 0; k < 4; ++k) Percentiles(ms[k], &r->median_ms[k], &r->p99_ms[k]);
  r->ok = true;
}

// The brute-force DTW baseline (engine/eval/dtw_baseline.h: full DTW on
// heading-normalised joint positions at 10 fps) over every stored sequence, for
// the `examples` (positions in ingest order), leave-one-out: each query ranks
// all other sequences, as `motiondb eval --baseline dtw` does. Its feature
// preparation (its "index") is timed apart from the queries.
void BrutePhase(const fs::path& dir, const std::vector<size_t>& examples, PhaseResult* r) {
  std::unique_ptr<Database> db;
  Status s = OpenDb(dir, &db);
  std::vector<SequenceInfo> infos;
  if (s.ok()) s = db->List(&infos);
  eval::DtwBaseline baseline{eval::BaselineOptions{}};
  const auto t0 = std::chrono::steady_clock::now();
  if (s.ok()) s = baseline.Build(*db);
  r->extra_seconds = Since(t0);
  std::vector<double> ms;
  for (size_t e : examples) {
    if (!s.ok() || e >= infos.size()) break;
    std::vector<eval::Neighbor> ranking;
    const auto t1 = std::chrono::steady_clock::now();
    s = baseline.Neighbors(infos[e].id, &ranking);
    ms.push_back(Since(t1) * 1e3);
    r->items += 1;
  }
  if (!s.ok()) return SetError(r, s.ToString());
  Percentiles(ms, &r->median_ms[0], &r->p99_ms[0]);
  r->ok = true;
}

uint64_t DataFileBytes(const fs::path& dir) {
  std::error_code ec;
  const auto n = fs::file_size(dir / "data.mdb", ec);
  return ec ? 0 : n;
}

struct Settings {
  size_t extra = 200, queries = 100, brute_queries = 5;
  // Rows larger than this skip the index (build, grow, query): ingest and
  // brute force only, for sizes whose index build does not fit the time at hand.
  size_t index_max = SIZE_MAX;
  fs::path tmp;
  bool keep = false;
  // Databases an earlier --keep run left (its motiondb-scale-bench-PID
  // folder): only the query and brute-force phases run, on them.
  fs::path reuse;
};

bool Check(const char* phase, const PhaseResult& r) {
  if (r.ok) return true;
  std::printf("  %s failed: %s\n", phase, r.error);
  return false;
}

// Evenly spread picks of `count` out of [0, n).
std::vector<size_t> Spread(size_t n, size_t count) {
  std::vector<size_t> out;
  count = std::min(count, n);
  for (size_t i = 0; i < count; ++i) out.push_back(i * n / count);
  return out;
}

// The measurements of one row of the summary table.
struct Row {
  std::string data;
  size_t stored = 0;
  PhaseResult ingest, build, grow, query, brute;
  uint64_t bytes = 0;  // data.mdb after grow
};

// Brute-force DTW k-NN over the database in `dir`, compared with the row's
// query latencies when it has them.
void RunBrute(const fs::path& dir, size_t stored, const Settings& set, Row* row) {
  const std::vector<size_t> examples = Spread(stored, set.brute_queries);
  const PhaseResult& brute = row->brute = RunInChild([&](PhaseResult* r) { BrutePhase(dir, examples, r); });
  if (!Check("brute", brute)) return;
  std::printf("  brute    DTW k-NN, all ranked  median %8.2f ms  p99 %8.2f ms  (%llu queries; features %.1f s, "
              "peak %.0f MiB)",
              brute.median_ms[0], brute.p99_ms[0], (unsigned long long)brute.items, brute.extra_seconds,
              brute.peak_rss_kb / 1024.0);
  if (row->query.ok)
    std::printf("  brute/motiondb = %.2fx (stored), %.2fx (by motion)", brute.median_ms[0] / row->query.median_ms[0],
                brute.median_ms[0] / row->query.median_ms[2]);
  std::printf("\n");
}

// The query phase, then brute force over the same database.
void QueryAndBrute(const Corpus& corpus, const fs::path& dir, size_t stored, const Settings& set, Row* row) {
  const std::vector<size_t> examples = Spread(stored, set.queries);
  const PhaseResult& query = row->query =
      RunInChild([&](PhaseResult* r) { QueryPhase(corpus, dir, examples, r); });
  if (!Check("query", query)) return;
  const char* names[4] = {"stored body", "stored left_arm_chain", "motion body", "motion left_arm_chain"};
  for (int k = 0; k < 4; ++k)
    std::printf("  query    %-22s median %8.2f ms  p99 %8.2f ms  (%llu queries)\n", names[k], query.median_ms[k],
                query.p99_ms[k], (unsigned long long)query.items);
  RunBrute(dir, stored, set, row);
  std::fflush(stdout);
}

// One table row: the whole pipeline on `corpus` with `stored` captures before
// the index and the next `extra` after it. Prints each phase as it ends.
Row RunRow(const Corpus& corpus, size_t stored, const Settings& set) {
  Row row;
  row.data = corpus.label();
  row.stored = stored;
  const size_t extra = std::min(set.extra, corpus.size() - stored);
  const std::string name = "scale-" + corpus.label() + "-" + std::to_string(stored);
  if (!set.reuse.empty()) {
    if (!fs::exists(set.reuse / name / "data.mdb")) {
      std::printf("== %s: no database at %s (--reuse takes the folder a --keep run printed)\n",
                  corpus.label().c_str(), (set.reuse / name).c_str());
      return row;
    }
    std::printf("== %s: %zu captures, reusing %s\n", corpus.label().c_str(), stored, (set.reuse / name).c_str());
    QueryAndBrute(corpus, set.reuse / name, stored, set, &row);
    return row;
  }
  const fs::path dir = set.tmp / name;
  fs::remove_all(dir);
  std::printf("== %s: %zu captures, then %zu incrementally\n", corpus.label().c_str(), stored, extra);
  const PhaseResult& ingest = row.ingest =
      RunInChild([&](PhaseResult* r) { IngestPhase(corpus, dir, 0, stored, r); });
  if (!Check("ingest", ingest)) return row;
  std::printf("  ingest   %9llu frames %8.2f s  %9.0f frames/s  %7.2f ms/capture  (cpu %.1f s, of it generation %.1f s; "
              "peak %.0f MiB)\n",
              (unsigned long long)ingest.frames, ingest.seconds, ingest.frames / ingest.seconds,
              ingest.seconds * 1e3 / ingest.items, ingest.cpu_seconds, ingest.extra_seconds,
              ingest.peak_rss_kb / 1024.0);
  const uint64_t raw_bytes = row.bytes = DataFileBytes(dir);
  if (stored > set.index_max) {
    std::printf("  (no index: above --index-max)\n  data.mdb %8.1f MB\n", raw_bytes / 1e6);
    RunBrute(dir, stored, set, &row);
    if (!set.keep) fs::remove_all(dir);
    return row;
  }
  const PhaseResult& build = row.build = RunInChild([&](PhaseResult* r) { BuildPhase(dir, r); });
  if (!Check("build", build)) return row;
  std::printf("  build    %8.2f s wall %8.2f s cpu  peak %7.0f MiB  (analyse %.2f, cluster %.2f, assign %.2f, "
              "write %.2f s; %llu segments, %llu by exact QT, %llu patterns)\n",
              build.seconds, build.cpu_seconds, build.peak_rss_kb / 1024.0, build.median_ms[0], build.median_ms[1],
              build.median_ms[3], build.median_ms[2], (unsigned long long)build.frames,
              (unsigned long long)build.exact, (unsigned long long)build.items);
  std::printf("  stages   cpu s:");
  for (int k = 0; k < 10; ++k) std::printf(" %s %.2f%s", kStageNames[k], build.stage_cpu[k], k < 9 ? "," : "\n");
  const uint64_t indexed_bytes = DataFileBytes(dir);
  const PhaseResult& grow = row.grow;
  if (extra > 0) {
    row.grow = RunInChild([&](PhaseResult* r) { IngestPhase(corpus, dir, stored, extra, r); });
    if (!Check("grow", grow)) return row;
    std::printf("  grow     %9llu frames %8.2f s  %9.0f frames/s  %7.2f ms/capture  (cpu %.1f s, of it generation %.1f s)\n",
                (unsigned long long)grow.frames, grow.seconds, grow.frames / grow.seconds,
                grow.seconds * 1e3 / grow.items, grow.cpu_seconds, grow.extra_seconds);
  }
  row.bytes = DataFileBytes(dir);
  std::printf("  data.mdb %8.1f MB frames only, %8.1f MB indexed, %8.1f MB after grow\n", raw_bytes / 1e6,
              indexed_bytes / 1e6, row.bytes / 1e6);
  QueryAndBrute(corpus, dir, stored, set, &row);
  if (!set.keep) fs::remove_all(dir);
  return row;
}

// frames/s of a phase, or 0 when it did not run.
double Rate(const PhaseResult& r) { return r.ok && r.seconds > 0 ? r.frames / r.seconds : 0; }

void PrintSummary(const std::vector<Row>& rows) {
  std::printf("\n%-10s %7s %9s %9s %8s %8s %8s %9s %8s %15s %15s %15s %9s %7s\n", "data", "N", "frames",
              "ingest/s", "build_s", "cpu_s", "peak_MB", "grow/s", "mdb_MB", "stored_body_ms", "stored_arm_ms",
              "motion_body_ms", "brute_ms", "ratio");
  for (const Row& r : rows) {
    const auto pair = [&](int k) {
      return r.query.ok ? std::to_string(r.query.median_ms[k]).substr(0, 6) + "/" +
                              std::to_string(r.query.p99_ms[k]).substr(0, 6)
                        : std::string("-");
    };
    std::printf("%-10s %7zu %9llu %9.0f %8.2f %8.2f %8.0f %9.0f %8.1f %15s %15s %15s %9.2f %7.2f\n",
                r.data.c_str(), r.stored, (unsigned long long)r.ingest.frames, Rate(r.ingest),
                r.build.ok ? r.build.seconds : 0, r.build.cpu_seconds, r.build.peak_rss_kb / 1024.0,
                Rate(r.grow), r.bytes / 1e6, pair(0).c_str(), pair(1).c_str(), pair(2).c_str(),
                r.brute.ok ? r.brute.median_ms[0] : 0,
                r.brute.ok && r.query.ok ? r.brute.median_ms[0] / r.query.median_ms[0] : 0);
  }
  std::printf("0 or -: not measured (no index above --index-max); query columns: median/p99 ms; ratio = brute-force median / stored_body median (both by a stored sequence, leave-one-out)\n");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"scale_bench: ingest, index build and query against database size"};
  std::vector<size_t> sizes = {1000, 10000, 100000};
  Settings set;
  std::string bandai = std::string(MOTIONDB_SOURCE_DIR) + "/../shared/data/bandai/dataset-2";
  std::string tmp = fs::temp_directory_path().string();
  bool no_bandai = false;
  double min_seconds = 2, max_seconds = 4;
  app.add_option("--sizes", sizes, "synthetic database sizes")->delimiter(',');
  app.add_option("--extra", set.extra, "captures ingested after the index exists");
  app.add_option("--queries", set.queries, "queries per node and kind");
  app.add_option("--brute-queries", set.brute_queries, "brute-force DTW queries");
  app.add_option("--bandai", bandai, "real-data folder (its captures form the first row)");
  app.add_flag("--no-bandai", no_bandai, "skip the real-data row");
  app.add_option("--min-seconds", min_seconds, "shortest synthetic capture");
  app.add_option("--max-seconds", max_seconds, "longest synthetic capture");
  app.add_option("--tmp", tmp, "where the databases are made (removed afterwards)");
  app.add_flag("--keep", set.keep, "keep the databases");
  app.add_option("--index-max", set.index_max, "larger rows: ingest and brute force only");
  std::string reuse;
  app.add_option("--reuse", reuse, "query and brute force only, on the databases a --keep run left in this folder");
  CLI11_PARSE(app, argc, argv);
  set.reuse = reuse;
  set.tmp = fs::path(tmp) / ("motiondb-scale-bench-" + std::to_string(getpid()));
  fs::create_directories(set.tmp);

  std::vector<Row> rows;
  if (!no_bandai && fs::is_directory(bandai)) {
    std::unique_ptr<Corpus> corpus;
    const Status s = bench::FolderCorpus(bandai, &corpus);
    if (!s.ok()) std::printf("bandai: %s\n", s.ToString().c_str());
    // The last ~10 % (at least one) arrive after the index, like new takes.
    else if (corpus->size() > 1) {
      Settings real = set;
      real.extra = std::max<size_t>(1, corpus->size() / 10);
      rows.push_back(RunRow(*corpus, corpus->size() - real.extra, real));
    }
  }
  for (size_t n : sizes) {
    const std::unique_ptr<Corpus> corpus = bench::SyntheticCorpus(n + set.extra, min_seconds, max_seconds);
    rows.push_back(RunRow(*corpus, n, set));
  }
  PrintSummary(rows);
  if (set.keep) std::printf("databases kept in %s (for --reuse)\n", set.tmp.c_str());
  else fs::remove_all(set.tmp);
  return EXIT_SUCCESS;
}
