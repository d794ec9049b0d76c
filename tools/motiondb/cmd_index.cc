// motiondb index build | index stat, and motiondb segments: the motion index.
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "tools/motiondb/cli.h"
#include "tools/motiondb/pictures.h"

namespace motiondb::cli {

namespace {

// Where the build's time went: the phases' wall and CPU seconds, and the
// analysis split into its steps (CPU seconds summed over threads).
void PrintBuildStages(const IndexBuildReport& r) {
  std::printf("%-18s %9s %9s\n", "stage", "wall s", "cpu s");
  std::printf("%-18s %9.2f %9.2f\n", "analysis", r.analysis_seconds, r.analysis_cpu_seconds);
  const std::pair<const char*, double> steps[] = {
      {"  decode", r.decode_cpu_seconds},           {"  features", r.features_cpu_seconds},
      {"  neighbour graph", r.neighbour_graph_cpu_seconds}, {"  geodesics", r.geodesics_cpu_seconds},
      {"  eigen-solve", r.eigen_solve_cpu_seconds}, {"  cut rule", r.cut_rule_cpu_seconds},
      {"  descriptors", r.descriptors_cpu_seconds}};
  for (const auto& [name, cpu] : steps) std::printf("%-18s %9s %9.2f\n", name, "", cpu);
  std::printf("%-18s %9.2f %9.2f\n", "clustering", r.clustering_seconds, r.clustering_cpu_seconds);
  std::printf("%-18s %9.2f %9.2f\n", "joins", r.assign_seconds, r.assign_cpu_seconds);
  if (r.caught_up > 0)
    std::printf("%-18s %9.2f %9.2f   (%llu captures ingested during the build)\n", "catch up", r.catch_up_seconds,
                r.catch_up_cpu_seconds, (unsigned long long)r.caught_up);
  std::printf("%-18s %9.2f %9.2f\n", "write", r.write_seconds, r.write_cpu_seconds);
  std::printf("%-18s %9.2f %9.2f\n", "total", r.seconds, r.cpu_seconds);
  std::printf("(clustering and joins run beside the analysis, on the thread that takes its captures in order: "
              "their wall time overlaps it, their CPU is that thread's; QT's helper threads count in the total)\n");
}

// "--memory-limit": bytes, or a number with K, M, G or T (powers of 1024, an
// optional B after them: 512M, 1.5GiB, 2G).
CLI::Validator ByteSize() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::string bad = text + " is not a size (bytes, or a number with K, M, G or T: 512M, 2G)";
        size_t used = 0;
        double v = 0;
        try {
          v = std::stod(text, &used);
        } catch (...) {
          return bad;
        }
        std::string unit = text.substr(used);
        if (!unit.empty() && (unit.back() == 'B' || unit.back() == 'b')) unit.pop_back();
        if (unit.size() == 2 && (unit[1] == 'i' || unit[1] == 'I')) unit.pop_back();
        const std::string units = "KMGT";
        double scale = 1;
        if (unit.size() == 1 && units.find(char(std::toupper(unit[0]))) != std::string::npos)
          scale = std::pow(1024.0, double(units.find(char(std::toupper(unit[0]))) + 1));
        else if (!unit.empty())
          return bad;
        if (!std::isfinite(v) || v * scale < 1 || v * scale > 1.8e19) return bad;
        text = std::to_string(static_cast<uint64_t>(v * scale));
        return {};
      },
      "SIZE");
}

// The estimate, in a line a user sees before the build starts.
void PrintEstimate(const IndexBuildEstimate& e) {
  std::fprintf(stderr,
               "motiondb index build: estimated peak memory %.0f MB (%.0f MB allocated, %.0f MB of database file "
               "mapped), limit %.0f MB allocated\n",
               double(e.peak_bytes()) / 1e6, double(e.heap_bytes) / 1e6, double(e.mapped_bytes) / 1e6,
               double(e.limit_bytes) / 1e6);
}

