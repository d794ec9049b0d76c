#include "engine/query/query_engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <unordered_map>

#include "engine/body/body_map.h"
#include "engine/features/features.h"
#include "engine/index/analysis.h"
#include "engine/query/rerank.h"
#include "engine/query/fusion.h"
#include "engine/query/similarity.h"
#include "engine/query/soft_alignment.h"
#include "engine/store/catalog.h"

namespace motiondb::query {

namespace {

// One node's pattern string with its frame ranges.
struct NodeString {
  std::vector<Symbol> symbols;
  std::vector<FrameRange> ranges;
  PatternListView view() const { return {symbols, ranges}; }
};

// The query node and every node its fused score reads: the whole tree for a
// whole-body query (FuseUp), the node and its ancestors for a part (FuseDown).
index::NodeMask NeededNodes(Node node) {
  index::NodeMask mask{};
  if (node == Node::kBody) return index::AllNodes();
  for (Node n = node;; n = NodeParent(n)) {
    mask[static_cast<int>(n)] = true;
    if (n == Node::kBody) break;
  }
  return mask;
}

NodeString FromList(const index::PatternList& list, uint32_t begin, uint32_t end) {
  NodeString s;
  for (size_t i = 0; i < list.patterns.size(); ++i) {
    const uint32_t b = std::max(begin, list.begins[i]), e = std::min(end, list.ends[i]);
    if (b >= e) continue;  // outside the requested frames
    s.symbols.push_back(list.patterns[i]);
    s.ranges.push_back({b, e});
  }
  return s;
}

// The query's strings from a stored sequence: its own pattern lists, clipped to
// the requested frames (it was segmented and mapped when it was indexed).
Status StoredStrings(const store::Txn& txn, const QueryExample& ex, const index::NodeMask& mask,
                     std::array<NodeString, kNodeCount>* out) {
  for (int n = 0; n < kNodeCount; ++n) {
    if (!mask[n]) continue;
    index::PatternList list;
    MOTIONDB_RETURN_IF_ERROR(index::LoadPatternList(txn, ex.sequence_id, static_cast<Node>(n), &list));
    (*out)[n] = FromList(list, ex.begin, ex.end);
  }
  return Status::OK();
}

// The query's strings from a motion: analysed like an ingest, each segment
// mapped to its nearest library pattern.
Status MotionStrings(const store::Txn& txn, index::LibraryCache& libraries, const index::IndexMeta& meta,
                     const Motion& motion, const index::NodeMask& mask, index::SequenceAnalysis* analysis,
                     std::array<NodeString, kNodeCount>* out) {
  body::BodyMap map;
  MOTIONDB_RETURN_IF_ERROR(body::MapSkeleton(motion.skeleton, nullptr, &map));
  MOTIONDB_RETURN_IF_ERROR(index::AnalyzeMotion(motion, map, meta.params, mask, analysis));
  for (int n = 0; n < kNodeCount; ++n) {
    if (!mask[n]) continue;
    std::shared_ptr<const pattern::PatternLibrary> lib;
    MOTIONDB_RETURN_IF_ERROR(libraries.Get(txn, static_cast<Node>(n), meta, &lib));
    const index::NodeSegments& segs = analysis->nodes[n];
    for (Eigen::Index i = 0; i < segs.descriptors.rows(); ++i) {
      pattern::PatternMatch m = lib->Nearest(segs.descriptors.row(i).transpose());
      if (m.index < 0) continue;  // an empty library: nothing can match
      (*out)[n].symbols.push_back(static_cast<Symbol>(m.index));
      (*out)[n].ranges.push_back({segs.begins[static_cast<size_t>(i)], segs.ends[static_cast<size_t>(i)]});
    }
  }
  return Status::OK();
}

// Everything that scores one node of the query against stored pattern lists.
struct NodeMatcher {
  NodeMatcher(int n, const pattern::PatternLibrary& library, float diameter, const NodeString& query)
      : node(n), exact(query.view()), soft(query.view()), affinity(library, diameter, query.symbols) {}

