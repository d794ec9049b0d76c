#include "engine/query/query_engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <numeric>
#include <queue>
#include <unordered_map>

#include "engine/body/body_map.h"
#include "engine/features/features.h"
#include "engine/index/analysis.h"
#include "engine/query/fusion.h"
#include "engine/query/motion_distance.h"
#include "engine/query/pattern_pyramid.h"
#include "engine/query/similarity.h"
#include "engine/query/soft_alignment.h"
#include "engine/query/visit_queue.h"
#include "engine/store/catalog.h"

namespace motiondb::query {

namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A hit more than this many times the example's length is compared on a
// window of the example's length around the index's best match, and pays the
// tempo of a hit this many times the example's length at least, so that being
// longer never makes a hit cheaper. Performances of one action differ in
// length by 2-3x; a 1.5 s example inside 6-10 s takes is what the window is
// for (docs/experiments.md, "Containment").
constexpr uint32_t kWholeHitRatio = 4;

// One node's pattern string with its frame ranges.
struct NodeString {
  std::vector<Symbol> symbols;
  std::vector<FrameRange> ranges;
  PatternListView view() const { return {symbols, ranges}; }
};

// The query node and every node its fused index score reads: the whole tree
// for a whole-body query (FuseUp), the node and its ancestors for a part
// (FuseDown).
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

// The frames a pattern list spans, from its first symbol's to its last's.
uint32_t SpanOf(PatternListView list) {
  if (list.size() == 0) return 0;
  uint32_t first = UINT32_MAX, last = 0;
  for (size_t i = 0; i < list.size(); ++i)
    first = std::min(first, list.ranges[i].begin), last = std::max(last, list.ranges[i].end);
  return last > first ? last - first : 0;
}

// The weight of the pyramids' similarity in a node's index score, the pattern
// evidence taking the rest: the middle of 1/3-2/3, over which the index-only
// mAP moved by 0.01 on dataset-2 and 0.025 on its variants
// (docs/experiments.md, "The index's own ranking").
constexpr float kPyramidWeight = 0.5f;

// Everything that gives one node of a candidate the index's own score. The
// affinity of the soft alignment and the pyramid need the node's pattern
// library and its neighbourhoods, so they are made only when a score is asked
// for; KMP alone (the window of a long hit) needs neither.
struct NodeMatcher {
  NodeMatcher(int n, const NodeString& query)
      : node(n), query(query.view()), query_span(SpanOf(query.view())), exact(query.view()), soft(query.view()) {}

  // The node's score (README.md, "Node score"): the pattern evidence — KMP
  // and the soft alignment, the patterns themselves and their neighbourhoods,
  // each the lesser of its two directions — and the pyramids' similarity, the
  // patterns' representatives, weighed alike. A stored list longer than
  // kWholeHitRatio times the query's span is compared on a window of the
  // query's span around KMP's best match, as the exact stage compares a long
  // hit; a shorter one whole. *range gets KMP's best-matching frames.
  // REQUIRES: affinity, library.
  float Score(PatternListView stored, FrameRange* range) {
    const SimilarityResult r = exact.Score(stored);
    *range = r.range;
    const bool windowed = SpanOf(stored) > kWholeHitRatio * query_span;
    const FrameRange window = windowed ? WindowOf(r.range) : FrameRange{};
    const PatternListView compared = Within(stored, window);
    const float forward = 0.5f * (r.score + soft.Score(stored, *affinity));
    const float backward = 0.5f * (PatternSimilarity(compared, query).score + soft.ScoreReverse(compared, *affinity));
    PyramidOf(stored, *library, window, &stored_pyramid);
    const float pyramids = PyramidSimilarity(pyramid, stored_pyramid, diameter);
    return (1 - kPyramidWeight) * std::min(forward, backward) + kPyramidWeight * pyramids;
  }

  // KMP's best match `match` in a stored list, widened around its centre to
  // the query's span (all of the list when KMP found nothing).
  FrameRange WindowOf(FrameRange match) const {
    if (match.empty()) return {};
    if (match.size() >= query_span) return match;
    const uint32_t centre = match.begin + match.size() / 2;
    const uint32_t begin = centre > query_span / 2 ? centre - query_span / 2 : 0;
    return {begin, begin + query_span};
  }
  // The symbols of `list` with a frame in `window` (all when it is empty).
  static PatternListView Within(PatternListView list, FrameRange window) {
    if (window.empty()) return list;
    size_t b = 0, e = list.size();
    while (b < e && list.ranges[b].end <= window.begin) ++b;
    while (e > b && list.ranges[e - 1].begin >= window.end) --e;
    return {list.symbols.subspan(b, e - b), list.ranges.subspan(b, e - b)};
  }

  int node;
  PatternListView query;
  uint32_t query_span;
  QueryScorer exact;
  SoftAligner soft;
  std::unique_ptr<PatternAffinity> affinity;
  std::shared_ptr<const pattern::PatternLibrary> library;
  std::vector<float> pyramid;         // the query's
  std::vector<float> stored_pyramid;  // scratch, reused from candidate to candidate
  float diameter = 1;                 // the node's QT diameter
};

// The example: its pattern strings (for the index stage, long hits' windows
// and the hits' index scores) and its signature (for the exact stage). A
// stored example's strings are read when first asked for (`Strings`): a
// default query under the candidate cap needs the query node's at most.
struct Example {
  std::array<NodeString, kNodeCount> strings;
  std::array<bool, kNodeCount> has_string{};
  // A stored example: the sequence and frames [begin, end) its strings are read from.
  uint64_t sequence_id = 0;
  uint32_t begin = 0, end = 0;
  features::SequenceSignature signature;

