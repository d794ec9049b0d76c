#include "engine/query/rerank.h"

#include <algorithm>
#include <cmath>

#include "engine/index/index_store.h"
#include "engine/query/dtw.h"
#include "engine/store/catalog.h"

namespace motiondb::query {

namespace {

// Frames [begin, end) of a node's features, averaged in blocks of `step` frames
// (a box filter before decimation, so the 10 fps samples do not alias).
Eigen::MatrixXf Decimate(const Eigen::MatrixXf& frames, uint32_t begin, uint32_t end, int step) {
  end = std::min<uint32_t>(end, static_cast<uint32_t>(frames.rows()));
  begin = std::min(begin, end);
  const Eigen::Index n = (end - begin + step - 1) / step;
  Eigen::MatrixXf out(n, frames.cols());
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Index b = begin + i * step, e = std::min<Eigen::Index>(b + step, end);
    out.row(i) = frames.middleRows(b, e - b).colwise().mean();
  }
  return out;
}

// A hit at most this many times longer than the query is compared whole.
// Performances of one action differ in length by 2-3x (a tired walk and an
// active one, one cycle more or less), and whole-to-whole DTW absorbs that
// within its band, while KMP's range, made of whole segments, can miss part
// of a segment at either end. A hit longer than that holds much more than the
// query's motion; whole-to-whole DTW would charge the query for the unrelated
// remainder, so KMP's stretch (widened to the query's length) is compared.
constexpr uint32_t kWholeHitRatio = 4;

// The stretch's mean frame is subtracted and what is left divided by its RMS
// (per frame) plus this floor; see "Normalised aspects" in rerank.h. Features
// are unit directions, so an RMS of 0.1 is a swing of ~6 degrees around the
// mean pose: below it a stretch is essentially still and its jitter must not
// be blown up to the scale of a real movement. On bandai dataset-2 floors of
// 0.03, 0.1 and 0.3 give mAP 0.747, 0.764 and 0.754: the choice is not
// sensitive, and 0.1 is the middle of that range, not a tuned optimum.
constexpr float kStillnessFloor = 0.1f;

// What DTW compares of a stretch (rows = frames): the movement around its
// mean pose, in units of its own amplitude.
Eigen::MatrixXf Normalise(Eigen::MatrixXf m) {
  if (m.rows() == 0) return m;
  m.rowwise() -= m.colwise().mean();
  const float rms = std::sqrt(m.squaredNorm() / static_cast<float>(m.rows()));
  return m / (rms + kStillnessFloor);
}

// What DTW aligns of frames [begin, end) of a node's features: decimated to
// kRerankFps by `step`, then normalised.
Eigen::MatrixXf Stretch(const Eigen::MatrixXf& frames, uint32_t begin, uint32_t end, int step) {
  return Normalise(Decimate(frames, begin, end, step));
}

int DecimationStep(double fps) { return std::max(1, static_cast<int>(std::lround(fps / kRerankFps))); }

// The analysis frames of a hit to compare: KMP's range, widened around its
// centre to the query's length (clamped to the sequence).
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

}  // namespace

Status StoredFeatures(const store::Txn& txn, uint64_t id, uint32_t begin, uint32_t end,
                      features::SequenceFeatures* out) {
  store::SequenceRow row;
  MOTIONDB_RETURN_IF_ERROR(store::LoadSequence(txn, id, &row));
  end = std::min(end, row.info.frame_count);
  begin = std::min(begin, end);
  Motion motion;
  MOTIONDB_RETURN_IF_ERROR(store::LoadMotion(txn, row, begin, end, &motion));
  index::SequenceIndex si;
  MOTIONDB_RETURN_IF_ERROR(index::LoadSequenceIndex(txn, id, &si));
  return features::ComputeFeatures(motion, index::MapFromLandmarks(si.landmarks), out);
}

std::vector<Node> RerankAspects(Node node) {
  if (node == Node::kBody) return {Node::kBody, Node::kTorso};
  return {node};
}

Status RerankHits(const store::Txn& txn, const features::SequenceFeatures& query, Node node,
                  size_t pool, std::vector<QueryHit>* hits) {
  pool = std::min(pool, hits->size());

  if (pool == 0 || query.frames == 0) return Status::OK();
  const std::vector<Node> aspects = RerankAspects(node);
  const int step = DecimationStep(query.fps);
  std::vector<Eigen::MatrixXf> q;
  for (Node a : aspects) q.push_back(Stretch(query.Node(a), 0, query.frames, step));

  // cost[k][i]: aspect k of hit i, DTW cost per aligned frame pair.
  std::vector<std::vector<float>> cost(aspects.size(), std::vector<float>(pool, kNoAlignment));
  for (size_t i = 0; i < pool; ++i) {
    QueryHit& h = (*hits)[i];
    features::SequenceFeatures f;
    MOTIONDB_RETURN_IF_ERROR(StoredFeatures(txn, h.id, 0, UINT32_MAX, &f));
    if (f.frames == 0) continue;
    uint32_t b = 0, e = 0;
    Window(f, h, query.frames, &b, &e);
    if (f.frames <= kWholeHitRatio * query.frames) b = 0, e = f.frames;
    for (size_t k = 0; k < aspects.size(); ++k) {
      const Eigen::MatrixXf w = Stretch(f.Node(aspects[k]), b, e, step);
      if (w.rows() == 0 || q[k].rows() == 0) continue;
      cost[k][i] = DtwDistance(q[k], w) / static_cast<float>(q[k].rows() + w.rows());
    }
    h.begin = f.SourceFrame(b);
    h.end = e >= f.frames ? f.source_frames : f.SourceFrame(e);
  }
  for (size_t i = 0; i < pool; ++i) {
    float total = 0;
    for (size_t k = 0; k < aspects.size(); ++k) total += cost[k][i];
    QueryHit& h = (*hits)[i];
    h.dtw_cost = total;
    h.score = std::isfinite(total) ? 1.0f / (1.0f + total) : 0.0f;
  }
  std::stable_sort(hits->begin(), hits->begin() + static_cast<std::ptrdiff_t>(pool),
                   [](const QueryHit& a, const QueryHit& b) {
                     return a.dtw_cost < b.dtw_cost || (a.dtw_cost == b.dtw_cost && a.id < b.id);
                   });
  return Status::OK();
}

}  // namespace motiondb::query