  // The node's similarity (README.md, "Node score"): the mean of the exact
  // (KMP) similarity and the soft alignment — the same evidence read at two
  // resolutions, the pattern itself and its neighbourhood, neither more
  // trustworthy than the other. *range gets KMP's best-matching frames.
  float Score(PatternListView stored, FrameRange* range) {
    const SimilarityResult r = exact.Score(stored);
    *range = r.range;
    return 0.5f * (r.score + soft.Score(stored, affinity));
  }

  int node;
  QueryScorer exact;
  SoftAligner soft;
  PatternAffinity affinity;
};

// Candidate weights by sequence id. Ids are assigned in order, so they are
// nearly dense: a plain array up to a bound (a hash map was the largest cost
// of a query at 100,000 captures, where every sequence is a candidate), and a
// map for any id above it, which a database with many removals may hold.
class CandidateWeights {
 public:
  explicit CandidateWeights(uint64_t sequences) : dense_(4 * sequences + 4096, 0.0), seen_(dense_.size(), 0) {}

  void Add(uint64_t id, double w) {
    if (id >= dense_.size()) {
      sparse_[id] += w;
      return;
    }
    if (!seen_[id]) seen_[id] = 1, touched_.push_back(id);
    dense_[id] += w;
  }

  size_t size() const { return touched_.size() + sparse_.size(); }

  // (-weight, id) of every candidate but `exclude`.
  std::vector<std::pair<double, uint64_t>> Ranked(uint64_t exclude) const {
    std::vector<std::pair<double, uint64_t>> out;
    out.reserve(size());
    for (uint64_t id : touched_)
      if (id != exclude) out.push_back({-dense_[id], id});
    for (const auto& [id, w] : sparse_)
      if (id != exclude) out.push_back({-w, id});
    return out;
  }

 private:
  std::vector<double> dense_;
  std::vector<uint8_t> seen_;
  std::vector<uint64_t> touched_;
  std::unordered_map<uint64_t, double> sparse_;
};

// Sequences sharing patterns with the query, best first. Every node the fused
// score reads contributes (a walk with a different arm swing still shares its
// legs' patterns); each query pattern brings the postings of itself and of its
// neighbours in the library (the same motion, a little different, often falls
// into the next pattern), weighted by affinity and rarity (idf), so a pattern
// every sequence has (standing still) does not crowd out the telling ones.
Status Candidates(const store::Txn& txn, const index::NodeMask& mask,
                  const std::array<const PatternAffinity*, kNodeCount>& affinity, uint64_t total_sequences,
                  uint64_t exclude, size_t limit, std::vector<uint64_t>* out, size_t* found) {
  CandidateWeights weight(total_sequences);
  std::vector<index::PostingEntry> entries;
  std::vector<uint64_t> ids;
  for (int n = 0; n < kNodeCount; ++n) {
    if (!mask[n]) continue;
    for (const auto& [p, a] : affinity[n]->Neighbourhood()) {
      MOTIONDB_RETURN_IF_ERROR(index::LoadPosting(txn, static_cast<Node>(n), p, &entries));
      ids.clear();
      for (size_t i = 0; i < entries.size(); ++i)
        if (i == 0 || entries[i].sequence_id != entries[i - 1].sequence_id) ids.push_back(entries[i].sequence_id);
      const double idf = std::log(1.0 + double(total_sequences) / std::max<size_t>(ids.size(), 1));
      for (uint64_t id : ids) weight.Add(id, a * idf);
    }
  }
  *found = weight.size();
  std::vector<std::pair<double, uint64_t>> ranked = weight.Ranked(exclude);
  if (ranked.size() > limit) {
    std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(limit), ranked.end());
    ranked.resize(limit);
  } else {
    std::sort(ranked.begin(), ranked.end());
  }
  out->clear();
  for (const auto& r : ranked) out->push_back(r.second);
  return Status::OK();
}

}  // namespace