  Status Strings(const store::Txn& txn, int node, const NodeString** out) {
    if (!has_string[node]) {
      index::PatternList list;
      MOTIONDB_RETURN_IF_ERROR(index::LoadPatternList(txn, sequence_id, static_cast<Node>(node), &list));
      strings[node] = FromList(list, begin, end);
      has_string[node] = true;
    }
    *out = &strings[node];
    return Status::OK();
  }
};

Status StoredExample(const store::Txn& txn, const QueryExample& ex, Example* out) {
  store::SequenceRow row;
  MOTIONDB_RETURN_IF_ERROR(store::LoadSequence(txn, ex.sequence_id, &row));
  const uint32_t frames = row.info.frame_count;
  const uint32_t end = ex.end == UINT32_MAX ? frames : ex.end;
  if (ex.begin >= end || end > frames)
    return Status::InvalidArgument("frames " + std::to_string(ex.begin) + ":" + std::to_string(end) + " of sequence " +
                                   std::to_string(ex.sequence_id) + " (" + row.info.name + ") are not within its " +
                                   std::to_string(frames) + " frames");
  out->sequence_id = ex.sequence_id;
  out->begin = ex.begin;
  out->end = end;
  // The whole sequence has its signature stored; a part is made from the
  // coarse features, as a stored one was.
  if (ex.begin == 0 && end == frames) return index::LoadSignature(txn, ex.sequence_id, &out->signature);
  index::SequenceIndex si;
  MOTIONDB_RETURN_IF_ERROR(index::LoadSequenceIndex(txn, ex.sequence_id, &si));
  if (!si.has_coarse) return Status::NotSupported("the index predates coarse features; " + std::string(index::kRebuildIndex));
  const features::SequenceFeatures& c = si.coarse;
  const uint32_t cb = std::min(c.AnalysisFrame(ex.begin), c.frames - 1);
  const uint32_t ce = std::max(cb + 1, end == frames ? c.frames : c.AnalysisFrame(end));
  out->signature = features::SignatureOf(c, cb, ce);
  return Status::OK();
}

// A motion as the example: analysed like an ingest, each segment mapped to
// its nearest library pattern.
Status MotionExample(const store::Txn& txn, index::LibraryCache& libraries, const index::IndexMeta& meta,
                     const Motion& motion, const index::NodeMask& mask, Example* out) {
  body::BodyMap map;
  MOTIONDB_RETURN_IF_ERROR(body::MapMotion(motion, nullptr, &map));
  index::SequenceAnalysis analysis;
  MOTIONDB_RETURN_IF_ERROR(index::AnalyzeMotion(motion, map, meta.params, mask, &analysis));
  for (int n = 0; n < kNodeCount; ++n) {
    if (!mask[n]) continue;
    std::shared_ptr<const pattern::PatternLibrary> lib;
    MOTIONDB_RETURN_IF_ERROR(libraries.Get(txn, static_cast<Node>(n), meta, &lib));
    const index::NodeSegments& segs = analysis.nodes[n];
    for (Eigen::Index i = 0; i < segs.descriptors.rows(); ++i) {
      pattern::PatternMatch m = lib->Nearest(segs.descriptors.row(i).transpose());
      if (m.index < 0) continue;  // an empty library: nothing can match
      out->strings[n].symbols.push_back(static_cast<Symbol>(m.index));
      out->strings[n].ranges.push_back({segs.begins[static_cast<size_t>(i)], segs.ends[static_cast<size_t>(i)]});
    }
    out->has_string[n] = true;
  }
  const features::SequenceFeatures coarse = features::Coarsen(analysis.features);
  if (coarse.frames == 0) return Status::InvalidArgument("the example has no frames");
  out->signature = features::SignatureOf(coarse, 0, coarse.frames);
  return Status::OK();
}

// The example's NodeMatchers, each made on first use, with its affinity only
// when a stage asks for it (`with_affinity`): a default query of a collection
// under the candidate cap needs KMP alone, for its long hits' windows.
class Matchers {
 public:
  Matchers(const store::Txn& txn, QueryCaches& caches, const index::IndexMeta& meta, Example& example)
      : txn_(txn), caches_(caches), meta_(meta), example_(example) {}

  Status Get(int node, bool with_affinity, NodeMatcher** out) {
    if (!of_[node]) {
      const NodeString* string = nullptr;
      MOTIONDB_RETURN_IF_ERROR(example_.Strings(txn_, node, &string));
      of_[node] = std::make_unique<NodeMatcher>(node, *string);
    }
    if (with_affinity && !of_[node]->affinity) {
      std::shared_ptr<const Neighbourhoods> near;
      MOTIONDB_RETURN_IF_ERROR(caches_.neighbourhoods.Get(txn_, caches_.libraries, static_cast<Node>(node), meta_, &near));
      of_[node]->affinity = std::make_unique<PatternAffinity>(*near, example_.strings[node].symbols);
      MOTIONDB_RETURN_IF_ERROR(caches_.libraries.Get(txn_, static_cast<Node>(node), meta_, &of_[node]->library));
      of_[node]->pyramid = PyramidOf(of_[node]->query, *of_[node]->library);
      of_[node]->diameter = meta_.params.max_diameter[node];
    }
    *out = of_[node].get();
    return Status::OK();
  }