// The estimate's parts (upper bounds) against the peak measured.
void PrintMemory(const IndexBuildEstimate& e) {
  const std::pair<const char*, uint64_t> parts[] = {
      {"  analysis", e.analysis_bytes},    {"  clustering", e.clustering_bytes},
      {"  (QT graph)", e.qt_graph_bytes},  {"  segments", e.plan_bytes},
      {"  write", e.write_bytes},          {"allocated", e.heap_bytes},
      {"database file", e.mapped_bytes},   {"before build", e.resident_bytes},
      {"peak estimate", e.peak_bytes()}};
  std::printf("\n%-18s %12s   (%llu segments at most, %llu in the largest exact-QT run)\n", "memory", "MB",
              (unsigned long long)e.segments, (unsigned long long)e.qt_sample_segments);
  for (const auto& [name, bytes] : parts) std::printf("%-18s %12.1f\n", name, double(bytes) / 1e6);
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0)
    std::printf("%-18s %12.1f\n", "peak measured", double(usage.ru_maxrss) * 1024 / 1e6);
}

void AddIndexBuild(CLI::App& parent, Outcome& out) {
  auto* cmd = parent.add_subcommand("build", "Build or rebuild the whole index (readers see the old one until it is complete)");
  auto db_path = std::make_shared<std::string>();
  auto options = std::make_shared<IndexBuildOptions>();
  auto verbose = std::make_shared<bool>(false);
  cmd->add_option("DB", *db_path, "Database directory")->required();
  cmd->add_option("--pattern-angle", options->pattern_angle_degrees,
                  "QT diameter as a per-bone angle in degrees (default " +
                      std::to_string(static_cast<int>(kDefaultPatternAngleDegrees)) + "; kept by later rebuilds)")
      ->check(RealIn(0, 180, /*open_lo=*/true));
  cmd->add_option("--exact-limit", options->qt_exact_limit,
                  "Segments per node clustered by exact QT; above it a sample is, and the rest join "
                  "as at ingest (default " + std::to_string(kDefaultQtExactLimit) + "; kept by later rebuilds)")
      ->check(WholeIn(1, 4294967295u));
  cmd->add_option("--threads", options->threads,
                  "Threads that decode and analyse captures (default: one per core; the index is the same "
                  "for any count)")
      ->check(WholeIn(1, 256));
  cmd->add_option("--memory-limit", options->memory_limit_bytes,
                  "Refuse to start, writing nothing, when the estimated memory is above SIZE (512M, 2G; "
                  "default " + std::to_string(static_cast<int>(kDefaultMemoryLimitFraction * 100)) +
                      " % of physical memory or of the cgroup's limit)")
      ->transform(ByteSize());
  cmd->add_flag("-v,--verbose", *verbose,
                "Print the time of every stage (wall and CPU seconds) and the memory estimate's parts");
  cmd->callback([&out, db_path, options, verbose] {
    std::unique_ptr<Database> db;
    Status s = OpenDatabase(*db_path, false, &db);
    if (!s.ok()) return void(out.exit_code = Report("index build", s));
    IndexBuildEstimate estimate;
    s = db->EstimateIndexBuild(*options, &estimate);
    if (!s.ok()) return void(out.exit_code = Report("index build", s));
    PrintEstimate(estimate);
    ProgressBar bar("index");
    IndexBuildReport r;
    s = db->BuildIndex([&](size_t done, size_t total, const char* stage) { bar.Update(done, total, stage); }, &r,
                       *options);
    bar.Finish();
    if (!s.ok()) return void(out.exit_code = Report("index build", s));
    for (const auto& skipped : r.skipped)
      std::cerr << "motiondb index build: skipped " << Printable(skipped) << "\n";
    std::printf("indexed %llu sequences: %llu segments (%llu by exact QT), %llu patterns over 18 nodes "
                "(analysis %.2f s, clustering %.2f s, assignment %.2f s, write %.2f s)\n",
                (unsigned long long)r.sequences, (unsigned long long)r.segments,
                (unsigned long long)r.exact_segments, (unsigned long long)r.patterns, r.analysis_seconds,
                r.clustering_seconds, r.assign_seconds, r.write_seconds);
    if (*verbose) PrintBuildStages(r), PrintMemory(r.estimate);
  });
}