Status RunQuery(const store::Txn& txn, index::LibraryCache& libraries, const QueryExample& ex,
                const QueryOptions& options, std::vector<QueryHit>* hits, QueryStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  *stats = QueryStats();
  hits->clear();
  index::IndexMeta meta;
  bool exists = false;
  MOTIONDB_RETURN_IF_ERROR(index::LoadIndexMeta(txn, &meta, &exists));
  if (!exists) return Status::NotFound("the database has no index (run `motiondb index build`)");
  MOTIONDB_RETURN_IF_ERROR(index::CheckFeaturesVersion(meta.params));
  const Node node = options.node;
  const int qn = static_cast<int>(node);
  const index::NodeMask mask = NeededNodes(node);

  std::array<NodeString, kNodeCount> query;
  index::SequenceAnalysis analysis;
  if (ex.motion) {
    MOTIONDB_RETURN_IF_ERROR(MotionStrings(txn, libraries, meta, *ex.motion, mask, &analysis, &query));
  } else {
    store::SequenceRow row;
    MOTIONDB_RETURN_IF_ERROR(store::LoadSequence(txn, ex.sequence_id, &row));
    MOTIONDB_RETURN_IF_ERROR(StoredStrings(txn, ex, mask, &query));
  }
  stats->query_segments = query[qn].symbols.size();

  std::vector<std::unique_ptr<NodeMatcher>> matchers;
  std::array<const PatternAffinity*, kNodeCount> affinity_of{};
  for (int n = 0; n < kNodeCount; ++n) {
    if (!mask[n]) continue;
    std::shared_ptr<const pattern::PatternLibrary> lib;
    MOTIONDB_RETURN_IF_ERROR(libraries.Get(txn, static_cast<Node>(n), meta, &lib));
    matchers.push_back(std::make_unique<NodeMatcher>(n, *lib, meta.params.max_diameter[n], query[n]));
    affinity_of[n] = &matchers.back()->affinity;
  }
  MDB_stat st;
  MOTIONDB_RETURN_IF_ERROR(txn.TableStat(store::Table::kSegments, &st));
  const uint64_t exclude = !ex.motion && options.exclude_self ? ex.sequence_id : 0;
  std::vector<uint64_t> candidates;
  MOTIONDB_RETURN_IF_ERROR(Candidates(txn, mask, affinity_of, st.ms_entries, exclude,
                                      std::max<size_t>(options.max_candidates, 1), &candidates, &stats->candidates));

  std::vector<Hit> ranked;
  std::unordered_map<uint64_t, QueryHit> details;
  for (uint64_t id : candidates) {
    QueryHit h;
    h.id = id;
    NodeScores raw = AbsentScores();
    for (auto& m : matchers) {
      index::PatternList list;
      MOTIONDB_RETURN_IF_ERROR(index::LoadPatternList(txn, id, static_cast<Node>(m->node), &list));
      FrameRange range;
      raw[m->node] = m->Score(FromList(list, 0, UINT32_MAX).view(), &range);
      if (m->node == qn) h.begin = range.begin, h.end = range.end;
    }
    h.node_scores = raw;
    h.score = FusedScoreFor(raw, node, options.alpha);
    ranked.push_back({id, h.score});
    details[id] = h;
  }
  stats->scored = candidates.size();
  RankHits(&ranked, options.rerank ? std::max(options.rerank_pool, options.top_k) : options.top_k);
  for (const Hit& r : ranked) hits->push_back(details[r.id]);

  if (options.rerank) {
    features::SequenceFeatures coarse;
    if (ex.motion) coarse = features::Coarsen(analysis.features);
    else MOTIONDB_RETURN_IF_ERROR(StoredCoarseFeatures(txn, ex.sequence_id, ex.begin, ex.end, &coarse));
    MOTIONDB_RETURN_IF_ERROR(RerankHits(txn, coarse, node, options.rerank_pool, hits));
    if (hits->size() > options.top_k) hits->resize(options.top_k);
  }
  for (QueryHit& h : *hits) {
    store::SequenceRow row;
    MOTIONDB_RETURN_IF_ERROR(store::LoadSequence(txn, h.id, &row));
    h.name = row.info.name;
  }
  stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return Status::OK();
}

}  // namespace motiondb::query