 private:
  const store::Txn& txn_;
  QueryCaches& caches_;
  const index::IndexMeta& meta_;
  Example& example_;
  std::array<std::unique_ptr<NodeMatcher>, kNodeCount> of_;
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
  double Of(uint64_t id) const {
    if (id < dense_.size()) return dense_[id];
    auto it = sparse_.find(id);
    return it == sparse_.end() ? 0.0 : it->second;
  }
  size_t size() const { return touched_.size() + sparse_.size(); }

 private:
  std::vector<double> dense_;
  std::vector<uint8_t> seen_;
  std::vector<uint64_t> touched_;
  std::unordered_map<uint64_t, double> sparse_;
};

// The index stage: sequences sharing patterns with the example, best first.
// Every node the fused score reads contributes (a walk with a different arm
// swing still shares its legs' patterns); each query pattern brings the
// postings of itself and of its neighbours in the library (the same motion, a
// little different, often falls into the next pattern), weighted by affinity
// and rarity (idf), so a pattern every sequence has (standing still) does not
// crowd out the telling ones. *out gets rows of `hot`.
//
// When every sequence the filter admits fits under the cap, the exact stage's
// bounds order the visit and the postings would only be read to pass them all
// on: the stage then passes them without reading a posting (at 2,730 captures
// reading them was most of a query's time; docs/experiments.md).
Status Candidates(const store::Txn& txn, const HotIndex& hot, const index::NodeMask& mask, Matchers& matchers,
                  uint64_t exclude, const QueryOptions& options, std::vector<size_t>* out, QueryStats* stats) {
  out->clear();
  // The rows the filter admits (tags are read only when there is a filter).
  std::span<const Tags> tags;
  if (!options.where.empty()) MOTIONDB_RETURN_IF_ERROR(hot.RowTags(txn, &tags));
  auto admitted = [&](size_t r) {
    return hot.sequence_id(r) != exclude && (options.where.empty() || TagsMatch(tags[r], options.where));
  };
  if (options.exact) {
    for (size_t r = 0; r < hot.size(); ++r)
      if (admitted(r)) out->push_back(r);
    if (options.max_candidates == 0 || out->size() <= options.max_candidates) {
      stats->index.considered = stats->index.passed = out->size();
      if (options.trace)
        for (size_t r : *out) stats->index_ids.push_back(hot.sequence_id(r));
      return Status::OK();
    }
    out->clear();
  }
  CandidateWeights weight(hot.size());
  std::vector<index::PostingEntry> entries;
  std::vector<uint64_t> ids;
  for (int n = 0; n < kNodeCount; ++n) {
    if (!mask[n]) continue;
    NodeMatcher* matcher = nullptr;
    MOTIONDB_RETURN_IF_ERROR(matchers.Get(n, /*with_affinity=*/true, &matcher));
    for (const auto& [p, a] : matcher->affinity->Neighbourhood()) {
      MOTIONDB_RETURN_IF_ERROR(index::LoadPosting(txn, static_cast<Node>(n), p, &entries));
      stats->postings_read += entries.size();
      ids.clear();
      for (size_t i = 0; i < entries.size(); ++i)
        if (i == 0 || entries[i].sequence_id != entries[i - 1].sequence_id) ids.push_back(entries[i].sequence_id);
      const double idf = std::log(1.0 + double(hot.size()) / std::max<size_t>(ids.size(), 1));
      for (uint64_t id : ids) weight.Add(id, a * idf);
    }
  }
  stats->index.considered = weight.size();
  const bool all = options.max_candidates == 0;
  std::vector<std::pair<double, size_t>> ranked;  // (-weight, row)
  for (size_t r = 0; r < hot.size(); ++r) {
    if (!admitted(r)) continue;
    const double w = weight.Of(hot.sequence_id(r));
    if (w > 0 || all) ranked.push_back({-w, r});
  }
  const size_t limit = all ? ranked.size() : std::min(options.max_candidates, ranked.size());
  std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(limit), ranked.end());
  for (size_t i = 0; i < limit; ++i) out->push_back(ranked[i].second);
  stats->index.passed = out->size();
  if (options.trace)
    for (size_t r : *out) stats->index_ids.push_back(hot.sequence_id(r));
  return Status::OK();
}

// The exact stage's view of one node of the query, its weight in the fused
// distance (FuseDownWeights) and every row's global terms for the node.
struct ChainNode {
  Node node;
  float weight;
  QueryView query;
  std::span<const float> table;  // HotIndex::GlobalTable(node)
  std::span<const float> keys;   // HotIndex::GlobalKeys(node)
  std::span<const float> parts;  // HotIndex::AspectPartsTable(node)
  int width = 0;                 // GlobalTermsWidth(node)
  int key_width = 0;             // GlobalKeyWidth(node)
  int parts_width = 0;           // AspectPartsWidth(node)
  // The whole body's view in a part query: the weight its moving and gait
  // terms have beyond `weight` (PartTravelWeight), part of its key.
  float travel_extra = 0;
};

