#include "engine/query/movement_shares.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace motiondb::query {
namespace {

// The weight. On bandai dataset-2 (whole body, mAP; cross-style in brackets),
// with the travel term (travel.h) in place, weights 0, 0.1, 0.15, 0.2, 0.25,
// 0.3, 0.35, 0.5, 1 give 0.887, 0.901, 0.904, 0.905, 0.906, 0.906, 0.905,
// 0.900, 0.875 (0.916, 0.923, 0.925, 0.924, 0.924, 0.923, 0.922, 0.917,
// 0.897); dataset-1 0.626, 0.637, 0.641, 0.644, 0.647, 0.649, 0.651, 0.656,
// 0.659; the demo's 64 synthetic captures 0.843, 0.850, 0.853, 0.852, 0.850,
// 0.844, 0.841, 0.837, 0.834; 700 synthetic captures 0.892 throughout (0.890
// at 1). A left-arm part query (left_arm_chain, left-arm labels) 0.819 at 0
// and 0.25, 0.815 at 0.5. 0.25 is the middle of 0.15-0.35, where dataset-2
// is flat. Against it, a movement in another part entirely costs 0.5 and the
// 20th hit of a bandai query costs 0.2-0.95 (rerank.cc).
constexpr float kSharesWeight = 0.25f;

}  // namespace

Eigen::VectorXf MovementShares(const features::SequenceFeatures& f, Node node, uint32_t begin, uint32_t end) {
  const auto leaves = NodeLeaves(node);
  Eigen::VectorXf shares = Eigen::VectorXf::Zero(static_cast<Eigen::Index>(leaves.size()));
  end = std::min(end, f.frames);
  if (begin >= end) return shares;
  for (size_t l = 0; l < leaves.size(); ++l) {
    const auto stretch = f.Leaf(leaves[l]).middleRows(begin, end - begin);
    shares[static_cast<Eigen::Index>(l)] = (stretch.rowwise() - stretch.colwise().mean()).squaredNorm();
  }
  const float total = shares.sum();
  if (!(total > 0) || !std::isfinite(total)) return Eigen::VectorXf::Zero(shares.size());
  return (shares / total).cwiseSqrt();
}

float SharesCost(const Eigen::VectorXf& query, const Eigen::VectorXf& hit) {
  if (query.size() != hit.size()) return std::numeric_limits<float>::infinity();
  return kSharesWeight * (query - hit).squaredNorm();
}

}  // namespace motiondb::query
