#include "engine/query/motion_distance.h"

#include <cassert>
#include <cmath>

#include "engine/segment/simd.h"

namespace motiondb::query {

namespace {

float SquaredDistance(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return kNoAlignment;
  float sum = 0;
  for (size_t i = 0; i < a.size(); ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return sum;
}

float Square(float x) { return x * x; }

const size_t kAlignmentRadius = BandRadius(features::kSignatureFrames, features::kSignatureFrames, kDefaultDtwBand);
// AlignmentBound's LB_Enhanced bands at each end: 2 (8 cell costs; an
// alignment computes 288) left the fewest instructions per query at 2,730
// and 10,000 captures among 1-6; more bands rule out more candidates, but
// every visited candidate pays for their cells (docs/experiments.md,
// "LB_Enhanced").
constexpr size_t kEnhancedBands = 2;
static_assert(2 * kEnhancedBands <= features::kSignatureFrames);

Eigen::ArrayXf PartMeans(const FrameMatrix& m) {
  Eigen::ArrayXf out(features::kPyramidParts * m.cols());
  features::PartMeans(m, out.data());
  return out;
}

// Where GlobalTerms puts the pyramid: after the key (and the whole body's uneven turn).
int PyramidOffset(Node node) { return GlobalKeyWidth(node) + (node == Node::kBody ? 1 : 0); }

FrameView View(const FrameMatrix& m) {
  return {m.data(), static_cast<size_t>(m.rows()), static_cast<size_t>(m.cols())};
}

}  // namespace

float TravelDistance(const TravelSignature& q, const TravelSignature& h, const DistanceWeights& w) {
  return w.moving * Square(q.moving - h.moving) +
         w.gait * Square(0.5f * (q.stepping * q.gait - h.stepping * h.gait)) +
         w.direction * (Square(q.moving * q.forward - h.moving * h.forward) + Square(q.moving * q.left - h.moving * h.left)) +
         w.turn * Square(q.turn - h.turn);
}

float GlobalDistance(const NodeGlobals& q, const NodeGlobals& h, const DistanceWeights& w) {
  float d = w.shares * SquaredDistance(q.shares, h.shares) + w.tempo * Square(q.log_seconds - h.log_seconds) +
            w.pyramid * SquaredDistance(q.pyramid, h.pyramid);
  if (q.travels && h.travels)
    d += TravelDistance(q.travel, h.travel, w) + w.uneven_turn * Square(q.uneven_turn - h.uneven_turn);
  if (!q.travels && !h.travels) d += w.amplitude * Square(q.log_amplitude - h.log_amplitude);
  return std::isfinite(d) ? d : kNoAlignment;
}

float PartTravelWeight(const std::vector<std::pair<Node, float>>& fused) {
  if (fused.empty() || fused.front().first == Node::kBody) return 0;
  return fused.front().second;
}

int GlobalKeyWidth(Node node) {
  return static_cast<int>(NodeLeaves(node).size()) + 1 + (node == Node::kBody ? 5 : 1);
}

int GlobalTermsWidth(Node node) {
  int width = 0;
  for (Node l : NodeLeaves(node)) width += features::LeafDim(l);
  return PyramidOffset(node) + features::kPyramidParts * width;
}

void GlobalTerms(const NodeGlobals& g, Node node, float* out, const DistanceWeights& w) {
  const float shares = std::sqrt(w.shares), pyramid = std::sqrt(w.pyramid);
  for (float x : g.shares) *out++ = shares * x;
  *out++ = std::sqrt(w.tempo) * g.log_seconds;
  if (node != Node::kBody) {
    *out++ = std::sqrt(w.amplitude) * g.log_amplitude;
  } else {
    const TravelSignature& t = g.travel;
    assert(g.shares.size() + 1 == kTravelKeyColumn);
    *out++ = std::sqrt(w.moving) * t.moving;
    *out++ = std::sqrt(w.gait) * 0.5f * t.stepping * t.gait;
    *out++ = std::sqrt(w.direction) * t.moving * t.forward;
    *out++ = std::sqrt(w.direction) * t.moving * t.left;
    *out++ = std::sqrt(w.turn) * t.turn;
    *out++ = std::sqrt(w.uneven_turn) * g.uneven_turn;
  }
  for (float x : g.pyramid) *out++ = pyramid * x;
}

// Summed in kLanes fixed lanes, then the lanes in a fixed tree: every clone
// adds the same values in the same order, so a database ranks alike on any
// x86-64 while AVX2 machines take 8 floats a step (the bound stage computes
// this for every candidate: 14 % of a whole-body query at 2,730 captures in
// SSE2).
MOTIONDB_AVX2_CLONE float GlobalTermsDistance(const float* q, const float* h, int width) {
  constexpr int kLanes = 8;
  float lane[kLanes] = {};
  int i = 0;
  for (; i + kLanes <= width; i += kLanes)
    for (int l = 0; l < kLanes; ++l) lane[l] += (q[i + l] - h[i + l]) * (q[i + l] - h[i + l]);
  for (int l = 0; i + l < width; ++l) lane[l] += (q[i + l] - h[i + l]) * (q[i + l] - h[i + l]);
  for (int half = kLanes / 2; half > 0; half /= 2)
    for (int l = 0; l < half; ++l) lane[l] += lane[l + half];
  return std::isfinite(lane[0]) ? lane[0] : kNoAlignment;
}

float SaturatedAlignment(float a, const DistanceWeights& w) {
  return w.alignment_tau * -std::expm1(-a / w.alignment_tau);
}

float AlignmentBudget(float s, const DistanceWeights& w) {
  if (!(s < w.alignment_tau)) return kNoAlignment;
  if (s <= 0) return 0;
  return -w.alignment_tau * std::log1p(-s / w.alignment_tau);
}

QueryView PrepareQuery(const SequenceSignature& s, Node node) {
  QueryView v;
  v.globals = features::GlobalsOf(features::SummaryOf(s), node);
  v.terms.resize(static_cast<size_t>(GlobalTermsWidth(node)));
  GlobalTerms(v.globals, node, v.terms.data());
  v.node = node;
  v.aspects = features::AspectsOf(s, node);
  const Eigen::Index r = static_cast<Eigen::Index>(kAlignmentRadius);
  for (const FrameMatrix& a : v.aspects) {
    FrameMatrix up(a.rows(), a.cols()), lo(a.rows(), a.cols());
    for (Eigen::Index i = 0; i < a.rows(); ++i) {
      const Eigen::Index first = std::max<Eigen::Index>(0, i - r), last = std::min<Eigen::Index>(a.rows() - 1, i + r);
      up.row(i) = a.middleRows(first, last - first + 1).colwise().maxCoeff();
      lo.row(i) = a.middleRows(first, last - first + 1).colwise().minCoeff();
    }
    v.upper_parts.push_back(PartMeans(up));
    v.lower_parts.push_back(PartMeans(lo));
    v.padded_aspects.emplace_back(View(a));
    v.padded_upper.emplace_back(View(up));
    v.padded_lower.emplace_back(View(lo));
    v.upper.push_back(std::move(up));
    v.lower.push_back(std::move(lo));
  }
  return v;
}

int AspectPartsWidth(Node node) {
  int width = 0;
  for (int a = 1; a < features::AspectCount(node); ++a)
    for (Node l : features::AspectLeaves(node, a)) width += features::kPyramidParts * features::LeafDim(l);
  return width;
}

void AspectParts(const features::SignatureSummary& s, Node node, float* out) {
  for (int a = 1; a < features::AspectCount(node); ++a) {
    const features::AspectSlice slice = features::AspectSliceOf(s.leaf_ms, node, a);
    for (int p = 0; p < features::kPyramidParts; ++p) {
      const float* from = s.leaf_pyramid.data() + p * features::kSignatureDims + slice.column;
      for (int c = 0; c < slice.width; ++c) *out++ = from[c] * slice.scale;
    }
  }
}

float PartsBound(const QueryView& q, const float* h_terms, const float* h_parts, const DistanceWeights& w) {
  using Row = Eigen::Map<const Eigen::ArrayXf>;
  auto lb_keogh = [](const auto& u, const auto& l, const auto& x) {
    return ((x - u).max(0.0f).square() + (l - x).max(0.0f).square()).sum();
  };
  float sum = 0;
  for (size_t a = 0; a < q.upper_parts.size(); ++a) {
    const Eigen::ArrayXf& up = q.upper_parts[a];
    const Eigen::Index width = up.size();
    if (a == 0) {
      // The first aspect's part means are GlobalTerms' pyramid, scaled back.
      const float to_means = std::sqrt(static_cast<float>(features::kPyramidParts) / w.pyramid);
      sum += lb_keogh(up, q.lower_parts[a], Row(h_terms + PyramidOffset(q.node), width) * to_means);
    } else {
      sum += lb_keogh(up, q.lower_parts[a], Row(h_parts, width));
      h_parts += width;
    }
  }
  constexpr float kPartFrames = float(features::kSignatureFrames / features::kPyramidParts);
  const float bound = 0.999f * kPartFrames * sum / (2.0f * features::kSignatureFrames);
  return std::isfinite(bound) ? bound : 0.0f;
}

AspectViews ViewAspects(const float* shape, const std::array<float, kLeafCount>& leaf_ms, Node node) {
  AspectViews out;
  out.count = static_cast<size_t>(features::AspectCount(node));
  for (size_t a = 0; a < out.count; ++a) {
    const features::AspectSlice slice = features::AspectSliceOf(leaf_ms, node, static_cast<int>(a));
    out.view[a] = {shape + slice.column, features::kSignatureFrames, static_cast<size_t>(slice.width),
                   features::kSignatureDims, slice.scale};
  }
  return out;
}

AspectViews ViewAspects(const std::vector<FrameMatrix>& aspects) {
  AspectViews out;
  out.count = std::min(aspects.size(), out.view.size());
  for (size_t a = 0; a < out.count; ++a) out.view[a] = View(aspects[a]);
  return out;
}

float AlignmentCost(const QueryView& q, std::span<const FrameView> h, float abandon_above,
                    const AlignmentTails* tails) {
  if (h.size() != q.aspects.size()) return kNoAlignment;
  const float pairs = 2.0f * features::kSignatureFrames;
  float total = 0;
  for (size_t k = 0; k < h.size(); ++k) {
    // What the aspects not aligned yet cost at least.
    const float later = tails ? BoundAfter(tails->bound.data(), tails->bound.size(), k) : 0.0f;
    const float left = abandon_above - total - later;
    const float limit = std::isfinite(left) ? left * pairs : kNoAlignment;
    // The candidate's frames are the rows, so LB_Keogh's terms bound them.
    const FrameView query = q.padded_aspects[k].view();
    const float cost = tails ? DtwDistance(h[k], query, kAlignmentRadius, limit, tails->tail[k].data())
                             : DtwDistance(query, h[k], kAlignmentRadius, limit);
    total += cost / pairs;
    if (!(total < abandon_above)) return kNoAlignment;
  }
  return total;
}

float AlignmentBound(const QueryView& q, std::span<const FrameView> h, float abandon_above,
                     AlignmentTails* tails) {
  if (h.size() != q.aspects.size()) return kNoAlignment;
  const float pairs = 2.0f * features::kSignatureFrames;
  if (tails) tails->bound.resize(h.size()), tails->tail.resize(h.size());
  std::array<float, features::kSignatureFrames + 1> own_tail;
  float total = 0;
  for (size_t k = 0; k < h.size(); ++k) {
    float* tail = tails ? tails->tail[k].data() : own_tail.data();
    const float limit = (abandon_above - total) * pairs;
    float bound = LbKeogh(q.padded_upper[k].view(), q.padded_lower[k].view(), h[k], limit, tail);
    if (bound < limit) {
      // LB_Enhanced: the ends' exact band minima in place of LB_Keogh's rows
      // there (tail[i] sums LB_Keogh's rows i..).
      constexpr size_t n = features::kSignatureFrames, v = kEnhancedBands;
      const float middle = tail[v] - tail[n - v];
      const float ends =
          LbEnhancedEnds(h[k], q.padded_aspects[k].view(), kAlignmentRadius, v, middle, limit / kBoundShare);
      bound = std::max(bound, kBoundShare * (ends + middle));
    }
    bound /= pairs;
    if (tails) tails->bound[k] = bound;
    total += bound;
    if (!(total < abandon_above)) return total;
  }
  return total;
}

}  // namespace motiondb::query
