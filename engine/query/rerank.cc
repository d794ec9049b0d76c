#include "engine/query/rerank.h"

#include <algorithm>
#include <cmath>

#include "engine/index/index_store.h"
#include "engine/query/dtw.h"
#include "engine/query/movement_shares.h"
#include "engine/query/travel.h"

namespace motiondb::query {

namespace {

// A hit at most this many times longer than the query is compared whole.
// Performances of one action differ in length by 2-3x (a tired walk and an
// active one, one cycle more or less), and whole-to-whole DTW aligns them
// within its band (the tempo term, below, charges a modest price for the
// difference), while KMP's range, made of whole segments, can miss part of a
// segment at either end. A hit longer than that holds much more than the
// query's motion; whole-to-whole DTW would charge the query for the unrelated
// remainder, so KMP's stretch (widened to the query's length) is compared.
// Measured both ways: 6 or 8 instead of 4 give bandai dataset-2's whole takes
// mAP 0.818 instead of 0.807 (its quick raises then meet the wave takes
// whole, tempo term and all), but 1.5 s stretches of multi-action takes
// (tools/containment_eval.py, 700 synthetic captures indexed with
// --exact-limit 1024) find the captures that contain their action with P@10
// 0.943 / 0.935 instead of 0.966 (jumps 0.69 / 0.49 instead of 0.88): a
// short example inside longer takes is the case this boundary is for, so it
// stays at 4. A windowed hit's tempo term is that of a hit 4x the query's
// length (RerankHits), so a hit just past the boundary does not undercut
// one just short of it: that took bandai dataset-2's mAP from 0.878 to
// 0.887 (cross-style 0.905 to 0.916) and the 1.5 s stretches from P@10
// 0.983 to 0.986; the demo's 64 and 700 synthetic captures did not change.
constexpr uint32_t kWholeHitRatio = 4;

// The stretch's mean frame is subtracted and what is left divided by its RMS
// (per frame) plus this floor; see "Normalised aspects" in rerank.h. Features
// are unit directions, so an RMS of 0.1 is a swing of ~6 degrees around the
// mean pose: below it a stretch is essentially still and its jitter must not
// be blown up to the scale of a real movement. On bandai dataset-2 floors of
// 0.03, 0.1 and 0.3 give mAP 0.747, 0.764 and 0.754: the choice is not
// sensitive, and 0.1 is the middle of that range, not a tuned optimum.
constexpr float kStillnessFloor = 0.1f;

// The weight of the tempo term (TempoCost, rerank.h). ln(ratio)^2 is ~0 for
// the +-20 % between repeated takes (0.003 at 1.2x), 0.05 at 2x and 0.12 at
// 3x (bandai's styles stretch one action by up to 3.6x, elderly against
// active), against bandai DTW costs (both aspects) of 0-0.25
// for a query's best hit, 0.2-0.95 for its 20th and 0.8-1.5 for its 100th
// (four queries, one per kind of action). On bandai dataset-2 weights 0.05, 0.07,
// 0.1, 0.14, 0.2 and 0.4 give whole-body mAP 0.805, 0.807, 0.807, 0.806,
// 0.802 and 0.784 (0.789 without): flat from 0.05 to 0.2, and 0.1 is the
// middle of that range, not a tuned optimum. |ln ratio| instead of its square
// (charging small differences more) gave 0.801-0.802.
constexpr float kTempoWeight = 0.1f;

// What DTW compares of a stretch (rows = frames): the movement around its
// mean pose, in units of its own amplitude.
Eigen::MatrixXf Normalise(Eigen::MatrixXf m) {
  if (m.rows() == 0) return m;
  m.rowwise() -= m.colwise().mean();
  const float rms = std::sqrt(m.squaredNorm() / static_cast<float>(m.rows()));
  return m / (rms + kStillnessFloor);
}

// StretchCost of stretches already normalised, its tempo term charged as for
// a hit stretch of `tempo_frames` (the compared stretch's own length unless
// the caller says otherwise).
float NormalisedCost(const std::vector<Eigen::MatrixXf>& q, const std::vector<Eigen::MatrixXf>& hit,
                     uint32_t tempo_frames) {
  if (q.size() != hit.size() || q.empty()) return kNoAlignment;
  float total = 0;
  for (size_t k = 0; k < q.size(); ++k) {
    if (q[k].rows() == 0 || hit[k].rows() == 0) return kNoAlignment;
    total += DtwDistance(q[k], hit[k]) / static_cast<float>(q[k].rows() + hit[k].rows());
  }
  if (!std::isfinite(total)) return kNoAlignment;
  return total + TempoCost(static_cast<uint32_t>(q[0].rows()), tempo_frames);
}

// The frames of a hit to compare, in coarse frames: KMP's range, widened
// around its centre to the query's length (clamped to the sequence).
void Window(const features::SequenceFeatures& f, const QueryHit& h, uint32_t query_frames,
            uint32_t* begin, uint32_t* end) {
  uint32_t b = 0, e = f.frames;
  if (h.end > h.begin) b = f.AnalysisFrame(h.begin), e = std::max(b + 1, f.AnalysisFrame(h.end));
  if (e - b < query_frames) {
    const uint32_t grow = query_frames - (e - b);
    b = b > grow / 2 ? b - grow / 2 : 0;
    e = std::min(f.frames, b + query_frames);
    b = e > query_frames ? e - query_frames : 0;
  }
  *begin = b, *end = std::min(e, f.frames);
}

// A hit's coarse features, as its index record stores them.
Status HitFeatures(const store::Txn& txn, uint64_t id, features::SequenceFeatures* out) {
  index::SequenceIndex si;
  MOTIONDB_RETURN_IF_ERROR(index::LoadSequenceIndex(txn, id, &si));
  if (!si.has_coarse)
    return Status::NotSupported("sequence " + std::to_string(id) +
                                ": the index predates stored re-ranking features; " + std::string(index::kRebuildIndex));
  *out = std::move(si.coarse);
  return Status::OK();
}

}  // namespace

Status StoredCoarseFeatures(const store::Txn& txn, uint64_t id, uint32_t begin, uint32_t end,
                            features::SequenceFeatures* out) {
  index::SequenceIndex si;
  MOTIONDB_RETURN_IF_ERROR(index::LoadSequenceIndex(txn, id, &si));
  if (si.has_coarse && begin == 0 && end >= si.coarse.source_frames) {
    *out = std::move(si.coarse);
    return Status::OK();
  }
  features::SequenceFeatures f;
  MOTIONDB_RETURN_IF_ERROR(index::ComputeStoredFeatures(txn, id, index::MapFromLandmarks(si.landmarks), begin, end, &f));
  *out = features::Coarsen(f);
  return Status::OK();
}

float TempoCost(uint32_t query_frames, uint32_t hit_frames) {
  if (query_frames == 0 || hit_frames == 0) return kNoAlignment;
  const float log_ratio = std::log(static_cast<float>(hit_frames) / static_cast<float>(query_frames));
  return kTempoWeight * log_ratio * log_ratio;
}

float StretchCost(const std::vector<Eigen::MatrixXf>& query, const std::vector<Eigen::MatrixXf>& hit) {
  std::vector<Eigen::MatrixXf> q, w;
  for (const auto& m : query) q.push_back(Normalise(m));
  for (const auto& m : hit) w.push_back(Normalise(m));
  return NormalisedCost(q, w, w.empty() ? 0 : static_cast<uint32_t>(w[0].rows()));
}

std::vector<Node> RerankAspects(Node node) {
  if (node == Node::kBody) return {Node::kBody, Node::kTorso};
  return {node};
}

Status RerankHits(const store::Txn& txn, const features::SequenceFeatures& coarse_query, Node node,
                  size_t pool, std::vector<QueryHit>* hits) {
  pool = std::min(pool, hits->size());

  if (pool == 0 || coarse_query.frames == 0) return Status::OK();
  const std::vector<Node> aspects = RerankAspects(node);
  std::vector<Eigen::MatrixXf> q;
  for (Node a : aspects) q.push_back(Normalise(coarse_query.Node(a)));
  const uint32_t query_frames = coarse_query.frames;
  // Travel belongs to the whole body (travel.h): a part query leaves it out.
  const bool travel = node == Node::kBody;
  const TravelSignature query_travel = travel ? TravelOf(coarse_query, 0, query_frames) : TravelSignature{};
  const Eigen::VectorXf query_shares = MovementShares(coarse_query, node, 0, query_frames);

  for (size_t i = 0; i < pool; ++i) {
    QueryHit& h = (*hits)[i];
    features::SequenceFeatures f;
    MOTIONDB_RETURN_IF_ERROR(HitFeatures(txn, h.id, &f));
    h.dtw_cost = kNoAlignment;
    h.score = 0;
    if (f.frames == 0) continue;
    uint32_t b = 0, e = f.frames;
    const bool windowed = f.frames > kWholeHitRatio * query_frames;
    if (windowed) Window(f, h, query_frames, &b, &e);
    std::vector<Eigen::MatrixXf> w;
    for (Node a : aspects) w.push_back(Normalise(f.Node(a).middleRows(b, e - b)));
    // A hit compared on a window pays at least the tempo term of the longest
    // hit compared whole: crossing kWholeHitRatio never makes a hit cheaper.
    const uint32_t tempo_frames = windowed ? std::max(e - b, kWholeHitRatio * query_frames) : e - b;
    h.dtw_cost = NormalisedCost(q, w, tempo_frames);
    h.dtw_cost += SharesCost(query_shares, MovementShares(f, node, b, e));
    if (travel) h.dtw_cost += TravelCost(query_travel, TravelOf(f, b, e));
    if (std::isfinite(h.dtw_cost)) h.score = 1.0f / (1.0f + h.dtw_cost);
    h.begin = f.SourceFrame(b);
    h.end = e >= f.frames ? f.source_frames : f.SourceFrame(e);
  }
  std::stable_sort(hits->begin(), hits->begin() + static_cast<std::ptrdiff_t>(pool),
                   [](const QueryHit& a, const QueryHit& b) {
                     return a.dtw_cost < b.dtw_cost || (a.dtw_cost == b.dtw_cost && a.id < b.id);
                   });
  return Status::OK();
}

}  // namespace motiondb::query