void AddIndexStat(CLI::App& parent, Outcome& out) {
  auto* cmd = parent.add_subcommand("stat", "Patterns per node, list lengths and posting sizes");
  auto db_path = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  cmd->add_option("DB", *db_path, "Database directory")->required();
  cmd->add_flag("--json", *as_json, "Print JSON");
  cmd->callback([&out, db_path, as_json] {
    std::unique_ptr<Database> db;
    IndexStats st;
    Status s = OpenDatabase(*db_path, true, &db);
    if (s.ok()) s = db->IndexStat(&st);
    if (!s.ok()) return void(out.exit_code = Report("index stat", s));
    if (*as_json) {
      nlohmann::json nodes = nlohmann::json::object();
      for (const auto& n : st.nodes)
        nodes[std::string(NodeName(n.node))] = {{"patterns", n.patterns}, {"segments", n.segments},
                                               {"postings", n.postings}, {"posting_bytes", n.posting_bytes},
                                               {"posting_chunks", n.posting_chunks}};
      PrintJson(nlohmann::json{{"exists", st.exists}, {"generation", st.generation},
                               {"sequences", st.sequences}, {"nodes", nodes}});
      return;
    }
    if (!st.exists)
      return void(std::printf("no index (run `motiondb index build %s`)\n", Printable(*db_path).c_str()));
    std::printf("index generation %llu, %llu sequences\n\n", (unsigned long long)st.generation,
                (unsigned long long)st.sequences);
    std::printf("%-16s %9s %10s %12s %10s %13s %7s\n", "node", "patterns", "segments", "mean list", "postings",
                "posting bytes", "chunks");
    for (const auto& n : st.nodes)
      std::printf("%-16s %9u %10llu %12.1f %10llu %13llu %7llu\n", std::string(NodeName(n.node)).c_str(),
                  n.patterns, (unsigned long long)n.segments, st.sequences ? double(n.segments) / st.sequences : 0.0,
                  (unsigned long long)n.postings, (unsigned long long)n.posting_bytes,
                  (unsigned long long)n.posting_chunks);
  });
}

}  // namespace

void AddIndex(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("index", "Build and inspect the hierarchical motion index");
  cmd->require_subcommand(1);
  AddIndexBuild(*cmd, out);
  AddIndexStat(*cmd, out);
}

void AddSegments(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("segments", "Show a sequence's cuts and patterns per node");
  auto db_path = std::make_shared<std::string>();
  auto seq = std::make_shared<std::string>();
  auto node_name = std::make_shared<std::string>();
  auto as_json = std::make_shared<bool>(false);
  auto plot = std::make_shared<std::string>();
  cmd->add_option("DB", *db_path, "Database directory")->required();
  cmd->add_option("SEQ", *seq, "Sequence id or name")->required();
  cmd->add_option("--node", *node_name, "One node (default: all 18)");
  cmd->add_flag("--json", *as_json, "Print JSON");
  cmd->add_option("--plot", *plot, "Draw the node's ISOMAP curve with its cuts and pattern ids (OUT.svg or .png; needs --node)");
  cmd->callback([&out, db_path, seq, node_name, as_json, plot] {
    std::vector<Node> nodes;
    if (node_name->empty()) {
      for (int n = 0; n < kNodeCount; ++n) nodes.push_back(static_cast<Node>(n));
    } else if (auto n = ParseNode(*node_name)) {
      nodes.push_back(*n);
    } else {
      return void(out.exit_code = (Report("segments", Status::InvalidArgument("unknown node '" + *node_name + "'")),
                                   kExitUsage));
    }
    view::ImageFormat picture;
    Status s;
    if (!plot->empty() && node_name->empty()) s = Status::InvalidArgument("--plot draws one node: give --node");
    if (s.ok() && !plot->empty()) s = PlotFormat(*plot, &picture);
    if (!s.ok()) return void(out.exit_code = (Report("segments", s), kExitUsage));
    std::unique_ptr<Database> db;
    SequenceInfo info;
    s = OpenDatabase(*db_path, true, &db);
    if (s.ok()) s = db->Find(*seq, &info);
    nlohmann::json all = nlohmann::json::object();
    for (Node n : nodes) {
      std::vector<SegmentInfo> segs;
      if (s.ok()) s = db->Segments(info.id, n, &segs);
      if (!s.ok()) break;
      nlohmann::json arr = nlohmann::json::array();
      for (const auto& g : segs) arr.push_back({{"begin", g.begin}, {"end", g.end}, {"pattern", g.pattern}});
      all[std::string(NodeName(n))] = arr;
      if (*as_json) continue;
      std::printf("%-16s", std::string(NodeName(n)).c_str());
      for (const auto& g : segs) std::printf(" [%u,%u)#%u", g.begin, g.end, g.pattern);
      std::printf("\n");
    }
    if (s.ok() && !plot->empty()) s = PlotSegments(*db, info, nodes[0], *plot);
    if (!s.ok()) return void(out.exit_code = Report("segments", s));
    if (*as_json) PrintJson({{"id", info.id}, {"name", info.name}, {"nodes", all}});
  });
}

}  // namespace motiondb::cli
