// motiondb query | eval: retrieval by example, and its evaluation.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "motiondb/eval.h"
#include "motiondb/import.h"
#include "tools/motiondb/cli.h"
#include "tools/motiondb/pictures.h"
#include "tools/serve/query_json.h"

namespace motiondb::cli {

namespace {

// A ranked list of more than this many hits is no query result; the
// exact stage's bounds rule out all but the candidates that can still enter
// it.
constexpr uint64_t kMaxTop = 100000;
constexpr uint64_t kMaxCandidates = 100000000;

struct QueryArgs {
  std::string db, file, seq, frames, render;
  std::string node = std::string(NodeName(QueryOptions().node));
  size_t top = QueryOptions().top_k;
  float alpha = QueryOptions().alpha;
  bool index_only = false, index_scores = false, json = false;
  size_t max_candidates = QueryOptions().max_candidates;
  std::vector<std::string> where;
};

Status ParseNodeArg(const std::string& name, Node* out) {
  auto n = ParseNode(name);
  if (!n) {
    std::string nodes;
    for (int i = 0; i < kNodeCount; ++i) nodes += (i ? ", " : "") + std::string(NodeName(static_cast<Node>(i)));
    return Status::InvalidArgument("unknown node '" + name + "' (the nodes are " + nodes + ")");
  }
  *out = *n;
  return Status::OK();
}

int RunQueryCommand(const QueryArgs& a) {
  QueryOptions options;
  Status s = ParseNodeArg(a.node, &options.node);
  uint32_t begin = 0, end = 0;
  if (s.ok() && a.file.empty() == a.seq.empty()) s = Status::InvalidArgument("give either FILE or --seq SEQ");
  view::ImageFormat picture;
  if (s.ok() && !a.render.empty()) s = view::FormatFromPath(a.render, &picture);
  if (!s.ok()) return Report("query", s), kExitUsage;
  if (s.ok()) s = ParseWhere(a.where, &options.where);
  if (!s.ok()) return Report("query", s), kExitUsage;
  options.top_k = a.top;
  options.alpha = a.alpha;
  options.exact = !a.index_only;
  options.index_scores = a.index_scores;
  options.max_candidates = a.max_candidates;
  std::unique_ptr<Database> db;
  s = OpenDatabase(a.db, true, &db);
  std::vector<QueryHit> hits;
  QueryStats stats;
  view::Take example;  // for --render
  // --frames is checked against the example's own length: a usage error.
  Status range;
  if (s.ok() && !a.file.empty()) {
    Motion m;
    io::ImportOptions import;
    io::ImportWarnings warnings;
    import.warnings = &warnings;
    s = io::ImportFile(a.file, import, &m);
    for (const std::string& w : warnings) Warn("query", w);
    if (s.ok()) range = FrameRange(a.frames, m.frame_count, a.file, &begin, &end);
    if (s.ok() && range.ok() && (begin > 0 || end < m.frame_count)) {
      const size_t c = m.channel_count();
      m.values = std::vector<float>(m.values.begin() + begin * c, m.values.begin() + end * c);
      m.frame_count = end - begin;
    }
    if (s.ok() && range.ok()) s = db->Query(m, options, &hits, &stats);
    if (s.ok() && range.ok() && !a.render.empty()) {
      s = ComputePositions(m, &example.positions);
      example.positions.first_frame = begin;
      example.label = "example  " + a.file + "  " + RangeText(begin, begin + m.frame_count);
    }
  } else if (s.ok()) {
    SequenceInfo info;
    s = db->Find(a.seq, &info);
    options.exclude_self = true;
    if (s.ok()) range = FrameRange(a.frames, info.frame_count, "sequence '" + info.name + "'", &begin, &end);
    if (s.ok() && range.ok()) s = db->QueryStored(info.id, begin, end, options, &hits, &stats);
    if (s.ok() && range.ok() && !a.render.empty()) {
      s = db->Positions(info.id, begin, end, &example.positions);
      const uint32_t first = example.positions.first_frame;
      example.label = "example  " + info.name + "  " + RangeText(first, first + example.positions.frame_count);
    }
  }
  if (!range.ok()) return Report("query", range), kExitUsage;
  if (s.ok() && !a.render.empty()) s = RenderHits(*db, std::move(example), hits, options.node, a.render);
  if (!s.ok()) return Report("query", s);
  if (a.json) {
    PrintJson(serve::QueryJson(a.node, hits, stats));
    return kExitOk;
  }
  std::printf("node %s: %zu candidates of %zu with evidence, %zu bounded past, %zu aligned; %.2f ms\n",
              a.node.c_str(), stats.index.passed, stats.index.considered, stats.bound.passed,
              stats.exact.considered, stats.seconds * 1e3);
  // The index's own score gets a column when it was asked for and is not
  // already the score (--index-only).
  const bool index_column = a.index_scores && options.exact;
  std::printf("%4s %6s  %-48s %7s%s  %s\n", "rank", "id", "name", "score", index_column ? "   index" : "", "frames");
  for (const QueryHit& h : hits) {
    std::printf("%4zu %6llu  %-48s %7.3f", size_t(&h - hits.data()) + 1, (unsigned long long)h.id,
                Printable(h.name).c_str(), h.score);
    if (index_column) std::printf(" %7.3f", h.index_score);
    std::printf("  [%u, %u)\n", h.begin, h.end);
  }
  return kExitOk;
}

struct EvalArgs {
  std::string db, labels, column = eval::EvalOptions().column, exclude_column;
  std::string node = std::string(NodeName(QueryOptions().node));
  float alpha = QueryOptions().alpha;
  bool index_only = false, json = false;
  std::string baseline;  // empty: motiondb's own retrieval; "dtw": the DTW k-NN baseline
  std::string plot;      // --plot OUT.svg
  bool root_motion = false;
  uint32_t every = 1;
  size_t max_candidates = 0;  // 0: score every sequence
};

nlohmann::json MeasuresJson(const eval::Measures& m) {
  return {{"queries", m.queries},   {"p_at_1", m.p_at_1},           {"p_at_10", m.p_at_10},
          {"recall_at_10", m.recall_at_10}, {"r_precision", m.r_precision}, {"map", m.map}};
}

int RunEval(const EvalArgs& a) {
  eval::EvalOptions options;
  options.column = a.column;
  options.exclude_column = a.exclude_column;
  options.query.exact = !a.index_only;
  options.every = a.every;
  options.max_candidates = a.max_candidates;
  options.query.alpha = a.alpha;
  Status s = ParseNodeArg(a.node, &options.query.node);
  if (s.ok() && !a.baseline.empty() && a.baseline != "dtw")
    s = Status::InvalidArgument("unknown --baseline '" + a.baseline + "' (the one baseline is 'dtw')");
  if (s.ok() && a.root_motion && a.baseline.empty()) s = Status::InvalidArgument("--root-motion needs --baseline dtw");
  if (s.ok() && a.max_candidates && !a.baseline.empty())
    s = Status::InvalidArgument("--max-candidates applies to motiondb's retrieval; the baseline ranks every sequence");
  view::ImageFormat picture;
  if (s.ok() && !a.plot.empty()) s = PlotFormat(a.plot, &picture);
  if (!s.ok()) return Report("eval", s), kExitUsage;
  ingest::LabelTable labels;
  std::unique_ptr<Database> db;
  eval::EvalReport r;
  eval::BaselineRun baseline;
  s = ingest::ReadLabels(a.labels, &labels);
  if (s.ok()) s = OpenDatabase(a.db, true, &db);
  if (s.ok() && a.baseline.empty()) s = eval::Evaluate(*db, labels, options, &r);
  if (s.ok() && !a.baseline.empty()) {
    const eval::BaselineOptions method{.node = options.query.node, .root_motion = a.root_motion};
    s = eval::EvaluateDtwBaseline(*db, labels, options, method, &r, &baseline);
  }
  if (s.ok() && !a.plot.empty()) {
    view::RetrievalSummary summary;
    summary.title = "eval " + a.db + "  ·  '" + a.column + "'" +
                    (a.exclude_column.empty() ? "" : ", own " + a.exclude_column + " left out") + "  ·  node " + a.node +
                    (a.baseline.empty() ? "" : "  ·  baseline " + a.baseline);
    for (const auto& [label, m] : r.classes) summary.class_ap.emplace_back(label, m.map);
    summary.map = r.overall.map;
    summary.interpolated_precision.assign(r.interpolated_precision.begin(), r.interpolated_precision.end());
    s = PlotRetrieval(summary, a.plot);
  }
  if (!s.ok()) return Report("eval", s);
  if (a.json) {
    nlohmann::json classes = nlohmann::json::object();
    for (const auto& [label, m] : r.classes) classes[label] = MeasuresJson(m);
    nlohmann::json j = {{"node", a.node}, {"column", a.column}, {"exclude_column", a.exclude_column},
                        {"classes", classes}, {"overall", MeasuresJson(r.overall)},
                        {"latency_ms", {{"median", r.latency_median_ms}, {"p99", r.latency_p99_ms}}}};
    if (a.baseline.empty()) {
      nlohmann::json stages = nlohmann::json::array();
      for (const eval::StageReport& st : r.stages)
        stages.push_back({{"stage", st.name}, {"considered", st.considered}, {"passed", st.passed},
                          {"median_ms", st.median_ms}, {"recall_top", st.recall_top},
                          {"recall_relevant", st.recall_relevant}});
      j["default_query"] = {{"top_k", options.stage_top_k},
                            {"latency_ms", {{"median", r.default_latency_median_ms}, {"p99", r.default_latency_p99_ms}}},
                            {"stages", stages}};
      if (!r.index_cuts.empty()) {
        nlohmann::json cuts = nlohmann::json::array();
        for (const eval::CutReport& c : r.index_cuts)
          cuts.push_back({{"candidates", c.candidates}, {"recall_top", c.recall_top},
                          {"recall_relevant", c.recall_relevant}});
        j["index_ranking_cuts"] = cuts;
      }
    }
    if (!a.baseline.empty())
      j["baseline"] = {{"method", a.baseline}, {"root_motion", a.root_motion}, {"fps", eval::kBaselineFps},
                       {"sequences", baseline.sequences}, {"feature_seconds", baseline.feature_seconds},
                       {"skipped", baseline.skipped}};
    PrintJson(j);
    return kExitOk;
  }
  std::printf("leave-one-out on '%s'%s%s, node %s\n", Printable(a.column).c_str(),
              a.exclude_column.empty() ? "" : ", leaving out the query's own ", Printable(a.exclude_column).c_str(),
              a.node.c_str());
  if (!a.baseline.empty()) {
    std::printf("baseline: brute-force k-NN, full multivariate DTW on heading-normalised joint positions at %g fps%s\n",
                eval::kBaselineFps, a.root_motion ? " with root motion" : "");
    std::printf("features of %zu sequences in %.2f s\n", baseline.sequences, baseline.feature_seconds);
    for (const std::string& why : baseline.skipped) std::printf("skipped %s\n", Printable(why).c_str());
  }
  std::printf("\n");
  std::printf("%-28s %7s %6s %6s %9s %7s %6s\n", "class", "queries", "P@1", "P@10", "recall@10", "R-prec", "AP");
  auto row = [](const std::string& name, const eval::Measures& m) {
    std::printf("%-28s %7zu %6.3f %6.3f %9.3f %7.3f %6.3f\n", Printable(name).c_str(), m.queries, m.p_at_1, m.p_at_10,
                m.recall_at_10, m.r_precision, m.map);
  };
  for (const auto& [label, m] : r.classes) row(label, m);
  row("all (mAP in the last column)", r.overall);
  std::printf("\nranking the whole database: median %.2f ms, p99 %.2f ms per query\n", r.latency_median_ms,
              r.latency_p99_ms);
  if (a.baseline.empty()) {
    std::printf("a default query (top %zu): median %.2f ms, p99 %.2f ms; its stages:\n", options.stage_top_k,
                r.default_latency_median_ms, r.default_latency_p99_ms);
    std::printf("  %-6s %11s %9s %10s %11s %16s\n", "stage", "considered", "passed", "median ms", "recall@top",
                "recall relevant");
    for (const eval::StageReport& st : r.stages)
      std::printf("  %-6s %11.1f %9.1f %10.3f %11.3f %16.3f\n", st.name.c_str(), st.considered, st.passed,
                  st.median_ms, st.recall_top, st.recall_relevant);
    if (!r.index_cuts.empty()) {
      std::printf("the index's ranking cut at N candidates keeps, of the default query's top %zu and of all relevant:\n",
                  options.stage_top_k);
      std::printf("  %10s %11s %16s\n", "candidates", "recall@top", "recall relevant");
      for (const eval::CutReport& c : r.index_cuts)
        std::printf("  %10zu %11.3f %16.3f\n", c.candidates, c.recall_top, c.recall_relevant);
    }
  }
  return kExitOk;
}

// --index-only, the same for query and eval.
void AddIndexOnlyOption(CLI::App* cmd, bool* index_only) {
  cmd->add_flag("--index-only", *index_only,
                "Rank by the index's own score (KMP and soft alignment of the pattern lists both ways, and their "
                "pattern pyramids, fused over the body tree) without the exact stage: the paper's method; eval also "
                "reports what cuts of that ranking keep of the default query's hits");
}

}  // namespace

void AddQuery(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("query", "Find the stored motions most like an example");
  auto a = std::make_shared<QueryArgs>();
  cmd->add_option("DB", a->db, "Database directory")->required();
  cmd->add_option("FILE", a->file, "A BVH, AMC or glTF capture to use as the example (file.glb#anim for one animation)");
  cmd->add_option("--seq", a->seq, "A stored sequence (id or name) as the example");
  cmd->add_option("--frames", a->frames, "Frames A:B of the example, A < B <= its frames (either may be left out)");
  cmd->add_option("--node", a->node, "Body node to match (body, left_arm_chain, ...)")->capture_default_str();
  cmd->add_option("--top", a->top, "Number of hits")->capture_default_str()->check(WholeIn(1, kMaxTop));
  cmd->add_option("--alpha", a->alpha, "Fusion weight of a node's own index score (the index's ranking and --index-scores; the exact distance fuses with its own)")
      ->capture_default_str()
      ->check(RealIn(0, 1));
  AddIndexOnlyOption(cmd, &a->index_only);
  cmd->add_flag("--index-scores", a->index_scores,
                "Also give each hit the index's own scores (KMP and soft alignment of every node's pattern list, "
                "fused: the `index` column, and index_score / node_scores in --json); they cost a read of the "
                "hits' pattern lists and the pattern libraries");
  cmd->add_option("--where", a->where,
                  "Only sequences tagged KEY=VALUE (repeatable; all must hold); applied before scoring");
  cmd->add_option("--max-candidates", a->max_candidates,
                  "Candidates the index stage passes on at most (those sharing the most rare patterns with the "
                  "example, read from the postings); 0: every indexed sequence, each visited only if its lower "
                  "bound can still enter the top")
      ->capture_default_str()
      ->check(WholeIn(0, kMaxCandidates));
  cmd->add_flag("--json", a->json, "Print JSON");
  cmd->add_option("--render", a->render,
                  "Also draw the example and its hits, one row each at its matching frames (OUT.svg, .png or .gif)");
  cmd->callback([&out, a] { out.exit_code = RunQueryCommand(*a); });
}

void AddEval(CLI::App& app, Outcome& out) {
  auto* cmd = app.add_subcommand("eval", "Leave-one-out retrieval quality over a labelled database");
  auto a = std::make_shared<EvalArgs>();
  cmd->add_option("DB", a->db, "Database directory")->required();
  cmd->add_option("--labels", a->labels, "TSV of labels (first column: sequence name)")->required();
  cmd->add_option("--column", a->column, "Label column that defines relevance")->capture_default_str();
  cmd->add_option("--exclude-column", a->exclude_column,
                  "Leave out items sharing the query's value in this column (e.g. style)");
  cmd->add_option("--node", a->node, "Body node to match")->capture_default_str();
  cmd->add_option("--alpha", a->alpha, "Fusion weight of a node's own index score (the index's ranking and --index-scores; the exact distance fuses with its own)")
      ->capture_default_str()
      ->check(RealIn(0, 1));
  AddIndexOnlyOption(cmd, &a->index_only);
  cmd->add_option("--baseline", a->baseline,
                  "Evaluate a baseline instead: 'dtw' = brute-force DTW k-NN on joint positions at 10 fps");
  cmd->add_flag("--root-motion", a->root_motion, "With --baseline dtw: add root speed, turn rate and height");
  cmd->add_option("--every", a->every,
                  "Query only every K-th labelled sequence (a sample of a large database; all stay candidates)")
      ->capture_default_str()
      ->check(WholeIn(1, 1000000));
  cmd->add_option("--max-candidates", a->max_candidates,
                  "Rank at most N candidates per query (default: every indexed sequence, so AP sees the whole "
                  "ranking)")
      ->check(WholeIn(1, kMaxCandidates));
  cmd->add_flag("--json", a->json, "Print JSON");
  cmd->add_option("--plot", a->plot, "Also draw per-class AP and the precision-recall curve (OUT.svg or .png)");
  cmd->callback([&out, a] { out.exit_code = RunEval(*a); });
}

}  // namespace motiondb::cli