// A candidate the visit has reached, on its way through the exact stage.
struct Candidate {
  size_t row = 0;
  // The visit's key: a lower bound of the distance. First the global
  // terms' key (GlobalKeyWidth), then, once `refined`, all of the global
  // terms (`global`) and the alignment's PartsBound.
  float bound = 0;
  float global = 0;
  bool refined = false;
  // A long hit whose windows are not read yet: `bound` is then only the
  // tempo it pays at least (WindowFloor), and the exact stage compares its
  // windows when the visit reaches it (most never are: they cost a read and
  // a decode).
  bool deferred = false;
};

// A hit of `frames` coarse frames (HotIndex::frames), compared on a window
// rather than whole (kWholeHitRatio).
bool IsLongHit(uint32_t frames, uint32_t example_frames) { return frames > kWholeHitRatio * example_frames; }

// The least distance of any hit compared on a window: its tempo term alone,
// for a hit kWholeHitRatio times the example's length, on every node of the
// chain (the other terms are >= 0). Rounded down a little so that it stays
// below the computed distance whatever the float rounding.
float WindowFloor(const std::vector<ChainNode>& chain) {
  const float log_ratio = std::log(static_cast<float>(kWholeHitRatio));
  float weights = 0;
  for (const ChainNode& c : chain) weights += c.weight;
  return 0.999f * weights * kDistanceWeights.tempo * log_ratio * log_ratio;
}

// What a part query adds to the whole body's key (ChainNode::travel_extra),
// of global terms `h`. Two values, so not a kernel's call.
float PartTravelDistance(const ChainNode& c, const float* h) {
  const float* q = c.query.terms.data() + kTravelKeyColumn;
  h += kTravelKeyColumn;
  float travel = 0;
  for (int i = 0; i < kTravelKeyWidth; ++i) travel += (q[i] - h[i]) * (q[i] - h[i]);
  return c.travel_extra * (std::isfinite(travel) ? travel : kNoAlignment);
}

// The weighted distance of the chain's global terms (for node k of the
// chain, terms(k)): their keys, or the rest (the pyramid, and the whole
// body's uneven turn before it). A lower bound of the distance, and with
// both its part that needs no alignment.
enum class TermsPart { kKey, kRest };
// Inlined where it is called (with `part` known there): the bound stage
// runs it on every row, and as a call it cost a whole-body query 1.8 %.
template <class Terms>
[[gnu::always_inline]] inline float ChainDistance(const std::vector<ChainNode>& chain, TermsPart part, Terms terms) {
  float sum = 0;
  for (size_t k = 0; k < chain.size(); ++k) {
    const ChainNode& c = chain[k];
    const int begin = part == TermsPart::kKey ? 0 : c.key_width;
    const int end = part == TermsPart::kKey ? c.key_width : c.width;
    sum += c.weight * GlobalTermsDistance(c.query.terms.data() + begin, terms(k) + begin, end - begin);
  }
  // The whole body is the chain's last node (FuseDownWeights).
  if (part == TermsPart::kKey && chain.back().travel_extra > 0)
    sum += PartTravelDistance(chain.back(), terms(chain.size() - 1));
  return sum;
}
// Of hot index row `row`.
[[gnu::always_inline]] inline float ChainDistance(const std::vector<ChainNode>& chain, TermsPart part, size_t row) {
  if (part == TermsPart::kKey)  // from the keys' own table: the bound stage reads every row's
    return ChainDistance(chain, part, [&](size_t k) { return chain[k].keys.data() + row * size_t(chain[k].key_width); });
  return ChainDistance(chain, part, [&](size_t k) { return chain[k].table.data() + row * size_t(chain[k].width); });
}
// What the hot index's tables hold of a row, for a window's summary: for
// each node of the chain its global terms and its aspect parts, into *out
// (its vectors' memory reused). Every term is the window's own but the
// tempo, which is that of a hit kWholeHitRatio times the example's length
// at least, so that being longer never makes a hit cheaper.
struct WindowTerms {
  std::vector<std::vector<float>> terms, parts;
};
void ChainTerms(const std::vector<ChainNode>& chain, const features::SignatureSummary& s, uint32_t example_frames,
                WindowTerms* out, features::NodeGlobals* globals) {
  out->terms.resize(chain.size());
  out->parts.resize(chain.size());
  const float least_log_seconds = features::LogSeconds(kWholeHitRatio * example_frames);
  for (size_t k = 0; k < chain.size(); ++k) {
    features::GlobalsOf(s, chain[k].node, globals);
    globals->log_seconds = std::max(globals->log_seconds, least_log_seconds);
    out->terms[k].resize(size_t(chain[k].width));
    GlobalTerms(*globals, chain[k].node, out->terms[k].data());
    out->parts[k].resize(size_t(chain[k].parts_width));
    AspectParts(s, chain[k].node, out->parts[k].data());
  }
}
// All of a window's global terms.
float ChainDistance(const std::vector<ChainNode>& chain, const WindowTerms& window) {
  auto of = [&](size_t k) { return window.terms[k].data(); };
  return ChainDistance(chain, TermsPart::kKey, of) + ChainDistance(chain, TermsPart::kRest, of);
}

