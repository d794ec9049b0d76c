// segment_corpus_bench: the index build's per-node analysis (SegmentSequence
// of every body node) over the captures of an indexed database, alone: CPU
// seconds per step, and whether the cuts are still the ones the index stored.
//
//   segment_corpus_bench DB [--every N] [--repeats R] [--isomap-stride S]
//
// Every N-th indexed sequence (default 5) is loaded and its features computed
// once, with the landmarks the index recorded; then every node of every one
// is segmented R times (default 3) on this thread. Printed per repeat: the
// CPU seconds of each step (segment/timings.h), and then the nodes whose cuts
// differ from the stored pattern lists' (0 when the analysis still computes
// what the build stored), an FNV-1a hash of every embedding's bits and of
// every cut (equal hashes from two binaries: the same bits, not only the same
// cuts), and the median of the repeats. --isomap-stride replaces the stride
// the index recorded (segment.h), to measure another against it. Not run by
// ctest.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "engine/index/index_store.h"
#include "engine/segment/segment.h"
#include "engine/store/catalog.h"

namespace {

using namespace motiondb;

struct NodeInput {
  Eigen::MatrixXf frames;
  std::vector<uint32_t> stored_cuts;
};

struct Hash {
  uint64_t value = 14695981039346656037ull;
  void Add(const void* data, size_t bytes) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (size_t i = 0; i < bytes; ++i) value = (value ^ p[i]) * 1099511628211ull;
  }
};

Status Load(const std::string& db, int every, segment::SegmentOptions* options, std::vector<NodeInput>* out) {
  std::unique_ptr<store::Env> env;
  store::EnvOptions env_options;
  env_options.read_only = true;
  MOTIONDB_RETURN_IF_ERROR(store::Env::Open(db, env_options, &env));
  std::unique_ptr<store::ReadTxn> txn;
  MOTIONDB_RETURN_IF_ERROR(env->BeginRead(&txn));
  index::IndexMeta meta;
  bool indexed = false;
  MOTIONDB_RETURN_IF_ERROR(index::LoadIndexMeta(*txn, &meta, &indexed));
  if (!indexed) return Status::InvalidArgument(db + ": no index (run motiondb index build)");
  *options = meta.params.segment;
  std::vector<store::SequenceRow> rows;
  MOTIONDB_RETURN_IF_ERROR(store::ListSequences(*txn, &rows));
  for (size_t r = 0; r < rows.size(); r += static_cast<size_t>(every)) {
    const store::SequenceRow& row = rows[r];
    index::SequenceIndex si;
    if (!index::LoadSequenceIndex(*txn, row.info.id, &si).ok()) continue;  // not indexed
    Motion motion;
    MOTIONDB_RETURN_IF_ERROR(store::LoadMotion(*txn, row, 0, row.info.frame_count, &motion));
    features::SequenceFeatures features;
    MOTIONDB_RETURN_IF_ERROR(
        features::ComputeFeatures(motion, index::MapFromLandmarks(si.landmarks), &features));
    for (int n = 0; n < kNodeCount; ++n) {
      NodeInput input;
      input.frames = features.Node(static_cast<Node>(n));
      index::PatternList list;
      MOTIONDB_RETURN_IF_ERROR(index::LoadPatternList(*txn, row.info.id, static_cast<Node>(n), &list));
      input.stored_cuts = list.cuts;
      out->push_back(std::move(input));
    }
  }
  return Status::OK();
}

struct Round {
  segment::SegmentTimings timings;
  double total = 0;
  size_t differing = 0;
  uint64_t embedding_hash = 0, cut_hash = 0;
};

Status RunOnce(const std::vector<NodeInput>& inputs, const segment::SegmentOptions& options, Round* round) {
  Hash embeddings, cuts;
  segment::SegmentTimings t;
  const double start = segment::ThreadCpuSeconds();
  for (const NodeInput& input : inputs) {
    segment::SegmentAnalysis analysis;
    MOTIONDB_RETURN_IF_ERROR(segment::AnalyzeSequence(input.frames, options, &analysis, &t));
    embeddings.Add(analysis.embedding.data(), sizeof(float) * static_cast<size_t>(analysis.embedding.size()));
    cuts.Add(analysis.cuts.data(), sizeof(uint32_t) * analysis.cuts.size());
    if (analysis.cuts != input.stored_cuts) ++round->differing;
  }
  round->total = segment::ThreadCpuSeconds() - start;
  round->timings = t;
  round->embedding_hash = embeddings.value;
  round->cut_hash = cuts.value;
  return Status::OK();
}

int Usage() {
  std::fprintf(stderr, "usage: segment_corpus_bench DB [--every N] [--repeats R] [--isomap-stride S]\n");
  return EXIT_FAILURE;
}

}  // namespace

int main(int argc, char** argv) {
  std::string db;
  int every = 5, repeats = 3, stride = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--every" && i + 1 < argc) every = std::atoi(argv[++i]);
    else if (arg == "--repeats" && i + 1 < argc) repeats = std::atoi(argv[++i]);
    else if (arg == "--isomap-stride" && i + 1 < argc) stride = std::atoi(argv[++i]);
    else if (arg.empty() || arg[0] == '-' || !db.empty()) return Usage();
    else db = arg;
  }
  if (db.empty() || every < 1 || repeats < 1 || stride < 0) return Usage();
  segment::SegmentOptions options;
  std::vector<NodeInput> inputs;
  Status s = Load(db, every, &options, &inputs);
  if (s.ok() && stride != 0) {
    options.isomap_stride = static_cast<uint32_t>(stride);
    s = segment::ValidateOptions(options);
  }
  if (!s.ok()) {
    std::fprintf(stderr, "segment_corpus_bench: %s\n", s.message().c_str());
    return EXIT_FAILURE;
  }
  size_t frames = 0;
  for (const NodeInput& input : inputs) frames += static_cast<size_t>(input.frames.rows());
  std::printf("%zu node sequences, %zu frames (every %d-th sequence of %s)\n", inputs.size(), frames, every,
              db.c_str());
  std::printf("%-6s %9s %9s %9s %9s %9s %9s %18s %18s\n", "repeat", "graph", "geodesic", "eigen", "cut rule",
              "total", "differ", "embedding hash", "cut hash");
  std::vector<double> totals;
  for (int r = 0; r < repeats; ++r) {
    Round round;
    s = RunOnce(inputs, options, &round);
    if (!s.ok()) {
      std::fprintf(stderr, "segment_corpus_bench: %s\n", s.message().c_str());
      return EXIT_FAILURE;
    }
    const segment::SegmentTimings& t = round.timings;
    std::printf("%-6d %9.3f %9.3f %9.3f %9.3f %9.3f %9zu %016llx %016llx\n", r, t.neighbour_graph, t.geodesics,
                t.eigen_solve, t.cut_rule, round.total, round.differing,
                static_cast<unsigned long long>(round.embedding_hash),
                static_cast<unsigned long long>(round.cut_hash));
    totals.push_back(round.total);
  }
  std::sort(totals.begin(), totals.end());
  std::printf("median total CPU s: %.3f\n", totals[totals.size() / 2]);
  return EXIT_SUCCESS;
}
