#include "engine/query/fusion.h"

#include <algorithm>
#include <cmath>

namespace motiondb::query {

namespace {

int Index(Node n) { return static_cast<int>(n); }

float ClampAlpha(float alpha) { return std::isnan(alpha) ? kDefaultFusionAlpha : std::clamp(alpha, 0.0f, 1.0f); }

// Orders hits best first; NaN after every number.
bool RanksBefore(const Hit& a, const Hit& b) {
  const bool a_nan = std::isnan(a.score);
  const bool b_nan = std::isnan(b.score);
  if (a_nan != b_nan) return b_nan;
  if (!a_nan && a.score != b.score) return a.score > b.score;
  return a.id < b.id;
}

}  // namespace

NodeScores AbsentScores() {
  NodeScores s;
  s.fill(kAbsentScore);
  return s;
}

NodeScores FuseDown(const NodeScores& raw, float alpha) {
  alpha = ClampAlpha(alpha);
  NodeScores fused = raw;
  // Node values are numbered so that every parent precedes its children
  // (motion.h: layer by layer), so one ascending pass is a top-down walk.
  for (int i = 1; i < kNodeCount; ++i) {
    const float parent = fused[Index(NodeParent(static_cast<Node>(i)))];
    if (std::isnan(raw[i]) || std::isnan(parent)) continue;
    fused[i] = alpha * raw[i] + (1.0f - alpha) * parent;
  }
  return fused;
}

NodeScores FuseUp(const NodeScores& raw, float alpha) {
  alpha = ClampAlpha(alpha);
  NodeScores fused = raw;
  // Descending order visits every child before its parent.
  for (int i = kNodeCount - 1; i >= 0; --i) {
    const Node node = static_cast<Node>(i);
    float sum = 0.0f;
    int present = 0;
    for (Node child : NodeChildren(node)) {
      if (std::isnan(fused[Index(child)])) continue;
      sum += fused[Index(child)];
      ++present;
    }
    if (present == 0) continue;  // a leaf, or no evidence below: keep the raw score
    const float children = sum / static_cast<float>(present);
    fused[i] = std::isnan(raw[i]) ? children : alpha * raw[i] + (1.0f - alpha) * children;
  }
  return fused;
}

float FusedScoreFor(const NodeScores& raw, Node node, float alpha) {
  if (node == Node::kBody) return FuseUp(raw, alpha)[Index(node)];
  return FuseDown(raw, alpha)[Index(node)];
}

std::vector<std::pair<Node, float>> FuseDownWeights(Node node, float alpha) {
  alpha = std::clamp(alpha, 0.0f, 1.0f);
  std::vector<std::pair<Node, float>> out;
  float left = 1;
  for (Node n = node; n != Node::kBody; n = NodeParent(n)) {
    out.push_back({n, left * alpha});
    left *= 1 - alpha;
  }
  out.push_back({Node::kBody, left});
  return out;
}

void RankHits(std::vector<Hit>* hits, size_t limit) {
  if (limit < hits->size()) {
    std::partial_sort(hits->begin(), hits->begin() + static_cast<std::ptrdiff_t>(limit), hits->end(),
                      RanksBefore);
    hits->resize(limit);
  } else {
    std::sort(hits->begin(), hits->end(), RanksBefore);
  }
}

}  // namespace motiondb::query