// The alignment's bounds that read no shape: node k's weighted, saturated
// PartsBound from its global terms terms(k) and aspect parts parts(k), into
// out[k]; returns their sum.
template <class Terms, class Parts>
float ChainPartsBounds(const std::vector<ChainNode>& chain, Terms terms, Parts parts, float* out) {
  float sum = 0;
  for (size_t k = 0; k < chain.size(); ++k) {
    out[k] = chain[k].weight * SaturatedAlignment(PartsBound(chain[k].query, terms(k), parts(k)));
    sum += out[k];
  }
  return sum;
}

// How far apart the windows of a long hit start: half the example's length,
// so that any stretch of its length overlaps a compared window by three
// quarters at least, which the alignment's warping bridges. Steps of 1/8 to
// 1 of the example gave containment the same P@10 at 10x to 1.9x main's CPU;
// 1/2 is the largest that covers every stretch by more than half
// (docs/experiments.md, "Long hits by their best window", which also says
// why the window is no longer the one around KMP's best match).
constexpr uint32_t kWindowStepsPerExample = 2;

// One window of a long hit: its summary but the part that needs its shape
// (features::ShapelessSummaryOf: its signature is made only if the key terms
// this gives leave it a chance), its coarse frames [first, first + the
// example's length) and its source frames [begin, end) in the hit.
struct Window {
  features::SignatureSummary shapeless;
  uint32_t first = 0;
  uint32_t begin = 0, end = 0;
};

// The windows of a long hit compared with the example: stretches of the
// example's length, 1 / kWindowStepsPerExample of it apart, from the
// hit's first frame to its last; *all gets the hit's coarse features, which
// their shapes are made from. `coarse`, *all and *scratch are reused from
// hit to hit, so that their copies of a long hit's record keep their memory.
// *whole is set, and no window made, where KMP matches none of the
// example's patterns at the query node: the hit is then compared whole, as
// a shorter one is, from the hot index, known before its record is read
// (for one V2 query, so were all 656 of its long hits).
Status OpenWindows(const store::Txn& txn, uint64_t id, NodeMatcher& matcher, uint32_t example_frames,
                   index::CoarseStretches& coarse, features::SequenceFeatures* all,
                   features::SignatureScratch* scratch, std::vector<Window>* windows, bool* whole) {
  windows->clear();
  index::PatternList list;
  MOTIONDB_RETURN_IF_ERROR(index::LoadPatternList(txn, id, static_cast<Node>(matcher.node), &list));
  *whole = matcher.exact.Score(FromList(list, 0, UINT32_MAX).view()).range.empty();
  if (*whole) return Status::OK();
  MOTIONDB_RETURN_IF_ERROR(index::LoadCoarseStretches(txn, id, &coarse));
  const features::SequenceFeatures& f = coarse.whole();
  if (f.frames == 0) return Status::Corruption("sequence " + std::to_string(id) + ": indexed without coarse frames");
  const uint32_t length = std::max<uint32_t>(example_frames, 1);
  *whole = f.frames <= length;
  if (*whole) return Status::OK();
  MOTIONDB_RETURN_IF_ERROR(coarse.Stretch(0, f.frames, all));
  const uint32_t step = std::max<uint32_t>(length / kWindowStepsPerExample, 1);
  const uint32_t last = f.frames - length;
  for (uint32_t b = 0;; b = std::min(b + step, last)) {
    const uint32_t e = b + length;
    windows->push_back({features::ShapelessSummaryOf(*all, b, e, scratch), b, f.SourceFrame(b),
                        e >= f.frames ? f.source_frames : f.SourceFrame(e)});
    if (b == last) break;
  }
  return Status::OK();
}

struct Scored {
  size_t row;
  float distance;
  uint32_t begin, end;
  bool operator<(const Scored& o) const { return distance < o.distance || (distance == o.distance && row < o.row); }
};

// What aligning one candidate reuses from candidate to candidate: no
// allocation per candidate.
struct AlignScratch {
  explicit AlignScratch(size_t nodes) : aspects(nodes), tails(nodes), bounds(nodes) {}
  std::vector<AspectViews> aspects;
  std::vector<AlignmentTails> tails;
  std::vector<float> bounds;  // each chain node's weighted, saturated alignment bound
};

// The distance of a shape (and its leaf_ms) whose global terms cost `global`
// and whose alignment's weighted, saturated PartsBound per chain node is
// pb[k], when it can be below `limit`. LB_Keogh node by node, the query's
// own node first (it weighs most), the nodes after it counted at their
// PartsBound: false at the first node whose bound shows it cannot. Else
// each node's alignment may spend what `limit` leaves after the bounds of
// the nodes after it, and *distance is >= limit when one gave up.
bool AlignedDistance(const std::vector<ChainNode>& chain, const float* shape,
                     const std::array<float, kLeafCount>& leaf_ms, float global, const float* pb, float limit,
                     AlignScratch& scratch, float* distance) {
  float lower = global;
  for (size_t k = 0; k < chain.size(); ++k) lower += pb[k];
  if (!(lower < limit)) return false;
  for (size_t k = 0; k < chain.size(); ++k) {
    scratch.aspects[k] = ViewAspects(shape, leaf_ms, chain[k].node);
    const float others = lower - pb[k];
    const float budget = AlignmentBudget((limit - others) / chain[k].weight);
    const float keogh = AlignmentBound(chain[k].query, scratch.aspects[k].span(), budget, &scratch.tails[k]);
    scratch.bounds[k] = chain[k].weight * SaturatedAlignment(keogh);
    lower = others + scratch.bounds[k];
    // A bound that reached its budget stopped early, its tails unfilled:
    // the candidate is given up even where rounding left `lower` a hair
    // below the limit.
    if (!(keogh < budget) || !(lower < limit)) return false;
  }
  float d = global;
  for (size_t k = 0; k < chain.size() && d < limit; ++k) {
    const float later = BoundAfter(scratch.bounds.data(), scratch.bounds.size(), k);
    const float budget = AlignmentBudget((limit - d - later) / chain[k].weight);
    d += chain[k].weight *
         SaturatedAlignment(AlignmentCost(chain[k].query, scratch.aspects[k].span(), budget, &scratch.tails[k]));
  }
  *distance = d;
  return true;
}

// The exact stage: candidates by increasing bound, each compared whole (its
// alignment bounded by LB_Keogh first, then aligned with early abandoning)
// or, a long hit, by its best window, until the next bound cannot beat the
// k-th best distance.
Status ExactStage(const store::Txn& txn, const HotIndex& hot, const std::vector<ChainNode>& chain,
                  Matchers& matchers, int query_node, uint32_t example_frames, std::vector<VisitEntry>&& entries,
                  size_t top_k, bool trace, std::vector<Scored>* best, QueryStats* stats) {
  // The visit order: a candidate whose bound grows (a deferred hit compared
  // whole, a bound refined) goes back in at it.
  VisitQueue visit(std::move(entries));
  std::priority_queue<Scored> heap;  // the best so far, worst on top
  auto worst = [&] { return heap.size() < top_k ? kNoAlignment : heap.top().distance; };
  auto enter = [&](const Scored& s) {
    heap.push(s);
    if (heap.size() > top_k) heap.pop();
  };
  AlignScratch scratch(chain.size());
  // The candidates reached so far, and each one's weighted, saturated
  // PartsBound per chain node once refined.
  std::vector<Candidate> candidates;
  std::vector<float> part_bounds;
  // The long hits' records and windows, reused from hit to hit.
  index::CoarseStretches coarse;
  features::SequenceFeatures hit_features;
  features::SignatureScratch signature_scratch;
  features::SequenceSignature window_signature;
  std::vector<Window> windows;
  std::vector<float> window_keys;
  std::vector<size_t> window_order;
  WindowTerms window_terms;
  std::vector<float> window_bounds(chain.size());
  features::NodeGlobals globals;
  while (!visit.empty()) {
    VisitEntry entry = visit.top();
    if (!(entry.bound < worst())) break;
    visit.pop();
    if (entry.state == kUnreached) {
      Candidate reached;
      reached.row = entry.row;
      reached.deferred = IsLongHit(hot.frames(entry.row), example_frames);
      reached.bound = reached.global = entry.bound;
      entry.state = static_cast<uint32_t>(candidates.size());
      candidates.push_back(std::move(reached));
      part_bounds.resize(candidates.size() * chain.size());
    }
    Candidate& c = candidates[entry.state];
    if (c.deferred) {
      NodeMatcher* matcher = nullptr;
      MOTIONDB_RETURN_IF_ERROR(matchers.Get(query_node, /*with_affinity=*/false, &matcher));
      bool whole = false;
      MOTIONDB_RETURN_IF_ERROR(
          OpenWindows(txn, hot.sequence_id(c.row), *matcher, example_frames, coarse, &hit_features,
                      &signature_scratch, &windows, &whole));
      c.deferred = false;
      if (whole) {  // compared as a hit of its length is: keyed by its global terms' key
        c.global = ChainDistance(chain, TermsPart::kKey, c.row);
        c.bound = std::max(c.bound, c.global);
        visit.push({c.bound, entry.row, entry.state});
        continue;
      }
      ++stats->windows;
      // The hit's distance is its best window's, the first of equals: each
      // window bounded and aligned as a whole candidate is, against the
      // lesser of the k-th best and the best window so far. Windows are
      // tried by increasing key (their global terms' key, which needs no
      // shape and is the same value as their full summary's), so that the
      // best is found early and the rest stop at the first whose key
      // reaches the limit, their shapes never made.
      auto terms_of = [&](size_t k) { return window_terms.terms[k].data(); };
      window_keys.clear();
      for (const Window& w : windows) {
        ChainTerms(chain, w.shapeless, example_frames, &window_terms, &globals);
        window_keys.push_back(ChainDistance(chain, TermsPart::kKey, terms_of));
      }
      window_order.resize(windows.size());
      std::iota(window_order.begin(), window_order.end(), size_t{0});
      std::stable_sort(window_order.begin(), window_order.end(),
                       [&](size_t a, size_t b) { return window_keys[a] < window_keys[b]; });
      constexpr size_t kNone = SIZE_MAX;
      size_t chosen = kNone;
      float chosen_distance = kNoAlignment;
      for (size_t i : window_order) {
        // A window before the chosen one in the hit wins a tie.
        const float tie = std::nextafter(chosen_distance, kNoAlignment);
        if (!(window_keys[i] < std::min(worst(), tie))) break;  // nor can any after it
        const float limit = std::min(worst(), chosen != kNone && i < chosen ? tie : chosen_distance);
        if (!(window_keys[i] < limit)) continue;
        const Window& w = windows[i];
        features::SequenceSignature& signature = window_signature;  // SignatureOf the window's frames
        signature.leaf_ms = w.shapeless.leaf_ms;
        signature.travel = w.shapeless.travel;
        signature.frames = w.shapeless.frames;
        features::ShapeOf(hit_features, w.first, w.first + signature.frames, &signature_scratch, &signature.shape);
        ChainTerms(chain, features::SummaryOf(signature), example_frames, &window_terms, &globals);
        const float global = ChainDistance(chain, window_terms);
        ChainPartsBounds(chain, terms_of, [&](size_t k) { return window_terms.parts[k].data(); },
                         window_bounds.data());
        const bool listed_anyway = chosen == kNone && heap.size() < top_k;
        float distance = 0;
        if (!AlignedDistance(chain, signature.shape.data(), signature.leaf_ms, global, window_bounds.data(), limit,
                             scratch, &distance))
          continue;
        if (distance < limit || listed_anyway) chosen = i, chosen_distance = distance;
      }
      if (chosen == kNone) continue;  // no window can enter: nor can the hit, ever
      ++stats->bound.passed;
      ++stats->exact.considered;
      if (trace) stats->bound_ids.push_back(hot.sequence_id(c.row));
      enter({c.row, chosen_distance, windows[chosen].begin, windows[chosen].end});
      continue;
    }
    float* pb = part_bounds.data() + size_t(entry.state) * chain.size();
    if (!c.refined) {  // the alignment's bounds that read no shape, before one is read
      c.global = c.bound = c.global + ChainDistance(chain, TermsPart::kRest, c.row);
      c.bound += ChainPartsBounds(
          chain, [&](size_t k) { return chain[k].table.data() + c.row * size_t(chain[k].width); },
          [&](size_t k) { return chain[k].parts.data() + c.row * size_t(chain[k].parts_width); }, pb);
      c.refined = true;
      visit.push({c.bound, entry.row, entry.state});
      continue;
    }
    ++stats->bound.passed;
    const HotIndex::Row& row = hot.row(c.row);
    if (trace) stats->bound_ids.push_back(row.sequence_id);
    const float* shape = nullptr;
    MOTIONDB_RETURN_IF_ERROR(hot.Shape(txn, c.row, &shape));
    float distance = 0;
    if (!AlignedDistance(chain, shape, row.summary.leaf_ms, c.global, pb, worst(), scratch, &distance)) continue;
    ++stats->exact.considered;
    if (!(distance < worst()) && heap.size() >= top_k) continue;
    enter({c.row, distance, 0, row.source_frames});
  }
  best->clear();
  for (; !heap.empty(); heap.pop()) best->push_back(heap.top());
  std::sort(best->begin(), best->end());
  stats->exact.passed = best->size();
  return Status::OK();
}

}  // namespace

Status NeighbourhoodCache::Get(const store::Txn& txn, index::LibraryCache& libraries, Node node,
                               const index::IndexMeta& meta, std::shared_ptr<const Neighbourhoods>* out) {
  std::shared_ptr<const pattern::PatternLibrary> library;
  MOTIONDB_RETURN_IF_ERROR(libraries.Get(txn, node, meta, &library));
  const int n = static_cast<int>(node);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!of_[n] || of_[n]->library() != library.get())
    of_[n] = std::make_shared<const Neighbourhoods>(library, meta.params.max_diameter[n]);
  *out = of_[n];
  return Status::OK();
}

namespace {

// The index meta of `txn`'s snapshot, checked: NotFound without an index.
Status QueryableIndex(const store::Txn& txn, QueryCaches& caches, index::IndexMeta* meta) {
  bool exists = false;
  MOTIONDB_RETURN_IF_ERROR(caches.meta.Load(txn, meta, &exists));
  if (!exists) return Status::NotFound("the database has no index (run `motiondb index build`)");
  return index::CheckIndexVersion(meta->params);
}

}  // namespace

Status PreloadQueries(const store::Txn& txn, QueryCaches& caches) {
  index::IndexMeta meta;
  MOTIONDB_RETURN_IF_ERROR(QueryableIndex(txn, caches, &meta));
  std::shared_ptr<const HotIndex> hot;
  MOTIONDB_RETURN_IF_ERROR(caches.hot.Get(txn, meta.generation, &hot));
  bool done = false;
  return hot->ReadShapes(txn, SIZE_MAX, &done);
}

Status RunQuery(const store::Txn& txn, QueryCaches& caches, const QueryExample& ex, const QueryOptions& options,
                std::vector<QueryHit>* hits, QueryStats* stats) {
  const Clock::time_point t0 = Clock::now();
  *stats = QueryStats();
  hits->clear();
  index::IndexMeta meta;
  MOTIONDB_RETURN_IF_ERROR(QueryableIndex(txn, caches, &meta));
  const Node node = options.node;
  const int qn = static_cast<int>(node);
  const index::NodeMask mask = NeededNodes(node);

  // The index stage.
  Example example;
  if (ex.motion) MOTIONDB_RETURN_IF_ERROR(MotionExample(txn, caches.libraries, meta, *ex.motion, mask, &example));
  else MOTIONDB_RETURN_IF_ERROR(StoredExample(txn, ex, &example));
  const NodeString* query_string = nullptr;
  MOTIONDB_RETURN_IF_ERROR(example.Strings(txn, qn, &query_string));
  stats->query_segments = query_string->symbols.size();
  std::shared_ptr<const HotIndex> hot;
  MOTIONDB_RETURN_IF_ERROR(caches.hot.Get(txn, meta.generation, &hot));
  MOTIONDB_RETURN_IF_ERROR(caches.hot.BeginQuery(txn, hot));
  Matchers matchers(txn, caches, meta, example);
  const uint64_t exclude = !ex.motion && options.exclude_self ? ex.sequence_id : 0;
  std::vector<size_t> rows;
  Clock::time_point t = Clock::now();
  MOTIONDB_RETURN_IF_ERROR(Candidates(txn, *hot, mask, matchers, exclude, options, &rows, stats));
  stats->index.seconds = SecondsSince(t);

  // The index's own scores of one row: raw per node, fused, and KMP's range.
  auto index_scores = [&](size_t row, QueryHit* h) -> Status {
    NodeScores raw = AbsentScores();
    for (int n = 0; n < kNodeCount; ++n) {
      if (!mask[n]) continue;
      NodeMatcher* m = nullptr;
      MOTIONDB_RETURN_IF_ERROR(matchers.Get(n, /*with_affinity=*/true, &m));
      index::PatternList list;
      MOTIONDB_RETURN_IF_ERROR(index::LoadPatternList(txn, hot->sequence_id(row), static_cast<Node>(m->node), &list));
      FrameRange range;
      raw[m->node] = m->Score(FromList(list, 0, UINT32_MAX).view(), &range);
      if (m->node == qn && !options.exact) h->begin = range.begin, h->end = range.end;
    }
    h->node_scores = raw;
    h->index_score = FusedScoreFor(raw, node, options.alpha);
    return Status::OK();
  };

  std::vector<Scored> best;
  if (options.exact) {
    // The bound stage.
    t = Clock::now();
    std::vector<ChainNode> chain;
    const auto fused = FuseDownWeights(node, kDistanceWeights.fusion_alpha);
    for (const auto& [n, w] : fused)
      if (w > 0)
        chain.push_back({n, w, PrepareQuery(example.signature, n), hot->GlobalTable(n), hot->GlobalKeys(n),
                         hot->AspectPartsTable(n), GlobalTermsWidth(n), GlobalKeyWidth(n), AspectPartsWidth(n),
                         n == Node::kBody ? std::max(0.0f, PartTravelWeight(fused) - w) : 0.0f});
    const uint32_t example_frames = example.signature.frames;
    // Every candidate keyed by its global terms' key, or, for a hit long
    // enough to be compared on a window, by the least its window costs.
    if (hot->size() > kUnreached) return Status::NotSupported("more than 2^32 - 1 indexed sequences");
    std::vector<VisitEntry> entries(rows.size());
    const float window_floor = WindowFloor(chain);
    for (size_t i = 0; i < rows.size(); ++i) {
      const size_t r = rows[i];
      const float key = IsLongHit(hot->frames(r), example_frames) ? window_floor : ChainDistance(chain, TermsPart::kKey, r);
      entries[i] = {key, static_cast<uint32_t>(r), kUnreached};
    }
    stats->bound.considered = entries.size();
    stats->bound.seconds = SecondsSince(t);
    // The exact stage.
    t = Clock::now();
    MOTIONDB_RETURN_IF_ERROR(ExactStage(txn, *hot, chain, matchers, qn, example_frames, std::move(entries),
                                        options.top_k, options.trace, &best, stats));
    stats->exact.seconds = SecondsSince(t);
  } else {
    for (size_t row : rows) best.push_back({row, 0, 0, 0});
  }

  for (const Scored& s : best) {
    QueryHit h;
    h.id = hot->sequence_id(s.row);
    if (!options.exact || options.index_scores) MOTIONDB_RETURN_IF_ERROR(index_scores(s.row, &h));
    if (options.exact) {
      h.distance = s.distance;
      h.score = 1.0f / (1.0f + s.distance);
      h.begin = s.begin, h.end = s.end;
    } else {
      h.score = h.index_score;
    }
    hits->push_back(std::move(h));
  }
  if (!options.exact) {
    std::vector<Hit> ranked;
    for (size_t i = 0; i < hits->size(); ++i) ranked.push_back({(*hits)[i].id, (*hits)[i].score});
    RankHits(&ranked, options.top_k);
    std::unordered_map<uint64_t, QueryHit> by_id;
    for (QueryHit& h : *hits) by_id[h.id] = std::move(h);
    hits->clear();
    for (const Hit& r : ranked) hits->push_back(std::move(by_id[r.id]));
  }
  for (QueryHit& h : *hits) {
    store::SequenceRow row;
    MOTIONDB_RETURN_IF_ERROR(store::LoadSequence(txn, h.id, &row));
    h.name = row.info.name;
  }
  stats->seconds = SecondsSince(t0);
  return Status::OK();
}

}  // namespace motiondb::query
